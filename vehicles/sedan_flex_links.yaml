# The bundled sedan with its body model coupled at every chassis-side hard point: the body of
# sedan_body_links.bdf (sedan_body_pivots.bdf plus a grid at each tie rod / toe link inner
# joint and at each anti-roll bar link point, RBE2 to the frame: tools/scripts/gen_sedan_body.py
# --links). In a flexible run the lower-arm bushings load the elastic modes at their nodes
# as the top mounts do (two-way: the bushing joins the arm to the deformed node); the tie
# rods, toe links and anti-roll bars load them one way (their reaction on the chassis as a
# point load at the node; the joint's chassis end stays on the rigid chassis). ISO 8855, SI.
name: sedan_flex_links
body:
  model: sedan_body_links.bdf    # modes solved at load (body.modal: a .fbm of them instead)
  mounts: {FL: 9001, FR: 9002, RL: 9003, RR: 9004}   # strut-top nodes, at the hard points
  mount_tol: 0.001               # m (mounts and attachments)
  points:                        # measurement points: nodes of the deck
    driver_seat: 9101            # driver seat track
    rear_seat: 9102              # rear seat track
    steering_wheel: 9104
    floor: 9103                  # front footwell
  attachments:                   # chassis-side hard points joined to body nodes
    FL: {lca_front: 9201, lca_rear: 9202, tierod_inner: 9301, arb_link: 9311}
    FR: {lca_front: 9203, lca_rear: 9204, tierod_inner: 9302, arb_link: 9312}
    RL: {lca_front: 9205, lca_rear: 9206, toe_inner: 9303, arb_link: 9313}
    RR: {lca_front: 9207, lca_rear: 9208, toe_inner: 9304, arb_link: 9314}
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
