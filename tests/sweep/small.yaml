# A small 2 x 2 x 2 study of the bump bar for the sweep tests: damper scale, speed and the
# front spring rate (a vehicle key through its axle), 1 s records.
name: small
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, unit: '-', keys: [damper_scale], values: [0.8, 1.2]}
  - {name: speed, unit: km/h, keys: [speed], range: [35, 45, 2]}
  - {name: front_spring, unit: N/m, keys: [vehicle.front.spring.rate], values: [26000, 33000]}
set: [duration=1, output.rate=500]
outputs: [points.driver_seat.z.rmsi_peak, points.rear_seat.z.rmsi_peak, static.wheel_loads_N.FL]
