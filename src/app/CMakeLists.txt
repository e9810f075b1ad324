# src/app: flexride_app's own sources (the command line's host operations); the rest of it
# comes from the folders of what it supports (io, study, config, kc, sim).
target_sources(flexride_app PRIVATE
  app_host.c)
