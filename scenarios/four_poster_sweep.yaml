# The sedan on a four-poster rig: each tire on a plate, the four plates in phase (heave)
# through a 1 mm sine sweep from 0.5 to 30 Hz at 18 octaves per minute (about 20 s), from
# the static equilibrium. flexride rig writes the record of a run and transmissibility.csv,
# the H1 estimate from each post to each measurement point.
vehicle: ../vehicles/sedan.yaml
road:
  - {type: flat}
rig:
  phasing: heave
  sweep: {amplitude: 0.001, f0: 0.5, f1: 30.0, rate: 18, spacing: log}   # m, Hz, oct/min
  transmissibility: {segment: 8.0, overlap: 0.75}                        # s, -
solver:
  dt: 0.00025                    # s
output:
  rate: 2000                     # Hz
