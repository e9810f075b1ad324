# flexbody/beam: part of libflexbody.
target_sources(flexbody PRIVATE
  beam_model.c
  beam_exact.c
  beam_fe.c
  beam_forced.c
  beam_newmark.c
  beam_study.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
