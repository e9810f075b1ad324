# double_wishbone_front.yaml with the coil-over's chassis end (damper_upper) at the body
# deck's front mount node (sedan_body.bdf 9001, 0.10 m above and behind the original point;
# sedan_dw_flex.yaml), the spring's free length keeping its static compression (0.0796 m) and
# the coil-over's length range moved with the longer unit. Otherwise as that file:
#
# Front double-wishbone corner of the bundled mid-size sedan variant (sedan_dw.yaml; left
# side, the right mirrored y -> -y). Hard points of this project's design, named as Adams/Car
# names them, metres relative to the front wheel centre (track 1.50 m): a lower A-arm on two
# body pivots, a shorter upper A-arm (short-long arm: camber gain in bump), the kingpin from
# lca_outer to uca_outer (about 7 deg inclination, 4 deg caster), a tie rod behind the axle
# from the rack, and a coil-over from the body to the lower arm (motion ratio near 0.65, so
# the spring rate is about 1 / 0.65^2 of the wheel rate: 71 kN/m for 30 kN/m at the wheel).
# Masses: upright with hub 22 kg, lower arm 3.2 kg, upper arm 1.6 kg, wheel and tire 18 kg.
# Tire, damper curve (scaled to the coil-over's travel) and bushings as the strut sedan's.
template: double_wishbone
hardpoints:                      # m
  wheel_centre: [0.0, 0.75, 0.0]
  lca_front: [0.20, 0.35, -0.10]
  lca_rear: [-0.20, 0.35, -0.10]
  lca_outer: [0.0, 0.70, -0.13]
  uca_front: [0.12, 0.45, 0.16]
  uca_rear: [-0.12, 0.45, 0.15]
  uca_outer: [-0.02, 0.665, 0.17]
  tierod_inner: [-0.15, 0.375, -0.03]
  tierod_outer: [-0.13, 0.688, -0.03]
  damper_lower: [0.0, 0.58, -0.11]
  damper_upper: [-0.08382, 0.54102, 0.46863]   # body node 9001
  arb_link: [0.0, 0.55, -0.11]   # anti-roll bar drop link on the lower arm
camber: -1.0                     # deg
toe: 0.0                         # deg, toe-in positive
bodies:                          # mass kg; principal inertia about the CG, vehicle axes, kg m^2
  lca: {mass: 3.2, inertia: [0.015, 0.012, 0.025]}
  uca: {mass: 1.6, inertia: [0.006, 0.004, 0.009]}
  knuckle: {mass: 22.0, inertia: [0.30, 0.25, 0.18]}
  wheel: {mass: 18.0, inertia: [0.60, 1.00, 0.60]}
spring:
  rate: 71000                    # N/m
  free_length: 0.6656            # m (design coil-over length 0.5860 m)
  preload: 0.0                   # N
damper:                          # [velocity m/s (extension +), force N]: the strut's / 0.65
  curve: [[-1.3, -1282], [-0.65, -1003], [-0.325, -700], [-0.1625, -435], [-0.065, -205],
          [-0.0325, -108], [0.0, 0.0], [0.0325, 217], [0.065, 408], [0.1625, 871],
          [0.325, 1398], [0.65, 2006], [1.3, 2565]]
bump_stop: {clearance: 0.040, k1: 45000, k3: 2.0e8}    # on the coil-over length: m, N/m, N/m^3
rebound_stop: {clearance: 0.050, k1: 230000}           # m, N/m
coilover: {min_length: 0.48, max_length: 0.70}         # length range, m
lca_bushings:                    # both lower-arm pivots; bushing frame x along the pivot axis
  stiffness: [0.6e6, 4.0e6, 4.0e6, 40, 400, 400]   # N/m axial, radial, radial; N m/rad
  damping: [400, 1000, 1000, 0.5, 1.0, 1.0]        # N s/m; N m s/rad
tire:
  model: cam
  r0: 0.3186                     # unloaded radius, m
  vertical_stiffness: 310500     # N/m
  vertical_damping: 150          # N s/m
  carcass_damping_long: 1000     # N s/m
  carcass_damping_lat: 600       # N s/m
