# src/road: part of libflexride.
target_sources(flexride PRIVATE
  road_feature.c
  road_track.c
  road_flat.c
  road_bar.c
  road_impulse.c
  road_ramp.c
  road_pothole.c
  road_iso8608.c
  road_csv.c
  road_obstacle.c
  road_obstacle_shape.c
  road_obstacle_ccd.c
  road_kerb.c
  road_vtk.c

  road_crg.c
  road_crg_read.c
  road_crg_data.c
  road_crg_write.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
