# scenarios/rigid_vs_flex_40kph.yaml on a vehicle whose measurement point is named as a path
# out of the output folder (tests/malformed/point_escape_vehicle.yaml).
vehicle: point_escape_vehicle.yaml
speed: 40
duration: 3.0
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 15.0, height: 0.01, width: 0.01}
body:
  type: flexible
  modes: 20
  residual: true
  damping: default
solver:
  dt: 0.000125
output:
  rate: 2000
  rmsi_window: 0.04
