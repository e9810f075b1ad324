#--set road.0.file=road.csv
vehicle: ../vehicles/sedan.yaml
speed: 40
duration: 1
road:
  - type: measured
    file: profile.csv
  - type: bar
    x: 5
    height: 0.01
    width: 0.1
solver: {dt: 0.00025}
output: {rate: 1000}
