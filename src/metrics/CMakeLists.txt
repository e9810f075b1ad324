# src/metrics: part of libflexride.
target_sources(flexride PRIVATE
  metrics_weighting.c
  metrics.c
  spectrum.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
