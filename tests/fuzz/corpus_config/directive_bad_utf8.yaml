cmjsris:
  mass: 0

-c--xhassis:
  mass: 11450

%c--ha…ssis:
  mass: 1500
