# A small fast study for the Slurm and GNU parallel test (tests/slurm_array.sh): 2 x 3 cases
# of the bump bar, 0.6 s records at a 500 Hz output rate.
name: slurm_study
scenario: ../../scenarios/bump_bar_40kph.yaml
factors:
  - {name: damper, keys: [damper_scale], values: [0.8, 1.2]}
  - {name: speed, keys: [speed], range: [36, 44, 3]}
set: [duration=0.6, output.rate=500, x_start=12]
outputs: [points.driver_seat.z.rmsi_peak, points.rear_seat.z.rmsi_peak]
