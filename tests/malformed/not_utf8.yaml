name: café
chassis:
  mass: 1450
