name: negative
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, keys: [damper_scale], values: [1.0, -0.5]}
