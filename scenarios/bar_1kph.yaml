# Rolling over the 10 mm x 10 mm bar at 1 km/h: the tire's enveloping shows as a vertical
# force pulse longer than the bar by about the contact length, without steps. Front axle at
# x = 0 when the 1 s run-in starts.
vehicle: ../vehicles/sedan.yaml
speed: 1                         # km/h
duration: 2.2                    # s
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 0.6, height: 0.01, width: 0.01}   # m
solver:
  dt: 0.00025                    # s
output:
  rate: 2000                     # Hz
