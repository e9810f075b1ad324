# The paper's strut-mount study (Kim et al.: ORIGINAL, STIFF 1, STIFF 2, Figures 12 and 13) on
# the shell body of the sedan over the 10 mm bar at 40 km/h: the panel thickness of the four
# strut-tower groups of the body deck (STRUT_FL, STRUT_FR, STRUT_RL, STRUT_RR) scaled by one
# factor (body.scale_section: PSHELL T of the towers, their mass with it), the body's modes
# solved for each variant (and cached by its checksum), the rigid body as the reference row.
# STIFF1 has the mounts softer (x 0.5), STIFF2 stiffer (x 2); SWEEP_* go from 0.25 to 4.
#   flexride sweep scenarios/shell_strut_mount_study.yaml --jobs 2 --out out/shell_strut_mount_study
name: shell_strut_mount_study
scenario: shell_rigid_vs_flex_40kph.yaml
design: cases
factors:
  - name: strut_mount_factor
    unit: '-'                    # a scale of the towers' panel thickness
    keys: [body.scale_section.STRUT_FL, body.scale_section.STRUT_FR, body.scale_section.STRUT_RL,
           body.scale_section.STRUT_RR]
cases:
  - {name: RIGID, values: [1], set: [body.type=rigid], reference: true}
  - {name: ORIGINAL, values: [1]}
  - {name: STIFF1, values: [0.5]}
  - {name: STIFF2, values: [2]}
  - {name: SWEEP_0.25, values: [0.25]}
  - {name: SWEEP_0.35, values: [0.353553390593274]}
  - {name: SWEEP_0.71, values: [0.707106781186548]}
  - {name: SWEEP_1.41, values: [1.41421356237310]}
  - {name: SWEEP_2.83, values: [2.82842712474619]}
  - {name: SWEEP_4, values: [4]}
outputs: [points.driver_seat.x.rmsi_peak, points.driver_seat.z.rmsi_peak,
          points.rear_seat.x.rmsi_peak, points.rear_seat.z.rmsi_peak]
