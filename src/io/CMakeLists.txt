# src/io: the file helpers of libflexride (atomic files, CSV and JSON, names, the plot data,
# plots by the host) and the command line's (staging folders, gnuplot) in flexride_app.
target_sources(flexride PRIVATE
  output.c
  output_name.c
  output_number.c
  plot_envelope.c
  io_host.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_sources(flexride_app PRIVATE
  output_stage.c
  plot.c)
