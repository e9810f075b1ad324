# flexbody/modal: part of libflexbody.
target_sources(flexbody PRIVATE
  modal_core.c
  modal_file.c
  modal_resvec.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
