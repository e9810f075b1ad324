# A Latin hypercube of 6 samples over two ranges, seeded.
name: lhs
scenario: ../../scenarios/bump_bar_40kph.yaml
design: lhs
samples: 6
seed: 42
factors:
  - {name: damper, keys: [damper_scale], range: [0.7, 1.3]}
  - {name: speed, keys: [speed], range: [30, 50]}
set: [duration=1, output.rate=500]
