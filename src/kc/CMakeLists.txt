# src/kc: part of libflexride.
target_sources(flexride PRIVATE
  kc.c
  kc_check.c
  kc_geom.c
  kc_report.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the K&C files and plots (fr_kc_write, flexride/app.h): the command line's
target_sources(flexride_app PRIVATE kc_out.c)
