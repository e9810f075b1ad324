# src/config: part of libflexride.
target_sources(flexride PRIVATE
  config_doc.c
  config_set.c
  config_read.c
  config_check.c
  config_kind.c
  beam_load.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
