# The bundled sedan with its body model coupled at the lower-arm pivots too: sedan_flex.yaml
# with the body of sedan_body_pivots.bdf (sedan_body.bdf plus a grid at each lower-arm pivot
# hard point, RBE2 to the frame: tools/scripts/gen_sedan_body.py --pivots). In a flexible run the
# lower-arm bushings load the elastic modes at those nodes as the top mounts do at theirs.
# ISO 8855, SI.
name: sedan_flex_pivots
body:
  model: sedan_body_pivots.bdf   # modes solved at load (body.modal: a .fbm of them instead)
  mounts: {FL: 9001, FR: 9002, RL: 9003, RR: 9004}   # strut-top nodes, at the hard points
  mount_tol: 0.001               # m (mounts and attachments)
  points:                        # measurement points: nodes of the deck
    driver_seat: 9101            # driver seat track
    rear_seat: 9102              # rear seat track
    steering_wheel: 9104
    floor: 9103                  # front footwell
  attachments:                   # chassis-side hard points joined to body nodes
    FL: {lca_front: 9201, lca_rear: 9202}
    FR: {lca_front: 9203, lca_rear: 9204}
    RL: {lca_front: 9205, lca_rear: 9206}
    RR: {lca_front: 9207, lca_rear: 9208}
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
