# flexbody/dyn: part of libflexbody (the modal body stepped by a host).
target_sources(flexbody PRIVATE
  dyn_expm.c
  modal_body.c
  modal_body_state.c
  modal_body_exact.c
  modal_body_blocks.c
  modal_body_single.c
  modal_body_cvode.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
