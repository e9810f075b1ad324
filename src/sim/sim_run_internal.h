/* The run of flexride/run.h inside the library: its world, vehicle, recorder, monitors and
 * counters (sim_run.c steps it, sim_run_state.c saves and restores it). */
#ifndef FLEXRIDE_SIM_RUN_INTERNAL_H
#define FLEXRIDE_SIM_RUN_INTERNAL_H

#include <jansson.h>
#include <pthread.h>

#include "flexride/output.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

enum { FR_RUN_BUILT, FR_RUN_SETTLED, FR_RUN_DRIVING, FR_RUN_DONE };
/* The stage timers (frRunTimings us_*) run on every FR_RUN_TIMED_EVERY-th recorded step, the
 * per-step figures their mean: odd, so that the timed steps fall on every phase of the
 * output's decimation. */
#define FR_RUN_TIMED_EVERY 7

/* channels.csv written by a thread of its own as the record grows: the recorder publishes
 * its row count every FR_STREAM_ROWS rows; the writer formats the published rows (which the
 * recorder no longer touches) while the run steps on. */
#define FR_STREAM_ROWS 256
typedef struct frRunStream {
  frCsvStream *csv;
  const frHostOps *host; /* its thread_start and thread_join */
  void *thread;
  pthread_mutex_t mu;
  pthread_cond_t cv;
  const double *data; /* the recorder's rows */
  size_t ncol;
  size_t published; /* rows the writer may format (under mu) */
  int finished;     /* no more rows (under mu) */
  char path[4096];
} frRunStream;

struct frRun {
  const frCase *c;
  dWorldID world;
  dThreadingImplementationID threading; /* the world's own (ODE's default is shared) */
  frVehicle *veh;
  frRecorder rec;
  frMonitor mon;
  frQuiet quiet;           /* the run-in's quiet test */
  frRunTimings *tm;        /* or NULL */
  long k;                  /* the state is at time k dt (k < 0 in the run-in) */
  long n_in, n_run, every; /* steps of the run-in and the record, steps per sample */
  int phase;               /* FR_RUN_* */
  int reported;            /* the monitors' warnings are out */
  frStatus st;             /* FR_OK, or the failure that ended the run */
  frError err;             /*   and its message */
  int has_static;
  frRunStatic stat;
  json_t *warnings;    /* the scenario's, then the run's (strings) */
  double t_run_in0;    /* wall clock when the run-in starts [s] */
  double t_record0;    /* and when the record starts [s] */
  double wall_timed;   /* the timed steps' wall time, whole (FR_RUN_TIMED_EVERY) [s] */
  frRunStream *stream; /* channels.csv as the record grows, or NULL */
  frModeStats modes;   /* a flexible body's participation */
};

#endif
