name: unknown_group
scenario: ../../scenarios/rigid_vs_flex_40kph.yaml
factors:
  - {name: mounts, keys: [body.scale_section.STRUT_XX], values: [2]}
