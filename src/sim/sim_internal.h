/* Internal interfaces of the scripted run: scenario, channel recording, summary, monitors
 * (the driver is in vehicle_internal.h). */
#ifndef FLEXRIDE_SIM_INTERNAL_H
#define FLEXRIDE_SIM_INTERNAL_H

#include "flexbody/modes.h"
#include "flexride/run.h"
#include "vehicle_internal.h"

#define FR_SCN_FEATURES 32
/* A body variant's factor on one element group of the deck (body.scale_E, body.scale_section). */
#define FR_SCN_BODY_SCALES 8
typedef struct frScnScale {
  char group[64]; /* $GROUP name */
  double factor;  /* factor on Young's modulus or on the wall thickness [-] */
  char at[1100];  /* "file:line:col" of the key, for messages */
} frScnScale;
/* The scenario's body section: the chassis rigid or flexible (the vehicle file's body
 * model), and the flexible body's modal basis and damping. */
typedef struct frScnBody {
  int flexible;           /* body.type: 0 rigid, 1 flexible */
  long modes;             /* body.modes: normal elastic modes (default 20) */
  int residual;           /* body.residual: residual modes at the mounts (default on) */
  long residual_blocks;   /* body.residual_blocks: Krylov blocks of residual vectors per mount
                             load (default 2; 1 the static correction alone) */
  int damping;            /* body.damping: 0 the default law, 1 the modal model's zeta */
  double stiffness_scale; /* body.stiffness_scale: modal stiffness factor (rigid limit) [-] */
  int method;             /* body.method: 0 exact per-step update, 1 CVODE */
  char at_type[1100];     /* "file:line:col" of body.type, body.modes, body.residual (of the */
  char at_modes[1100];    /*   section or the file where absent), for messages */
  char at_residual[1100];
  size_t nscale_E, nscale_section;              /* entries of body.scale_E, body.scale_section */
  frScnScale scale_E[FR_SCN_BODY_SCALES];       /* factors on E of named groups */
  frScnScale scale_section[FR_SCN_BODY_SCALES]; /* factors on their sections' walls */
  unsigned long long variant;                   /* set by the case load: the variant checksum */
  int from_cache;                               /*   and 1 if its modes came from the cache */
} frScnBody;
typedef struct frScenario {
  char path[1024];         /* scenario file */
  char vehicle_path[1024]; /* vehicle file */
  double speed;            /* [m/s] */
  double duration;         /* recorded time [s] */
  double dt;               /* step [s] */
  double settle_max;       /* longest settle at rest [s] */
  double settle_tol;       /* settle speed tolerance [m/s] */
  int settle_dynamic;      /* solver.settle: 0 static (Newton), 1 dynamic (damped steps) */
  double run_in;           /* time at speed before recording [s] */
  int check_step;          /* solver.check_step: 1 repeats the run at dt / 2 */
  double rate;             /* output sample rate [Hz] */
  double rmsi_window;      /* [s] */
  double kp, ki;           /* driver gains */
  double damper_scale;     /* [-] */
  long tire_slices;        /* every tire's lateral slices for this run (0: the tire files') */
  int road_vtk;            /* 1: road.vtk of the road's lines into the output folder */
  double x_start;          /* front axle x at the start of the run-in [m] */
  int plots;               /* 1: write PNG plots */
  size_t nchan;            /* output.channels entries (0: all) */
  char (*channels)[80];    /* output.channels: names or groups (nchan) */
  char channels_at[1100];  /* "file:line:col: output.channels" of the key, for messages */
  size_t nfeat;
  frRoadFeatureSpec feat[FR_SCN_FEATURES];
  frScnBody body;
  void *resolved; /* json_t * of the scenario */
  void *warnings; /* json_t * array of warning strings */
  frHostOps host; /* the host's operations (fr_case_load_with; zero: none) */
  /* the rig: section (sim_rig_read.c, the four-poster rig); NULL: a run on the road */
  struct frRigSpec *rig;
} frScenario;
frStatus fr_scenario_load(const char *path, const char *const *overrides, frScenario *s,
                          frError *err);
void fr_scenario_free(frScenario *s);

/* The channel registry (sim_channels.c): every output channel of a vehicle, found by name
 * once when the run is built and then used by handle (its index in the list). */
typedef enum frChanGroup {
  FR_CHG_TIME,     /* time (always written) */
  FR_CHG_MOTION,   /* x, speed, drive torque */
  FR_CHG_POINTS,   /* measurement point accelerations ("seats" too) */
  FR_CHG_KNUCKLES, /* knuckle accelerations */
  FR_CHG_WHEELS,   /* wheel centre accelerations and wheel travel */
  FR_CHG_STRUTS,   /* strut, spring, damper and stop forces, strut travel */
  FR_CHG_TIRES,    /* tire forces */
  FR_CHG_ROAD,     /* effective road height */
  FR_CHG_ELASTIC,  /* a flexible body's elastic motion at the measurement points */
  FR_CHG_COUNT
} frChanGroup;
/* What a getter reads at one sample: the vehicle and the run state. */
typedef struct frSample {
  const frVehicle *v;
  double t, x, speed, torque; /* time [s], travelled [m], speed [m/s], drive torque [N m] */
  const double *acc;          /* chassis-frame accelerations, 3 per accelerometer [m/s^2] */
} frSample;
typedef double (*frChanGet)(const frSample *s, int index, int k);
/* An accelerometer's channels are "<prefix>" FR_CHAN_ACC_SEP "<x|y|z>" ("driver_seat_az"). */
#define FR_CHAN_ACC_SEP "_a"
typedef struct frChannel {
  char name[80];     /* "FL_knuckle_az" */
  const char *unit;  /* "m/s^2" */
  frChanGet get;     /* the value at a sample */
  int index, k;      /* getter arguments: accelerometer or corner, axis or component */
  frChanGroup group; /* for output.channels */
  int element, axis; /* what it measures (frChannelInfo's): point or corner, axis; -1 none */
} frChannel;
/* Every channel of v in the order channels.csv lists them (*out from malloc). */
frStatus fr_channels_list(const frVehicle *v, frChannel **out, size_t *n, frError *err);
const char *fr_chan_group_name(frChanGroup g);
int fr_chan_group_find(const char *name); /* -1 if no group has that name */
/* Accelerometers: the measurement points, then per corner the knuckle and the wheel centre,
 * then (a flexible body) the elastic motion alone at each measurement point. */
size_t fr_chan_sensor_count(const frVehicle *v);
void fr_chan_knuckle_point(const frVehicle *v, int c, double pos[3], double vel[3]);
double fr_chan_wheel_travel(const frVehicle *v, int c); /* [m] */

/* The handles the summary and the plots use, found when the run is built. */
typedef struct frSummaryChannels {
  size_t point_acc[FR_POINT_MAX][3];      /* measurement point accelerations x, y, z */
  size_t knuckle_acc[FR_CORNER_COUNT][3]; /* knuckle accelerations x, y, z */
  size_t plot_acc[4];                     /* seat plot: two points' az, then their ax */
  size_t nplot;                           /* series of the seat plot */
} frSummaryChannels;

/* Channel recording: every channel of the registry at each sample; channels.csv gets those
 * output.channels selects. */
/* A channel's getter and its arguments alone: the table a sample walks (compact, so a
 * row reads a few cache lines rather than the registry's). */
typedef struct frChanCall {
  frChanGet get;
  int index, k;
} frChanCall;
typedef struct frRecorder {
  size_t ncol, nrow, cap; /* channels (columns), rows, row capacity */
  frChannel *chan;        /* the registry (ncol) */
  frChanCall *call;       /* each channel's getter, from chan (ncol) */
  char **names;           /* "name[unit]" (ncol) */
  unsigned char *write;   /* 1: the column goes to channels.csv (ncol) */
  double *data;           /* row-major (cap x ncol) */
  double *v_prev, *acc;   /* velocities at the previous sample, accelerations (nvel) */
  size_t nvel;            /* velocity slots */
  double t_prev;          /* time of the previous sample [s] */
  frSummaryChannels sum;  /* handles of the summary and the plots */
} frRecorder;
/* The recorder of v for rows samples; s->channels selects what channels.csv holds (names or
 * groups; an unknown one is an input error). */
frStatus fr_recorder_init(frRecorder *r, const frVehicle *v, const frScenario *s, size_t rows,
                          frError *err);
/* The handle of channel name; an error names the channel if there is none. */
frStatus fr_recorder_find(const frRecorder *r, const char *name, size_t *h, frError *err);
/* Record one row at time t (accelerations from the velocity change since the last row). */
void fr_recorder_sample(frRecorder *r, const frVehicle *v, double t, double x, double speed,
                        double torque);
void fr_recorder_free(frRecorder *r);
/* The summary's and plots' channels (sim_summary.c), found in r by what they measure. */
frStatus fr_summary_channels(frRecorder *r, const frVehicle *v, frError *err);
/* The public description of n registry channels into info (n). */
void fr_chan_info(const frChannel *c, size_t n, frChannelInfo *info);

/* The case of flexride/run.h: the scenario, the vehicle model and the road it builds. */
struct frCase {
  frScenario s;
  frVehicleModel *model;
  frRoad *road;
  fbModal *modal;              /* a flexible body's modes (mount and point nodes), or NULL */
  fbModalBodyOptions body_opt; /*   and its options */
  int check_only;              /* fr_case_check: the files' checks, no road, no modes */
};
#define FR_RIGID_COUPLING_WARN 1e-3 /* a modal basis's rigid coupling above which runs warn [-] */
/* The modal participation of a flexible run (sim_modes.c), sampled with the record. */
typedef struct frModeStats {
  size_t nq, np;
  double *phi;              /* shapes at the points: np x nq x 3 (T1 T2 T3) */
  double *num;              /* sum of a_kp . a_p: np x nq */
  double den[FR_POINT_MAX]; /* sum of |a_p|^2 */
  double *q_peak;           /* nq */
  double *qd_prev, t_prev;  /* q' and the time at the last sample (NAN: none yet) */
  double *a;                /* q'' over the last sample interval (nq) */
  /* a body that steps in eigen-blocks: its samples' stepping states z kept, their q for a
     chunk of them in one product (FR_MODES_CHUNK samples, fb_modal_body_eigen_q); the points'
     elastic acceleration a_p from the change of z (pv z: pv the rows of Phi_p q' in z) and the
     shares' sums from sum_t a_pd dz / dt (msum), mapped to q'' once at the end */
  int blocks; /* 1: the body steps in eigen-blocks (else q, q' read per sample) */
  double *zbuf, *xbuf, *tbuf;
  size_t nbuf, ne;          /* samples kept, values of a z */
  double *prow, *pv, *msum; /* Phi_p rows (3 np x nq), pv and msum (3 np x ne) */
  double *zprev, *pprev;    /* the last sample's z and pv z */
  double *wv, *pbuf, *abuf; /* per chunk: dz / dt (ne), pv z and a_p (3 np) per sample */
  int pv_ok, zprev_ok;      /* pv made; zprev holds the last sample (its q' not kept) */
  double *qabs;        /* |X_q| and X_q's rows gathered (2 x nq x ne): q where a peak may rise */
  size_t *rows;        /* those rows (nq) */
  unsigned char *need; /* per group of coordinates: 1 where q is made (nq) */
} frModeStats;
frStatus fr_modes_init(frModeStats *ms, const fbModal *m, const frVehicle *v, frError *err);
void fr_modes_sample(frModeStats *ms, const frVehicle *v, double t);
frStatus fr_modes_results(frModeStats *ms, const fbModal *m, const frVehicle *v, frRunResults *res,
                          frError *err);
/* A flexible run's mounts' input point inertance in z from its modal model (sim_modes.c),
 * into res (nipi, ipi_freq, ipi). */
frStatus fr_modes_ipi(const fbModal *m, const frVehicleModel *vm, frRunResults *res, frError *err);
void fr_modes_free(frModeStats *ms);

/* The modal model and options of a flexible case (sim_body.c); nothing for a rigid one. */
frStatus fr_case_body(frCase *c, frError *err);
/* fr_case_body's checks without the solve (fr_case_check): the body section, a modal file's
 * options, a variant's groups and walls against the deck. */
frStatus fr_case_body_check(frCase *c, frError *err);
/* The cache of deck bodies' modes, variants or not: the variant's checksum (sim_body_variant.c)
 * (the deck checksum, the scalings in group order, the assembly and modal solver options, the
 * eigen solver asked for and, for auto, the DOF count above which it is the sparse one, the
 * residual modes' mounts and blocks, the nodes ids[nid] of the shapes kept, the LAPACK thread
 * setting); and the command line's cache on disk (sim_body_cache.c, flexride_app, the
 * frHostOps modes_load / modes_store of fr_app_host): its modes from the cache folder
 * (NULL when absent, truncated or not the variant's: never trusted; the deck's checksum
 * restored); and its modes stored there atomically, the file's source_checksum the variant's
 * (a failure only logs a warning). */
uint64_t fr_body_variant_checksum(const frScnBody *sb, uint64_t deck, const fbFeOptions *fo,
                                  const fbModesOptions *mo, long sparse_above, const int *mounts,
                                  int nmount, int nblock, const int *ids, size_t nid);
fbModal *fr_body_cache_load(uint64_t variant, uint64_t deck, size_t nmodes, int residual,
                            const int *ids, size_t nid);
void fr_body_cache_store(uint64_t variant, fbModal *m);

/* Results (sim_summary.c). The warnings (a json_t * array of strings) into res. */
frStatus fr_results_warnings(frRunResults *res, const void *warnings, frError *err);
/* The record of r moves into res (r keeps its channel list and handles); for a complete run
 * (res->status FR_OK) of at least 16 rows, the metrics, knuckle peaks and spectra. */
frStatus fr_results_from_recorder(const frScenario *s, const frVehicleModel *m, frRecorder *r,
                                  frRunResults *res, frError *err);
/* The files: channels.csv, spectra.csv, plots, summary.json. */
frStatus fr_results_write(const frScenario *s, const frVehicleModel *m, const frRunResults *res,
                          const char *out_dir, frError *err);
/* Run monitors (sim_monitor.c). Bounds: an error stops the run; bands: a warning. */
#define FR_MON_ACC_FAIL_G 50.0       /* chassis acceleration bound [g] */
#define FR_MON_REL_SPEED_FAIL 20.0   /* body speed relative to the chassis bound [m/s] */
#define FR_MON_SPEED_BAND_REL 0.02   /* speed band after the run-in: the larger of 2 % */
#define FR_MON_SPEED_BAND_ABS 0.3    /*   and 0.3 m/s [m/s] */
#define FR_MON_SPEED_FAIL_REL 0.25   /* speed error bound: the larger of 25 % */
#define FR_MON_SPEED_FAIL_ABS 1.0    /*   and 1 m/s [m/s] */
#define FR_MON_STATIC_STOP_GAP 0.005 /* static strut this close to a stop: warning [m] */
#define FR_STATIC_LOAD_TOL 1e-3      /* settled wheel-load sum against the weight [-] */
enum {
  FR_MON_LIFTOFF,
  FR_MON_BUMP,
  FR_MON_REBOUND,
  FR_MON_BOTTOM,
  FR_MON_TOP,
  FR_MON_SPEED,
  FR_MON_COUNT
};
typedef struct frMonCount {
  long n;                 /* steps with the event */
  double t_first, t_last; /* [s] */
  double worst;           /* largest excess [m or m/s] */
} frMonCount;
typedef struct frMonitor {
  double v_target;        /* [m/s] */
  double band, band_fail; /* speed warning band and error bound [m/s] */
  double h;               /* step [s] */
  double vc_prev[3];      /* chassis velocity after the previous step [m/s] */
  int primed;
  frMonCount c[FR_MON_COUNT][FR_CORNER_COUNT]; /* per kind and corner (speed: corner 0) */
} frMonitor;
void fr_monitor_init(frMonitor *m, double v_target, double h);
/* After a step ending at t [s] (the vehicle's state as the step mirrored it): bounds always,
 * events and the speed band when recording. */
frStatus fr_monitor_step(frMonitor *m, const frVehicle *v, double t, double speed, int recording,
                         frError *err);
/* Warnings (json_t * array, and the log): one per corner and kind; the static stop gaps. */
void fr_monitor_report(const frMonitor *m, void *warnings);
void fr_monitor_static(const frVehicle *v, void *warnings);
/* The step against the model (sim_step_stability.c). The explicit elements' stability measure at
 * a step h: (2 h c/m + h^2 k/m) / 4, stable below 1 (ODE's semi-implicit Euler); warned above
 * FR_STEP_MARGIN. The worst element, and the largest step 1/(n rate) within the margin. */
#define FR_STEP_MARGIN 0.8
typedef struct frStepWorst {
  double measure;   /* the largest measure [-] */
  char element[96]; /* "FL strut rod on its top mount, ..." */
  double h_ok;      /* a step that keeps it within FR_STEP_MARGIN [s] */
} frStepWorst;
void fr_step_worst(const frVehicleModel *m, double h, double rate, frStepWorst *out);
/* The warning (log and json_t * array) where the worst measure is above the margin. */
void fr_step_warn(const frVehicleModel *m, double h, double rate, void *warnings);
/* The run-in's quiet test: on the flat road before the first feature, over the run-in's
 * second half, the rms of the measurement points' vertical acceleration at the step's
 * Nyquist rate above FR_QUIET_NYQ fails the run (a settled vehicle rings there only when the
 * step is beyond an element's bound: 1e-4 m/s^2 at 0.5 ms on the sedan, 0.04-1.2 from
 * 1/650 s). Fewer than FR_QUIET_MIN_STEPS flat steps: no test. */
#define FR_QUIET_NYQ 0.005     /* [m/s^2] */
#define FR_QUIET_MIN_STEPS 100 /* steps */
typedef struct frQuiet {
  double h, t_from;                          /* step [s]; the test's start [s] */
  double vz[FR_POINT_MAX], az[FR_POINT_MAX]; /* vertical velocity and acceleration */
  double sum2[FR_POINT_MAX];                 /* sum of the squared Nyquist part [m^2/s^4] */
  long n;                                    /* steps summed */
  int primed, off_flat;                      /* steps seen (up to 2); a wheel left the flat */
} frQuiet;
/* summary.json's check_step object (json_t *) of results with has_check. */
void *fr_check_json(const frRunResults *res);
void fr_quiet_init(frQuiet *q, double h, double run_in);
void fr_quiet_step(frQuiet *q, const frVehicle *v, double t);
/* At the end of the run-in: FR_ERR_DIVERGED naming the point, the element and a step. */
frStatus fr_quiet_check(const frQuiet *q, const frVehicle *v, double rate, frError *err);

#endif
