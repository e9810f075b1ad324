# vehicles/sedan_dw.yaml with the front corner of coincident upper-arm pivots.
name: sedan_dw_bad
chassis:
  mass: 1442.1
  inertia: [572, 2487, 2768]
  cg: [-1.371, 0.0, 0.51]
wheelbase: 2.757
front:
  corner: coincident_uca_pivots.yaml
  offset: [0.0, 0.0, 0.3057]
  anti_roll_bar: {stiffness: 9000, arm: 0.5}
  driven: false
rear:
  corner: ../../vehicles/corners/double_wishbone_rear.yaml
  offset: [-2.757, 0.0, 0.3077]
  anti_roll_bar: {stiffness: 4000, arm: 0.5}
  driven: true
points:
  driver_seat: [-1.35, 0.37, 0.45]
