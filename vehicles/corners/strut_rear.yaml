# Rear strut corner of the bundled sedan (left side; the right side is mirrored y -> -y).
# Hard points of this project's design (the public BMW E90 model has a multi-link rear): an
# A-shaped lower arm on two body pivots, a strut inclined inboard like the front, a toe link
# behind the axle. Metres relative to the rear wheel centre (track 1.499 m). Static camber
# -1.5 deg, toe-in 0.1 deg. Spring rate for a rear bounce near 1.3 Hz; damper as the front.
# Masses: knuckle with hub and strut tube 20 kg, lower arm 3.5 kg, rod 3 kg, wheel 15.4 kg
# (sedan data). Tire: r0 0.3186 m, vertical stiffness 357.9 kN/m (sedan data).
template: strut_rear
hardpoints:                      # m
  wheel_centre: [0.0, 0.7495, 0.0]
  lca_front: [0.20, 0.33, -0.08]
  lca_rear: [-0.20, 0.33, -0.08]
  lca_ball: [0.0, 0.68, -0.11]
  strut_top: [0.02, 0.56, 0.50]
  strut_lower: [0.0, 0.63, 0.02]
  toe_inner: [-0.22, 0.33, -0.04]
  toe_outer: [-0.20, 0.66, -0.04]
  arb_link: [0.0, 0.60, -0.10]
camber: -1.5                     # deg
toe: 0.1                         # deg
bodies:
  lca: {mass: 3.5, inertia: [0.03, 0.015, 0.04]}
  knuckle: {mass: 20.0, inertia: [0.30, 0.25, 0.18]}
  rod: {mass: 3.0, inertia: [0.03, 0.03, 0.004]}
  wheel: {mass: 15.4, inertia: [0.55, 0.95, 0.55]}
spring:
  rate: 28000                    # N/m
  free_length: 0.6150            # m (design seat distance 0.4856 m)
  preload: 0.0
damper:
  curve: [[-2.0, -833], [-1.0, -652], [-0.5, -455], [-0.25, -283], [-0.1, -133], [-0.05, -70],
          [0.0, 0.0], [0.05, 141], [0.1, 265], [0.25, 566], [0.5, 909], [1.0, 1304], [2.0, 1667]]
bump_stop: {clearance: 0.06, k1: 20000, k3: 5.0e7}
rebound_stop: {clearance: 0.08, k1: 100000}
strut: {min_length: 0.36, max_length: 0.60}
top_mount:
  stiffness: [3.0e6, 3.0e6, 1.0e6, 500, 500, 50]
  damping: [500, 500, 300, 1.0, 1.0, 1.0]
# Lower-arm bushings: assumed as the front's (no measured set; the usual range of solid
# rubber arm bushings of mid-size sedans), radial 3 kN/mm, axial 0.6 kN/mm (the fore-aft
# wheel mode on them near 22 Hz), torsion 0.7 N m/deg, conical 7 N m/deg; damping for a loss
# factor of about 0.1 axially and 0.04 radially at that mode.
lca_bushings:                    # both arm pivots; bushing frame x along the pivot axis
  stiffness: [0.6e6, 3.0e6, 3.0e6, 40, 400, 400]   # N/m axial, radial, radial; N m/rad torsion, conical, conical
  damping: [400, 800, 800, 0.5, 1.0, 1.0]        # N s/m; N m s/rad
tire:
  model: cam
  r0: 0.3186
  vertical_stiffness: 357900
  vertical_damping: 150
  carcass_damping_long: 1000     # N s/m
  carcass_damping_lat: 600       # N s/m
