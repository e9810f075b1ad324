# The flexride command line (thin: arguments -> library calls), benchmarks and examples.
add_executable(flexride_cli
  flexride.c
  cli.c
)
set_target_properties(flexride_cli PROPERTIES OUTPUT_NAME flexride)
target_link_libraries(flexride_cli PRIVATE flexride)
install(TARGETS flexride_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
