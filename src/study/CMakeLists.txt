# src/study: part of libflexride.
target_sources(flexride PRIVATE
  study.c
  study_merge.c
  study_plot.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
