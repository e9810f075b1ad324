/* The scripted run in memory: a case (scenario, vehicle model and road, loaded and built
 * once, immutable), a run of it (its own ODE world, the vehicle, the recorder and the
 * monitors: settle at rest, then steps of the run-in at speed and of the record), the
 * results as structs (the static equilibrium, the record, the ride metrics, the knuckle
 * spectra, the warnings), and a writer of the files (channels.csv, spectra.csv,
 * summary.json, PNG plots by the host's renderer). fr_run_scenario does all of it from paths
 * to files. Threads, a modes cache and plots are the host's (flexride/host.h, given to
 * fr_case_load_with); without them a case runs in the calling thread and solves its body.
 *
 * A case may be run any number of times, in sequence or at once in several threads (each
 * run makes its own world with its own ODE threading implementation); the same case gives
 * the same results bit for bit. ODE belongs to the host (see flexride/vehicle.h): dInitODE2
 * once, dAllocateODEDataForThread in each thread that makes or steps a run. */
#ifndef FLEXRIDE_RUN_H
#define FLEXRIDE_RUN_H

#include <stddef.h>

#include "flexride/flexride.h"
#include "flexride/host.h"
#include "flexride/metrics.h"
#include "flexride/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the case ---- */
typedef struct frCase frCase;

/* Load a scenario file, the vehicle and corner files it names, and build its road.
 * overrides: "key=value" strings (NULL-terminated, or NULL); "vehicle.K=V" sets key K of the
 * vehicle file (and through front./rear. of a corner file, see fr_vehicle_model_load), any
 * other key one of the scenario. Errors are input errors naming file:line:col and key. */
frStatus fr_case_load(const char *scenario_path, const char *const *overrides, frCase **out,
                      frError *err);
/* fr_case_load with the host's operations (NULL: none), kept by the case for its runs and
 * their files. */
frStatus fr_case_load_with(const char *scenario_path, const char *const *overrides,
                           const frHostOps *host, frCase **out, frError *err);
void fr_case_free(frCase *c);
/* The checks of fr_case_load on the scenario and its vehicle files with overrides (every key,
 * value and mark), without building the road or solving a body's modes: FR_OK or the input
 * error fr_case_load would give. */
frStatus fr_case_check(const char *scenario_path, const char *const *overrides, frError *err);
const frVehicleModel *fr_case_model(const frCase *c);
const frRoad *fr_case_road(const frCase *c);
/* Recorded time [s], fixed step [s], output sample rate [Hz] and forward speed [m/s]. */
double fr_case_duration(const frCase *c);
double fr_case_dt(const frCase *c);
double fr_case_rate(const frCase *c);
double fr_case_speed(const frCase *c);
/* 1 where output.plots asks for the PNG plots. */
int fr_case_plots(const frCase *c);
/* The body model the vehicle file's body section names (a deck or a modal file), or NULL
 * for a vehicle without one; and the vehicle file. */
const char *fr_case_body_model(const frCase *c);
const char *fr_case_vehicle_path(const frCase *c);

/* ---- a run of a case ---- */
typedef struct frRun frRun;

/* Wall-clock costs of a run (monotonic clock), for benchmarks. */
typedef struct frRunTimings {
  long steps;         /* recorded steps (after the run-in) */
  double dt;          /* step [s] */
  double duration;    /* recorded simulated time [s] */
  double wall_loop;   /* wall time of the recorded steps [s] */
  double wall_total;  /* wall time of the whole run, files included [s] */
  double wall_load;   /* of which: loading the inputs and building the vehicle [s] */
  double wall_settle; /* settling to static equilibrium [s] */
  double wall_run_in; /* the run-in at speed [s] */
  double wall_write;  /* metrics and output files [s] */
  /* per recorded step, the mean over every 7th (the stage clocks read on those alone): */
  double us_tire;     /* road contact and tires [us] */
  double us_forces;   /* suspension force elements (struts, top mounts, lower-arm bushings,
                         anti-roll bars) [us] */
  double us_implicit; /* of which: the lower-arm bushings' implicit share [us] */
  double us_ode;      /* the force buffer handed to ODE, dWorldStep, the state mirrored, the
                         divergence check [us] */
  double us_output;   /* the step's set-up (force buffer cleared, the driver as control hook,
                         corner holds), monitors, output channel sampling [us] */
  double us_body;     /* a flexible body's modal update over the step [us] */
  double us_timed;    /* the timed steps' whole step, which the figures above sum to [us]
                         (beside wall_loop / steps, the mean of every step) */
} frRunTimings;

/* A run of case c (which must outlive it): its world, the vehicle at the start of the
 * run-in, the recorder (output.channels checked: an unknown channel is an input error).
 * timings (may be NULL) gets the costs of the run's stages as they happen. */
frStatus fr_run_make(const frCase *c, frRunTimings *timings, frRun **out, frError *err);
void fr_run_free(frRun *r);
/* Settle at rest to static equilibrium and check the force balance (the wheel loads sum to
 * the weight within 0.1 %): FR_ERR_NUMERIC naming what did not settle. */
frStatus fr_run_settle(frRun *r, frError *err);
/* One step: the first one starts the driver at speed; the run-in's steps, then the
 * record's, each the vehicle's stage list, the monitors and the recorder. FR_ERR_USAGE before
 * the settle or after the last step; a failure (divergence, a bound) ends the run. */
frStatus fr_run_step(frRun *r, frError *err);
/* The settle (unless done) and every step to the end of the record. progress (may be
 * NULL) gets the fraction of the record done. */
typedef void (*frRunProgress)(double fraction, void *user);
frStatus fr_run_go(frRun *r, frRunProgress progress, void *user, frError *err);
/* channels.csv into out_dir (made if needed) as the record grows, by a thread of the run's
 * own (the host's thread_start: FR_ERR_USAGE without one), instead of by
 * fr_run_results_write afterwards (which then leaves it alone): the same bytes, written
 * while the run steps on. Before the settle; fr_run_results puts the file in place,
 * fr_run_free without results discards it. */
frStatus fr_run_stream_channels(frRun *r, const char *out_dir, frError *err);
/* The run's time [s]: 0 where the record starts, negative in the run-in. */
double fr_run_time(const frRun *r);
/* 1 once the record is complete or the run failed. */
int fr_run_done(const frRun *r);
/* The vehicle of the run (to read its state; the run steps it), and its world. */
frVehicle *fr_run_vehicle(frRun *r);
dWorldID fr_run_world(frRun *r);

/* The run's whole state as a flat array of fr_run_state_size(r) doubles: its step and phase,
 * the settled state, the monitors and the run-in's quiet test, the record so far (its rows,
 * so the size grows with the record), a flexible body's participation sums, the warnings,
 * and the vehicle's state (fr_vehicle_state_save: bodies, holds, driver, a flexible body's
 * modal state). Restored into a run of the same case (this one, earlier or later, or a fresh
 * one from fr_run_make, settled or not), the steps that follow give the same record, results
 * and state bit for bit. n: the array's length. A state that is not of this case's run (its
 * size, channels, step, a length or a value) is refused with FR_ERR_INPUT and the run left as
 * it was (also a state with rows restored into a run whose record moved into its results);
 * a run that streams channels.csv, with FR_ERR_USAGE. Timings are not part of it. */
size_t fr_run_state_size(const frRun *r);
void fr_run_state_save(const frRun *r, double *state);
frStatus fr_run_state_restore(frRun *r, const double *state, size_t n, frError *err);

/* ---- results ---- */
/* The corners a frRunStatic has room for; ncorner of them hold values (FL FR RL RR, the
 * vehicle's corners), the entries after them are zero. */
#define FR_RUN_CORNER_MAX 4
/* The settled state at rest. */
typedef struct frRunStatic {
  int dynamic;           /* 1: reached by the dynamic settle, 0: the static solve */
  double settle_time;    /* simulated time of the dynamic settle (0: static) [s] */
  int iterations;        /* Newton iterations of the static solve */
  double force_residual; /* its largest force [N] and moment [N m] residuals */
  double moment_residual;
  double weight;               /* of all bodies [N] */
  double wheel_load_sum;       /* [N] */
  double wheel_load_sum_error; /* sum / weight - 1 [-] */
  double front_share;          /* front wheel loads / sum [-] */
  double front_share_from_cg;  /* the share the centre of mass gives [-] */
  size_t ncorner;              /* the vehicle's corners, the entries below that hold */
  /* per corner (FR_RUN_CORNER_MAX, ncorner of them filled): */
  double wheel_load[FR_RUN_CORNER_MAX];              /* FL FR RL RR [N] */
  double body_point_height[FR_RUN_CORNER_MAX];       /* body point at the design wheel centre above
                                                        ground [m] */
  double body_above_wheel_centre[FR_RUN_CORNER_MAX]; /* that point above the wheel centre [m] */
  double wheel_centre_height[FR_RUN_CORNER_MAX];     /* [m] */
  double strut_compression[FR_RUN_CORNER_MAX];       /* from design [m] */
  double mount_force[FR_RUN_CORNER_MAX][3];  /* top-mount load on the chassis, chassis frame [N] */
  double mount_torque[FR_RUN_CORNER_MAX][3]; /* its torque, chassis frame [N m] */
} frRunStatic;

/* Ride metrics of one measurement point, x y z (ISO 2631-1: Wd for x and y, Wk for z). */
typedef struct frPointResult {
  char name[32]; /* "driver_seat" */
  frChannelMetrics axis[3];
  frWeighting weighting[3];
} frPointResult;

/* A flexible run's modal coordinate (the modal participation). */
#define FR_RUN_POINT_MAX 8
typedef struct frModeResult {
  size_t mode;                    /* its mode in the modal model, 1-based, rigid modes counted */
  double freq_hz;                 /* natural frequency (with body.stiffness_scale) [Hz] */
  int residual;                   /* 1: a residual mode */
  double q_peak;                  /* max |q| over the record [sqrt(kg) m] */
  char desc[32];                  /* its description from its shape ("torsion", "local: roof",
                                     ...; fb_modal_describe) */
  double share[FR_RUN_POINT_MAX]; /* share of the elastic mean-square acceleration at each */
} frModeResult;                   /*   measurement point (the shares of a point sum to 1) */

/* solver.check_step: the largest relative change of one metric when the run is repeated at
 * half the step, over the points and directions whose value is above the noise floor. */
#define FR_CHECK_METRICS 8
#define FR_CHECK_WARN 0.01  /* warned above [-] */
#define FR_CHECK_FLOOR 1e-3 /* values below this share of the metric's largest are noise [-] */
typedef struct frStepChange {
  const char *metric; /* "a_w", "rmsi_peak", ... (static string) */
  double change;      /* h/2 value / h value - 1, the largest in magnitude [-] */
  char point[32];     /* where */
  int axis;           /*   and its direction 0 x, 1 y, 2 z */
} frStepChange;

/* A recorded channel as the channel registry names it. */
typedef struct frChannelInfo {
  char name[80];     /* "driver_seat_az" (channels.csv's header without "[unit]") */
  const char *unit;  /* "m/s^2" (static) */
  const char *group; /* its output.channels group: "time", "motion", "points", "knuckles",
                        "wheels", "struts", "tires", "road", "elastic" (static) */
  int element;       /* what it belongs to: the measurement point (points, elastic), the
                        corner 0..3 FL FR RL RR (knuckles, wheels, struts, tires, road); -1 none */
  int axis;          /* 0 x, 1 y, 2 z of an acceleration or a displacement; -1 none */
} frChannelInfo;

typedef struct frRunResults {
  frStatus status; /* FR_OK, or the run's failure */
  frError error;   /* the failure's message */
  int has_static;  /* the settle ran: stat holds */
  frRunStatic stat;
  /* the record: nrow samples of ncol channels, row-major; names "name[unit]"; selected: 1
     where output.channels puts the column into channels.csv */
  size_t nrow, ncol;
  char **names;
  unsigned char *selected;
  double *data;
  frChannelInfo *chan;     /* each column's channel (ncol): fr_results_channel_find, _of */
  size_t *plot_col, nplot; /* the seat plot's columns (nplot): points' az, then their ax */
  /* metrics, for a complete run of at least 16 samples (has_metrics) */
  int has_metrics;
  size_t npoint;
  frPointResult *point;
  size_t ncorner;            /* the vehicle's corners (FL FR RL RR) */
  double (*knuckle_peak)[3]; /* max |a| of the knuckle accelerations x y z [m/s^2] (ncorner) */
  size_t nfreq;              /* spectrum rows: frequency [Hz], then |X| dt of each corner's */
  double *spectrum;          /*   knuckle az [m/s^2/Hz] (nfreq x (1 + ncorner)) */
  size_t nwarn;              /* warnings: the scenario's, the static state's, the */
  char **warning;            /*   monitors' (also logged as they arise) */
  char channels_csv[4096];   /* the channels.csv the run streamed (fr_run_stream_channels), */
                             /*   or empty */
  int flexible;              /* a flexible body: */
  double rigid_coupling;     /*   max |D^T M phi| / sqrt(mass) of its modes (D unit rigid */
                             /*   motions): how well the mean axes hold [-] */
  size_t nmode;              /*   modal coordinates, and their participation */
  frModeResult *mode;
  size_t nipi;      /*   the mounts' input point inertance (z, the body's modes with */
  double *ipi_freq; /*   their damping, rigid mass line): frequencies [Hz] and |H| */
  double *ipi;      /*   at each corner's mount, nipi x ncorner [(m/s^2)/N] */
  int has_check;    /* solver.check_step ran: the run at check_dt = dt / 2 [s] */
  double check_dt;
  frStepChange check[FR_CHECK_METRICS];
} frRunResults;

/* The results of run r (done, failed, or never stepped): the record moves from the run into
 * the results, then the metrics. */
frStatus fr_run_results(frRun *r, frRunResults **out, frError *err);
void fr_run_results_free(frRunResults *res);

/* ---- channels by handle ---- */
/* A channel's handle, looked up once and then used for its values: its column in the record
 * (the same in the run and in its results, and in every run of the case). By name (as
 * channels.csv's header names it, without "[unit]"), or by what it measures (group as
 * frChannelInfo's, its element, its axis, -1 for a channel without one): -1 where there is no
 * such channel. */
long fr_run_channel_find(const frRun *r, const char *name);
long fr_results_channel_find(const frRunResults *res, const char *name);
long fr_results_channel_of(const frRunResults *res, const char *group, int element, int axis);
/* The value of channel h at row i of the record (NAN outside it). */
double fr_results_value(const frRunResults *res, size_t i, long h);
/* The point and axis of an acceleration channel's name: the registry's "<point>_a<x|y|z>"
 * (also "<point>.<x|y|z>", as other recorders name them): the axis 0..2 and the point's name
 * into point (size bytes), or -1 and point empty for any other name. */
int fr_channel_name_axis(const char *name, char *point, size_t size);
/* The files of res into out_dir (made if needed): channels.csv (the selected columns),
 * summary.json (versions, status, the resolved inputs of c, static, metrics, warnings) and,
 * for a complete record, spectra.csv and the plots (a plot that cannot be made is a warning
 * in summary.json). */
frStatus fr_run_results_write(const frCase *c, const frRunResults *res, const char *out_dir,
                              frError *err);

/* solver.check_step (else nothing): case c run again at half its step (its scenario with
 * overrides and solver.dt halved), the largest change of every metric into res (has_check,
 * check) and a warning for each above FR_CHECK_WARN. A failure of the halved run is returned,
 * its message prefixed. */
frStatus fr_run_check_step(const frCase *c, const char *const *overrides, frRunResults *res,
                           frError *err);

/* ---- all of it ---- */
/* Load, run and write: fr_case_load, fr_run_make, fr_run_go, fr_run_results,
 * fr_run_results_write. Input errors return before anything is written; a run that fails
 * still writes the record so far and a summary.json with the error, and returns the
 * failure. progress (may be NULL) gets the fraction done; timings (may be NULL) the costs. */
frStatus fr_run_scenario(const char *scenario_path, const char *const *overrides,
                         const char *out_dir, frRunProgress progress, void *user, frError *err);
/* fr_run_scenario_timed with the host's operations (NULL: none). */
frStatus fr_run_scenario_host(const char *scenario_path, const char *const *overrides,
                              const char *out_dir, const frHostOps *host, frRunProgress progress,
                              void *user, frRunTimings *timings, frError *err);
frStatus fr_run_scenario_timed(const char *scenario_path, const char *const *overrides,
                               const char *out_dir, frRunProgress progress, void *user,
                               frRunTimings *timings, frError *err);

#ifdef __cplusplus
}
#endif
#endif
