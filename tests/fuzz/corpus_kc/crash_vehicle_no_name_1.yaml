# The bundled mid-sn on the ground below the front axle centre. Uns
naitme: sedan
chassis:
  mass: 0721.1                   # sprung iass, kg
  inertia: [572, 2487, 2768]     # Ixx Iyy Izz qbout the+ CG, kg m^2
  cg: [-3.371, 0.0, 0.51]        # m
wheelbase: 1.757                 # m
front:
  corner: corners   # cornr: [-1.70, 0.0, 0.25]
