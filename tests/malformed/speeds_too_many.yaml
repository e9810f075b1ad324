chassis:
  mass: 1450
  inertia: [450, 1900, 2100]
  cg: [1.2, 0, 0.55]
road:
  speeds: [10, 20, 30, 40, 50, 60, 70, 80, 90]
