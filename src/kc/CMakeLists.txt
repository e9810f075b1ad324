# src/kc: part of libflexride.
target_sources(flexride PRIVATE
  kc.c
  kc_check.c
  kc_geom.c
  kc_report.c
  kc_out.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
