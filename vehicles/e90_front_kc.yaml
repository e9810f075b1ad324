# K&C vehicle: the BMW E90 front MacPherson as modelled in Project Chrono (SAE 2007-01-0818),
# the public data set of the K&C reference (hard points, static camber -2 deg, toe 0, masses,
# tire radius), on its own: a front axle only, for flexride kc (a run needs both axles). The
# corner file is the bundled sedan's, which carries those hard points; its spring (29770 N/m,
# free length for the sedan's static load), damper, stops, top mount and lower-arm bushings
# are the sedan's. Chassis mass properties and wheelbase (for anti-dive) as the sedan's.
# ISO 8855: x forward, y left, z up, origin on the ground below the front axle centre. SI.
name: e90_front_kc
chassis:
  mass: 1442.1                   # kg
  inertia: [572, 2487, 2768]     # kg m^2
  cg: [-1.371, 0.0, 0.51]        # m
wheelbase: 2.757                 # m
front:
  corner: corners/macpherson_front.yaml
  offset: [0.0, 0.0, 0.3057]     # the hard points' origin (wheel-centre height), m
  anti_roll_bar: {stiffness: 9000, arm: 0.5}      # N m/rad, m
