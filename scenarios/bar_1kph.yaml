# Rolling over the 10 mm x 10 mm bar at 1 km/h: the tire's enveloping shows as a vertical
# force pulse longer than the bar by about the contact length, without steps. The front axle
# is at x = -0.8 m when the 6 s run-in starts and at about 0.87 m when recording starts; the
# stiff speed control keeps the walking pace while the front wheels climb the bar.
vehicle: ../vehicles/sedan.yaml
speed: 1                         # km/h
duration: 3.0                    # s
x_start: -0.8                    # m
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 1.3, height: 0.01, width: 0.01}   # m
driver:
  kp: 20000                      # N m s/m
  ki: 100000                     # N m/m
solver:
  dt: 0.00025                    # s
  run_in: 6.0                    # s
output:
  rate: 2000                     # Hz
