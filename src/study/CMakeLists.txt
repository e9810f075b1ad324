# src/study: part of libflexride.
target_sources(flexride PRIVATE
  study.c
  study_merge.c)
