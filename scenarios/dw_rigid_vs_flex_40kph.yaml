# The paper's comparison on the double-wishbone sedan with its body model
# (vehicles/sedan_dw_flex.yaml) at 40 km/h over the 10 mm x 10 mm rectangular bar, the body
# rigid and flexible (flexride compare runs both: same road, same settle, same step), as
# rigid_vs_flex_40kph.yaml; the modes coupled at the coil-overs' chassis ends (each unit's
# end follows its node, its force loads the modes there).
vehicle: ../vehicles/sedan_dw_flex.yaml
speed: 40                        # km/h
duration: 3.0                    # recorded time, s
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 15.0, height: 0.01, width: 0.01}   # m
body:
  type: flexible                 # flexride run: the flexible body; compare: both
  modes: 20                      # normal elastic modes (the sedan's below 80 Hz)
  residual: true                 # residual modes at the mounts (static correction)
  damping: default               # 1 % below 100 Hz, 10 % below 1 kHz, 100 % above
solver:
  dt: 0.000125                   # s (convergence: halving it changes every rmsi_peak of the
                                 # flexible run < 0.5 %; at 0.25 ms one lateral value by 1.04 %)
output:
  rate: 2000                     # Hz
  rmsi_window: 0.04              # s
