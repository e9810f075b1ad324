# Unit tests (cmocka, one file per source file), CLI end-to-end tests, fuzz corpus replay.
# fr_add_test(NAME SOURCES...): a cmocka test executable registered with ctest.
function(fr_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE flexride flexbody PkgConfig::CMOCKA m)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/flexbody)
  target_compile_definitions(${name} PRIVATE
    FR_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FR_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "CMOCKA_MESSAGE_OUTPUT=STDOUT")
endfunction()

fr_add_test(test_base test_base.c)
fr_add_test(test_bdf_lex test_bdf_lex.c)
fr_add_test(test_modes_solve test_modes_solve.c)
fr_add_test(test_config test_config.c)
target_link_libraries(test_config PRIVATE PkgConfig::JANSSON PkgConfig::FYAML)

# The installed package (CMake config and pkg-config) serves an outside ODE program.
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.sh
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
