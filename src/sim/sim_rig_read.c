/* Reading a scenario's rig: section (the four-poster rig): one input (sweep, dwell, random or
 * a drive file), the posts' phasing and the H1 estimator's settings; the checks that need
 * the output rate (every input frequency below its Nyquist rate) once the output is read. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"
#include "sim_rig.h"

#define FR_RIG_RUN_IN 0.1 /* default run-in at rest before the record [s] (the quiet test) */
#define FR_RIG_F_MAX 1e4  /* an upper bound on any input frequency [Hz] */

static frStatus fr_rig_sweep(frCfg m, frRigSpec *r, frError *err) {
  static const char *const spacing[] = {"linear", "log", NULL};
  frStatus st;
  r->log = 1;
  if ((st = fr_cfg_real(m, "amplitude", FR_REQUIRED, FR_BOUND_POS, &r->amplitude, err)) ||
      (st = fr_cfg_real(m, "f0", FR_REQUIRED, FR_BOUND_RANGE(1e-3, FR_RIG_F_MAX), &r->f0, err)) ||
      (st = fr_cfg_real(m, "f1", FR_REQUIRED, FR_BOUND_RANGE(1e-3, FR_RIG_F_MAX), &r->f1, err)) ||
      (st = fr_cfg_choice(m, "spacing", FR_OPTIONAL, spacing, &r->log, err)))
    return st;
  if (!(r->f1 > r->f0))
    return fr_cfg_error(m, "f1", err, "expected an end frequency above f0 = %g Hz, found %g Hz",
                        r->f0, r->f1);
  int has_rate = fr_cfg_has(m, "rate"), has_dur = fr_cfg_has(m, "duration");
  if (has_rate == has_dur)
    return fr_cfg_error(m, NULL, err, "expected one of rate (%s) and duration [s], found %s",
                        r->log ? "octaves per minute" : "Hz per second",
                        has_rate ? "both" : "neither");
  if (has_dur)
    return fr_cfg_real(m, "duration", FR_REQUIRED, FR_BOUND_RANGE(0.01, 3600), &r->duration, err);
  double rate = 0.0;
  if ((st = fr_cfg_real(m, "rate", FR_REQUIRED, FR_BOUND_POS, &rate, err))) return st;
  r->duration = r->log ? 60.0 * log2(r->f1 / r->f0) / rate : (r->f1 - r->f0) / rate;
  if (r->duration > 3600.0)
    return fr_cfg_error(m, "rate", err,
                        "expected a sweep of at most 3600 s, found %g s at this rate", r->duration);
  return FR_OK;
}

static frStatus fr_rig_dwell(frCfg m, frRigSpec *r, frError *err) {
  frStatus st;
  r->ramp = 2.0;
  if ((st = fr_cfg_real(m, "amplitude", FR_REQUIRED, FR_BOUND_POS, &r->amplitude, err)) ||
      (st = fr_cfg_real(m, "frequency", FR_REQUIRED, FR_BOUND_RANGE(1e-3, FR_RIG_F_MAX), &r->freq,
                        err)) ||
      (st = fr_cfg_real(m, "ramp", FR_OPTIONAL, FR_BOUND_RANGE(0.0, 1e4), &r->ramp, err)))
    return st;
  int has_cyc = fr_cfg_has(m, "cycles"), has_dur = fr_cfg_has(m, "duration");
  if (has_cyc == has_dur)
    return fr_cfg_error(m, NULL, err, "expected one of cycles and duration [s], found %s",
                        has_cyc ? "both" : "neither");
  if (has_dur)
    return fr_cfg_real(m, "duration", FR_REQUIRED, FR_BOUND_RANGE(0.01, 3600), &r->duration, err);
  double cycles = 0.0;
  if ((st = fr_cfg_real(m, "cycles", FR_REQUIRED, FR_BOUND_RANGE(1.0, 1e6), &cycles, err)))
    return st;
  r->duration = cycles / r->freq;
  if (r->duration > 3600.0)
    return fr_cfg_error(m, "cycles", err, "expected a dwell of at most 3600 s, found %g s",
                        r->duration);
  return FR_OK;
}

/* random: band f0..f1 [Hz], duration, seed; rms [m] (white) or class A-H with speed [km/h]
 * (ISO 8608 at a virtual speed). */
static frStatus fr_rig_random(frCfg m, frRigSpec *r, frError *err) {
  static const char *const classes[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};
  frStatus st;
  r->seed = 1, r->f0 = 0.5, r->f1 = 30.0, r->iso_class = -1;
  if ((st = fr_cfg_real(m, "f0", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, FR_RIG_F_MAX), &r->f0, err)) ||
      (st = fr_cfg_real(m, "f1", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, FR_RIG_F_MAX), &r->f1, err)) ||
      (st = fr_cfg_real(m, "duration", FR_REQUIRED, FR_BOUND_RANGE(0.01, 3600), &r->duration,
                        err)) ||
      (st = fr_cfg_int(m, "seed", FR_OPTIONAL, 0, 2147483647L, &r->seed, err)))
    return st;
  if (!(r->f1 > r->f0))
    return fr_cfg_error(m, "f1", err, "expected a band's top above f0 = %g Hz, found %g Hz", r->f0,
                        r->f1);
  int has_rms = fr_cfg_has(m, "rms"), has_cls = fr_cfg_has(m, "class");
  if (has_rms == has_cls)
    return fr_cfg_error(m, NULL, err,
                        "expected one of rms [m] (band-limited white) and class (ISO 8608 A-H, "
                        "with speed [km/h]), found %s",
                        has_rms ? "both" : "neither");
  if (has_rms) return fr_cfg_real(m, "rms", FR_REQUIRED, FR_BOUND_POS, &r->rms, err);
  double kph = 0.0;
  int cls = 0;
  if ((st = fr_cfg_choice(m, "class", FR_REQUIRED, classes, &cls, err)) ||
      (st = fr_cfg_real(m, "speed", FR_REQUIRED, FR_BOUND_RANGE(0.1, 300), &kph, err)))
    return st;
  r->iso_class = cls, r->iso_speed = kph / 3.6;
  return FR_OK;
}

/* rig.transmissibility: {segment [s], overlap [-]} of the Welch H1 estimate. */
static frStatus fr_rig_h1_read(frCfg rig, frRigSpec *r, frError *err) {
  frCfg m;
  r->segment = 8.0, r->overlap = 0.75;
  frStatus st = fr_cfg_map(rig, "transmissibility", FR_OPTIONAL, &m, err);
  if (st != FR_OK || fr_cfg_is_null(m)) return st;
  if ((st = fr_cfg_real(m, "segment", FR_OPTIONAL, FR_BOUND_POS, &r->segment, err)) ||
      (st = fr_cfg_real(m, "overlap", FR_OPTIONAL, (frBound){0.0, 0.9, 0, 0}, &r->overlap, err)))
    return st;
  return FR_OK;
}

/* The one input of the section: its reader, and the key whose frequency must stay below the
 * output's Nyquist rate. */
static frStatus fr_rig_input(frCfg rig, frRigSpec *r, frError *err) {
  static const char *const names[] = {"sweep", "dwell", "random", "file"};
  int n = 0, which = -1;
  for (int i = 0; i < 4; i++)
    if (fr_cfg_has(rig, names[i])) n++, which = i;
  if (n != 1)
    return fr_cfg_error(rig, NULL, err,
                        "expected one input (sweep, dwell, random or file), found %d", n);
  r->input = (frRigInput)which;
  if (r->input == FR_RIG_FILE) {
    char at[1100];
    fr_cfg_mark(rig, "file", at, sizeof at);
    frStatus st = fr_cfg_file(rig, "file", FR_REQUIRED, r->file, sizeof r->file, err);
    return st == FR_OK ? fr_rig_drive_file(r, at, err) : st;
  }
  frCfg m;
  frStatus st = fr_cfg_map(rig, names[which], FR_REQUIRED, &m, err);
  if (st == FR_OK && fr_cfg_is_null(m))
    st = fr_cfg_error(rig, names[which], err, "expected the %s's keys, found none", names[which]);
  if (st != FR_OK) return st;
  r->in_map = m;
  static const char *const phasing[] = {"heave", "roll", "pitch", "warp", NULL};
  if ((st = fr_cfg_choice(rig, "phasing", FR_OPTIONAL, phasing, &r->phasing, err))) return st;
  if (r->input == FR_RIG_SWEEP) return fr_rig_sweep(m, r, err);
  if (r->input == FR_RIG_DWELL) return fr_rig_dwell(m, r, err);
  return fr_rig_random(m, r, err);
}

/* The scenario keys a rig replaces: refused where given. */
static frStatus fr_rig_keys(frCfg root, frError *err) {
  static const char *const keys[] = {"speed", "duration", "driver", "x_start"};
  static const char *const why[] = {
      "the vehicle stands at rest on the posts", "the rig's input sets the record's duration",
      "the rig runs without a driver (no drive torque)", "the vehicle stands at rest on the posts"};
  for (int i = 0; i < 4; i++)
    if (fr_cfg_has(root, keys[i]))
      return fr_cfg_error(root, keys[i], err,
                          "expected no %s in a scenario with a rig: section "
                          "(%s), found one",
                          keys[i], why[i]);
  return FR_OK;
}

frStatus fr_rig_read(frCfg root, frScenario *s, frError *err) {
  frCfg m;
  s->rig = NULL;
  frStatus st = fr_cfg_map(root, "rig", FR_OPTIONAL, &m, err);
  if (st != FR_OK || !fr_cfg_has(root, "rig")) return st;
  if (fr_cfg_is_null(m))
    return fr_cfg_error(root, "rig", err, "expected the rig's input, found none");
  if ((st = fr_rig_keys(root, err))) return st;
  frRigSpec *r = calloc(1, sizeof *r);
  if (!r) return fr_error_set(err, FR_ERR_NOMEM, "rig: out of memory");
  s->rig = r;
  r->rig_map = m;
  if ((st = fr_rig_input(m, r, err)) || (st = fr_rig_h1_read(m, r, err))) return st;
  s->speed = 0.0, s->duration = r->duration, s->kp = s->ki = 0.0, s->run_in = FR_RIG_RUN_IN;
  return FR_OK;
}

/* The road under the posts: flat features only. */
static frStatus fr_rig_road(frCfg root, const frScenario *s, frError *err) {
  for (size_t i = 0; i < s->nfeat; i++)
    if (strcmp(s->feat[i].ops->name, "flat"))
      return fr_cfg_error(root, "road", err,
                          "expected a flat road under the posts ({type: flat}), found road.%zu "
                          "of type %s",
                          i, s->feat[i].ops->name);
  return FR_OK;
}

frStatus fr_rig_finish(frCfg root, frScenario *s, frError *err) {
  frRigSpec *r = s->rig;
  if (!r) return FR_OK;
  frStatus st = fr_rig_road(root, s, err);
  if (st != FR_OK) return st;
  double nyq = 0.5 * s->rate, top = r->input == FR_RIG_DWELL ? r->freq : r->f1;
  const char *key = r->input == FR_RIG_DWELL ? "frequency" : "f1";
  if (r->input != FR_RIG_FILE && !(top < nyq))
    return fr_cfg_error(r->in_map, key, err,
                        "expected a frequency below the output's Nyquist rate %g Hz (output.rate "
                        "%g Hz), found %g Hz",
                        nyq, s->rate, top);
  if (r->input == FR_RIG_SWEEP) {
    r->lead = r->tail = 0.5 * r->segment;
    s->duration += r->lead + r->tail;
  }
  if (!(r->segment <= s->duration))
    return fr_cfg_error(r->rig_map, "transmissibility", err,
                        "expected an H1 segment (rig.transmissibility.segment, default 8 s) of "
                        "at most the record's %g s, found %g s",
                        s->duration, r->segment);
  return fr_rig_drive_make(r, s->rate, err);
}

void fr_rig_free(frRigSpec *r) {
  if (!r) return;
  for (int c = 0; c < FR_RIG_POSTS; c++)
    free(r->drive.z[c]), free(r->drive.vz[c]);
  free(r);
}
