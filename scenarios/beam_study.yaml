# The paper's stiffened-region study on its 1-D model: the Table 1 beam with stiffer,
# heavier front and rear mounting regions (the Heaviside terms of the paper's Eq. 2), a
# stiffened region 0.4 m long moved along the beam (centre 0.1 L .. 0.9 L, the model's own
# regions removed), and the front and rear region increments scaled against each other.
# The paper gives no region positions, increments or damping: the values here are this
# scenario's choice.
beam:
  length: 4.0              # L [m]
  EI: 3.5764e6             # base bending stiffness [N m^2]
  mass_per_length: 306.60  # base mass per length [kg/m]
  modal_damping: [0.01, 0.1, 1.0]  # zeta below 100 Hz, below 1 kHz, above [-]
  regions:
    - {x_a: 0.0, x_b: 0.4, d_EI: 1.7882e6, d_m: 15.0}   # front mounting region [m, N m^2, kg/m]
    - {x_a: 3.6, x_b: 4.0, d_EI: 1.7882e6, d_m: 15.0}   # rear mounting region

suspensions:
  - {name: front, x: 0.0, k_s: 31686.5, c_s: 2200.0, m_u: 76.279, k_t: 237901.2, c_t: 0.0}
  - {name: rear, x: 4.0, k_s: 40160.0, c_s: 2500.0, m_u: 80.405, k_t: 293639.1, c_t: 0.0}

outputs:
  - {name: driver, x: 2.2}
  - {name: rear_passenger, x: 2.85}

modes: 8

forced:
  speed_kmh: 40.0
  impulse: {width: 0.01, height: 0.01, start: 0.1}
  duration: 2.0
  sample_rate: 2000.0
  modes: 12
  rmsi_window: 0.04
  convergence: [4, 8, 12, 16]
  newmark: true

study:
  positions: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]  # region centre / L [-]
  length: 0.4          # moving region length [m]
  d_EI: 3.5764e6       # its stiffness increment [N m^2] (doubles EI)
  d_m: 0.0             # its mass increment [kg/m]
  scales: [0.0, 0.5, 1.0, 2.0, 4.0]   # factors on the front / rear region increments [-]
