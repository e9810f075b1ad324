# The bundled mid-size sedan on double wishbones front and rear (corners/
# double_wishbone_front.yaml, corners/double_wishbone_rear.yaml): the chassis, wheelbase,
# measurement points and anti-roll bars of sedan.yaml, its wheel centres at the same heights.
# ISO 8855: x forward, y left, z up, origin on the ground below the front axle centre.
name: sedan_dw
chassis:
  mass: 1442.1                   # sprung mass, kg
  inertia: [572, 2487, 2768]     # Ixx Iyy Izz about the CG, kg m^2
  cg: [-1.371, 0.0, 0.51]        # m
wheelbase: 2.757                 # m
front:
  corner: corners/double_wishbone_front.yaml
  offset: [0.0, 0.0, 0.3057]     # corner hard points origin (front wheel centre height), m
  anti_roll_bar: {stiffness: 9000, arm: 0.5}      # N m/rad, m
  driven: false
rear:
  corner: corners/double_wishbone_rear.yaml
  offset: [-2.757, 0.0, 0.3077]  # m
  anti_roll_bar: {stiffness: 4000, arm: 0.5}
  driven: true
points:                          # measurement points on the body, m
  driver_seat: [-1.35, 0.37, 0.45]
  rear_seat: [-2.25, 0.37, 0.45]
  steering_wheel: [-0.95, 0.37, 0.95]
  floor: [-1.70, 0.0, 0.25]
