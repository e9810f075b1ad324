# libflexride: model and data, loading, the vehicle on ODE, tires, roads, driver, step loop,
# outputs, metrics, K&C.
add_library(flexride
  base.c
  config_doc.c config_set.c config_read.c config_check.c
  output.c output_number.c
  plot.c
  metrics_weighting.c
  metrics.c
  spectrum.c
  road_feature.c road_track.c road_flat.c road_bar.c road_impulse.c road_ramp.c road_pothole.c
  road_iso8608.c road_csv.c
  tire_model.c tire_cam.c tire_point.c
  force_spring.c force_damper.c force_stop.c force_bushing.c force_arb.c
  corner_macpherson.c corner_strut_rear.c vehicle_corner.c vehicle_load.c
  vehicle_build.c vehicle_step.c vehicle_state.c sim_contact.c sim_tire.c sim_suspension.c sim_world.c
  sim_settle.c sim_monitor.c sim_scenario.c sim_channels.c sim_output.c sim_summary.c sim_run.c
  driver.c
  beam_load.c
)
target_include_directories(flexride
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flexride PRIVATE FLEXRIDE_ODE_VERSION="${ODE_VERSION}")
target_link_libraries(flexride
  PUBLIC flexbody PkgConfig::ODE m
  PRIVATE PkgConfig::FYAML PkgConfig::JANSSON flexride_sundials)
install(TARGETS flexride EXPORT flexrideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexride DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
