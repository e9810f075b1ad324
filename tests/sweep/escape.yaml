# A listed case whose name climbs out of the sweep folder: refused at its mark (exit 2),
# nothing written anywhere.
name: escape
scenario: ../../scenarios/bump_bar_40kph.yaml
design: cases
factors:
  - {name: speed, keys: [speed]}
cases:
  - {name: ../../evil, values: [30]}
set: [duration=1, output.rate=500]
