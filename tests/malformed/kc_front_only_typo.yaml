# A one-axle K&C vehicle (as vehicles/e90_front_kc.yaml) whose front axle has a misspelt key.
name: kc_front_only_typo
chassis:
  mass: 1442.1
  inertia: [572, 2487, 2768]
  cg: [-1.371, 0.0, 0.51]
wheelbase: 2.757
front:
  corner: ../../vehicles/corners/macpherson_front.yaml
  offset: [0.0, 0.0, 0.3057]
  anti_rol_bar: {stiffness: 9000, arm: 0.5}
