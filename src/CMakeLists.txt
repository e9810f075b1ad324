# libflexride: model and data, loading, the vehicle on ODE, tires, roads, driver, step loop,
# outputs, metrics, K&C.
add_library(flexride
  base.c
)
add_subdirectory(config)
add_subdirectory(road)
add_subdirectory(tire)
add_subdirectory(vehicle)
add_subdirectory(sim)
add_subdirectory(metrics)
add_subdirectory(io)
add_subdirectory(flex)
add_subdirectory(kc)
add_subdirectory(study)
# the internal headers of every subsystem folder, for the unit tests and fuzz targets
set(FR_SRC_INTERNAL_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/config ${CMAKE_CURRENT_SOURCE_DIR}/road ${CMAKE_CURRENT_SOURCE_DIR}/tire ${CMAKE_CURRENT_SOURCE_DIR}/vehicle ${CMAKE_CURRENT_SOURCE_DIR}/sim ${CMAKE_CURRENT_SOURCE_DIR}/metrics ${CMAKE_CURRENT_SOURCE_DIR}/io ${CMAKE_CURRENT_SOURCE_DIR}/flex ${CMAKE_CURRENT_SOURCE_DIR}/kc ${CMAKE_CURRENT_SOURCE_DIR}/study PARENT_SCOPE)
target_include_directories(flexride
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(flexride PRIVATE FLEXRIDE_ODE_VERSION="${ODE_VERSION}")
find_package(Threads REQUIRED) # the run's channels.csv writer
target_link_libraries(flexride
  PUBLIC flexbody PkgConfig::ODE m
  PRIVATE PkgConfig::FYAML PkgConfig::JANSSON flexride_sundials Threads::Threads)
install(TARGETS flexride EXPORT flexrideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexride DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
