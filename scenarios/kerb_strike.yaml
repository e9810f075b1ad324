# A kerb strike: the sedan with its body model at 20 km/h, its right tires climbing a 50 mm
# kerb that begins at x = 15 m beside y = -0.80 m, so only the tread's outer 5 cm of each
# right tire (the slices outboard of the kerb's face) rides up onto it: a one-sided, partial-
# width step input (the load across the tread, the overturning moment of the lateral
# distribution), ending after 3 m. Each tire is 5 lateral slices. flexride run runs the
# flexible body; flexride compare the rigid and the flexible.
vehicle: ../vehicles/sedan_flex.yaml
speed: 20                        # km/h
duration: 3.0                    # recorded time, s (the rear tires off the kerb at 2.74 s)
tire_slices: 5                   # lateral slices of every tire
road:
  - {type: flat}
  - {type: kerb, x: 15.0, y: -0.80, side: right, height: 0.05, edge: 0.02, length: 3.0}  # m
body:
  type: flexible
  modes: 20
  residual: true
  damping: default
solver:
  dt: 0.000125                   # s
output:
  rate: 2000                     # Hz
  rmsi_window: 0.04              # s
