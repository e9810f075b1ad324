# The paper's comparison with the shell body: the sedan with the shell model of its trimmed body
# (vehicles/sedan_shell_coarse.yaml; tools/scripts/gen_sedan_shell.py) at 40 km/h over the 10 mm x 10 mm
# rectangular bar, the body rigid and flexible (flexride compare runs both: same road, same
# settle, same step). The rigid run uses the deck's mass properties, those of the beam-frame
# body's too, so the two differ by the body's elastic deformation alone. The production-size
# body (1.7e5 DOF, sparse eigensolver; its residual modes would need every mode below 1 kHz,
# so they are left out), from the repository
# root: --set vehicle=vehicles/sedan_shell.yaml --set body.residual=false
vehicle: ../vehicles/sedan_shell_coarse.yaml
speed: 40                        # km/h
duration: 3.0                    # recorded time, s
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 15.0, height: 0.01, width: 0.01}   # m
body:
  type: flexible                 # flexride run: the flexible body; compare: both
  modes: 50                      # normal elastic modes (the shell body's to about 50 Hz: its
                                 # panels' local modes below, the first torsion and bending)
  residual: true                 # residual modes at the mounts (static correction)
  damping: default               # 1 % below 100 Hz, 10 % below 1 kHz, 100 % above
solver:
  dt: 0.000125                   # s
output:
  rate: 2000                     # Hz
  rmsi_window: 0.04              # s
