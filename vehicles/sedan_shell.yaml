# The bundled sedan with a shell model of its trimmed body: the suspension, wheels and tires
# of sedan.yaml, and the shell body of sedan_shell.bdf (tools/scripts/gen_sedan_shell.py at its default element
# size, 0.035 m: 28507 grids, 171042 DOF; its modes need the sparse eigensolver).
# The deck gives the chassis's mass properties (those of sedan.yaml) and the measurement
# points; a scenario with body.type flexible couples its elastic modes at the four strut
# mounts (RBE2 spiders at the strut-top hard points). ISO 8855, SI.
name: sedan_shell
body:
  model: sedan_shell.bdf
  mounts: {FL: 9001, FR: 9002, RL: 9003, RR: 9004}   # strut-top nodes, at the hard points
  mount_tol: 0.001               # m
  points:                        # measurement points: nodes of the deck
    driver_seat: 9101            # driver seat track
    rear_seat: 9102              # rear seat track
    steering_wheel: 9104
    floor: 9103                  # front footwell
wheelbase: 2.757                 # m
front:
  corner: corners/macpherson_front.yaml
  offset: [0.0, 0.0, 0.3057]     # m
  anti_roll_bar: {stiffness: 9000, arm: 0.5}      # N m/rad, m
  driven: false
rear:
  corner: corners/strut_rear.yaml
  offset: [-2.757, 0.0, 0.3077]  # m
  anti_roll_bar: {stiffness: 4000, arm: 0.5}
  driven: true
