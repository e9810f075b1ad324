# The flexride command line (thin: arguments -> library calls), benchmarks and examples.
add_executable(flexride_cli
  flexride.c
  cli.c
  body_cli.c
  cmd_modes.c
  cmd_frf.c
  cmd_frf_out.c
  cmd_metrics.c
  cmd_metrics_out.c
  cmd_beam.c
  cmd_beam_out.c
  cmd_run.c
)
set_target_properties(flexride_cli PROPERTIES OUTPUT_NAME flexride)
target_link_libraries(flexride_cli PRIVATE flexride)
target_link_libraries(flexride_cli PRIVATE PkgConfig::JANSSON)
add_executable(bench_vehicle bench_vehicle.c)
target_link_libraries(bench_vehicle PRIVATE flexride)
add_executable(example_plugin example_plugin.c)
target_link_libraries(example_plugin PRIVATE flexride)
install(TARGETS flexride_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Benchmark of the 1-D beam model (medians of several runs).
add_executable(bench_beam bench_beam.c)
target_link_libraries(bench_beam PRIVATE flexbody)

# Benchmark of the ride-comfort metrics (medians of several runs).
add_executable(bench_metrics bench_metrics.c)
target_link_libraries(bench_metrics PRIVATE flexride)

# Benchmark of the flexible-body FE pipeline: 3000 DOF, 30 modes (medians of several runs).
add_executable(bench_fe bench_fe.c)
target_link_libraries(bench_fe PRIVATE flexbody)
