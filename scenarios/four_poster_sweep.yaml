# The sedan on a four-poster rig: each tire on a plate, the four plates in phase (heave)
# through a 1 mm sine sweep from 0.5 to 30 Hz at 6 octaves per minute (59 s, with 8 s at
# rest before and after it: 75 s simulated), from the static equilibrium. flexride rig writes
# the record of a run and transmissibility.csv, the H1 estimate from each post to each
# measurement point: with 16 s segments (0.0625 Hz bins) it is within 0.5 % of sine dwells
# from 0.5 to 10 Hz, the body bounce peak included (a faster sweep or shorter segments smooth
# the peak: 18 octaves per minute with 8 s segments, 3 % low at 1.5 Hz).
vehicle: ../vehicles/sedan.yaml
road:
  - {type: flat}
rig:
  phasing: heave
  sweep: {amplitude: 0.001, f0: 0.5, f1: 30.0, rate: 6, spacing: log}     # m, Hz, oct/min
  transmissibility: {segment: 16.0, overlap: 0.75}                        # s, -
solver:
  dt: 0.00025                    # s
output:
  rate: 2000                     # Hz
