# Two listed cases whose names differ only in case (one folder on a case-blind file
# system): refused at the second.
name: dup_case
scenario: ../../scenarios/bump_bar_40kph.yaml
design: cases
factors:
  - {name: speed, keys: [speed]}
cases:
  - {name: A, values: [35]}
  - {name: b, values: [40]}
  - {name: a, values: [45]}
set: [duration=1, output.rate=500]
