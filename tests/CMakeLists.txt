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
fr_add_test(test_beam_exact test_beam_exact.c)
fr_add_test(test_beam_fe test_beam_fe.c)
fr_add_test(test_beam_model test_beam_model.c)
fr_add_test(test_beam_forced test_beam_forced.c)
fr_add_test(test_beam_newmark test_beam_newmark.c)
fr_add_test(test_beam_study test_beam_study.c)
fr_add_test(test_beam_load test_beam_load.c)
fr_add_test(test_cli_beam test_cli_beam.c)
target_link_libraries(test_cli_beam PRIVATE PkgConfig::JANSSON)
add_dependencies(test_cli_beam flexride_cli)
fr_add_test(test_output test_output.c)
target_link_libraries(test_output PRIVATE PkgConfig::JANSSON)
fr_add_test(test_metrics_weighting test_metrics_weighting.c)
fr_add_test(test_metrics test_metrics.c)
fr_add_test(test_spectrum test_spectrum.c)
fr_add_test(test_cli_metrics test_cli_metrics.c)
target_link_libraries(test_cli_metrics PRIVATE PkgConfig::JANSSON)
add_dependencies(test_cli_metrics flexride_cli)
fr_add_test(test_config test_config.c)
target_link_libraries(test_config PRIVATE PkgConfig::JANSSON PkgConfig::FYAML)
fr_add_test(test_bdf_lex test_bdf_lex.c)
fr_add_test(test_modes_solve test_modes_solve.c)

# The installed package (CMake config and pkg-config) serves an outside ODE program.
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.sh
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

# The rigid vehicle: roads, tires, force elements, corners, assembly, run.
foreach(_t road_track road_bar road_impulse road_ramp road_pothole road_iso8608 road_csv
           tire_cam tire_point tire_model
           force_spring force_damper force_stop force_bushing force_arb
           vehicle_load vehicle_build sim_run)
  fr_add_test(test_${_t} test_${_t}.c)
endforeach()
target_link_libraries(test_sim_run PRIVATE PkgConfig::JANSSON)

# Fuzz target of the CSV time-history reader. Its corpus replays under ctest with any
# compiler; with FLEXRIDE_BUILD_FUZZERS (clang) it is also built for libFuzzer.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.c)
  add_executable(fuzz_csv_replay fuzz/fuzz_csv.c fuzz/replay_main.c)
  target_link_libraries(fuzz_csv_replay PRIVATE flexride)
  file(GLOB FR_CSV_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_csv/*.csv)
  add_test(NAME fuzz_csv_replay COMMAND fuzz_csv_replay ${FR_CSV_CORPUS})
endif()
if(FLEXRIDE_BUILD_FUZZERS)
  add_executable(fuzz_csv fuzz/fuzz_csv.c)
  target_compile_options(fuzz_csv PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_csv PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_csv PRIVATE flexride)
endif()

# Fuzz target of the YAML input loader. The replay runs the bundled vehicles/, scenarios/,
# the malformed inputs and the fuzz corpus through it under ctest (missing or empty folders
# pass); with FLEXRIDE_BUILD_FUZZERS (clang) the loader is also built for libFuzzer:
#   LSAN_OPTIONS=suppressions=tests/fuzz/lsan.supp build/tests/fuzz_config tests/fuzz/corpus_config
add_executable(fuzz_config_replay fuzz/fuzz_config.c fuzz/replay_main.c)
target_link_libraries(fuzz_config_replay PRIVATE flexride PkgConfig::JANSSON)
add_test(NAME fuzz_config_replay COMMAND fuzz_config_replay
  ${PROJECT_SOURCE_DIR}/vehicles ${PROJECT_SOURCE_DIR}/scenarios
  ${CMAKE_CURRENT_SOURCE_DIR}/malformed ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_config)
set_tests_properties(fuzz_config_replay PROPERTIES
  ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp")
if(FLEXRIDE_BUILD_FUZZERS)
  # the loader's sources are compiled into the target so that libFuzzer sees their coverage
  add_executable(fuzz_config fuzz/fuzz_config.c ${PROJECT_SOURCE_DIR}/src/config_doc.c
    ${PROJECT_SOURCE_DIR}/src/config_set.c ${PROJECT_SOURCE_DIR}/src/config_read.c
    ${PROJECT_SOURCE_DIR}/src/config_check.c)
  target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address)
  target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address)
  target_link_libraries(fuzz_config PRIVATE flexride PkgConfig::FYAML PkgConfig::JANSSON)
endif()
