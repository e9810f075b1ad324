chassis:
  mass: 1450
  inertia: [450, big, 2100]
  cg: [1.2, 0, 0.55]
