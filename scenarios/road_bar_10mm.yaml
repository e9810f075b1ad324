# A road on its own (for programs that build the vehicle into their own ODE world): flat,
# with the 10 mm x 10 mm rectangular bar across both tracks at x = 15 m.
road:
  - {type: flat}
  - {type: bar, shape: rectangular, x: 15.0, height: 0.01, width: 0.01}   # m
