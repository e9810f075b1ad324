/* Reading a scenario file: the vehicle it names, speed, recorded duration, the road features,
 * solver (step, settling, run-in), driver gains and output settings. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/config.h"
#include "flexride/metrics.h"
#include "sim_internal.h"
#include "sim_rig.h"
#include "vehicle_internal.h"

/* Settling at rest: at most 10 min (a model that needs longer does not come to rest, and each
 * simulated second costs 1/dt steps before anything is recorded); run-in at speed: at most
 * 1 min (the default 1 s lets the speed controller settle; more only delays the record). */
#define FR_SCN_SETTLE_MAX ((frBound){0.0, 600.0, 1, 0}) /* (0, 600] s */
#define FR_SCN_RUN_IN FR_BOUND_RANGE(0.0, 60.0)         /* [0, 60] s */

static frStatus fr_scenario_solver(frCfg root, frScenario *s, frError *err) {
  frCfg m;
  frStatus st;
  if ((st = fr_cfg_map(root, "solver", FR_OPTIONAL, &m, err))) return st;
  if (fr_cfg_is_null(m)) return FR_OK;
  if ((st = fr_cfg_real(m, "dt", FR_OPTIONAL, FR_BOUND_RANGE(1e-6, 0.01), &s->dt, err)) ||
      (st = fr_cfg_real(m, "settle_max", FR_OPTIONAL, FR_SCN_SETTLE_MAX, &s->settle_max, err)) ||
      (st = fr_cfg_real(m, "settle_tol", FR_OPTIONAL, FR_BOUND_POS, &s->settle_tol, err)) ||
      (st = fr_cfg_real(m, "run_in", FR_OPTIONAL, FR_SCN_RUN_IN, &s->run_in, err)) ||
      (st = fr_cfg_bool(m, "check_step", FR_OPTIONAL, &s->check_step, err)))
    return st;
  static const char *const settle[] = {"static", "dynamic", NULL};
  return fr_cfg_choice(m, "settle", FR_OPTIONAL, settle, &s->settle_dynamic, err);
}

/* output.channels: a list of channel names and groups (checked against the vehicle's
 * channels when the run is built); absent: every channel, and nothing is recorded. */
static frStatus fr_scenario_channels(frCfg m, frScenario *s, frError *err) {
  if (fr_cfg_is_null(m) || !fr_cfg_has(m, "channels")) return FR_OK;
  frCfg seq;
  size_t n = 0;
  frStatus st = fr_cfg_seq(m, "channels", FR_OPTIONAL, &seq, &n, err);
  if (st != FR_OK) return st;
  char at[1024];
  fr_cfg_mark(m, "channels", at, sizeof at);
  snprintf(s->channels_at, sizeof s->channels_at, "%s: output.channels", at);
  if (n == 0)
    return fr_cfg_error(m, "channels", err,
                        "expected a list of channel names or groups (all, time, motion, points, "
                        "seats, knuckles, wheels, struts, tires, road), found an empty list");
  s->channels = calloc(n, sizeof *s->channels);
  if (!s->channels) return fr_error_set(err, FR_ERR_NOMEM, "output.channels: out of memory");
  s->nchan = n;
  for (size_t i = 0; i < n && st == FR_OK; i++)
    st = fr_cfg_item_string(seq, i, s->channels[i], sizeof s->channels[i], err);
  return st;
}

static frStatus fr_scenario_output(frCfg root, frScenario *s, frError *err) {
  frCfg m;
  frStatus st;
  if ((st = fr_cfg_map(root, "output", FR_OPTIONAL, &m, err))) return st;
  if (!fr_cfg_is_null(m)) {
    if ((st = fr_cfg_real(m, "rate", FR_OPTIONAL, FR_BOUND_RANGE(10, 1e6), &s->rate, err)) ||
        (st = fr_cfg_real(m, "rmsi_window", FR_OPTIONAL, FR_BOUND_POS, &s->rmsi_window, err)) ||
        (st = fr_cfg_bool(m, "plots", FR_OPTIONAL, &s->plots, err)) ||
        (st = fr_cfg_has(m, "road_vtk") ? fr_cfg_bool(m, "road_vtk", FR_OPTIONAL, &s->road_vtk, err)
                                        : FR_OK) ||
        (st = fr_scenario_channels(m, s, err)))
      return st;
  }
  if (!(s->rmsi_window < s->duration))
    return fr_cfg_error(fr_cfg_is_null(m) ? root : m,
                        fr_cfg_is_null(m) ? "duration" : "rmsi_window", err,
                        "expected a window shorter than the record duration %g s, found %g",
                        s->duration, s->rmsi_window);
  /* the seats' metrics: Wd for x and y, Wk for z */
  double fs_min = fmax(fr_weighting_rate_min(FR_W_K), fr_weighting_rate_min(FR_W_D));
  if (s->rate < fs_min)
    return fr_cfg_error(m, "rate", err,
                        "expected a rate of at least %g Hz (the Wk and Wd weightings' band ends "
                        "at %g Hz, carried up to %g of the rate), found %g Hz",
                        fs_min, fr_weighting_band_hi(FR_W_K), FR_W_BAND_FS, s->rate);
  double k = 1.0 / (s->rate * s->dt);
  if (fabs(k - round(k)) > 1e-6 || round(k) < 1.0)
    return fr_cfg_error(
        fr_cfg_is_null(m) ? root : m, fr_cfg_is_null(m) ? NULL : "rate", err,
        "expected a sample rate that divides the step rate 1/dt = %g Hz, found %g Hz", 1.0 / s->dt,
        s->rate);
  return FR_OK;
}

/* body.scale_E / body.scale_section: {GROUP: factor, ...}, each factor > 0 and finite; the
 * groups are checked against the deck when the case is loaded. */
static frStatus fr_scenario_scales(frCfg m, const char *key, frScnScale *out, size_t *n,
                                   frError *err) {
  frCfg g;
  frStatus st = fr_cfg_map(m, key, FR_OPTIONAL, &g, err);
  if (st != FR_OK || fr_cfg_is_null(g)) return st;
  size_t k = fr_cfg_size(g);
  if (k == 0)
    return fr_cfg_error(m, key, err,
                        "expected element groups of the body model and their factors "
                        "({GROUP: factor, ...}), found an empty mapping");
  if (k > FR_SCN_BODY_SCALES)
    return fr_cfg_error(m, key, err, "expected at most %d element groups, found %zu",
                        FR_SCN_BODY_SCALES, k);
  for (size_t i = 0; i < k && st == FR_OK; i++) {
    if (!fr_cfg_key_at(g, i, out[i].group, sizeof out[i].group))
      return fr_cfg_error(m, key, err, "expected group names of at most %zu characters",
                          sizeof out[i].group - 1);
    fr_cfg_mark(g, out[i].group, out[i].at, sizeof out[i].at);
    st = fr_cfg_real(g, out[i].group, FR_REQUIRED, FR_BOUND_POS, &out[i].factor, err);
  }
  *n = k;
  return st;
}

/* body: type rigid | flexible, modes, residual, residual_blocks, damping default | model,
 * stiffness_scale,
 * method exact | cvode, scale_E and scale_section (a body variant). */
static frStatus fr_scenario_body(frCfg root, frScenario *s, frError *err) {
  static const char *const types[] = {"rigid", "flexible", NULL};
  static const char *const damping[] = {"default", "model", NULL};
  static const char *const methods[] = {"exact", "cvode", NULL};
  frScnBody *b = &s->body;
  frCfg m;
  frStatus st = fr_cfg_map(root, "body", FR_OPTIONAL, &m, err);
  if (st != FR_OK) return st;
  if (fr_cfg_is_null(m)) {
    fr_cfg_mark(root, NULL, b->at_type, sizeof b->at_type);
    return FR_OK;
  }
  fr_cfg_mark(m, "type", b->at_type, sizeof b->at_type);
  fr_cfg_mark(m, "modes", b->at_modes, sizeof b->at_modes);
  fr_cfg_mark(m, "residual", b->at_residual, sizeof b->at_residual);
  if ((st = fr_cfg_choice(m, "type", FR_OPTIONAL, types, &b->flexible, err)) ||
      (st = fr_cfg_int(m, "modes", FR_OPTIONAL, 1, 10000, &b->modes, err)) ||
      (st = fr_cfg_bool(m, "residual", FR_OPTIONAL, &b->residual, err)) ||
      (st = fr_cfg_int(m, "residual_blocks", FR_OPTIONAL, 1, 4, &b->residual_blocks, err)) ||
      (st = fr_cfg_choice(m, "damping", FR_OPTIONAL, damping, &b->damping, err)) ||
      (st = fr_cfg_real(m, "stiffness_scale", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, 1e6),
                        &b->stiffness_scale, err)) ||
      (st = fr_cfg_choice(m, "method", FR_OPTIONAL, methods, &b->method, err)) ||
      (st = fr_scenario_scales(m, "scale_E", b->scale_E, &b->nscale_E, err)) ||
      (st = fr_scenario_scales(m, "scale_section", b->scale_section, &b->nscale_section, err)))
    return st;
  return FR_OK;
}

static frStatus fr_scenario_doc(frDoc *doc, frScenario *s, frError *err) {
  frCfg root = fr_doc_root(doc), m, seq;
  frStatus st;
  double kph = 40.0;
  size_t n = 0;
  int rig = fr_cfg_has(root, "rig"); /* the four-poster rig: speed 0, duration its input's */
  frNeed need = rig ? FR_OPTIONAL : FR_REQUIRED;
  if ((st = fr_cfg_expect_kind(root, "vehicle", "scenario", err)) ||
      (st = fr_cfg_file(root, "vehicle", FR_REQUIRED, s->vehicle_path, sizeof s->vehicle_path,
                        err)) ||
      (st = fr_rig_read(root, s, err)) ||
      (st = fr_cfg_real(root, "speed", need, FR_BOUND_RANGE(0.1, 300), &kph, err)) ||
      (st = fr_cfg_real(root, "duration", need, FR_BOUND_RANGE(0.01, 3600), &s->duration, err)) ||
      (st = fr_cfg_real(root, "x_start", FR_OPTIONAL, FR_BOUND_ANY, &s->x_start, err)) ||
      (st = fr_cfg_real(root, "damper_scale", FR_OPTIONAL, FR_BOUND_NONNEG, &s->damper_scale, err)))
    return st;
  /* a road that varies across the tread: the tires' slices for it (tire_slices.c) */
  if (fr_cfg_has(root, "tire_slices") &&
      (st = fr_cfg_int(root, "tire_slices", FR_REQUIRED, 1, FR_TIRE_SLICES_MAX, &s->tire_slices,
                       err)))
    return st;
  s->speed = rig ? 0.0 : kph / 3.6;
  if ((st = fr_cfg_seq(root, "road", FR_REQUIRED, &seq, &n, err))) return st;
  if (n == 0)
    return fr_cfg_error(root, "road", err,
                        "expected at least one feature ({type: flat} for a level road), found "
                        "an empty list");
  if (n > FR_SCN_FEATURES)
    return fr_cfg_error(root, "road", err, "expected at most %d features, found %zu",
                        FR_SCN_FEATURES, n);
  s->nfeat = n;
  if ((st = fr_road_features_read(seq, n, s->feat, err))) return st;
  if ((st = fr_scenario_solver(root, s, err)) || (st = fr_scenario_body(root, s, err))) return st;
  if ((st = fr_cfg_map(root, "driver", FR_OPTIONAL, &m, err))) return st;
  if (!fr_cfg_is_null(m) &&
      ((st = fr_cfg_real(m, "kp", FR_OPTIONAL, FR_BOUND_NONNEG, &s->kp, err)) ||
       (st = fr_cfg_real(m, "ki", FR_OPTIONAL, FR_BOUND_NONNEG, &s->ki, err))))
    return st;
  if ((st = fr_scenario_output(root, s, err))) return st;
  return fr_rig_finish(root, s, err);
}

/* Obstacles the front axle reaches during the run-in or not before the record ends (each
 * located feature at its position: a bar's centre line, the others' x). */
static void fr_scenario_warn(frScenario *s) {
  s->warnings = json_array();
  double x0 = s->x_start + s->speed * s->run_in, x1 = x0 + s->speed * s->duration;
  for (size_t i = 0; i < s->nfeat; i++) {
    const frRoadFeatureOps *o = s->feat[i].ops;
    double x;
    if (!fr_road_feature_position(&s->feat[i], &x) || (x >= x0 && x <= x1)) continue;
    char msg[256];
    if (x < x0)
      snprintf(msg, sizeof msg,
               "road.%zu (%s) at x = %g m is passed during the run-in: the front axle is at "
               "x = %g m when recording starts",
               i, o->name, x, x0);
    else
      snprintf(msg, sizeof msg,
               "road.%zu (%s) at x = %g m is not reached within the record: the front axle is "
               "at x = %g m when recording ends",
               i, o->name, x, x1);
    fr_log(FR_LOG_WARNING, "%s", msg);
    json_array_append_new(s->warnings, json_string(msg));
  }
}

frStatus fr_scenario_load(const char *path, const char *const *overrides, frScenario *s,
                          frError *err) {
  memset(s, 0, sizeof *s);
  snprintf(s->path, sizeof s->path, "%s", path);
  s->dt = 2.5e-4, s->settle_max = 20.0, s->settle_tol = 1e-4, s->run_in = 1.0, s->rate = 2000.0;
  s->rmsi_window = 0.04, s->kp = 400.0, s->ki = 2000.0, s->damper_scale = 1.0, s->plots = 1;
  s->body.modes = 20, s->body.residual = 1, s->body.stiffness_scale = 1.0;
  s->body.residual_blocks = 2;
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(path, &doc, err);
  for (size_t i = 0; st == FR_OK && overrides && overrides[i]; i++)
    st = fr_doc_set(doc, overrides[i], err);
  if (st == FR_OK) st = fr_scenario_doc(doc, s, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  if (st == FR_OK) s->resolved = fr_doc_resolved_json(doc);
  if (st == FR_OK) fr_scenario_warn(s);
  fr_doc_free(doc);
  if (st != FR_OK) fr_scenario_free(s);
  return st;
}

void fr_scenario_free(frScenario *s) {
  fr_road_specs_free(s->feat, s->nfeat);
  fr_rig_free(s->rig);
  s->rig = NULL;
  if (s->resolved) json_decref(s->resolved);
  if (s->warnings) json_decref(s->warnings);
  s->resolved = s->warnings = NULL;
  s->nfeat = 0;
  free(s->channels);
  s->channels = NULL;
  s->nchan = 0;
}
