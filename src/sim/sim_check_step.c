/* solver.check_step: the run repeated at half the step and the largest change of every
 * comfort value (the seat metrics of summary.json) reported, warned above 1 %. The step is
 * first order, so the step's own error is about twice the change. */
#include <jansson.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"

static const struct {
  const char *name;
  size_t off;
} fr_check_metric[FR_CHECK_METRICS] = {
    {"rmsi_peak", offsetof(frChannelMetrics, rmsi_peak)},
    {"rmsi_mean", offsetof(frChannelMetrics, rmsi_mean)},
    {"a_w", offsetof(frChannelMetrics, a_w)},
    {"vdv", offsetof(frChannelMetrics, vdv)},
    {"mtvv", offsetof(frChannelMetrics, mtvv)},
    {"mtvv_exp", offsetof(frChannelMetrics, mtvv_exp)},
    {"crest_factor", offsetof(frChannelMetrics, crest_factor)},
    {"peak", offsetof(frChannelMetrics, peak)},
};

static double fr_check_value(const frRunResults *r, size_t p, int k, int j) {
  return *(const double *)((const char *)&r->point[p].axis[k] + fr_check_metric[j].off);
}

/* The largest of metric j over the points and directions. */
static double fr_check_big(const frRunResults *r, int j) {
  double big = 0.0;
  for (size_t p = 0; p < r->npoint; p++)
    for (int k = 0; k < 3; k++)
      big = fmax(big, fabs(fr_check_value(r, p, k, j)));
  return big;
}

/* The largest relative change of metric j from r to h (the halved run), where the metric and
 * the signal's a_w (a ratio such as the crest factor of noise means nothing) are above the
 * floor. */
static void fr_check_metric_change(const frRunResults *r, const frRunResults *h, int j,
                                   frStepChange *out) {
  double big = fr_check_big(r, j), big_aw = fr_check_big(r, 2);
  memset(out, 0, sizeof *out);
  out->metric = fr_check_metric[j].name;
  for (size_t p = 0; p < r->npoint && p < h->npoint; p++)
    for (int k = 0; k < 3; k++) {
      double a = fr_check_value(r, p, k, j), b = fr_check_value(h, p, k, j);
      if (!(fabs(a) > FR_CHECK_FLOOR * big) ||
          !(fabs(fr_check_value(r, p, k, 2)) > FR_CHECK_FLOOR * big_aw))
        continue;
      double d = b / a - 1.0;
      if (fabs(d) <= fabs(out->change) && out->point[0]) continue;
      out->change = d, out->axis = k;
      snprintf(out->point, sizeof out->point, "%s", r->point[p].name);
    }
}

static frStatus fr_check_warn(frRunResults *res, const frStepChange *c, frError *err) {
  static const char ax[3] = {'x', 'y', 'z'};
  char msg[512];
  snprintf(msg, sizeof msg,
           "solver.check_step: %s changes by %+.3g %% at %s %c when the step is halved to %.6g s "
           "(warned above %g %%): the step's own error is about twice that; use a smaller "
           "solver.dt",
           c->metric, 100.0 * c->change, c->point, ax[c->axis], res->check_dt,
           100.0 * FR_CHECK_WARN);
  fr_log(FR_LOG_WARNING, "%s", msg);
  char **w = realloc(res->warning, (res->nwarn + 1) * sizeof *w);
  if (!w) return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  res->warning = w;
  if (!(w[res->nwarn] = strdup(msg))) return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  res->nwarn++;
  return FR_OK;
}

/* The run of case h to its results (no files). */
static frStatus fr_check_run(const frCase *h, frRunResults **out, frError *err) {
  frRun *r = NULL;
  frStatus st = fr_run_make(h, NULL, &r, err);
  if (st == FR_OK) st = fr_run_go(r, NULL, NULL, err);
  if (st == FR_OK) st = fr_run_results(r, out, err);
  if (st == FR_OK && !(*out)->has_metrics)
    st = fr_error_set(err, FR_ERR_NUMERIC, "the record has no metrics");
  fr_run_free(r);
  return st;
}

frStatus fr_run_check_step(const frCase *c, const char *const *overrides, frRunResults *res,
                           frError *err) {
  if (!c->s.check_step || res->status != FR_OK || !res->has_metrics) return FR_OK;
  size_t n = 0;
  while (overrides && overrides[n])
    n++;
  const char **ov = malloc((n + 3) * sizeof *ov);
  if (!ov) return fr_error_set(err, FR_ERR_NOMEM, "solver.check_step: out of memory");
  char dt[64];
  snprintf(dt, sizeof dt, "solver.dt=%.17g", 0.5 * c->s.dt);
  for (size_t i = 0; i < n; i++)
    ov[i] = overrides[i];
  ov[n] = dt, ov[n + 1] = "solver.check_step=false", ov[n + 2] = NULL;
  frCase *h = NULL;
  frRunResults *hr = NULL;
  frError e;
  fr_error_clear(&e);
  frStatus st = fr_case_load_with(c->s.path, ov, &c->s.host, &h, &e);
  if (st == FR_OK) st = fr_check_run(h, &hr, &e);
  free(ov);
  if (st != FR_OK) {
    fr_error_set(err, st, "solver.check_step: the run at half the step (%.6g s): %s", 0.5 * c->s.dt,
                 e.msg);
  } else {
    res->has_check = 1, res->check_dt = 0.5 * c->s.dt;
    for (int j = 0; j < FR_CHECK_METRICS; j++)
      fr_check_metric_change(res, hr, j, &res->check[j]);
    for (int j = 0; j < FR_CHECK_METRICS && st == FR_OK; j++)
      if (fabs(res->check[j].change) > FR_CHECK_WARN) st = fr_check_warn(res, &res->check[j], err);
  }
  fr_run_results_free(hr);
  fr_case_free(h);
  return st;
}

void *fr_check_json(const frRunResults *res) {
  static const char *const ax[3] = {"x", "y", "z"};
  json_t *j = json_object(), *ch = json_object();
  json_object_set_new(j, "dt_half", json_real(res->check_dt));
  json_object_set_new(j, "warn_above", json_real(FR_CHECK_WARN));
  json_object_set_new(j, "floor", json_real(FR_CHECK_FLOOR));
  for (int i = 0; i < FR_CHECK_METRICS; i++) {
    const frStepChange *c = &res->check[i];
    json_object_set_new(
        ch, c->metric,
        json_pack("{s:f,s:s,s:s}", "change", c->change, "point", c->point, "dir", ax[c->axis]));
  }
  json_object_set_new(j, "largest_change", ch);
  return j;
}
