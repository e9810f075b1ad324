# src/sim: part of libflexride.
target_sources(flexride PRIVATE
  sim_contact.c
  sim_tire.c
  sim_suspension.c
  sim_world.c
  sim_settle.c
  sim_body.c
  sim_body_variant.c
  sim_modes.c
  sim_monitor.c
  sim_step_stability.c
  sim_check_step.c
  sim_scenario.c
  sim_channels.c
  sim_output.c
  sim_summary.c
  sim_run.c
  sim_run_state.c
  sim_rig.c
  sim_rig_read.c
  sim_rig_drive.c
  driver.c)
target_include_directories(flexride PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# the modes cache on disk (frHostOps modes_load / modes_store of fr_app_host)
target_sources(flexride_app PRIVATE sim_body_cache.c)
