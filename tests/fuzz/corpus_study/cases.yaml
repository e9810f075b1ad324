# Listed cases with a reference row, and a study.json-like mapping below the YAML keys.
name: listed
scenario: ../../scenarios/bump_bar_40kph.yaml
design: cases
factors:
  - {name: damper, keys: [damper_scale]}
cases:
  - {name: soft, values: [0.8], set: [speed=35]}
  - {name: base, values: [1.0], reference: true}
set: [duration=1]
outputs: [points.driver_seat.z.rmsi_peak]
