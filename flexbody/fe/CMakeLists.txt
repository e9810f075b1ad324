# flexbody/fe: part of libflexbody.
target_sources(flexbody PRIVATE
  fe_beam.c
  fe_bush.c
  fe_dofs.c
  fe_assemble.c
  fe_section.c
  fe_sparse.c
  fe_rbe3.c
  fe_shell.c
  fe_static.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
