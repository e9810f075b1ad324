# A study with a case whose run fails (a chassis of 1e30 kg: no static equilibrium): it is
# recorded with its error and the others finish.
name: failing
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: mass, keys: [vehicle.chassis.mass], values: [1442.1, 1e30, 1500]}
set: [duration=1, output.rate=500]
