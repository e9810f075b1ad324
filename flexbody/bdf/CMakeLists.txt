# flexbody/bdf: part of libflexbody.
target_sources(flexbody PRIVATE
  bdf_lex.c
  bdf_cards.c
  bdf_control.c
  bdf_props.c
  bdf_coord.c
  bdf_bush.c
  bdf_rbe3.c
  bdf_shell.c
  punch.c)
target_include_directories(flexbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
