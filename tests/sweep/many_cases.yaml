# 33000 speeds x 2 damper scales: 66000 cases, above the 10000 a design may have without
# --max-cases; loading it checks each factor at its ends, not at each of its values.
name: many_cases
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: speed, keys: [speed], range: [17, 40, 33000]}
  - {name: damper, keys: [damper_scale], values: [1, 1.2]}
set: [duration=1, output.rate=500]
