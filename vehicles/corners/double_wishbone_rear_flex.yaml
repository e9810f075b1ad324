# double_wishbone_rear.yaml with the coil-over's chassis end (damper_upper) at the body
# deck's rear mount node (sedan_body.bdf 9003, 0.08 m above the original point;
# sedan_dw_flex.yaml), the spring's free length keeping its static compression (0.0872 m) and
# the coil-over's length range moved with the longer unit. Otherwise as that file:
#
# Rear double-wishbone corner of the sedan variant (sedan_dw.yaml; left side, the right
# mirrored y -> -y): the front's layout with a toe link from the body in place of the tie
# rod (steered: false), a near-vertical kingpin, both arms on revolutes. Hard points of this
# project's design, Adams/Car names, metres relative to the rear wheel centre (track
# 1.499 m). Coil-over on the lower arm (motion ratio near 0.7): 57 kN/m for about 28 kN/m at
# the wheel. Masses: upright with hub 18 kg, lower arm 3.5 kg, upper arm 1.5 kg, wheel 15.4 kg.
template: double_wishbone
steered: false
hardpoints:                      # m
  wheel_centre: [0.0, 0.7495, 0.0]
  lca_front: [0.22, 0.33, -0.10]
  lca_rear: [-0.18, 0.33, -0.10]
  lca_outer: [0.0, 0.70, -0.12]
  uca_front: [0.12, 0.45, 0.16]
  uca_rear: [-0.12, 0.45, 0.16]
  uca_outer: [0.0, 0.68, 0.17]
  tierod_inner: [-0.25, 0.356, -0.04]
  tierod_outer: [-0.22, 0.694, -0.04]
  damper_lower: [0.0, 0.60, -0.11]
  damper_upper: [0.020, 0.560, 0.500]          # body node 9003
  arb_link: [0.0, 0.56, -0.11]
camber: -1.5                     # deg
toe: 0.1                         # deg
bodies:
  lca: {mass: 3.5, inertia: [0.016, 0.013, 0.027]}
  uca: {mass: 1.5, inertia: [0.006, 0.004, 0.009]}
  knuckle: {mass: 18.0, inertia: [0.28, 0.23, 0.17]}
  wheel: {mass: 15.4, inertia: [0.55, 0.95, 0.55]}
spring:
  rate: 57000                    # N/m
  free_length: 0.6988            # m (design coil-over length 0.6116 m)
  preload: 0.0
damper:                          # the strut's / 0.7
  curve: [[-1.4, -1190], [-0.7, -931], [-0.35, -650], [-0.175, -404], [-0.07, -190],
          [-0.035, -100], [0.0, 0.0], [0.035, 201], [0.07, 379], [0.175, 809],
          [0.35, 1299], [0.7, 1863], [1.4, 2381]]
bump_stop: {clearance: 0.042, k1: 40000, k3: 1.5e8}
rebound_stop: {clearance: 0.056, k1: 200000}
coilover: {min_length: 0.50, max_length: 0.72}
tire:
  model: cam
  r0: 0.3186
  vertical_stiffness: 357900
  vertical_damping: 150
  carcass_damping_long: 1000     # N s/m
  carcass_damping_lat: 600       # N s/m
