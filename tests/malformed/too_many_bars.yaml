chassis:
  mass: 1450
  inertia: [450, 1900, 2100]
  cg: [1.2, 0, 0.55]
road:
  bars:
    - {height: 0.01, width: 0.1}
    - {height: 0.01, width: 0.1}
    - {height: 0.01, width: 0.1}
    - {height: 0.01, width: 0.1}
    - {height: 0.01, width: 0.1}
