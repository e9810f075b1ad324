chassis:
	mass: 1450
