base: &b [450, 1900, 2100]
chassis:
  mass: 1450
  inertia: *b
  cg: [1.2, 0, 0.55]
