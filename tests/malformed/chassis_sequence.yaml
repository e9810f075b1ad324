chassis:
  - 1450
  - 450
