/* Studies: a base scenario and factors (any scenario or vehicle key by its dotted path, a
 * factor driving one or more keys with one value), crossed as a full factorial, sampled as a
 * Latin hypercube with a seed, or listed as named cases; the outputs to collect (paths into
 * each case's summary.json). The cases are numbered deterministically; each runs as
 * `flexride run` of the base scenario with its overrides into a folder of its own
 * (DIR/cases/NNNNN), and the merge reads them back into one table. */
#ifndef FLEXRIDE_STUDY_H
#define FLEXRIDE_STUDY_H

#include <stddef.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FR_STUDY_MAX_KEYS 8 /* keys one factor drives */
#define FR_STUDY_MAX_FACTORS 16
#define FR_STUDY_MAX_OUTPUTS 64
#define FR_STUDY_MAX_CASES 100000    /* cases of a design, --max-cases at most */
#define FR_STUDY_CASES_DEFAULT 10000 /* cases of a design without --max-cases */

typedef struct frStudyFactor {
  char name[64];
  char unit[32]; /* the unit of its values as the study states it ("N/m", "-"); "" none */
  size_t nkey;
  char key[FR_STUDY_MAX_KEYS][256]; /* dotted scenario keys ("vehicle." for the vehicle file) */
  size_t nvalue;                    /* values (factorial, cases) */
  double *value;
  double lo, hi; /* the range (Latin hypercube) */
  char at[1100]; /* "file:line:col" of the factor, for messages */
} frStudyFactor;

typedef struct frStudyCase {
  char name[64];                      /* "00017" or the case's own name */
  double value[FR_STUDY_MAX_FACTORS]; /* the factors' values */
  size_t nset;                        /* its overrides "key=value" */
  char **set;
  char at[1100]; /* a listed case's "file:line:col", for messages */
  int reference; /* 1: a reference row (a listed case's reference: true), never the best */
} frStudyCase;

typedef struct frStudy {
  char path[1024]; /* the study file */
  char name[128];
  char scenario[1024]; /* the base scenario, resolved against the study file's folder */
  int design;          /* 0 factorial, 1 lhs, 2 cases */
  size_t nfactor;
  frStudyFactor factor[FR_STUDY_MAX_FACTORS];
  size_t nout;
  char out[FR_STUDY_MAX_OUTPUTS][128]; /* summary.json paths: points.driver_seat.z.rmsi_peak */
  size_t ncase;
  frStudyCase *cases;
} frStudy;

/* Read and check a study file: every key, value and factor (an empty list, a value the
 * scenario refuses, an unknown dotted key: FR_ERR_INPUT at the factor's file:line:col). The
 * keys are checked by loading the base scenario and its vehicle with each factor's smallest
 * and largest value (a range's ends; no body modes solved), and each listed case's
 * overrides. Factor and case names follow fr_name_ok (they name files), no two alike. A
 * design of more than max_cases cases (0: FR_STUDY_CASES_DEFAULT; at most
 * FR_STUDY_MAX_CASES) is refused before any case is made. */
frStatus fr_study_load(const char *path, size_t max_cases, frStudy **out, frError *err);
void fr_study_free(frStudy *s);
/* The study's cases as JSON text (study.json of a sweep folder: the same study gives the same
 * bytes), into a new string the caller frees. */
char *fr_study_json(const frStudy *s);
/* A sweep folder's study.json read back (names, factors with their keys, outputs, cases with
 * their overrides, as fr_study_json wrote them; not the overrides' checks): for the merge of a
 * folder whose shards ran elsewhere. */
frStatus fr_study_from_json(const char *path, frStudy **out, frError *err);
/* A path of case i in sweep folder dir: dir/cases/<case name><suffix> (suffix the program's
 * own: "" the case's folder, "/summary.json"), built by fr_path_join_name (FR_ERR_INPUT for a
 * name that is not a file name). */
frStatus fr_study_case_path(const frStudy *s, size_t i, const char *dir, const char *suffix,
                            char *buf, size_t size, frError *err);
/* What a merge found: cases missing and failed, and per output the best case (the smallest
 * value among the finished cases; ncase where none) and its value. */
typedef struct frStudyMerged {
  size_t missing, failed;
  size_t best[FR_STUDY_MAX_OUTPUTS];
  double value[FR_STUDY_MAX_OUTPUTS];
} frStudyMerged;
/* Merge the cases' results in dir (dir/cases/NAME/summary.json): sweep.csv (case, factors,
 * status, outputs, error), sweep.json (the same, the best case per output), the figures
 * (effects.csv and effect_<factor>.png of a factorial or hypercube, cases.png of listed
 * cases); missing cases are listed with status "missing". m (may be NULL) gets the counts and
 * the best cases. */
frStatus fr_study_merge(const frStudy *s, const char *dir, frStudyMerged *m, frError *err);

/* The unit of an output (a dotted summary.json path): that of its metric (rmsi_peak: "m/s^2",
 * vdv "m/s^1.75", crest_factor "-") or of the last component whose name ends in one
 * (static.wheel_loads_N.FL: "N"); NULL where the path names none. sweep.csv and effects.csv
 * head the output's column out[unit]. */
const char *fr_study_output_unit(const char *out);

#ifdef __cplusplus
}
#endif
#endif
