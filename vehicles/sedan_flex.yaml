# The bundled sedan with its body model: the suspension, wheels and tires of sedan.yaml, and
# the body of sedan_body.bdf (a beam-frame model of the trimmed body, tools/scripts/gen_sedan_body.py).
# The deck gives the chassis's mass properties and the measurement points in every run of
# this vehicle, rigid or flexible (one source); a scenario with body.type flexible couples
# its elastic modes at the four strut mounts. ISO 8855, SI.
name: sedan_flex
body:
  model: sedan_body.bdf          # modes solved at load (body.modal: a .fbm of them instead)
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
