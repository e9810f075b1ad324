name: sedan
solver:
  dt: 0.001
