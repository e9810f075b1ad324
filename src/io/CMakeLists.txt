# src/io: part of libflexride.
target_sources(flexride PRIVATE
  output.c
  output_name.c
  output_number.c
  plot.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
