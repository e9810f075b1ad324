# A study with a case whose run fails (a road of ISO 8608 class H level, G_d(n0) = 0.262144
# m^3, under the wheels at rest: no static equilibrium): it is recorded with its error and
# the others finish.
name: failing
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: gd_n0, keys: [road.1.gd_n0], values: [0, 0.262144, 1e-9]}
set: ["road.1={type: iso8608}", duration=1, output.rate=500]
