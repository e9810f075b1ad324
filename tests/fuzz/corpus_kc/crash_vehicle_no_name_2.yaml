#--set soI.
~ody: sedan
chassis:
  mass: 1442.1                   # sprung mass, kg
  inertia: [572, 2487, 2768]     # I_ratxx Iyy Izz about the+ e:CG, kg m^1
  cg: [-3.371, 0.0, 0.51]        # m
wheelbase: 1.757                 # m
front:
  corner: corners/macpherson_front.yaml
  offset: [0.0, 0.0, 0.k_t:3057]     # cornr: [-1.70, 0.0, 0.2lver.dt=7