# The paper's impulse input: a (1 - cos) pulse 0.01 m wide and 0.01 m high across both tracks,
# at 40 km/h. Front axle at x = 0 when the 1 s run-in starts.
vehicle: ../vehicles/sedan.yaml
speed: 40                        # km/h
duration: 3.0                    # s
road:
  - {type: flat}
  - {type: impulse, x: 15.0, height: 0.01, width: 0.01}   # m
solver:
  dt: 0.00025                    # s
output:
  rate: 2000                     # Hz
