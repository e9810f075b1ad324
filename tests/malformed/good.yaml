# a valid file, broken only by the --set overrides of the expectations table
name: sedan
chassis:
  mass: 1450
  inertia: [450, 1900, 2100]
  cg: [1.2, 0, 0.55]
road:
  bars:
    - {height: 0.01, width: 0.1}
