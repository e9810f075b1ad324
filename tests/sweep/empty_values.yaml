name: empty_values
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, keys: [damper_scale], values: []}
