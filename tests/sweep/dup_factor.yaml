# Two factors of one name (one column of sweep.csv, one figure for both): refused.
name: dup_factor
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: sp, keys: [speed], values: [35, 45]}
  - {name: sp, keys: [damper_scale], values: [0.8, 1.2]}
set: [duration=1, output.rate=500]
