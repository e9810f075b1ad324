# K&C vehicle at the lock of its linkage (lock_pose_corner.yaml): the e90_front_kc vehicle
# with that corner; flexride kc must refuse or fail it with a message, never abort.
name: kc_lock_pose
chassis:
  mass: 1442.1                   # kg
  inertia: [572, 2487, 2768]     # kg m^2
  cg: [-1.371, 0.0, 0.51]        # m
wheelbase: 2.757                 # m
front:
  corner: lock_pose_corner.yaml
  offset: [0.0, 0.0, 0.3057]     # m
  anti_roll_bar: {stiffness: 9000, arm: 0.5}      # N m/rad, m
