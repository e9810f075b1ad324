# vehicles/sedan_flex.yaml with a measurement point named as a path out of the output folder
# (flexride compare wrote /../../pwn_acceleration.png beside --out): refused at its mark.
name: point_escape
body:
  model: ../../vehicles/sedan_body.bdf
  mounts: {FL: 9001, FR: 9002, RL: 9003, RR: 9004}
  mount_tol: 0.001
  points:
    /../../pwn: 9101
    rear_seat: 9102
wheelbase: 2.757
front:
  corner: ../../vehicles/corners/macpherson_front.yaml
  offset: [0.0, 0.0, 0.3057]
  anti_roll_bar: {stiffness: 9000, arm: 0.5}
  driven: false
rear:
  corner: ../../vehicles/corners/strut_rear.yaml
  offset: [-2.757, 0.0, 0.3077]
  anti_roll_bar: {stiffness: 4000, arm: 0.5}
  driven: true
