/* flexride beam: the run record shared by the command (tools/cli/cmd_beam.c: arguments, the
 * library calls, the printed tables) and its output writer (tools/cli/cmd_beam_out.c). */
#ifndef FLEXRIDE_TOOLS_CMD_BEAM_H
#define FLEXRIDE_TOOLS_CMD_BEAM_H

#include "flexbody/beam.h"
#include "flexride/beam_load.h"
#include "flexride/metrics.h"
#include "flexride/output.h"

#define FR_BM_SHAPE_NX 161 /* mode-shape samples along the beam */

/* Everything one `flexride beam` run computes. */
typedef struct frBeamCli {
  const char *file;                            /* scenario path */
  const char *out;                             /* folder the files go to (stage.stage) */
  frOutStage stage;                            /* the output folder and its staging folder */
  char outbuf[1024];                           /* the default output folder */
  int study;                                   /* --study given */
  frBeamScenario sc;                           /* the scenario */
  void *resolved;                              /* resolved inputs (json_t *) */
  size_t nmode;                                /* modes in the table */
  double w_ex[FB_BEAM_MAX_MODES];              /* exact natural frequencies [rad/s] */
  double w_fe[FB_BEAM_MAX_MODES];              /* FE natural frequencies [rad/s] */
  size_t fe_ndof;                              /* FE DOFs */
  double shape_x[FR_BM_SHAPE_NX];              /* shape sample positions [m] */
  double shape_ex[8][FR_BM_SHAPE_NX];          /* exact shapes of the first 8 [1/sqrt(kg)] */
  double shape_fe[8][FR_BM_SHAPE_NX];          /* FE shapes of the first 8 [1/sqrt(kg)] */
  fbBeamResponse resp;                         /* modal forced response */
  fbBeamResponse nm;                           /* Newmark response (if sc.newmark) */
  double *rmsi;                                /* RMSI of the modal response [m/s^2] (n x npoint) */
  frChannelMetrics met[FB_BEAM_MAX_POINTS];    /* ISO metrics per point (modal response) */
  frChannelMetrics met_nm[FB_BEAM_MAX_POINTS]; /* same of the Newmark response */
  double nm_rms_diff[FB_BEAM_MAX_POINTS];      /* RMS(a_modal - a_newmark) / RMS(a_newmark) [-] */
  double conv_peak[FR_BEAM_MAX_CONV][FB_BEAM_MAX_POINTS]; /* RMSI peak vs N [m/s^2] */
  double conv_mean[FR_BEAM_MAX_CONV][FB_BEAM_MAX_POINTS]; /* RMSI mean vs N [m/s^2] */
  size_t ncase;                                           /* study cases (0: no study) */
  fbBeamStudyCase cases[64];                              /* study results */
} frBeamCli;

/* Write modes.csv, mode_shapes.csv, channels.csv, study CSVs, summary.json and the PNGs
 * into r->out (created). Plot failures are warnings. */
frStatus fr_beam_cli_write(frBeamCli *r, frError *err);

#endif
