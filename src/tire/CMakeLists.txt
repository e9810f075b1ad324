# src/tire: part of libflexride.
target_sources(flexride PRIVATE
  tire_model.c
  tire_cam.c
  tire_point.c
  tire_slices.c

  tire_tir.c
  tire_tir_keys.c
  tire_tir_map.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
