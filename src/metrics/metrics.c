/* Ride-comfort metrics of a sampled channel: weighted RMS, running RMS (linear and
 * exponential, ISO 2631-1 6.3), MTVV, VDV, crest factor, the paper's RMSI (Eq. 10), the total
 * value with k-factors (ISO 2631-1 Eq. 9), the Annex C comfort bands, metrics over part of a
 * record and the ISO 2631-1 6.3 checks of the basic method. */
#include <math.h>
#include <stdlib.h>

#include "flexbody/fb_signal.h"
#include "flexride/metrics.h"

#define FR_RMSI_DEFAULT_S 0.04
#define FR_RUNNING_TAU_S 1.0

double fr_rms(const double *a, size_t n) {
  if (n == 0) return 0.0;
  double s = 0;
  for (size_t i = 0; i < n; i++)
    s += a[i] * a[i];
  return sqrt(s / (double)n);
}

/* VDV = [integral a^4 dt]^(1/4) (ISO 2631-1 Eq. 5), rectangle rule, record length n/fs. */
double fr_vdv(const double *a, size_t n, double fs) {
  double s = 0;
  for (size_t i = 0; i < n; i++) {
    double a2 = a[i] * a[i];
    s += a2 * a2;
  }
  return pow(s / fs, 0.25);
}

static frStatus fr_check_signal(const double *a, size_t n, double fs, frError *err) {
  if (!(fs > 0) || !isfinite(fs))
    return fr_error_set(err, FR_ERR_INPUT, "metrics: expected a sampling rate > 0 Hz, found %g",
                        fs);
  if (n < 2)
    return fr_error_set(err, FR_ERR_INPUT, "metrics: expected at least 2 samples, found %zu", n);
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(a[i]))
      return fr_error_set(err, FR_ERR_INPUT, "metrics: sample %zu (t = %g s) is not finite", i,
                          (double)i / fs);
    if (!(fabs(a[i]) < FR_METRICS_MAX_ABS)) /* its fourth power's sums would overflow */
      return fr_error_set(err, FR_ERR_INPUT,
                          "metrics: sample %zu (t = %g s): expected |a| < %g, found %.6g", i,
                          (double)i / fs, FR_METRICS_MAX_ABS, a[i]);
  }
  return FR_OK;
}

/* Compensated prefix sums p[0..n] of a^2 (p[0] = 0). */
static void fr_prefix_sq(const double *a, size_t n, double *p) {
  double s = 0, c = 0;
  p[0] = 0;
  for (size_t i = 0; i < n; i++) {
    double y = a[i] * a[i] - c, t = s + y;
    c = (t - s) - y;
    s = t;
    p[i + 1] = s;
  }
}

/* Linear running RMS (ISO 2631-1 Eq. 2 with a trailing rectangular window of length tau):
 * the signal is taken as zero before the record, so the sum is always divided by the full
 * window of round(tau fs) samples. */
frStatus fr_running_rms_linear(const double *a, size_t n, double fs, double tau, double *out,
                               frError *err) {
  if (!(fs > 0) || !(tau > 0))
    return fr_error_set(err, FR_ERR_INPUT, "running RMS: expected fs > 0 and tau > 0, found %g, %g",
                        fs, tau);
  if (n == 0) return FR_OK;
  double *p = malloc((n + 1) * sizeof *p);
  if (!p) return fr_error_set(err, FR_ERR_NOMEM, "running RMS: out of memory");
  fr_prefix_sq(a, n, p);
  size_t win = (size_t)llround(tau * fs);
  if (win < 1) win = 1;
  for (size_t i = 0; i < n; i++) {
    size_t lo = i + 1 > win ? i + 1 - win : 0;
    double s = p[i + 1] - p[lo];
    out[i] = sqrt(s > 0 ? s / (double)win : 0.0);
  }
  free(p);
  return FR_OK;
}

/* Exponential running RMS (ISO 2631-1 Eq. 3): s_i = (1 - alpha) s_(i-1) + alpha a_i^2,
 * alpha = 1 - exp(-1 / (tau fs)), starting from rest. */
frStatus fr_running_rms_exp(const double *a, size_t n, double fs, double tau, double *out,
                            frError *err) {
  if (!(fs > 0) || !(tau > 0))
    return fr_error_set(err, FR_ERR_INPUT, "running RMS: expected fs > 0 and tau > 0, found %g, %g",
                        fs, tau);
  double alpha = -expm1(-1.0 / (tau * fs)), s = 0;
  for (size_t i = 0; i < n; i++) {
    s += alpha * (a[i] * a[i] - s);
    out[i] = sqrt(s);
  }
  return FR_OK;
}

/* RMSI (paper Eq. 10): the flexbody implementation, shared with the 1-D beam study. */
frStatus fr_rmsi(const double *a, size_t n, double fs, double window_s, double *rmsi,
                 frError *err) {
  fbError fe = {FB_OK, ""};
  if (fb_rmsi(a, n, 1, fs, window_s, rmsi, &fe) != FB_OK) return fr_error_from_fb(err, &fe);
  return FR_OK;
}

frStatus fr_metrics_weighted(const double *a, const double *aw, size_t n, double fs,
                             double rmsi_window_s, frChannelMetrics *out, frError *err) {
  frStatus st = fr_check_signal(a, n, fs, err);
  if (st == FR_OK && aw != a) st = fr_check_signal(aw, n, fs, err);
  if (st != FR_OK) return st;
  if (!(rmsi_window_s > 0)) rmsi_window_s = FR_RMSI_DEFAULT_S;
  double *buf = malloc(n * sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "metrics: out of memory for %zu samples", n);
  frChannelMetrics m = {0};
  m.a_w = fr_rms(aw, n);
  m.vdv = fr_vdv(aw, n, fs);
  double pk = 0, pkw = 0;
  for (size_t i = 0; i < n; i++) {
    pk = fmax(pk, fabs(a[i]));
    pkw = fmax(pkw, fabs(aw[i]));
  }
  m.peak = pk;
  m.crest_factor = m.a_w > 0 ? pkw / m.a_w : 0.0;
  st = fr_running_rms_linear(aw, n, fs, FR_RUNNING_TAU_S, buf, err);
  for (size_t i = 0; st == FR_OK && i < n; i++)
    m.mtvv = fmax(m.mtvv, buf[i]);
  if (st == FR_OK) st = fr_running_rms_exp(aw, n, fs, FR_RUNNING_TAU_S, buf, err);
  for (size_t i = 0; st == FR_OK && i < n; i++)
    m.mtvv_exp = fmax(m.mtvv_exp, buf[i]);
  if (st == FR_OK) st = fr_rmsi(a, n, fs, rmsi_window_s, buf, err);
  if (st == FR_OK) fb_rmsi_stats(buf, n, fs, rmsi_window_s, 0, &m.rmsi_peak, &m.rmsi_mean);
  m.comfort = fr_comfort_band(m.a_w);
  free(buf);
  if (st == FR_OK) *out = m;
  return st;
}

frStatus fr_metrics_channel(const double *a, size_t n, double fs, frWeighting w,
                            double rmsi_window_s, frChannelMetrics *out, frError *err) {
  frStatus st = fr_check_signal(a, n, fs, err);
  if (st != FR_OK) return st;
  double *aw = malloc(n * sizeof *aw);
  if (!aw) return fr_error_set(err, FR_ERR_NOMEM, "metrics: out of memory for %zu samples", n);
  st = fr_weighting_apply(w, a, n, fs, aw, err);
  if (st == FR_OK) st = fr_metrics_weighted(a, aw, n, fs, rmsi_window_s, out, err);
  free(aw);
  return st;
}

/* MTVV and RMSI of the part [i0, i1) from the record's histories h. */
static void fr_metrics_part_running(const frMetricsHistory *h, size_t n, double fs, size_t i0,
                                    size_t i1, double rmsi_window_s, frChannelMetrics *m) {
  m->mtvv = m->mtvv_exp = 0;
  for (size_t i = i0; i < i1; i++) {
    m->mtvv = fmax(m->mtvv, h->rms_lin[i]);
    m->mtvv_exp = fmax(m->mtvv_exp, h->rms_exp[i]);
  }
  /* RMSI over the samples of [i0, i1) whose window lies whole inside the record */
  size_t hw = (size_t)ceil(0.5 * rmsi_window_s * fs - 1e-9);
  size_t lo = i0 > hw ? i0 : hw, hi = i1 + hw <= n ? i1 : (n > hw ? n - hw : 0);
  if (hi <= lo) lo = i0, hi = i1;
  fb_rmsi_stats(h->rmsi + lo, hi - lo, fs, rmsi_window_s, 1, &m->rmsi_peak, &m->rmsi_mean);
}

frStatus fr_metrics_window(const double *a, const double *aw, size_t n, double fs, size_t i0,
                           size_t i1, double rmsi_window_s, const frMetricsHistory *hist,
                           frChannelMetrics *out, frError *err) {
  if (!(i0 < i1 && i1 <= n))
    return fr_error_set(err, FR_ERR_INPUT,
                        "metrics: expected a part [i0, i1) with i0 < i1 <= %zu, found [%zu, %zu)",
                        n, i0, i1);
  frChannelMetrics m;
  frStatus st = fr_metrics_weighted(a + i0, aw + i0, i1 - i0, fs, rmsi_window_s, &m, err);
  if (st == FR_OK && i1 - i0 < n) st = fr_check_signal(a, n, fs, err); /* the whole record */
  if (st == FR_OK && i1 - i0 < n && aw != a) st = fr_check_signal(aw, n, fs, err);
  if (st != FR_OK) return st;
  if (i1 - i0 == n) {
    *out = m;
    return FR_OK;
  }
  if (!(rmsi_window_s > 0)) rmsi_window_s = FR_RMSI_DEFAULT_S;
  double *buf = NULL;
  frMetricsHistory h = hist ? *hist : (frMetricsHistory){NULL, NULL, NULL};
  if (!hist) {
    buf = malloc(3 * n * sizeof *buf);
    if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "metrics: out of memory for %zu samples", n);
    st = fr_running_rms_linear(aw, n, fs, FR_RUNNING_TAU_S, buf, err);
    if (st == FR_OK) st = fr_running_rms_exp(aw, n, fs, FR_RUNNING_TAU_S, buf + n, err);
    if (st == FR_OK) st = fr_rmsi(a, n, fs, rmsi_window_s, buf + 2 * n, err);
    h = (frMetricsHistory){buf, buf + n, buf + 2 * n};
  }
  if (st == FR_OK) fr_metrics_part_running(&h, n, fs, i0, i1, rmsi_window_s, &m);
  free(buf);
  if (st == FR_OK) *out = m;
  return st;
}

frIsoCheck fr_metrics_iso_check(const frChannelMetrics *m, double duration_s) {
  frIsoCheck c = {0, 0, 0, 0, 0};
  if (!(m->a_w > 0)) return c;
  c.mtvv_ratio = m->mtvv / m->a_w;
  c.vdv_ratio = m->vdv / (m->a_w * pow(duration_s, 0.25));
  c.crest_high = m->crest_factor > FR_ISO_CREST_MAX;
  c.report_mtvv = c.mtvv_ratio > FR_ISO_MTVV_RATIO_MAX;
  c.report_vdv = c.vdv_ratio > FR_ISO_VDV_RATIO_MAX;
  return c;
}

double fr_total_value(const double aw[3], const double k[3]) {
  double s = 0;
  for (int i = 0; i < 3; i++)
    s += k[i] * k[i] * aw[i] * aw[i];
  return sqrt(s);
}

/* ISO 2631-1 Annex C: the bands overlap; where two apply, both are named. */
const char *fr_comfort_band(double a) {
  static const struct {
    double lo;
    const char *text;
  } bands[] = {
      {2.5, "extremely uncomfortable"},
      {2.0, "very uncomfortable / extremely uncomfortable"},
      {1.6, "very uncomfortable"},
      {1.25, "uncomfortable / very uncomfortable"},
      {1.0, "uncomfortable"},
      {0.8, "fairly uncomfortable / uncomfortable"},
      {0.63, "fairly uncomfortable"},
      {0.5, "a little uncomfortable / fairly uncomfortable"},
      {0.315, "a little uncomfortable"},
  };
  if (!isfinite(a)) return "undefined";
  for (size_t i = 0; i < sizeof bands / sizeof bands[0]; i++)
    if (a >= bands[i].lo) return bands[i].text;
  return "not uncomfortable";
}
