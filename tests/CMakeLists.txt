# Unit tests (cmocka, one file per source file), CLI end-to-end tests, fuzz corpus replay.
# fr_add_test(NAME SOURCES...): a cmocka test executable registered with ctest.
function(fr_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE flexride_app flexride flexbody PkgConfig::CMOCKA m)
  target_include_directories(${name} PRIVATE ${FR_SRC_INTERNAL_DIRS} ${FB_INTERNAL_DIRS})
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
fr_add_test(test_fb_linalg test_fb_linalg.c)
fr_add_test(test_fb_newton2 test_fb_newton2.c)
target_link_libraries(test_fb_newton2 PRIVATE flexride_sundials)
target_link_libraries(test_fb_base PRIVATE ${OPENBLAS_LIB})
fr_add_test(test_cli_beam test_cli_beam.c)
target_link_libraries(test_cli_beam PRIVATE PkgConfig::JANSSON)
add_dependencies(test_cli_beam flexride_cli)
fr_add_test(test_output test_output.c)
fr_add_test(test_output_name test_output_name.c)
# study files: names, twins, the case limit, the checked values (scenarios/bump_bar_40kph.yaml)
fr_add_test(test_study test_study.c)
fr_add_test(test_output_number test_output_number.c)
fr_add_test(test_sim_summary test_sim_summary.c)
target_link_libraries(test_sim_summary PRIVATE PkgConfig::JANSSON)
target_link_libraries(test_output PRIVATE PkgConfig::JANSSON)
fr_add_test(test_metrics_weighting test_metrics_weighting.c)
fr_add_test(test_metrics test_metrics.c)
fr_add_test(test_spectrum test_spectrum.c)
fr_add_test(test_rig_spectrum test_rig_spectrum.c)
fr_add_test(test_rig_drive test_rig_drive.c)
fr_add_test(test_cli_metrics test_cli_metrics.c)
target_link_libraries(test_cli_metrics PRIVATE PkgConfig::JANSSON)
add_dependencies(test_cli_metrics flexride_cli)
fr_add_test(test_config test_config.c)
target_link_libraries(test_config PRIVATE PkgConfig::JANSSON PkgConfig::FYAML)
fr_add_test(test_bdf_lex test_bdf_lex.c)
fr_add_test(test_modes_solve test_modes_solve.c)
fr_add_test(test_modes_sparse test_modes_sparse.c)
fr_add_test(test_resvec_sparse test_resvec_sparse.c)
# the tests that start Open MPI and PETSc (the sparse eigen solver): their allocations kept to
# the end of the process are not leaks of flexride's (lsan_mpi.supp)
set(FR_LSAN_MPI
    "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan_mpi.supp:fast_unwind_on_malloc=0")
set_tests_properties(test_modes_sparse test_resvec_sparse PROPERTIES ENVIRONMENT "${FR_LSAN_MPI}")
fr_add_test(test_modes_krylov test_modes_krylov.c)
target_link_libraries(test_modes_krylov PRIVATE PkgConfig::LAPACKE ${OPENBLAS_LIB})
fr_add_test(test_fe_assemble test_fe_assemble.c)
fr_add_test(test_fe_bush test_fe_bush.c)
fr_add_test(test_fe_section test_fe_section.c)
fr_add_test(test_fe_static test_fe_static.c)
fr_add_test(test_modes_cb test_modes_cb.c)
fr_add_test(test_frf test_frf.c)
fr_add_test(test_modal_body test_modal_body.c)
fr_add_test(test_modal_body_cvode test_modal_body_cvode.c)
fr_add_test(test_modal_body_rig test_modal_body_rig.c)
fr_add_test(test_modal_body_blocks test_modal_body_blocks.c)
fr_add_test(test_modal_body_condense test_modal_body_condense.c)
fr_add_test(test_modal_body_mount_rotation test_modal_body_mount_rotation.c)
# its shell body is solved by SLEPc once (then cached)
set_tests_properties(test_modal_body_mount_rotation PROPERTIES ENVIRONMENT "${FR_LSAN_MPI}")
fr_add_test(test_modal_body_precision test_modal_body_precision.c)
set_tests_properties(test_modal_body_precision PROPERTIES ENVIRONMENT "${FR_LSAN_MPI}")
fr_add_test(test_flex_body test_flex_body.c)
fr_add_test(test_flex_vehicle test_flex_vehicle.c)
fr_add_test(test_flex_attach test_flex_attach.c)
fr_add_test(test_flex_loads test_flex_loads.c)
fr_add_test(test_sim_body_cache test_sim_body_cache.c)
target_link_libraries(test_flex_body PRIVATE PkgConfig::LAPACKE)
fr_add_test(test_modal_file test_modal_file.c)
fr_add_test(test_punch test_punch.c)
# OpenCRG roads: reader, writer, the road feature, the round trip
fr_add_test(test_crg test_crg.c)
# .tir tire property files: units, the MF mapping, the ring parameters, refusals
fr_add_test(test_tir test_tir.c)
fr_add_test(test_bdf_props test_bdf_props.c)
fr_add_test(test_bdf_cards test_bdf_cards.c)
fr_add_test(test_bdf_coord test_bdf_coord.c)
fr_add_test(test_fe_rbe3 test_fe_rbe3.c)
fr_add_test(test_fe_shell test_fe_shell.c)
fr_add_test(test_bdf_shell test_bdf_shell.c)
fr_add_test(test_bdf_rbar test_bdf_rbar.c)
fr_add_test(test_sedan_body test_sedan_body.c)
fr_add_test(test_modes_describe test_modes_describe.c)
# The independent kinematic reference of the strut corners (K&C check of issue 12): libm only,
# no ODE; kc_reference.c is compiled into each test that compares against it.
fr_add_test(test_kc_reference test_kc_reference.c kc_reference.c)
fr_add_test(test_kc test_kc.c kc_reference.c)
# the double-wishbone template against its own loop closure (test_kc_dw.c)
fr_add_test(test_kc_dw test_kc_dw.c)
fr_add_test(test_vehicle_static test_vehicle_static.c)
# the linear model: the frequency-domain core against closed forms (quarter car, half car);
# the sedan's modes against the free decay
fr_add_test(test_linear_core test_linear_core.c)
fr_add_test(test_linear test_linear.c)
# flexride kc end to end: the failing travel's rows written, two runs bit for bit, the
# report's '-' for figures whose test did not run (cli_kc.sh); bad input and usage refused
# with exit 2, the option or the file's mark named, nothing written.
# flexride sweep end to end: the factorial with two jobs, the rerun, a kill at a random moment
# and its rerun, three shards and the merge, a failing case, a Latin hypercube, bad input
# (cli_sweep.sh, the small studies of tests/sweep).
add_test(NAME cli_sweep COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sweep.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# SIGTERM to run and sweep (exit 143, staging and case folders removed, no case process left),
# a dead run's staging folder removed by the next run, a sweep into a full tmpfs (exit 1, the
# file and the reason named, nothing put in place), a file in the way of every command's --out
# (exit 2) (cli_signals.sh).
add_test(NAME cli_signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_signals.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
add_test(NAME cli_kc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_kc.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# flexride rig, the four-poster rig: a heave dwell's seat transmissibility against a sweep's
# H1, the quasi-static 0.5 Hz, a drive file and a random input, bad input refused with exit 2
# at file:line:col and nothing written (cli_rig.sh).
add_test(NAME cli_rig COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_rig.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# flexride linear end to end: the sedan's modes and FRFs, bit for bit, the flexible body's
# warning, a vehicle that does not settle (exit 1), bad options (exit 2) (cli_linear.sh).
add_test(NAME cli_linear COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_linear.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the double-wishbone sedan: a run with finite outputs and its ride heights at design, every
# K&C test (cli_dw.sh); hard points where the arms cannot close refused at file:line:col
# (exit 2, no output)
add_test(NAME cli_dw COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_dw.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the shared vehicle code names no template's parts outside its corner_*.c but the registration
add_test(NAME corner_neutral COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/corner_neutral.sh
         ${PROJECT_SOURCE_DIR})
set_tests_properties(corner_neutral PROPERTIES SKIP_RETURN_CODE 77)
fr_add_cli_test(NAME cli_dw_coincident_pivots EXPECT_EXIT 2
  EXPECT_STDERR "tests/dw/coincident_uca_pivots.yaml:10:14: hardpoints.uca_rear: corner FL, joint upper arm pivots: expected two distinct pivots, found 0 m apart"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_coincident_pivots
  COMMAND $<TARGET_FILE:flexride_cli> kc tests/dw/coincident_uca_pivots_vehicle.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_coincident_pivots)
fr_add_cli_test(NAME cli_dw_short_upper_arm EXPECT_EXIT 2
  EXPECT_STDERR "vehicles/corners/double_wishbone_front.yaml:18:15: hardpoints.uca_outer: corner FL, joint upper arm ball joint: the upper arm cannot close: expected the ball joint on its radius 0.15 m from the pivot axis, found 0.21[0-9]+ m"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_short_upper_arm
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/sedan_dw.yaml --set front.bodies.uca.radius=0.15
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_short_upper_arm)
fr_add_cli_test(NAME cli_dw_upper_ball_low EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:35: vehicle.rear.hardpoints.uca_outer: corner RL, joint upper ball joint: expected at least 0.05 m above lca_outer"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_upper_ball_low
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph_dw.yaml
          --set vehicle.rear.hardpoints.uca_outer=[0.0,0.68,-0.10]
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_upper_ball_low)
# flexride compare on the double-wishbone sedan with its body model (cli_dw_flex.sh)
add_test(NAME cli_dw_flex COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_dw_flex.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# and refused (exit 2, nothing written) where a coil-over's chassis end is off its mount node
fr_add_cli_test(NAME cli_dw_compare_refused EXPECT_EXIT 2
  EXPECT_STDERR "vehicles/sedan_dw_flex.yaml:13:16: body.mounts.FL: expected the FL mount node at the corner's damper_upper hard point \\[0, 0.52, 0.7257\\] m \\(body.mount_tol 0.001 m\\), found node 9001"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_compare_refused
  COMMAND $<TARGET_FILE:flexride_cli> compare scenarios/dw_rigid_vs_flex_40kph.yaml
          --set vehicle.front.hardpoints.damper_upper=[0.0,0.52,0.42]
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_dw_compare_refused)
# every command's CSV columns name[unit] (labels bare) and a units line under every stdout
# table (cli_units.sh)
# flexride road export: the ISO 8608 road through OpenCRG and back, the same road heights
# and run (cli_road.sh); bad usage and a crg file that lies about its size refused (exit 2)
add_test(NAME cli_road COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_road.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# a tire mapping naming a .tir file without its UNLOADED_RADIUS: refused at the key and the
# .tir's [DIMENSION] line (exit 2, nothing written)
fr_add_cli_test(NAME cli_tir_missing_key EXPECT_EXIT 2
  EXPECT_STDERR "vehicle.front.tire.file: tests/fuzz/corpus_tir/no_radius.tir:3:1: \\[DIMENSION\\].UNLOADED_RADIUS: expected the key, found none"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_tir_missing_key
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set vehicle.front.tire.file=tests/fuzz/corpus_tir/no_radius.tir
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_tir_missing_key)
add_test(NAME cli_units COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_units.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the plots' panels: metrics psd.png and weighted.png a panel per point and every channel,
# the knuckle spectra front and rear apart (cli_plots.sh, by the PNGs' heights)
add_test(NAME cli_plots COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_plots.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set(FR_KC_OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_kc)
fr_add_cli_test(NAME cli_kc_unknown_test EXPECT_EXIT 2
  EXPECT_STDERR "--test: expected parallel, opposite, steer, lateral, braking, traction or aligning, found 'roll'"
  OUT ${FR_KC_OUT}_unknown_test
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/sedan.yaml --test roll --out ${FR_KC_OUT}_unknown_test)
fr_add_cli_test(NAME cli_kc_travel_zero_step EXPECT_EXIT 2
  EXPECT_STDERR "--travel: expected FROM <= TO and a step > 0, found '0:10:0'"
  OUT ${FR_KC_OUT}_travel_zero_step
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/sedan.yaml --travel 0:10:0
          --out ${FR_KC_OUT}_travel_zero_step)
fr_add_cli_test(NAME cli_kc_travel_reversed EXPECT_EXIT 2
  EXPECT_STDERR "--travel: expected FROM <= TO and a step > 0, found '10:0:1'"
  OUT ${FR_KC_OUT}_travel_reversed
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/sedan.yaml --travel 10:0:1
          --out ${FR_KC_OUT}_travel_reversed)
fr_add_cli_test(NAME cli_kc_no_rear_axle EXPECT_EXIT 2
  EXPECT_STDERR "--axle rear: the vehicle vehicles/e90_front_kc.yaml has no rear axle"
  OUT ${FR_KC_OUT}_no_rear_axle
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/e90_front_kc.yaml --axle rear
          --out ${FR_KC_OUT}_no_rear_axle)
fr_add_cli_test(NAME cli_kc_vehicle_bad_key EXPECT_EXIT 2
  EXPECT_STDERR "tests/malformed/kc_front_only_typo.yaml:11:3: front.anti_rol_bar: unknown key \\(did you mean 'anti_roll_bar'\\?\\)"
  OUT ${FR_KC_OUT}_vehicle_bad_key
  COMMAND $<TARGET_FILE:flexride_cli> kc tests/malformed/kc_front_only_typo.yaml
          --out ${FR_KC_OUT}_vehicle_bad_key)
fr_add_cli_test(NAME cli_kc_steer_no_rack EXPECT_EXIT 2
  EXPECT_STDERR "--test steer: the rear axle of vehicles/sedan.yaml has no steering rack"
  OUT ${FR_KC_OUT}_steer_no_rack
  COMMAND $<TARGET_FILE:flexride_cli> kc vehicles/sedan.yaml --test steer --axle rear
          --out ${FR_KC_OUT}_steer_no_rack)
# a vehicle of one axle serves flexride kc only: flexride run refuses it
# A step beyond the strut rod's explicit bound (1/550 s on the sedan) fails in the run-in,
# naming the element and a step that works; below the weighting band's rate is refused.
fr_add_cli_test(NAME cli_run_step_too_large EXPECT_EXIT 1
  EXPECT_STDERR "beyond the explicit step's stability bound of the FL strut rod.*solver.dt = 0.00181818 s is too large: in the run-in on the flat road .* rings at the step's Nyquist rate 275 Hz .*FL strut rod .*use a step of at most 0.000909091 s"
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set solver.dt=0.0018181818181818182
          --set output.rate=550 --set duration=0.1 -q --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_step_too_large)
fr_add_cli_test(NAME cli_run_step_check EXPECT_EXIT 0
  EXPECT_STDOUT "step check: the largest change of each metric at half the step \\(0.00025 s\\).*rmsi_peak +-0\\.9[0-9]+  steering_wheel x.*summary check_step ok"
  COMMAND sh -c "d=${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_step_check && $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set solver.check_step=true --set solver.dt=0.0005 --set duration=1.5 --set output.plots=false --out $d && grep -q '\"largest_change\"' $d/summary.json && echo summary check_step ok")
fr_add_cli_test(NAME cli_run_rate_too_low EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:13: output.rate: expected a rate of at least 500 Hz \\(the Wk and Wd weightings' band ends at 80 Hz, carried up to 0.16 of the rate\\), found 10 Hz"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_rate_too_low
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set output.rate=10
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_rate_too_low)
fr_add_cli_test(NAME cli_compare_rate_too_low EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:13: output.rate: expected a rate of at least 500 Hz"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_compare_rate_too_low
  COMMAND $<TARGET_FILE:flexride_cli> compare scenarios/rigid_vs_flex_40kph.yaml --set output.rate=10
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_compare_rate_too_low)
fr_add_cli_test(NAME cli_beam_rate_too_low EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:20: forced.sample_rate: expected a rate of at least 500 Hz \\(the Wk weighting's band ends at 80 Hz"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_beam_rate_too_low
  COMMAND $<TARGET_FILE:flexride_cli> beam scenarios/paper_table1.yaml --set forced.sample_rate=10
          --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_beam_rate_too_low)
fr_add_cli_test(NAME cli_run_one_axle_vehicle EXPECT_EXIT 2
  EXPECT_STDERR "vehicles/e90_front_kc.yaml: expected a vehicle with a front and a rear axle for a run, found the front axle only"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_one_axle_vehicle
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set vehicle=vehicles/e90_front_kc.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_run_one_axle_vehicle)

# flexride modes / frf on the sedan body: outputs, exit codes, no output on bad input.
add_test(NAME cli_body COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the strut mounts of modes / frf: a vehicle file's body.mounts, else the deck's 9001-9004 with
# a warning, else refused.
add_test(NAME cli_body_mounts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body_mounts.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# flexride run with the tie rods, toe links and anti-roll bars on body nodes
# (vehicles/sedan_flex_links.yaml): the runs complete, the loads deflect the body at their
# nodes with their sign; the deck is its generator's output.
add_test(NAME cli_flex_links COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_flex_links.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# every bundled scenario, K&C and beam run against tests/golden/outputs: every number within
# a stated relative tolerance (across machines and BLAS kernels), and bit for bit on a second run
# on this machine (rewrite the copies with tests/golden_outputs.sh FLEXRIDE GOLDEN_NUMBERS
# SOURCE_DIR WORK_DIR --update when a change is meant, and say in the commit why values moved)
# the library's ODE calls only in the apply, world, kinematics and build files
add_test(NAME ode_calls COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ode_calls_check.sh
         ${PROJECT_SOURCE_DIR})
add_executable(golden_numbers golden_numbers.c)
target_link_libraries(golden_numbers PRIVATE PkgConfig::JANSSON m)
add_test(NAME golden_numbers COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_numbers_test.sh
         $<TARGET_FILE:golden_numbers> ${CMAKE_CURRENT_BINARY_DIR}/golden_numbers_tmp)
add_test(NAME golden_outputs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/golden_outputs.sh
         $<TARGET_FILE:flexride_cli> $<TARGET_FILE:golden_numbers> ${PROJECT_SOURCE_DIR}
         ${CMAKE_CURRENT_BINARY_DIR}/golden_outputs_tmp)
# flexride modes --solver sparse against dense, on 1 and 2 MPI ranks (skipped without mpirun),
# --export-mtx; bad --solver refused.
add_test(NAME cli_modes_sparse COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_modes_sparse.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(cli_modes_sparse PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${FR_LSAN_MPI}")
# bad input to modes / frf (deck fields, options against the deck, files, output folder,
# punched modes) refused before any work, on a 24-DOF frame: exit 2, message, nothing written.
add_test(NAME cli_body_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body_input.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# decks as NASTRAN users write them (executive and case control, PARAMs, scalar springs)
# against analytic frequencies, and their bad input refused at file:line:col.
add_test(NAME cli_body_deck COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body_deck.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# shell decks (CQUAD4, CTRIA3, PSHELL): NAFEMS FV12 free and FV16 clamped through modes, and
# their bad input (warped, degenerate, zero thickness, missing PSHELL/MAT1, unsupported field).
add_test(NAME cli_body_shell COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body_shell.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the bundled shell body: the coarse deck is its generator's output, reads with the sedan's mass
# and centre of mass, and has its first torsion and vertical bending modes in 25-45 Hz.
find_program(FR_PYTHON3 python3)
if(FR_PYTHON3)
  add_test(NAME cli_sedan_shell COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_sedan_shell.sh
           ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(cli_sedan_shell PROPERTIES ENVIRONMENT "${FR_LSAN_MPI}")
else()
  message(WARNING "python3 not found: the test cli_sedan_shell (the bundled shell body) is not run")
endif()
# fr_add_fuzz(NAME LIBS lib... [INPUTS pattern...]): the harness fuzz/fuzz_NAME.c as
# fuzz_NAME_replay, run under ctest over its committed corpus fuzz/corpus_NAME (every file,
# crash regressions included) and the INPUTS (glob patterns or files); with
# FLEXRIDE_BUILD_FUZZERS (clang, every library instrumented, see the top CMakeLists.txt) also
# as the libFuzzer target fuzz_NAME. tools/scripts/fuzz.sh runs the campaigns with fuzz/NAME.dict.
function(fr_add_fuzz name)
  cmake_parse_arguments(A "" "" "LIBS;INPUTS" ${ARGN})
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus_${name})
  foreach(pattern ${A_INPUTS})
    file(GLOB found ${pattern})
    list(APPEND inputs ${found})
  endforeach()
  set(targets fuzz_${name}_replay)
  add_executable(fuzz_${name}_replay fuzz/fuzz_${name}.c fuzz/replay_main.c)
  if(FLEXRIDE_BUILD_FUZZERS)
    add_executable(fuzz_${name} fuzz/fuzz_${name}.c)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    list(APPEND targets fuzz_${name})
  endif()
  foreach(t ${targets})
    target_link_libraries(${t} PRIVATE ${A_LIBS})
    target_include_directories(${t} PRIVATE ${FR_SRC_INTERNAL_DIRS} ${FB_INTERNAL_DIRS})
    target_compile_definitions(${t} PRIVATE FR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endforeach()
  add_test(NAME fuzz_${name}_replay COMMAND fuzz_${name}_replay ${inputs})
  set_tests_properties(fuzz_${name}_replay PROPERTIES
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp")
endfunction()

# The readers' fuzz targets (docs/testing.md lists each oracle), e.g.
#   tools/scripts/fuzz.sh bdf 60     or     build-fuzz/tests/fuzz_bdf -dict=tests/fuzz/bdf.dict DIR
# NASTRAN bulk data, then the FE assembly of small decks.
fr_add_fuzz(bdf LIBS flexbody INPUTS ${PROJECT_SOURCE_DIR}/vehicles/sedan_body.bdf
            ${CMAKE_CURRENT_SOURCE_DIR}/nastran_beam_modes/*.dat)
# The modal file (.fbm); one that reads writes and reads back bit for bit.
fr_add_fuzz(fbm LIBS flexbody INPUTS ${PROJECT_SOURCE_DIR}/vehicles/sedan_body.fbm)
# NASTRAN punch modes; one that reads writes and reads back.
fr_add_fuzz(punch LIBS flexbody)
# The CSV time-history reader of flexride metrics.
fr_add_fuzz(csv LIBS flexride_app)
# The measured road profile (road type "measured"): the CSV through the road loader.
fr_add_fuzz(road_csv LIBS flexride_app)
# The OpenCRG road (road type "crg"): the reader alone, its rewrite, and the road loader.
fr_add_fuzz(crg LIBS flexride_app)
# .tir tire property files: the reader alone, its rewrite in SI, and the tire mapping.
fr_add_fuzz(tir LIBS flexride_app INPUTS ${PROJECT_SOURCE_DIR}/vehicles/tires/*.tir)
# YAML input files with a --set override: the document walker, and the vehicle, corner and
# scenario loaders.
fr_add_fuzz(config LIBS flexride_app PkgConfig::JANSSON
  INPUTS ${PROJECT_SOURCE_DIR}/vehicles/*.yaml ${PROJECT_SOURCE_DIR}/vehicles/corners/*.yaml
         ${PROJECT_SOURCE_DIR}/scenarios/*.yaml ${CMAKE_CURRENT_SOURCE_DIR}/malformed/*.yaml)

# The K&C rig on vehicle and corner files: a short K&C test with bushings and rigid joints
# of every model that loads; no input reaches an ODE assertion.
fr_add_fuzz(kc LIBS flexride_app
  INPUTS ${PROJECT_SOURCE_DIR}/vehicles/*.yaml ${PROJECT_SOURCE_DIR}/vehicles/corners/*.yaml
         ${CMAKE_CURRENT_SOURCE_DIR}/kc/*.yaml)

# Study files (flexride sweep), their factors checked against the bundled scenarios, and the
# sweep folder's study.json.
fr_add_fuzz(study LIBS flexride_app PkgConfig::JANSSON
  INPUTS ${CMAKE_CURRENT_SOURCE_DIR}/sweep/*.yaml ${PROJECT_SOURCE_DIR}/scenarios/*study*.yaml)

# Bounded reads from the command line: a device that never ends is refused at each reader's
# limit (exit 2, the file and the limit named, nothing written) instead of filling the memory
# (a measured road must be a regular file: a device is refused at its key before any read);
# the deck whose GRID line ends in 9000 tabs (it wrote past the line buffer) now solves.
fr_add_cli_test(NAME cli_read_limit_metrics EXPECT_EXIT 2
  EXPECT_STDERR "/dev/zero: expected a CSV file of at most 256 MiB, found more"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_metrics
  COMMAND timeout 20 $<TARGET_FILE:flexride_cli> metrics /dev/zero
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_metrics)
# a sweep folder's study.json that never ends (a pipe of blanks, valid JSON as far as it goes)
fr_add_cli_test(NAME cli_read_limit_study_json EXPECT_EXIT 2
  EXPECT_STDERR "study.json: expected a study.json of at most 64 MiB, found more"
  COMMAND sh -c "d=${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_study_json && rm -rf $d && mkdir $d && mkfifo $d/study.json && (yes ' ' > $d/study.json 2>/dev/null &) && timeout 30 $<TARGET_FILE:flexride_cli> sweep-merge $d")
fr_add_cli_test(NAME cli_read_limit_modes EXPECT_EXIT 2
  EXPECT_STDERR "/dev/urandom: expected a NASTRAN deck of at most 256 MiB, found more"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_modes
  COMMAND timeout 20 $<TARGET_FILE:flexride_cli> modes /dev/urandom
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_modes)
fr_add_cli_test(NAME cli_read_limit_road EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:13: road.0.file: expected an existing file, found '/dev/zero' \\(not a regular file\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_road
  COMMAND timeout 20 $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set road.0.type=measured --set road.0.file=/dev/zero
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_read_limit_road)
fr_add_cli_test(NAME cli_deck_tab_line EXPECT_EXIT 0 EXPECT_STDOUT "4 grids, 24 DOF"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_tab_line EXPECT_FILES modes.csv body.fbm
  COMMAND $<TARGET_FILE:flexride_cli> modes tests/fuzz/corpus_bdf/crash_tab_overflow_frame.bdf
          --modes 4 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_tab_line)
fr_add_cli_test(NAME cli_deck_cbush EXPECT_EXIT 0 EXPECT_STDOUT "4 grids, 24 DOF"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_cbush EXPECT_FILES modes.csv body.fbm
  COMMAND $<TARGET_FILE:flexride_cli> modes tests/fuzz/corpus_bdf/cbush_pbush.bdf --constrained
          --modes 4 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_cbush)
fr_add_cli_test(NAME cli_deck_cbush_zero_length EXPECT_EXIT 2
  EXPECT_STDERR "tests/malformed/cbush_zero_length.bdf:4:1: CBUSH 3 field 9 \\(CID\\): expected a coordinate system for a zero-length CBUSH, found blank"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_cbush_zero_length
  COMMAND $<TARGET_FILE:flexride_cli> modes tests/malformed/cbush_zero_length.bdf
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_cbush_zero_length)
fr_add_cli_test(NAME cli_deck_pbush_negative EXPECT_EXIT 2
  EXPECT_STDERR "tests/malformed/pbush_negative_k.bdf:4:17: PBUSH field 5 \\(K1-K6\\): expected a finite value >= 0, found '-1.0E3'"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_pbush_negative
  COMMAND $<TARGET_FILE:flexride_cli> modes tests/malformed/pbush_negative_k.bdf
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_deck_pbush_negative)

# The installed package (CMake config and pkg-config) serves an outside ODE program.
set(FR_CONSUMER_FLAGS "")
if(FLEXRIDE_SANITIZE)
  set(FR_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/check_install.sh
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} "${FR_CONSUMER_FLAGS}")

# The rigid vehicle: roads, tires, force elements, corners, assembly, run.
foreach(_t road_track road_bar road_impulse road_ramp road_pothole road_iso8608 road_csv road_obstacle
           tire_cam tire_point tire_model tire_slices ops_conformance
           force_spring force_damper force_stop force_bushing force_arb force_conformance
           vehicle_load vehicle_build vehicle_step vehicle_state sim_run driver sim_output sim_world
           sim_monitor sim_contact sim_tire sim_suspension sim_settle sim_step_stability)
  fr_add_test(test_${_t} test_${_t}.c)
endforeach()
fr_add_test(test_vehicle_forces_idempotent test_vehicle_forces_idempotent.c)
# a tire of slices against one line contact on a level road (cli_slices.sh)
add_test(NAME cli_slices COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_slices.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# the run's whole state, the channel handles
fr_add_test(test_run_state test_run_state.c)
fr_add_test(test_run_channels test_run_channels.c)
find_package(Threads REQUIRED)
target_link_libraries(test_sim_run PRIVATE PkgConfig::JANSSON Threads::Threads)
# test_sim_run compares runs in threads with runs of the command line
target_compile_definitions(test_sim_run PRIVATE FR_CLI="$<TARGET_FILE:flexride_cli>")
add_dependencies(test_sim_run flexride_cli)
target_link_libraries(test_sim_monitor PRIVATE PkgConfig::JANSSON)
fr_add_test(test_cmd_run test_cmd_run.c)
add_dependencies(test_cmd_run flexride_cli)
# flexride compare end to end (and its writer, tools/cli/cmd_compare_out.c, compiled in)
fr_add_test(test_cmd_compare test_cmd_compare.c ${PROJECT_SOURCE_DIR}/tools/cli/cmd_compare_out.c)
target_include_directories(test_cmd_compare PRIVATE ${PROJECT_SOURCE_DIR}/tools/cli)
target_link_libraries(test_cmd_compare PRIVATE PkgConfig::JANSSON Threads::Threads)
add_dependencies(test_cmd_compare flexride_cli)
# ODE is initialised by the host program (the CLI, the bench, the plugin example, the tests),
# never by the library: no dInitODE*/dCloseODE call in the library's sources (vehicle.h
# documents the host's calls).
add_test(NAME library_leaves_ode_init_to_host
  COMMAND sh -c "! grep -rn --include=*.c 'dInitODE\\|dCloseODE' src/"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
# The road API (flexride/road.h) reads without ODE: its includes name no ODE header.
add_test(NAME road_header_without_ode
  COMMAND sh -c "${CMAKE_C_COMPILER} -M -I${PROJECT_SOURCE_DIR}/src/include -I${PROJECT_SOURCE_DIR}/flexbody/include ${PROJECT_SOURCE_DIR}/src/include/flexride/road.h > road_h.dep && ! grep -q 'ode/' road_h.dep")
# The host operations: a run's files without them (no plots, no stream) and with a counting
# host (every thread and plot asked of it, the streamed channels.csv the same bytes).
fr_add_test(test_host_ops test_host_ops.c)
target_link_libraries(test_host_ops PRIVATE Threads::Threads)
# libflexride starts no thread, runs no program, reads no environment and names no cache
# folder (those are flexride_app's, the host operations of the command line).
add_test(NAME plugin_lib_no_host_calls
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plugin_lib_check.sh $<TARGET_FILE:flexride>
          $<TARGET_FILE:flexride_app>)
# The plugin example embeds the vehicle in its own ODE loop; it is built against the plugin's
# headers alone (flexride_app's are not on its include path).
add_test(NAME example_plugin COMMAND example_plugin ${PROJECT_SOURCE_DIR}/vehicles/sedan.yaml
         ${PROJECT_SOURCE_DIR}/scenarios/road_bar_10mm.yaml)
# The flexible-body example: the sedan's modal body on a four-post rig in its own ODE world.
add_test(NAME example_flexbody COMMAND example_flexbody ${PROJECT_SOURCE_DIR}/vehicles/sedan_body.fbm)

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
# Names that input gives files follow one rule (README.md): a body's
# measurement point named /../../pwn (compare wrote its plots beside --out) is refused at its
# mark with nothing written; an input whose file name is no folder name gets no default
# out/<name> (out/.. was the working folder), in every command.
fr_add_cli_test(NAME cli_compare_point_escape EXPECT_EXIT 2
  EXPECT_STDERR "point_escape_vehicle.yaml:9:17: body.points./../../pwn: expected a name of 1 to 63 letters, digits and _ . \\+ - \\(the first neither '.' nor '-'\\), found '/../../pwn'"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_compare_point_escape/out
  COMMAND $<TARGET_FILE:flexride_cli> compare tests/malformed/point_escape.yaml -q
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_compare_point_escape/out)
foreach(cmd run kc sweep modes)
  fr_add_cli_test(NAME cli_${cmd}_default_out_dots EXPECT_EXIT 2
    EXPECT_STDERR "flexride ${cmd}: --out: the default folder out/<input file name> needs a name of 1 to 63 letters.*, found '..': name the folder with --out DIR"
    COMMAND $<TARGET_FILE:flexride_cli> ${cmd} tests/...yaml)
endforeach()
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
# the tires' slices: a scenario's tire_slices and a tire file's slices within [1, 16]
fr_add_cli_test(NAME cli_run_bad_tire_slices EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:13: tire_slices: expected an integer in \\[1, 16\\], found 17"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_tire_slices
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/twist_cleat_45deg.yaml --set tire_slices=17
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_tire_slices)
fr_add_cli_test(NAME cli_run_bad_slices EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:27: vehicle.front.tire.slices: expected an integer in \\[1, 16\\], found 0"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_slices
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set vehicle.front.tire.slices=0 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_bad_slices)
fr_add_cli_test(NAME cli_run_missing_vehicle EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:9: vehicle: expected an existing file, found 'vehicles/nope.yaml' \\(No such file"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_missing_vehicle
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle=vehicles/nope.yaml
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_missing_vehicle)
# Vehicle keys by --set vehicle.KEY (corner file keys through their axle): an unknown key or a
# bad value is exit 2, the whole key named at its column, nothing written.
fr_add_cli_test(NAME cli_run_set_vehicle_unknown EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:17: vehicle.chassis.mas: unknown key \\(did you mean 'mass'\\?\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_vehicle_unknown
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle.chassis.mas=1000
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_vehicle_unknown)
fr_add_cli_test(NAME cli_run_set_corner_unknown EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:15: vehicle.front.sprng: unknown key \\(did you mean 'spring'\\?\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_corner_unknown
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle.front.sprng.rate=1
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_corner_unknown)
fr_add_cli_test(NAME cli_run_set_corner_bad EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:27: vehicle.front.spring.rate: expected a number > 0, found -5"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_corner_bad
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle.front.spring.rate=-5
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_set_corner_bad)
# A file given to the command that does not read it names the command that does (before:
# "expected key 'vehicle' at the top level"); an empty road list is refused (a level road is
# {type: flat}).
foreach(kind_case
    "run_beam|run|scenarios/beam_study.yaml|scenarios/beam_study.yaml:8:3: beam: this looks like a beam file \\(key 'beam'\\), not a scenario \\(no key 'vehicle' at the top level\\): use flexride beam scenarios/beam_study.yaml"
    "run_study|run|scenarios/strut_mount_study.yaml|this looks like a study file \\(key 'factors'\\), not a scenario .*: use flexride sweep scenarios/strut_mount_study.yaml"
    "run_vehicle|run|vehicles/sedan.yaml|this looks like a vehicle file \\(key 'wheelbase'\\), not a scenario .*: use flexride kc vehicles/sedan.yaml"
    "beam_scenario|beam|scenarios/bump_bar_40kph.yaml|scenarios/bump_bar_40kph.yaml:4:10: vehicle: this looks like a scenario \\(key 'vehicle'\\), not a beam file .*: use flexride run scenarios/bump_bar_40kph.yaml"
    "sweep_scenario|sweep|scenarios/bump_bar_40kph.yaml|this looks like a scenario \\(key 'vehicle'\\), not a study file \\(no key 'scenario' at the top level\\): use flexride run"
    "kc_corner|kc|vehicles/corners/strut_rear.yaml|this looks like a corner file \\(key 'hardpoints'\\), not a vehicle file .*: a vehicle file names it")
  string(REPLACE "|" ";" kc_parts "${kind_case}")
  list(GET kc_parts 0 kc_name)
  list(GET kc_parts 1 kc_cmd)
  list(GET kc_parts 2 kc_file)
  list(GET kc_parts 3 kc_msg)
  fr_add_cli_test(NAME cli_kind_${kc_name} EXPECT_EXIT 2 EXPECT_STDERR "${kc_msg}"
    OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_kind_${kc_name}
    COMMAND $<TARGET_FILE:flexride_cli> ${kc_cmd} ${kc_file} --out ${CMAKE_CURRENT_BINARY_DIR}/cli_kind_${kc_name})
endforeach()
fr_add_cli_test(NAME cli_run_road_empty EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:6: road: expected at least one feature \\(\\{type: flat\\} for a level road\\), found an empty list"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_road_empty
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set road=[]
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_road_empty)
# A vehicle without a driven wheel under the speed driver is refused before the run, at the
# driven key that was set (here the override), naming the other axle's and a value that works.
fr_add_cli_test(NAME cli_run_no_driven_axle EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:21: vehicle.rear.driven: expected a driven axle for the speed driver, found none \\(vehicle.front.driven is false or absent at .*sedan.yaml:15:11\\): set vehicle.rear.driven=true"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_no_driven_axle
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set vehicle.rear.driven=false
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_no_driven_axle)
# output.channels: an unknown name is refused before the run, naming the list item.
fr_add_cli_test(NAME cli_run_channels_unknown EXPECT_EXIT 2
  EXPECT_STDERR "output.channels.1: expected a channel of the vehicle .*found 'FL_tyre_fz'"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_channels_unknown
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set output.channels=[seats,FL_tyre_fz]
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_channels_unknown)
fr_add_cli_test(NAME cli_run_channels_empty EXPECT_EXIT 2
  EXPECT_STDERR "output.channels: expected a list of channel names or groups"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_channels_empty
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml
          --set output.channels=[]
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_channels_empty)
fr_add_cli_test(NAME cli_run_rmsi_window EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:20: output.rmsi_window: expected a window shorter than the record duration 3 s, found 5"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/cli_run_rmsi_window
  COMMAND $<TARGET_FILE:flexride_cli> run scenarios/bump_bar_40kph.yaml --set output.rmsi_window=5
          --out ${CMAKE_CURRENT_BINARY_DIR}/cli_run_rmsi_window)

# The flexible body's inputs (scenarios/rigid_vs_flex_40kph.yaml, vehicles/sedan_flex.yaml):
# each bad one stops the run with exit 2, its mark and key, and no output (here set on the
# command line: the mark is the --set argument's).
set(FR_FLEX_SCN ${PROJECT_SOURCE_DIR}/scenarios/rigid_vs_flex_40kph.yaml)
fr_add_cli_test(NAME cli_flex_mount_missing EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.mounts.FL: expected a node of the body model .*sedan_body.bdf, found 12345"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_mount_missing
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle.body.mounts.FL=12345
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_mount_missing)
fr_add_cli_test(NAME cli_flex_mount_off EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.mounts.FL: expected the FL mount node at the corner's strut_top hard point .* found node 9003 at .* m away"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_mount_off
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle.body.mounts.FL=9003
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_mount_off)
# body.attachments (vehicles/sedan_flex_pivots.yaml): a key that is no chassis-side hard point
# (the allowed ones named), a node not in the deck or off its hard point, a bad value: exit 2
# at the mark.
set(FR_PIVOTS_VEH ${PROJECT_SOURCE_DIR}/vehicles/sedan_flex_pivots.yaml)
fr_add_cli_test(NAME cli_flex_attach_hp EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.FL.lca_middle: expected a chassis-side hard point of the FL corner \\(lca_front, lca_rear, tierod_inner, arb_link\\), found 'lca_middle' \\(not a hard point of the corner\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_hp
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.FL.lca_middle=9201" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_hp)
fr_add_cli_test(NAME cli_flex_attach_link EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.FL.tierod_inner: expected the node at the FL tierod_inner hard point \\[-0.2, 0.2, 0.2557\\] m \\(body.mount_tol 0.001 m\\), found node 9201 at \\[0.27051, 0.34544, 0.24601\\] m, 0.4926 m away"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_link
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.FL.tierod_inner=9201" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_link)
fr_add_cli_test(NAME cli_flex_attach_mount EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.RL.strut_top: expected a chassis-side hard point of the RL corner \\(lca_front, lca_rear, toe_inner, arb_link\\), found 'strut_top' \\(the strut top is coupled through body.mounts\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_mount
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.RL.strut_top=9003" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_mount)
fr_add_cli_test(NAME cli_flex_attach_arm_side EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.FL.lca_ball: expected a chassis-side hard point of the FL corner \\(lca_front, lca_rear, tierod_inner, arb_link\\), found 'lca_ball' \\(not a chassis-side hard point\\)"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_arm_side
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.FL.lca_ball=9201" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_arm_side)
set(FR_LINKS_VEH ${PROJECT_SOURCE_DIR}/vehicles/sedan_flex_links.yaml)
fr_add_cli_test(NAME cli_flex_attach_toe_off EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.RL.toe_inner: expected the node at the RL toe_inner hard point \\[-2.977, 0.33, 0.2677\\] m \\(body.mount_tol 0.001 m\\), found node 9304 at \\[-2.977, -0.33, 0.2677\\] m, 0.66 m away"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_toe_off
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_LINKS_VEH}
  "--set" "vehicle.body.attachments.RL.toe_inner=9304" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_toe_off)
fr_add_cli_test(NAME cli_flex_attach_missing EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.FL.lca_front: expected a node of the body model .*sedan_body_pivots.bdf, found 12345"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_missing
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.FL.lca_front=12345" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_missing)
fr_add_cli_test(NAME cli_flex_attach_value EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.FL.lca_front: expected an integer in \\[1, 999999999\\], found 'abc'"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_value
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.FL.lca_front=abc" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_value)
fr_add_cli_test(NAME cli_flex_attach_corner EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.attachments.XL: expected a corner of the vehicle \\(FL, FR, RL, RR\\), found 'XL'"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_corner
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=${FR_PIVOTS_VEH}
  "--set" "vehicle.body.attachments.XL={lca_front: 9201}" --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_corner)
fr_add_cli_test(NAME cli_flex_attach_far EXPECT_EXIT 2
  EXPECT_STDERR "tests/malformed/attach_far_vehicle.yaml:16:37: body.attachments.RL.lca_rear: expected the node at the RL lca_rear hard point \\[-2.957, 0.33, 0.2277\\] m \\(body.mount_tol 0.001 m\\), found node 9205 at \\[-2.557, 0.33, 0.2277\\] m, 0.4 m away"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_far
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle=tests/malformed/attach_far_vehicle.yaml
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_attach_far)
fr_add_cli_test(NAME cli_flex_modal_other_deck EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.body.modal: expected the modes of body.model .*sedan_body.bdf \\(deck checksum [0-9a-f]+\\), found a modal file of deck dd39e7f5da103935"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_other_deck
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN}
  --set vehicle.body.modal=tests/fuzz/corpus_fbm/frame.fbm --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_other_deck)
fr_add_cli_test(NAME cli_flex_modal_truncated EXPECT_EXIT 2
  EXPECT_STDERR "truncated.fbm:[0-9]+(:[0-9]+)?: "
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_truncated
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN}
  --set vehicle.body.modal=tests/fuzz/corpus_fbm/truncated.fbm --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_truncated)
fr_add_cli_test(NAME cli_flex_modal_nonfinite EXPECT_EXIT 2
  EXPECT_STDERR "frame_nan.fbm:21:3: mode 7: expected .* found .nan."
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_nonfinite
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN}
  --set vehicle.body.modal=tests/malformed/frame_nan.fbm --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modal_nonfinite)
fr_add_cli_test(NAME cli_flex_no_model EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: body.type: expected rigid: the vehicle .*sedan.yaml has no body section"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_no_model
  COMMAND $<TARGET_FILE:flexride_cli> run ${PROJECT_SOURCE_DIR}/scenarios/bump_bar_40kph.yaml
  --set body.type=flexible --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_no_model)
fr_add_cli_test(NAME cli_flex_too_many_modes EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: body.modes: expected at most [0-9]+ modes \\(the body model .*sedan_body.bdf has [0-9]+ DOFs"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_too_many_modes
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set body.modes=9999
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_too_many_modes)
# below the DOFs but above the DOFs with mass: refused at the key, the limit and the count
# asked for as the key counts them (the solver's "at most 777 ... found 1536" before)
fr_add_cli_test(NAME cli_flex_modes_mass_dofs EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:12: body.modes: expected at most 771 modes \\(the body model .*sedan_body.bdf has 777 DOFs with mass of its 1542 DOFs, six of them rigid-body modes\\), found 1530"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modes_mass_dofs
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set body.modes=1530
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_modes_mass_dofs)
fr_add_cli_test(NAME cli_flex_chassis_and_body EXPECT_EXIT 2
  EXPECT_STDERR "--set:1:[0-9]+: vehicle.chassis: expected no chassis where the vehicle has a body section"
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_chassis_and_body
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set vehicle.chassis.mass=1400
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_cli_flex_chassis_and_body)
# A diverging coupled run (the body 1000 times too soft) stops with exit 1 naming the point,
# its node, the mode and the time; the record so far and summary.json are written.
fr_add_cli_test(NAME cli_flex_diverges EXPECT_EXIT 1
  EXPECT_STDERR "flexible body diverged at t = [0-9.]+ s: .* \\(node [0-9]+\\) deflects [0-9.]+ m \\(bound 0.05 m\\); the largest modal coordinate is mode [0-9]+ at [0-9.]+ Hz"
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set body.stiffness_scale=0.001
  --set duration=0.5 --out ${CMAKE_CURRENT_BINARY_DIR}/out_flex_diverges)
# A flexible run writes the modal participation: modes.csv and its bar chart.
fr_add_cli_test(NAME cli_flex_run_files EXPECT_EXIT 0
  OUT ${CMAKE_CURRENT_BINARY_DIR}/out_flex_run
  EXPECT_FILES channels.csv summary.json modes.csv participation.png seat_accelerations.png
  COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} --set duration=0.5
  --out ${CMAKE_CURRENT_BINARY_DIR}/out_flex_run)
# Body variants (body.scale_E, body.scale_section): bad input stops the run with exit 2, the
# key's mark, nothing written; the variants' modes, the direction of the change and the modes
# cache (hit, miss, truncated or foreign files) in cli_body_variants.sh.
# fr_flex_scale_test(NAME STDERR ARGS...): run of the flexible scenario with ARGS, exit 2,
# STDERR matched, nothing written.
function(fr_flex_scale_test name stderr)
  fr_add_cli_test(NAME ${name} EXPECT_EXIT 2 EXPECT_STDERR "${stderr}"
    OUT ${CMAKE_CURRENT_BINARY_DIR}/out_${name}
    COMMAND $<TARGET_FILE:flexride_cli> run ${FR_FLEX_SCN} ${ARGN}
    --out ${CMAKE_CURRENT_BINARY_DIR}/out_${name})
endfunction()
fr_flex_scale_test(cli_flex_scale_unknown_group
  "--set:1:23: body.scale_E.STRUT_XX: expected an element group of the body model .*sedan_body.bdf \\(\\$GROUP: STRUT_FL, STRUT_RL, STRUT_FR, STRUT_RR, ENGINE_MOUNTS\\), found 'STRUT_XX'"
  --set body.scale_E.STRUT_XX=2)
fr_flex_scale_test(cli_flex_scale_zero
  "--set:1:23: body.scale_E.STRUT_FL: expected a number > 0, found 0"
  --set body.scale_E.STRUT_FL=0)
fr_flex_scale_test(cli_flex_scale_inf
  "--set:1:29: body.scale_section.STRUT_FL: expected a finite number, found .inf"
  --set body.scale_section.STRUT_FL=.inf)
fr_flex_scale_test(cli_flex_scale_empty
  "--set:1:14: body.scale_E: expected element groups of the body model and their factors \\({GROUP: factor, ...}\\), found an empty mapping"
  --set body.scale_E={})
fr_flex_scale_test(cli_flex_scale_walls
  "--set:1:29: body.scale_section.STRUT_FL: expected a factor that keeps the walls of the group's sections inside them, found 30 \\(.*sedan_body.bdf:51: PBARL 10: walls times 30: BOX walls thicker than the box\\)"
  --set body.scale_section.STRUT_FL=30)
fr_flex_scale_test(cli_flex_scale_modal_file
  "--set:1:23: body.scale_E: expected the body model as a deck \\(body.model a .bdf, without body.modal\\) to scale its groups, found the modal file vehicles/sedan_body.fbm"
  --set vehicle.body.modal=vehicles/sedan_body.fbm --set body.scale_E.STRUT_FL=2)
add_test(NAME cli_body_variants COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_body_variants.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# A real one-node Slurm (tools/scripts/slurm_local.sh) runs a job array and its afterok merge, a failed
# task cancels the merge, and a study through tools/scripts/sweep_slurm.sh and tools/scripts/sweep_parallel.sh
# merges to the single-process tables (a stand-in for `flexride sweep`, and flexride itself
# once `flexride sweep` exists); skipped (77) where Slurm cannot start (not root, slurm-wlm or
# munge missing).
add_test(NAME slurm_array COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array.sh
         $<TARGET_FILE:flexride_cli> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/slurm_array_tmp)
set_tests_properties(slurm_array PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 180 LABELS slurm)

# README.md and docs/: every relative link and heading it names, and every repository path
# named in backticks, resolves; none leaves the repository (tools/scripts/check_doc_links.py).
add_test(NAME docs_links COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/scripts/check_doc_links.py
         ${PROJECT_SOURCE_DIR})

# Labels. slow: the tests that take more than about 5 s on a 2-core machine (the modes of the
# body decks, the compare and sweep runs, the plots); slurm: the cluster runs (skipped without
# Slurm); fuzz: the corpus replays; quick: every test that is neither slow nor slurm, the
# subset `ctest --test-dir build -L quick -j2` runs in about a minute (docs/testing.md).
set(FR_SLOW_TESTS
    cli_body test_output test_frf test_fe_shell cli_units cli_body_variants test_modes_cb
    test_cmd_compare test_cli_metrics cli_sedan_shell test_cli_beam test_flex_vehicle
    cli_body_deck test_cmd_run cli_sweep test_metrics_weighting cli_body_input cli_modes_sparse
    test_sim_run test_vehicle_build install_consumer test_flex_attach test_resvec_sparse
    cli_read_limit_modes cli_flex_run_files cli_flex_diverges golden_outputs test_kc cli_signals
    test_modal_body_rig test_vehicle_static cli_kc test_modes_sparse cli_body_shell
    test_sim_body_cache cli_body_mounts)
get_property(fr_all_tests DIRECTORY PROPERTY TESTS)
foreach(fr_slow IN LISTS FR_SLOW_TESTS)
  if(NOT fr_slow IN_LIST fr_all_tests)
    message(FATAL_ERROR "FR_SLOW_TESTS names ${fr_slow}, which is not a test")
  endif()
endforeach()
foreach(fr_t IN LISTS fr_all_tests)
  get_test_property(${fr_t} LABELS fr_labels)
  if(NOT fr_labels)
    set(fr_labels "")
  endif()
  if(fr_t IN_LIST FR_SLOW_TESTS)
    list(APPEND fr_labels slow)
  elseif(NOT "slurm" IN_LIST fr_labels)
    list(APPEND fr_labels quick)
  endif()
  if(fr_t MATCHES "^fuzz_")
    list(APPEND fr_labels fuzz)
  endif()
  set_tests_properties(${fr_t} PROPERTIES LABELS "${fr_labels}")
endforeach()
