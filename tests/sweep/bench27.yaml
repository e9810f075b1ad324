# The 27-case, 3-factor sweep of the sweep benchmark (tools/bench/bench_sweep.sh): damper scale x
# speed x front spring rate over the bump bar, 2 s records.
name: bench27
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, keys: [damper_scale], values: [0.8, 1.0, 1.2]}
  - {name: speed, keys: [speed], range: [30, 50, 3]}
  - {name: front_spring, keys: [vehicle.front.spring.rate], values: [26000, 29770, 33000]}
set: [duration=2]
