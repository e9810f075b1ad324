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

# fr_add_cli_test(NAME name EXPECT_EXIT code [EXPECT_STDERR regex] [EXPECT_STDOUT regex]
#                 [OUT dir] [EXPECT_FILES file...] [WORKING_DIRECTORY dir] COMMAND exe args...)
# A CLI end-to-end test: runs the command (e.g. $<TARGET_FILE:flexride_cli> run
# ${PROJECT_SOURCE_DIR}/scenarios/x.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/out_x), checks its
# exit code and the regexes on stderr/stdout; OUT is removed before the run and must not exist
# after a failing one (no partial output), and each EXPECT_FILES name must exist in OUT after a
# run. Arguments may not contain ';'. Example:
#   fr_add_cli_test(NAME cli_run_bad_mass EXPECT_EXIT 2 EXPECT_STDERR "x.yaml:3:9: .*mass"
#     OUT ${CMAKE_CURRENT_BINARY_DIR}/out_bad COMMAND $<TARGET_FILE:flexride_cli> run x.yaml
#     --out ${CMAKE_CURRENT_BINARY_DIR}/out_bad)
function(fr_add_cli_test)
  cmake_parse_arguments(A "" "NAME;EXPECT_EXIT;EXPECT_STDERR;EXPECT_STDOUT;OUT;WORKING_DIRECTORY"
    "COMMAND;EXPECT_FILES" ${ARGN})
  if(NOT A_NAME OR "${A_EXPECT_EXIT}" STREQUAL "" OR NOT A_COMMAND)
    message(FATAL_ERROR "fr_add_cli_test: NAME, EXPECT_EXIT and COMMAND are required")
  endif()
  if(NOT A_WORKING_DIRECTORY)
    set(A_WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  endif()
  set(defs -DFR_EXPECT_EXIT=${A_EXPECT_EXIT} -DFR_WORKDIR=${A_WORKING_DIRECTORY})
  if(DEFINED A_EXPECT_STDERR)
    list(APPEND defs "-DFR_EXPECT_STDERR=${A_EXPECT_STDERR}")
  endif()
  if(DEFINED A_EXPECT_STDOUT)
    list(APPEND defs "-DFR_EXPECT_STDOUT=${A_EXPECT_STDOUT}")
  endif()
  if(A_OUT)
    list(APPEND defs "-DFR_OUT=${A_OUT}")
  endif()
  if(A_EXPECT_FILES)
    string(REPLACE ";" "|" files "${A_EXPECT_FILES}")
    list(APPEND defs "-DFR_EXPECT_FILES=${files}")
  endif()
  set(i 0)
  foreach(arg IN LISTS A_COMMAND)
    list(APPEND defs "-DFR_ARG${i}=${arg}")
    math(EXPR i "${i} + 1")
  endforeach()
  add_test(NAME ${A_NAME} COMMAND ${CMAKE_COMMAND} ${defs} -DFR_NARGS=${i}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.cmake)
endfunction()

fr_add_test(test_base test_base.c)
fr_add_test(test_beam_exact test_beam_exact.c)
fr_add_test(test_beam_fe test_beam_fe.c)
fr_add_test(test_beam_model test_beam_model.c)
fr_add_test(test_beam_forced test_beam_forced.c)
fr_add_test(test_beam_newmark test_beam_newmark.c)
fr_add_test(test_beam_study test_beam_study.c)
fr_add_test(test_beam_load test_beam_load.c)
fr_add_test(test_fb_signal test_fb_signal.c)
fr_add_test(test_fb_base test_fb_base.c)
target_link_libraries(test_fb_base PRIVATE ${OPENBLAS_LIB})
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
fr_add_test(test_fe_assemble test_fe_assemble.c)
fr_add_test(test_modes_cb test_modes_cb.c)
fr_add_test(test_frf test_frf.c)
fr_add_test(test_modal_file test_modal_file.c)
fr_add_test(test_punch test_punch.c)
fr_add_test(test_bdf_props test_bdf_props.c)
fr_add_test(test_sedan_body test_sedan_body.c)

# flexride modes / frf on the sedan body: outputs, exit codes, no output on bad input.
add_test(NAME cli_body COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# fr_add_fuzz(NAME LIB INPUT...): fuzz/fuzz_NAME.c linked with LIB, as fuzz_NAME_replay run
# under ctest over the inputs (glob patterns or files) and, with FLEXRIDE_BUILD_FUZZERS
# (clang), as the libFuzzer target fuzz_NAME.
function(fr_add_fuzz name lib)
  set(inputs "")
  foreach(pattern ${ARGN})
    file(GLOB found ${pattern})
    list(APPEND inputs ${found})
  endforeach()
  add_executable(fuzz_${name}_replay fuzz/fuzz_${name}.c fuzz/replay_main.c)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${lib})
  add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name}_replay ${inputs})
  if(FLEXRIDE_BUILD_FUZZERS)
    add_executable(fuzz_${name} fuzz/fuzz_${name}.c)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address)
    target_link_libraries(fuzz_${name} PRIVATE ${lib})
  endif()
endfunction()

# Fuzz target of the NASTRAN bulk-data reader; the replay runs its corpus and the sedan body
# deck under ctest; with FLEXRIDE_BUILD_FUZZERS (clang) also built for libFuzzer:
#   build/tests/fuzz_bdf tests/fuzz/corpus_bdf
fr_add_fuzz(bdf flexbody ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_bdf/*.bdf
            ${PROJECT_SOURCE_DIR}/vehicles/sedan_body.bdf)

# Fuzz target of the modal-file and punch readers (the same bytes through both; a modal file
# that reads writes and reads back bit for bit); the replay runs its corpus under ctest:
#   build/tests/fuzz_modal tests/fuzz/corpus_modal
fr_add_fuzz(modal flexbody ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_modal/*
            ${PROJECT_SOURCE_DIR}/vehicles/sedan_body.fbm)

# The installed package (CMake config and pkg-config) serves an outside ODE program.
set(FR_CONSUMER_FLAGS "")
if(FLEXRIDE_SANITIZE)
  set(FR_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.sh
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${FR_CONSUMER_FLAGS}")

# The rigid vehicle: roads, tires, force elements, corners, assembly, run.
foreach(_t road_track road_bar road_impulse road_ramp road_pothole road_iso8608 road_csv
           tire_cam tire_point tire_model
           force_spring force_damper force_stop force_bushing force_arb
           vehicle_load vehicle_build vehicle_step sim_run driver sim_output sim_world)
  fr_add_test(test_${_t} test_${_t}.c)
endforeach()
target_link_libraries(test_sim_run PRIVATE PkgConfig::JANSSON)
fr_add_test(test_cmd_run test_cmd_run.c)
add_dependencies(test_cmd_run flexride_cli)
# The plugin example embeds the vehicle in its own ODE loop.
add_test(NAME example_plugin COMMAND example_plugin ${PROJECT_SOURCE_DIR}/vehicles/sedan.yaml
         ${PROJECT_SOURCE_DIR}/scenarios/road_bar_10mm.yaml)

# Fuzz target of the CSV time-history reader. Its corpus replays under ctest with any
# compiler; with FLEXRIDE_BUILD_FUZZERS (clang) it is also built for libFuzzer:
#   build/tests/fuzz_csv tests/fuzz/corpus_csv
fr_add_fuzz(csv flexride ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_csv/*.csv)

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
# End to end: a malformed scenario stops the run with exit code 2, its mark, and no output.
fr_add_cli_test(NAME cli_config_bad_input EXPECT_EXIT 2
  EXPECT_STDERR "tests/malformed/mass_word.yaml:1:1: vehicle: expected key 'vehicle' at the top level"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_config_bad_input
  COMMAND $<TARGET_FILE:flexride_cli> run tests/malformed/mass_word.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_config_bad_input)
fr_add_cli_test(NAME cli_config_bad_set EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:11: solver.dt: expected a number in .*, found -1"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_config_bad_set
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set solver.dt=-1
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_config_bad_set)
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
# Output folders are checked before any work (exit 2, the folder named) and input folders are
# bad input; the shared staging and its stale-file rule are tested in test_cli_metrics.
fr_add_cli_test(NAME cli_run_out_blocked EXPECT_EXIT 2
  EXPECT_STDERR "README.md/x: output folder: README.md: cannot create folder: a file is in the way"
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --out README.md/x)
fr_add_cli_test(NAME cli_beam_out_blocked EXPECT_EXIT 2
  EXPECT_STDERR "README.md/x: output folder: README.md: cannot create folder"
  COMMAND $<TARGET_FILE:flexride_cli> beam scenarios/paper_table1.yaml --out README.md/x)
fr_add_cli_test(NAME cli_metrics_folder_input EXPECT_EXIT 2
  EXPECT_STDERR "scenarios: cannot read: a folder, not a file"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_metrics_folder_input
  COMMAND $<TARGET_FILE:flexride_cli> metrics scenarios
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_metrics_folder_input)
fr_add_cli_test(NAME cli_run_bad_input_no_folder EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:11: solver.dt: expected a number"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_new/a/b
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set solver.dt=-1
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_new/a/b)
fr_add_cli_test(NAME cli_run_missing_vehicle EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:9: vehicle: expected an existing file, found 'vehicles/nope.yaml' \\(No such file"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_missing_vehicle
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle=vehicles/nope.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_missing_vehicle)
fr_add_cli_test(NAME cli_run_rmsi_window EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:20: output.rmsi_window: expected a window shorter than the record duration 3 s, found 5"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_rmsi_window
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set output.rmsi_window=5
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_rmsi_window)
