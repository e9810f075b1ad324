/* The 1-D beam scenario (the paper's theoretical model) read from a YAML file into the
 * flexbody beam model, road, run and study settings, with physical consistency checked at
 * each key's file:line:col mark. */
#ifndef FLEXRIDE_BEAM_LOAD_H
#define FLEXRIDE_BEAM_LOAD_H

#include "flexbody/beam.h"
#include "flexride/config.h"
#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FR_BEAM_MAX_CONV 16

/* Everything a `flexride beam` run needs. */
typedef struct frBeamScenario {
  fbBeamModel model;                           /* beam, regions, suspensions, points */
  char support_name[FB_BEAM_MAX_SUPPORTS][32]; /* suspension names ("front", "rear") */
  char point_name[FB_BEAM_MAX_POINTS][32];     /* output point names ("driver", ...) */
  size_t nmode_table;                          /* modes in the frequency table */
  size_t nref;                                 /* reference frequencies given */
  double ref_hz[FB_BEAM_MAX_MODES];            /* reference (paper Table 1) [Hz] */
  fbBeamRoad road;                             /* impulse road */
  fbBeamRun run;                               /* record length, sampling, tolerances */
  size_t nmode_forced;                         /* modes in the modal superposition */
  double rmsi_window_s;                        /* RMSI window [s] */
  int weighting;                               /* frWeighting for the ISO metrics */
  size_t nconv;                                /* mode counts of the convergence table */
  size_t conv[FR_BEAM_MAX_CONV];               /* mode counts */
  int newmark;                                 /* 1: check against direct FE (Newmark) */
  int has_study;                               /* 1: a study section is present */
  fbBeamStudy study;                           /* study settings */
} frBeamScenario;

/* Read the scenario from a loaded document (overrides already applied). Checks the unknown
 * keys too. Errors: "file:line:col: key: expected ..., found ..." and FR_ERR_INPUT. */
frStatus fr_beam_read(frDoc *doc, frBeamScenario *sc, frError *err);

/* Scenario sanity: a message (at most cap, 256 characters each) per suspension that meets
 * the impulse at or after the end of the record; returns the count. */
size_t fr_beam_event_warnings(const frBeamScenario *sc, char (*msg)[256], size_t cap);

#ifdef __cplusplus
}
#endif
#endif
