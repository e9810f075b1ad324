# flexbody/modes: part of libflexbody.
target_sources(flexbody PRIVATE
  modes_solve.c
  modes_describe.c
  modes_describe_geom.c
  modes_cb.c
  modes_krylov.c
  modes_sparse.c
  modes_solve_sparse.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
