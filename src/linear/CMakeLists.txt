# src/linear: part of libflexride (the linearised vehicle, flexride/linear.h).
target_sources(flexride PRIVATE
  linear_core.c
  linear_vehicle.c
  linear_modes.c
  linear_out.c
  linear_psd.c
  linear_tire.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(flexride PRIVATE PkgConfig::LAPACKE)
