# src/study: part of flexride_app (studies are the command line's).
target_sources(flexride_app PRIVATE
  study.c
  study_merge.c
  study_plot.c)
target_include_directories(flexride_app PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
