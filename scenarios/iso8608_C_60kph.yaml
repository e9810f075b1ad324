# The sedan at 60 km/h on an ISO 8608 class C random road (G_d(n0) = 256e-6 m^3, seeded,
# independent left and right tracks), faded in over 5 m from x = 5 m.
vehicle: ../vehicles/sedan.yaml
speed: 60                        # km/h
duration: 8.0                    # s
road:
  - {type: iso8608, class: C, seed: 1, x: 5.0, fade_in: 5.0, spacing: 0.02}
solver:
  dt: 0.0005                     # s: a_w and VDV within 0.4 % (vertical) and 1.5 % (fore-aft)
                                 # of the converged values on this road (README, Time step)
output:
  rate: 2000                     # Hz
