# src/tire: part of libflexride.
target_sources(flexride PRIVATE
  tire_model.c
  tire_cam.c
  tire_point.c
  tire_slices.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
