# A valid corner at the lock of its linkage: the bundled front MacPherson
# (vehicles/corners/macpherson_front.yaml) with its moving hard points (wheel centre, ball
# joint, strut lower point, tie rod outer end, anti-roll bar link) where its rigid linkage
# reaches its limit in rebound (-325.2 mm of travel: the wheel centre's height along the
# mechanism at its minimum, so no vertical load can be held there), every point moved up by
# that travel so the wheel centre keeps the design height; the spring's free length and the
# strut range follow the longer strut. Camber and toe as the bundled corner's. For
# flexride kc: with rigid joints the design pose itself has no equilibrium.
template: macpherson
hardpoints:                      # m
  wheel_centre: [0.114135805, 0.459456799, 0.000000000]
  lca_front: [0.270510000, 0.345440000, 0.265558901]
  lca_rear: [-0.043180000, 0.373380000, 0.199518901]
  lca_ball: [0.063923612, 0.357305964, -0.079119965]
  strut_top: [-0.083820000, 0.541020000, 0.793878901]
  strut_lower: [0.020762471, 0.372774490, 0.027814175]
  tierod_inner: [-0.200000000, 0.200000000, 0.275248901]
  tierod_outer: [-0.150335871, 0.476253473, 0.022128449]
  arb_link: [0.031463157, 0.372905550, -0.020279515]
camber: -2.0                     # deg
toe: 0.0                         # deg, toe-in positive
bodies:                          # mass kg; principal inertia about the CG, vehicle axes, kg m^2
  lca: {mass: 2.72, inertia: [0.012, 0.012, 0.020]}
  knuckle: {mass: 25.97, inertia: [0.35, 0.30, 0.20]}
  rod: {mass: 3.0, inertia: [0.03, 0.03, 0.004]}
  wheel: {mass: 18.0, inertia: [0.60, 1.00, 0.60]}
spring:
  rate: 29770                    # N/m
  free_length: 0.9100            # m (design seat distance 0.7913 m)
  preload: 0.0                   # N
damper:                          # [velocity m/s (extension +), force N]
  curve: [[-2.0, -833], [-1.0, -652], [-0.5, -455], [-0.25, -283], [-0.1, -133], [-0.05, -70],
          [0.0, 0.0], [0.05, 141], [0.1, 265], [0.25, 566], [0.5, 909], [1.0, 1304], [2.0, 1667]]
bump_stop: {clearance: 0.06, k1: 20000, k3: 5.0e7}     # m, N/m, N/m^3
rebound_stop: {clearance: 0.08, k1: 100000}            # m, N/m
strut: {min_length: 0.36, max_length: 0.90}             # seat distance range, m
top_mount:                       # bushing frame z along the strut; x y z N/m, rx ry rz N m/rad
  stiffness: [3.0e6, 3.0e6, 1.0e6, 500, 500, 50]
  damping: [500, 500, 300, 1.0, 1.0, 1.0]              # N s/m, N m s/rad
# Lower-arm bushings: no measured set is public for this car; assumed within the usual range
# of solid rubber arm bushings of mid-size sedans (radial 2-8 kN/mm, axial a fifth to a
# tenth of that): radial 4 kN/mm, axial 0.6 kN/mm (the fore-aft wheel mode on them near
# 22 Hz), torsion 0.7 N m/deg (under 2 % on the wheel rate), conical 7 N m/deg; damping for a
# loss factor of about 0.1 axially and 0.04 radially at that mode (the radial value bounded
# by the explicit bushing on the 2.7 kg arm at the default step).
lca_bushings:                    # both arm pivots; bushing frame x along the pivot axis
  stiffness: [0.6e6, 4.0e6, 4.0e6, 40, 400, 400]   # N/m axial, radial, radial; N m/rad torsion, conical, conical
  damping: [400, 1000, 1000, 0.5, 1.0, 1.0]        # N s/m; N m s/rad
tire:
  model: cam                     # cam (tandem elliptical cam) or point
  r0: 0.3186                     # unloaded radius, m
  vertical_stiffness: 310500     # N/m
  vertical_damping: 150          # N s/m
  fz_nominal: 4000               # N
  q_ra1: 0.6715
  q_ra2: 0.7308
  ellips_shift: 0.8328
  ellips_length: 1.4634
  ellips_height: 0.9551
  ellips_order: 1.5257
  slip_stiffness: 100000         # N per unit slip
  cornering_stiffness: 80000     # N/rad
  relaxation_long: 0.15          # m
  relaxation_lat: 0.40           # m
  carcass_damping_long: 1000     # N s/m, about 20 % of critical for the wheel spin on the carcass
  carcass_damping_lat: 600       # N s/m, about 10 % of critical laterally
  friction: 1.0
  rolling_resistance: 0.010
