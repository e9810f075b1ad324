# tools/: the flexride command line (cli/), the benchmarks (bench/), the example host programs
# (examples/); scripts/ holds the shell and Python scripts (nothing to build). Every program
# lands in the build folder's tools/ (build/tools/flexride, build/tools/bench_*), the paths the
# scripts, the tests and the docs name.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_subdirectory(cli)
add_subdirectory(bench)
add_subdirectory(examples)
