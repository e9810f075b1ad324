# The twist test: the sedan with its body model at 40 km/h over a 10 mm x 10 mm cleat laid at
# 45 deg across both tracks (a box obstacle), so the left wheels meet it w tan 45 / v before
# the right ones (w the track width): a roll and twist input to the body (sedan_body.bdf's
# first modes: lateral bending 26.7 Hz, vertical bending 30.2 Hz, torsion with lateral
# bending 37.0 Hz; against the square bar of rigid_vs_flex_40kph the peak modal coordinate of
# the first grows 390 times, of the torsion mode at 37.0 Hz 5.9 times). Each tire is 5
# lateral slices (the convergence study of the slices, this run with the body rigid: 5 slices
# are within 0.9 % of 16 in the peak tire loads and 0.5 % in the driver seat's accelerations;
# 3 within 4 %; one line contact meets the cleat 28-34 % too hard). flexride run runs the
# flexible body; flexride compare the rigid and the flexible.
vehicle: ../vehicles/sedan_flex.yaml
speed: 40                        # km/h
duration: 2.0                    # recorded time, s
tire_slices: 5                   # lateral slices of every tire
road:
  - {type: flat}
  - {type: obstacle, shape: box, x: 15.0, y: 0.0, yaw_deg: 45, length: 0.01, width: 4.0,
     height: 0.01}               # m: 10 mm across, 10 mm high, its long side at 45 deg
body:
  type: flexible
  modes: 20
  residual: true
  damping: default
solver:
  dt: 0.000125                   # s (as rigid_vs_flex_40kph)
output:
  rate: 2000                     # Hz
  rmsi_window: 0.04              # s
