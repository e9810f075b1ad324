# src/vehicle: part of libflexride.
target_sources(flexride PRIVATE
  force_element.c
  force_spring.c
  force_spring_curve.c
  force_spring_progressive.c
  force_damper.c
  force_stop.c
  force_bushing.c
  force_arb.c
  corner_macpherson.c
  corner_strut_rear.c
  corner_strut.c
  corner_double_wishbone.c
  vehicle_corner.c
  vehicle_load.c
  vehicle_body.c
  vehicle_build.c
  vehicle_step.c
  vehicle_state.c
  vehicle_kinematics.c
  vehicle_flex.c
  vehicle_static.c
  vehicle_plausible.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
