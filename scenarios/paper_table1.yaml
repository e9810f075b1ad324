# The paper's 1-D theoretical model (Kim et al., "Analysis of automotive ride comfort
# considering vehicle body flexibility"): a uniform free-free beam (the body) carried at
# both ends by a suspension spring and damper to an unsprung mass on a tire spring.
# Parameters: the set that reproduces the paper's Table 1 (per axle, both wheels together).
# The paper gives no damping; the dampers below give the bounce mode about 25 % of critical.
beam:
  length: 4.0              # L [m]
  EI: 3.5764e6             # bending stiffness [N m^2]
  mass_per_length: 306.60  # [kg/m]
  modal_damping: [0.01, 0.1, 1.0]  # zeta of elastic modes below 100 Hz, below 1 kHz, above [-]
  fe_elements: 40          # FE mesh: target element count over L [-]
  regions: []              # uniform beam: no stepped regions

suspensions:
  - name: front
    x: 0.0           # attachment [m]
    k_s: 31686.5     # suspension stiffness [N/m]
    c_s: 2200.0      # suspension damping [N s/m]
    m_u: 76.279      # unsprung mass [kg]
    k_t: 237901.2    # tire stiffness [N/m]
    c_t: 0.0         # tire damping [N s/m]
  - name: rear
    x: 4.0
    k_s: 40160.0
    c_s: 2500.0
    m_u: 80.405
    k_t: 293639.1
    c_t: 0.0

outputs:
  - {name: driver, x: 2.2}           # [m]
  - {name: rear_passenger, x: 2.85}  # [m]

modes: 8
# The paper's Table 1, theoretical column [Hz]
reference_hz: [1.13, 1.98, 9.47, 10.27, 24.16, 66.3, 129.92, 214.74]

forced:
  speed_kmh: 40.0         # [km/h]
  impulse:
    width: 0.01           # length along the road [m]
    height: 0.01          # [m]
    start: 0.1            # time the front tire meets it [s]
  duration: 2.0           # record length [s]
  sample_rate: 2000.0     # output sampling [Hz]
  modes: 12               # free-free beam modes in the superposition (2 rigid + 10 elastic)
  rmsi_window: 0.04       # RMSI window Delta T [s]
  weighting: Wk           # ISO 2631-1 weighting of the seat metrics
  rtol: 1.0e-8            # CVODE relative tolerance [-]
  atol: 1.0e-12           # CVODE absolute tolerance on displacements [m]
  convergence: [4, 6, 8, 10, 12, 16, 20, 24]
  newmark: true           # check against direct FE integration (Newmark)
