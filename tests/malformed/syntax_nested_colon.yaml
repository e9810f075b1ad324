chassis:
  mass: 1450: 3
