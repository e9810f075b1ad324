/* Inside the studies: one merged row per case, and the merge's figures (study_plot.c). */
#ifndef FLEXRIDE_STUDY_INTERNAL_H
#define FLEXRIDE_STUDY_INTERNAL_H

#include <stdio.h>

#include "flexride/study.h"

typedef struct frMergeRow {
  const char *status; /* "ok", "failed", "missing" */
  char error[1024];
  double out[FR_STUDY_MAX_OUTPUTS];
} frMergeRow;

/* The first of n names (stride bytes apart from names) in their order that an earlier one
 * has, ignoring case (a case-blind file system makes them one file): its index, and the
 * earlier one's in *twin; n when no two are alike. */
size_t fr_study_twin(const char *names, size_t stride, size_t n, size_t *twin);

/* fp gets the column name of output out, out[unit] (out alone where its unit is not known), as
 * a CSV field. */
void fr_study_out_head(FILE *fp, const char *out);

/* effects.csv and effect_<factor>.png (factorial, hypercube) or cases.png (listed cases) into
 * dir; a plot that cannot be made is a warning. */
frStatus fr_study_plots(const frStudy *s, const frMergeRow *rows, const char *dir, frError *err);

#endif
