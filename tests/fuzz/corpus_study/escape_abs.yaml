# Listed cases named as absolute paths, hidden files and options: each refused.
name: escape_abs
scenario: ../../scenarios/bump_bar_40kph.yaml
design: cases
factors:
  - {name: damper, keys: [damper_scale]}
cases:
  - {name: /tmp/evil, values: [0.8]}
  - {name: .hidden, values: [1.0]}
  - {name: -rf, values: [1.2]}
