# The double-wishbone sedan (sedan_dw.yaml's wheelbase and anti-roll bars) with the
# body model of sedan_flex.yaml (sedan_body.bdf): the deck gives the chassis's mass properties
# and the measurement points; a scenario with body.type flexible loads its elastic modes at
# the four coil-overs' chassis ends (nodes 9001-9004: each unit's end follows its node, its
# spring, damper and stops' force a point load there). The deck's mount nodes sit above and
# behind sedan_dw.yaml's damper_upper points (front 0.10 m, rear 0.08 m), so its corners
# (corners/double_wishbone_*_flex.yaml) are sedan_dw.yaml's with damper_upper moved to them,
# each spring's free length keeping its static compression and the coil-over length ranges
# moved with the longer units (front 0.586 m, rear 0.612 m at design). ISO 8855, SI.
name: sedan_dw_flex
body:
  model: sedan_body.bdf          # modes solved at load (body.modal: a .fbm of them instead)
  mounts: {FL: 9001, FR: 9002, RL: 9003, RR: 9004}   # the coil-overs' chassis ends
  mount_tol: 0.001               # m
  points:                        # measurement points: nodes of the deck
    driver_seat: 9101            # driver seat track
    rear_seat: 9102              # rear seat track
    steering_wheel: 9104
    floor: 9103                  # front footwell
wheelbase: 2.757                 # m
front:
  corner: corners/double_wishbone_front_flex.yaml
  offset: [0.0, 0.0, 0.3057]     # m
  anti_roll_bar: {stiffness: 9000, arm: 0.5}      # N m/rad, m
  driven: false
rear:
  corner: corners/double_wishbone_rear_flex.yaml
  offset: [-2.757, 0.0, 0.3077]  # m
  anti_roll_bar: {stiffness: 4000, arm: 0.5}
  driven: true
