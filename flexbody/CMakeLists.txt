# libflexbody: FE, NASTRAN reader, modes, Craig-Bampton, modal integration, FRF, 1-D beam.
# No ODE, no src/ headers.
add_library(flexbody
  fb_base.c
  fb_signal.c
  bdf_lex.c
  bdf_cards.c
  bdf_props.c
  fe_beam.c
  fe_dofs.c
  fe_assemble.c
  modes_solve.c
  modes_describe.c
  modes_cb.c
  modes_krylov.c
  modal_core.c
  modal_file.c
  frf.c
  frf_residual.c
  modal_resvec.c
  punch.c
  beam_model.c
  beam_exact.c
  beam_fe.c
  beam_forced.c
  beam_newmark.c
  beam_study.c
)
target_include_directories(flexbody PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(flexbody PUBLIC m PRIVATE PkgConfig::LAPACKE ${OPENBLAS_LIB} flexride_sundials)
install(TARGETS flexbody flexride_sundials EXPORT flexrideTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/flexbody DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
