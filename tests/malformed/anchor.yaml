chassis:
  mass: &m 1450
  inertia: [450, 1900, 2100]
  cg: [1.2, 0, 0.55]
