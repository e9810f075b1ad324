# The benchmarks (medians of several runs; docs/benchmarks.md).
add_executable(bench_flex bench_flex.c)
target_link_libraries(bench_flex PRIVATE flexride_app)
add_executable(bench_vehicle bench_vehicle.c)
target_link_libraries(bench_vehicle PRIVATE flexride_app)

# Benchmark of the 1-D beam model (medians of several runs).
add_executable(bench_beam bench_beam.c)
target_link_libraries(bench_beam PRIVATE flexbody)

# Benchmark of the ride-comfort metrics (medians of several runs).
add_executable(bench_metrics bench_metrics.c)
target_link_libraries(bench_metrics PRIVATE flexride_app)

# Benchmark of the outputs: the 60 s ISO road run with and without plots and flexride
# metrics on its channels (medians of several runs of the commands).
add_executable(bench_outputs bench_outputs.c)
target_link_libraries(bench_outputs PRIVATE flexride_app)
target_compile_definitions(bench_outputs PRIVATE FR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench_outputs flexride_cli)

# Benchmark of the K&C rig: a 161-increment parallel travel of one axle (medians of several runs).
add_executable(bench_kc bench_kc.c)
target_link_libraries(bench_kc PRIVATE flexride_app)

# Benchmark of the flexible-body FE pipeline: 3000 DOF, 30 modes (medians of several runs).
add_executable(bench_fe bench_fe.c)
target_link_libraries(bench_fe PRIVATE flexbody)

# Benchmark of the sparse eigen solver: a generated free-free cylinder of --dof DOFs (default
# 300000), assembly, MUMPS factor and 30 modes (medians), peak memory, scipy ratio (--scipy).
add_executable(bench_sparse bench_sparse.c)
target_link_libraries(bench_sparse PRIVATE flexbody m)
target_include_directories(bench_sparse PRIVATE ${FB_INTERNAL_DIRS})
target_compile_definitions(bench_sparse PRIVATE FR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Benchmark of the modal body's integrators: sedan body, 20 modes + residual modes, 4 mounts.
add_executable(bench_modal_body bench_modal_body.c)
target_link_libraries(bench_modal_body PRIVATE flexbody)
target_compile_definitions(bench_modal_body PRIVATE FR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
