# The flexride command line (thin: arguments -> library calls).
add_executable(flexride_cli
  flexride.c
  cli.c
  cli_signal.c
  body_cli.c
  cmd_modes.c
  cmd_frf.c
  cmd_kc.c
  cmd_linear.c
  cmd_sweep.c
  cmd_frf_out.c
  cmd_metrics.c
  cmd_metrics_out.c
  cmd_metrics_par.c
  cmd_beam.c
  cmd_beam_out.c
  cmd_run.c
  cmd_rig.c
  cmd_compare.c
  cmd_compare_out.c
  cmd_road.c
)
set_target_properties(flexride_cli PROPERTIES OUTPUT_NAME flexride)
target_link_libraries(flexride_cli PRIVATE flexride_app)
target_link_libraries(flexride_cli PRIVATE PkgConfig::JANSSON)
find_package(Threads REQUIRED)
target_link_libraries(flexride_cli PRIVATE Threads::Threads)
install(TARGETS flexride_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
