/* flexride metrics, internal: the settings, channels and run state shared by the command
 * (tools/cli/cmd_metrics.c: arguments, checks, computation) and its outputs
 * (tools/cli/cmd_metrics_out.c: CSV files, plots, summary.json, the table). */
#ifndef FLEXRIDE_TOOLS_CMD_METRICS_H
#define FLEXRIDE_TOOLS_CMD_METRICS_H

#include <jansson.h>
#include <stddef.h>

#include "flexride/metrics.h"
#include "flexride/output.h"

#define FR_MX_DT_RTOL 0.01 /* relative tolerance on uniform time steps (timestamp rounding) */
#define FR_MX_TAU_S 1.0    /* running RMS integration time [s] */

/* Command-line settings. */
typedef struct frMxArgs {
  const char *csv;       /* input CSV path */
  const char **chan;     /* --channel names (nchan; argv strings) */
  int nchan;             /* number of --channel options */
  int all;               /* --all-channels: every column but time */
  const char *weighting; /* --weighting name, NULL: by axis */
  double rmsi_s;         /* RMSI window [s] */
  double psd_seg_s;      /* Welch segment length [s], 0: automatic */
  double k[3];           /* total-value k-factors x, y, z [-] */
  double start_s, end_s; /* evaluated interval [s] (NAN: record start/end) */
  const char *out;       /* output folder, NULL: out/<basename> */
  int plots;             /* 1: write PNG plots */
  int weighted;          /* 1: write weighted.csv (the weighted time histories) */
  int remove_mean;       /* 1: subtract each channel's mean first */
} frMxArgs;

/* One analysed channel. */
typedef struct frMxChannel {
  int col;             /* CSV column */
  char name[128];      /* column name without unit */
  char unit[48];       /* unit from "[...]" ("m/s^2" if none) */
  char point[128];     /* measurement point for the total value ("" if no axis) */
  int axis;            /* 0, 1, 2 for x, y, z; -1 unknown */
  frWeighting w;       /* weighting applied */
  double mean;         /* mean of the channel as read [unit] */
  frChannelMetrics m;  /* metrics */
  double *a, *aw;      /* unweighted and weighted signal [unit] (n) */
  double *rlin, *rexp; /* linear and exponential running RMS, tau = 1 s [unit] (n) */
  double *rmsi;        /* RMSI of the unweighted signal [unit] (n) */
} frMxChannel;

/* Everything of one run of the command. */
typedef struct frMxRun {
  frMxArgs args;
  frTable t;         /* the CSV */
  int tcol;          /* time column */
  size_t n;          /* samples */
  double fs, t0;     /* sampling rate [Hz], first time [s] */
  size_t i0, i1;     /* evaluated samples i0 .. i1-1 */
  int nch;           /* channels */
  frMxChannel *ch;   /* the analysed channels (nch) */
  char outdir[4300]; /* folder the files are written to: the staging folder of stage */
  frOutStage stage;  /* the output folder (stage.dir) and its staging folder */
  json_t *warnings;  /* array of warning strings */
} frMxRun;

/* The channels in parallel (cmd_metrics_par.c): task(r, c, arg, scratch, err) for every
 * channel c on a few threads; scratch holds a thread's FFT plan of length fft_n (0: none)
 * and its re, im (fft_n/2 + 1). Returns the first failing channel's error. */
typedef struct frMxScratch {
  frFftPlan *plan;
  double *re, *im, *re2, *im2; /* two spectra (n/2 + 1 each) */
} frMxScratch;
typedef frStatus (*frMxTask)(frMxRun *r, int c, void *arg, frMxScratch *s, frError *err);
frStatus fr_mx_parallel(frMxRun *r, frMxTask task, void *arg, size_t fft_n, frError *err);

/* Add a warning (log it and keep it for summary.json). */
void fr_mx_warn(frMxRun *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Write spectrum.csv, psd.csv, the plots, summary.json (and with --weighted weighted.csv) into
 * r->outdir. */
frStatus fr_mx_write(frMxRun *r, frError *err);
/* The result table on stdout. */
void fr_mx_print(const frMxRun *r);

#endif
