#--set solver.dt=0.00025
solver:
  dt: 0.001
  steps: [1, 2, 3]
