# flexbody/frf: part of libflexbody.
target_sources(flexbody PRIVATE
  frf.c
  frf_residual.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
