/* The four-poster rig (flexride/rig.h): the rig: section of a scenario, the posts' drive
 * (their displacement and rate per corner on the output grid), and the rig run's pieces. */
#ifndef FLEXRIDE_SIM_RIG_H
#define FLEXRIDE_SIM_RIG_H

#include "flexride/config.h"
#include "flexride/rig.h"
#include "flexride/run.h"

struct frScenario;

typedef enum frRigInput {
  FR_RIG_SWEEP,  /* sine sweep, log or linear in frequency */
  FR_RIG_DWELL,  /* sine at one frequency */
  FR_RIG_RANDOM, /* band-limited white, or ISO 8608 at a virtual speed */
  FR_RIG_FILE    /* a drive file, one column per post */
} frRigInput;

/* The posts' displacement z(t) and rate, per corner, sampled every dt from t = 0 to
 * (n - 1) dt; between samples cubic Hermite, before 0 and after the end at rest (z = 0 and
 * the last sample). */
typedef struct frRigDrive {
  size_t n;                 /* samples */
  double dt;                /* [s] */
  double *z[FR_RIG_POSTS];  /* displacement [m] (n each) */
  double *vz[FR_RIG_POSTS]; /* rate [m/s] (n each) */
} frRigDrive;

typedef struct frRigSpec {
  frRigInput input;
  int phasing;             /* FR_RIG_HEAVE ... (not for a drive file) */
  double amplitude;        /* sweep, dwell: displacement amplitude [m] */
  double f0, f1;           /* sweep: start and end; random: the band [Hz] */
  double freq;             /* dwell [Hz] */
  int log;                 /* sweep: 1 log (octaves per minute), 0 linear */
  double ramp;             /* dwell: raised-cosine ramp-in [cycles] */
  double rms;              /* random white: displacement rms [m] */
  int iso_class;           /* random: -1 white, else ISO 8608 class A = 0 ... H = 7 */
  double iso_speed;        /* random ISO: the virtual speed [m/s] */
  long seed;               /* random: the phases' seed */
  double duration;         /* the input's duration [s] */
  double lead, tail;       /* a sweep's rest before and after it in the record (half an H1
                              segment each, so that the window's centre passes its ends) [s] */
  char file[1024];         /* drive file */
  double segment, overlap; /* H1: Welch segment [s] and overlap [-] */
  frRigDrive drive;        /* built by fr_rig_finish (a drive file's by fr_rig_read) */
  frCfg rig_map, in_map;   /* the section and its input's mapping, for messages while the
                              scenario is read (not valid afterwards) */
} frRigSpec;

/* The scenario's rig: section into s->rig (NULL where it has none); sets s->speed 0, the
 * record's duration from the input, the driver off. Errors at file:line:col. */
frStatus fr_rig_read(frCfg root, struct frScenario *s, frError *err);
/* After the output section: the road flat, every input frequency below the output's Nyquist
 * rate, the H1 segment within the record; the posts' drive built. */
frStatus fr_rig_finish(frCfg root, struct frScenario *s, frError *err);
void fr_rig_free(frRigSpec *r);
/* The posts' drive of an input read (fr_rig_read calls it). */
frStatus fr_rig_drive_make(frRigSpec *r, double rate, frError *err);
/* A drive file (CSV time,fl,fr,rl,rr, uniform time from 0) into r->drive; errors name the
 * file, line and column. at: "file:line:col" of the rig.file key. */
frStatus fr_rig_drive_file(frRigSpec *r, const char *at, frError *err);
/* Post c's displacement and rate at time t [s]. */
void fr_rig_post(const frRigDrive *d, int c, double t, double *z, double *vz);

#endif
