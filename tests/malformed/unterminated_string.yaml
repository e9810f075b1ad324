name: "sedan
chassis:
  mass: 1450
