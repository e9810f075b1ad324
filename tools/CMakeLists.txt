# The flexride command line (thin: arguments -> library calls), benchmarks and examples.
add_executable(flexride_cli
  flexride.c
  cli.c
  cmd_metrics.c
)
set_target_properties(flexride_cli PROPERTIES OUTPUT_NAME flexride)
target_link_libraries(flexride_cli PRIVATE flexride)
target_link_libraries(flexride_cli PRIVATE PkgConfig::JANSSON)
install(TARGETS flexride_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
