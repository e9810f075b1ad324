# src/flex: part of libflexride.
target_sources(flexride PRIVATE
  flex_body.c
  flex_kinematics.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
