# A factor's unit with a comma: it would split sweep.csv's header (exit 2 at the unit's mark).
name: bad_unit
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, unit: 'N,m', keys: [damper_scale], values: [0.8, 1.2]}
