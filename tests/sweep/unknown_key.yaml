name: unknown_key
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, keys: [damper_scal], values: [0.8, 1.2]}
