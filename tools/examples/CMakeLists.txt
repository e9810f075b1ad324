# Example host programs of the plugin API (run by ctest).
add_executable(example_plugin example_plugin.c)
target_link_libraries(example_plugin PRIVATE flexride)
add_executable(example_flexbody example_flexbody.c)
target_link_libraries(example_flexbody PRIVATE flexride)
