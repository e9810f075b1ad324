# src/config: part of libflexride.
target_sources(flexride PRIVATE
  config_doc.c
  config_set.c
  config_read.c
  config_check.c
  config_kind.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the 1-D beam scenario of flexride beam: the command line's
target_sources(flexride_app PRIVATE beam_load.c)
