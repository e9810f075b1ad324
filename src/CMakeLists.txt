# libflexride, the plugin library: model and data, loading, the vehicle on ODE, tires, roads,
# driver, step loop, the run and its results, metrics, K&C. It starts no thread, runs no
# program and keeps no file between runs: the host gives those (flexride/host.h frHostOps).
add_library(flexride
  base.c
)
# libflexride_app, the command line's support: the host operations of the command line
# (threads, the modes cache on disk, gnuplot), staging folders, studies, the beam scenario,
# the K&C files. Its headers (src/app/include) are not the plugin's.
add_library(flexride_app)
add_subdirectory(app)
add_subdirectory(config)
add_subdirectory(road)
add_subdirectory(tire)
add_subdirectory(vehicle)
add_subdirectory(sim)
add_subdirectory(metrics)
add_subdirectory(io)
add_subdirectory(flex)
add_subdirectory(kc)
add_subdirectory(linear)
add_subdirectory(study)
# the internal headers of every subsystem folder, for the unit tests and fuzz targets
set(FR_SRC_INTERNAL_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/config ${CMAKE_CURRENT_SOURCE_DIR}/road ${CMAKE_CURRENT_SOURCE_DIR}/tire ${CMAKE_CURRENT_SOURCE_DIR}/vehicle ${CMAKE_CURRENT_SOURCE_DIR}/sim ${CMAKE_CURRENT_SOURCE_DIR}/metrics ${CMAKE_CURRENT_SOURCE_DIR}/io ${CMAKE_CURRENT_SOURCE_DIR}/flex ${CMAKE_CURRENT_SOURCE_DIR}/kc ${CMAKE_CURRENT_SOURCE_DIR}/study ${CMAKE_CURRENT_SOURCE_DIR}/linear PARENT_SCOPE)
# the library's own sources read the file helpers' declarations (flexride/output.h,
# flexride/config.h) from the app's include folder; its public headers never include them
target_include_directories(flexride
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/app/include)
target_compile_definitions(flexride PRIVATE FLEXRIDE_ODE_VERSION="${ODE_VERSION}")
# the step's small fixed loops (3-vectors, 3x3 frames, 6-axis bushings) unrolled and paired as
# in a Release build: -O3 changes no result (no reassociation without -ffast-math, no FMA on
# the baseline target), measured bit for bit on the bundled runs; RelWithDebInfo's -O2 left
# a fifth of the stages' instructions in loop control
target_compile_options(flexride PRIVATE $<$<CONFIG:RelWithDebInfo>:-O3>)
find_package(Threads REQUIRED) # the mutex of the run's channels.csv writer (the host's thread)
target_link_libraries(flexride
  PUBLIC flexbody PkgConfig::ODE m
  PRIVATE PkgConfig::FYAML PkgConfig::JANSSON PkgConfig::CCD flexride_sundials Threads::Threads)
target_include_directories(flexride_app
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/app/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/io ${CMAKE_CURRENT_SOURCE_DIR}/sim
          ${CMAKE_CURRENT_SOURCE_DIR}/config ${CMAKE_CURRENT_SOURCE_DIR}/kc
          ${CMAKE_CURRENT_SOURCE_DIR}/vehicle ${CMAKE_CURRENT_SOURCE_DIR}/road
          ${CMAKE_CURRENT_SOURCE_DIR}/tire ${CMAKE_CURRENT_SOURCE_DIR}/study)
target_link_libraries(flexride_app
  PUBLIC flexride flexbody PkgConfig::ODE m
  PRIVATE PkgConfig::FYAML PkgConfig::JANSSON flexride_sundials Threads::Threads)
install(TARGETS flexride EXPORT flexrideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexride DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
