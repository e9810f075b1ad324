# flexride: vehicle ride comfort with a flexible body, on ODE.
cmake_minimum_required(VERSION 3.18)
project(flexride VERSION 0.1.0 LANGUAGES C)

option(FLEXRIDE_BUILD_TESTS "Build the test suite" ON)
option(FLEXRIDE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(FLEXRIDE_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(FLEXRIDE_WITH_SLEPC "Sparse eigen solver on SLEPc/PETSc (MUMPS) and MPI" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)

add_compile_options(-Wall -Wextra -Wpedantic)
add_compile_definitions(_POSIX_C_SOURCE=200809L)
if(FLEXRIDE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The fuzz build (its own build folder, clang) instruments all it compiles, the libraries
# included, for coverage and with address + undefined sanitizers, as OSS-Fuzz builds them;
# the libFuzzer targets add -fsanitize=fuzzer at link (tests/CMakeLists.txt).
if(FLEXRIDE_BUILD_FUZZERS)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLEXRIDE_BUILD_FUZZERS needs clang: CC=clang cmake -S . -B build-fuzz "
                        "-DFLEXRIDE_BUILD_FUZZERS=ON")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- dependencies (Debian 12 packages) ----
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# libccd: the road obstacles' heights (MPR queries of a vertical probe, src/road/road_obstacle_ccd.c).
pkg_check_modules(CCD REQUIRED IMPORTED_TARGET ccd)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(JANSSON REQUIRED IMPORTED_TARGET jansson)
find_library(OPENBLAS_LIB NAMES openblas REQUIRED)
# SLEPc on PETSc (Debian libslepc-real-dev; PETSc brings MUMPS and OpenMPI): the sparse eigen
# solver of large bodies, on one process or under mpirun. Off: the dense solver alone.
if(FLEXRIDE_WITH_SLEPC)
  pkg_check_modules(SLEPC REQUIRED IMPORTED_TARGET slepc PETSc)
  pkg_search_module(MPIC REQUIRED IMPORTED_TARGET mpi ompi-c)
  find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec)
  # the installed pkg-config file links the shared SLEPc, PETSc and MPI libraries themselves
  # (PETSc's own .pc --static would ask for its private dependencies' development files)
  set(FLEXRIDE_PC_SLEPC "")
  foreach(_lib ${SLEPC_LINK_LIBRARIES} ${MPIC_LINK_LIBRARIES})
    string(APPEND FLEXRIDE_PC_SLEPC " ${_lib}")
  endforeach()
endif()

# ODE must be the double-precision build: checked here and again at run time.
include(CheckCSourceCompiles)
set(CMAKE_REQUIRED_INCLUDES ${ODE_INCLUDE_DIRS})
check_c_source_compiles("
#include <ode/ode.h>
#ifndef dDOUBLE
#error ODE is not double precision
#endif
int main(void) { return (int)sizeof(dReal) == 8 ? 0 : 1; }" FLEXRIDE_ODE_DOUBLE)
unset(CMAKE_REQUIRED_INCLUDES)
if(NOT FLEXRIDE_ODE_DOUBLE)
  message(FATAL_ERROR "flexride needs ODE built in double precision (dDOUBLE)")
endif()

# SUNDIALS CVODE: found by library, since Debian's CMake config drags in MPI/PETSc.
find_path(SUNDIALS_INCLUDE_DIR cvode/cvode.h REQUIRED)
foreach(_lib cvode nvecserial sunmatrixdense sunlinsoldense)
  find_library(SUNDIALS_${_lib}_LIB NAMES sundials_${_lib} REQUIRED)
  list(APPEND SUNDIALS_LIBS ${SUNDIALS_${_lib}_LIB})
endforeach()
add_library(flexride_sundials INTERFACE)
target_include_directories(flexride_sundials INTERFACE ${SUNDIALS_INCLUDE_DIR})
target_link_libraries(flexride_sundials INTERFACE ${SUNDIALS_LIBS})

find_program(GNUPLOT_EXECUTABLE gnuplot)
if(NOT GNUPLOT_EXECUTABLE)
  message(WARNING "gnuplot not found: PNG plots will be skipped with a warning")
endif()

add_subdirectory(flexbody)
add_subdirectory(src)
add_subdirectory(tools)

if(FLEXRIDE_BUILD_TESTS)
  pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
  enable_testing()
  add_subdirectory(tests)
endif()

# ---- install: CMake package config and pkg-config ----
include(CMakePackageConfigHelpers)
install(EXPORT flexrideTargets NAMESPACE flexride:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexride)
configure_package_config_file(cmake/flexrideConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/flexrideConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexride)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/flexrideConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexrideConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/flexrideConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/flexride)
configure_file(cmake/flexride.pc.in ${CMAKE_CURRENT_BINARY_DIR}/flexride.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/flexride.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
