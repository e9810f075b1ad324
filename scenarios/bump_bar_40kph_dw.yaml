# The double-wishbone sedan (vehicles/sedan_dw.yaml) at 40 km/h over a 10 mm x 10 mm
# rectangular bar across both tracks (the paper's bar input), as bump_bar_40kph.yaml: the
# front axle is at x = 0 when the 1 s run-in at speed starts, so it reaches the bar (x = 15 m)
# about 0.35 s into the 3 s record.
vehicle: ../vehicles/sedan_dw.yaml
speed: 40                        # km/h
duration: 3.0                    # recorded time, s
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 15.0, height: 0.01, width: 0.01}   # m
solver:
  dt: 0.00025                    # s (convergence: halving it changes every rmsi_peak < 1 %)
output:
  rate: 2000                     # Hz
  rmsi_window: 0.04              # s
