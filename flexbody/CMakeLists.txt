# libflexbody: FE, NASTRAN reader, modes, Craig-Bampton, modal integration, FRF, 1-D beam.
# No ODE, no src/ headers.
add_library(flexbody
  fb_base.c
  fb_signal.c
  fb_linalg.c
  fb_newton2.c
)
add_subdirectory(bdf)
add_subdirectory(fe)
add_subdirectory(modes)
add_subdirectory(modal)
add_subdirectory(frf)
add_subdirectory(beam)
add_subdirectory(dyn)
# the internal headers of every subsystem folder, for the unit tests and fuzz targets
set(FB_INTERNAL_DIRS ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/bdf ${CMAKE_CURRENT_SOURCE_DIR}/fe ${CMAKE_CURRENT_SOURCE_DIR}/modes ${CMAKE_CURRENT_SOURCE_DIR}/modal ${CMAKE_CURRENT_SOURCE_DIR}/frf ${CMAKE_CURRENT_SOURCE_DIR}/beam ${CMAKE_CURRENT_SOURCE_DIR}/dyn PARENT_SCOPE)
# fb_newton2.h, shared by beam/ and dyn/
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(flexbody PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexbody PUBLIC m PRIVATE PkgConfig::LAPACKE ${OPENBLAS_LIB} flexride_sundials)
if(FLEXRIDE_WITH_SLEPC)
  target_compile_definitions(flexbody PRIVATE FB_HAVE_SLEPC=1)
  target_link_libraries(flexbody PRIVATE PkgConfig::SLEPC PkgConfig::MPIC)
endif()
install(TARGETS flexbody flexride_sundials EXPORT flexrideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexbody DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
