/* flexride compare, between its two files: the runs (cmd_compare.c) and what is made of their
 * results side by side (cmd_compare_out.c: the table, compare.csv, summary.json, the overlay
 * plots). Internal to the command line. */
#ifndef FLEXRIDE_TOOLS_CMD_COMPARE_H
#define FLEXRIDE_TOOLS_CMD_COMPARE_H

#include <stddef.h>

#include "flexride/output.h"
#include "flexride/run.h"

/* One run of the comparison: its case, run, results and staged output folder. */
typedef struct frCmpRun {
  const char *label;       /* "rigid" or "flexible": its folder's name too */
  const char *const *sets; /* its overrides (the user's, then body.type), NULL-terminated */
  frCase *c;
  frRun *r;
  frRunResults *res; /* NULL until the run has results */
  frOutStage stage;  /* DIR/<label>/ and its staging folder */
  int staged;        /* stage begun and not yet published or aborted */
  frStatus st;       /* the run's outcome: FR_OK, or its failure (err) */
  frError err;
  void *prog; /* the shared progress bar (frCmpProgress) */
  int index;  /* 0 rigid, 1 flexible */
} frCmpRun;

/* One compared value: metric of a measurement point (or a knuckle) in one direction. */
typedef struct frCmpRow {
  char point[40];     /* "driver_seat", "FL_knuckle" */
  char dir[2];        /* "x", "y" or "z" */
  const char *metric; /* "rmsi_peak", "rmsi_mean", "a_w", "vdv"; "peak" of a knuckle */
  double rigid, flexible;
  double diff_pct; /* 100 (flexible - rigid) / rigid [%]; NaN where rigid is 0 or below floor */
  double floor;    /* noise floor of the metric: FR_CMP_NOISE_FLOOR of its largest value [unit] */
  int significant; /* 1: rigid at or above floor, diff_pct stands; 0: below it (diff_pct NaN) */
} frCmpRow;

/* The noise floor of a difference, relative to the largest value of the same metric over all
 * points and directions of both runs: a rigid value below it is numerical noise (a symmetric
 * run's lateral values lie at 0.02-0.08 % of the largest, its real ones at 6 % or more), and
 * a ratio to noise is no result. A direction below 1 % of the largest adds under 0.005 % to
 * the ISO 2631-1 total value. */
#define FR_CMP_NOISE_FLOOR 0.01

/* 100 (f - r) / r, NaN where r is 0 or either is not finite. */
double fr_cmp_diff_pct(double r, double f);
/* floor and significant of rows[n] (diff_pct NaN where not significant). */
void fr_cmp_noise_floor(frCmpRow *rows, size_t n);
/* The values of res (with metrics) in the table's order into rows[] (capacity max), rigid
 * and flexible both set to the value; returns the count. fr_cmp_rows_max: the capacity. */
size_t fr_cmp_rows_max(const frRunResults *res);
size_t fr_cmp_values(const frRunResults *res, frCmpRow *rows, size_t max);
/* The rows of rigid and flexible matched by point, direction and metric; returns the count. */
size_t fr_cmp_rows(const frRunResults *rg, const frRunResults *fx, frCmpRow *rows, size_t max);

/* The terminal table. */
void fr_cmp_print(const frCmpRow *rows, size_t n);
/* DIR/compare.csv (point,dir,metric,rigid,flexible,diff_pct,significant), written atomically:
 * diff_pct empty and significant 0 where the difference is not significant. */
frStatus fr_cmp_write_csv(const char *dir, const frCmpRow *rows, size_t n, frError *err);

/* The seats of the overlay plots: driver_seat and rear_seat where the vehicle has them, else
 * its first two measurement points; their indices into seat[] (up to 2); returns the count. */
size_t fr_cmp_seats(const frRunResults *res, size_t seat[2]);
/* The plot files of a seat: "<point>_acceleration.png", "<point>_psd.png". */
void fr_cmp_plot_names(const char *point, char acc[64], char psd[64]);
/* The overlay plots of the seats into dir (records sampled at fs [Hz]); a plot that cannot be
 * made is a warning on the log and in warnings (a jansson array, as void *). */
void fr_cmp_plots(const char *dir, const frRunResults *rg, const frRunResults *fx,
                  const size_t *seat, size_t nseat, double fs, void *warnings);

/* DIR/summary.json: versions, status (and error), scenario, overrides, the metrics of each
 * run and their differences (point -> dir -> metric), the runs' settings (from their own
 * summary.json: status, versions, resolved inputs), the plots and the warnings. */
typedef struct frCmpSummary {
  const char *dir;      /* where to write it (the staging folder) */
  const char *scenario; /* the scenario path as given */
  const char *const *user_sets;
  const frCmpRun *run[2]; /* rigid, flexible */
  const frCmpRow *rows;   /* compared rows (n 0 where a run has no metrics) */
  size_t nrow;
  const size_t *seat;
  size_t nseat;
  void *warnings; /* the comparison's own warnings (jansson array, as void *) */
  frStatus st;    /* the comparison's outcome */
  const char *error;
} frCmpSummary;
frStatus fr_cmp_write_summary(const frCmpSummary *s, frError *err);

#endif
