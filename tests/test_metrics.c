/* Tests of src/metrics/metrics.c: the ISO 2631 test vectors (a) and (b) and the paper's RMSI
 * vector (c) against their closed forms, running RMS, total value, comfort bands, the full
 * channel metrics of a weighted sine against |W(f)|, metrics over part of a record and the
 * ISO 2631-1 6.3 checks against the standard's definitions. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"

#define PI 3.14159265358979323846

static void assert_rel(double got, double want, double tol, const char *what) {
  if (!(fabs(got - want) <= tol * fabs(want)))
    fail_msg("%s: got %.9g, expected %.9g (rel. tol %g)", what, got, want, tol);
}

/* n samples at fs [Hz] of sin(2 pi f t) (the caller frees). */
static double *sine_new(size_t n, double fs, double f) {
  double *a = malloc(n * sizeof *a);
  assert_non_null(a);
  for (size_t i = 0; i < n; i++)
    a[i] = sin(2 * PI * f * (double)i / fs);
  return a;
}

/* (a) a = sin(2 pi 4 t), T = 10 s, fs = 1024 Hz, taken as already weighted. */
static void test_vector_a(void **state) {
  (void)state;
  size_t n = 10240;
  double fs = 1024, *a = sine_new(n, fs, 4);
  frChannelMetrics m;
  frError err;
  assert_int_equal(fr_metrics_weighted(a, a, n, fs, 0.04, &m, &err), FR_OK);
  assert_rel(m.a_w, sqrt(0.5), 1e-4, "a_w");
  assert_rel(m.vdv, pow(3 * 10.0 / 8, 0.25), 1e-4, "VDV");
  assert_rel(m.vdv, 1.391579, 1e-4, "VDV table");
  assert_rel(m.crest_factor, sqrt(2.0), 1e-4, "crest factor");
  assert_rel(m.mtvv, 0.707107, 1e-4, "MTVV");
  /* exponential running RMS in steady state: a^2 = (1 - cos 2wt)/2 through the first-order
   * smoother s_i = (1-alpha) s_(i-1) + alpha a_i^2 gives a ripple of amplitude
   * 0.5 alpha / |1 - (1-alpha) exp(-j 2 w / fs)| on 0.5 */
  double alpha = 1 - exp(-1 / fs), th = 2 * 2 * PI * 4 / fs;
  double ripple = 0.5 * alpha / cabs(1 - (1 - alpha) * cexp(-I * th));
  assert_rel(m.mtvv_exp, sqrt(0.5 + ripple), 1e-4, "MTVV exponential");
  assert_rel(m.peak, 1.0, 1e-12, "peak");
  free(a);
}

/* (b) one 4 Hz cycle (0-0.25 s) then zeros, T = 10 s. */
static void test_vector_b(void **state) {
  (void)state;
  size_t n = 10240;
  double fs = 1024, *a = calloc(n, sizeof *a);
  assert_non_null(a);
  for (size_t i = 0; i < 256; i++)
    a[i] = sin(2 * PI * 4 * (double)i / fs);
  frChannelMetrics m;
  frError err;
  assert_int_equal(fr_metrics_weighted(a, a, n, fs, 0.04, &m, &err), FR_OK);
  assert_rel(m.a_w, 0.111803, 1e-4, "a_w");
  assert_rel(m.a_w, sqrt(0.125 / 10), 1e-4, "a_w closed form");
  assert_rel(m.vdv, 0.553341, 1e-4, "VDV");
  assert_rel(m.vdv, pow(3.0 / 8 * 0.25, 0.25), 1e-4, "VDV closed form");
  assert_rel(m.crest_factor, 8.944, 1e-4, "crest factor");
  assert_rel(m.mtvv, 0.353553, 1e-4, "MTVV");
  free(a);
}

/* (c) RMSI with the centred 0.04 s window on A sin(2 pi 4 t):
 * RMSI^2 = A^2 [1/2 - cos(2wt) sin(w dT) / (2 w dT)], between 0.28296 A and 0.95913 A. */
static void test_vector_c_rmsi(void **state) {
  (void)state;
  double fs = 2000, amp = 2.5, dt = 0.04, w = 2 * PI * 4;
  size_t n = 4000;
  double *a = malloc(n * sizeof *a), *r = malloc(n * sizeof *r);
  assert_non_null(a);
  assert_non_null(r);
  for (size_t i = 0; i < n; i++)
    a[i] = amp * sin(w * (double)i / fs);
  frError err;
  assert_int_equal(fr_rmsi(a, n, fs, dt, r, &err), FR_OK);
  double lo = 1e9, hi = 0;
  for (size_t i = 40; i + 40 < n; i++) { /* away from the ends the window is whole */
    double t = (double)i / fs;
    double want = amp * sqrt(0.5 - cos(2 * w * t) * sin(w * dt) / (2 * w * dt));
    assert_rel(r[i], want, 1e-4, "RMSI");
    lo = fmin(lo, r[i]);
    hi = fmax(hi, r[i]);
  }
  assert_rel(lo, 0.28296 * amp, 1e-4, "RMSI minimum");
  assert_rel(hi, 0.95913 * amp, 1e-4, "RMSI maximum");
  frChannelMetrics m;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_NONE, dt, &m, &err), FR_OK);
  assert_rel(m.rmsi_peak, 0.95913 * amp, 1e-4, "RMSI peak");
  /* the mean of RMSI(t) over the full windows (t from dT/2 to T - dT/2): the closed form
   * A sqrt(1/2 - c cos 2wt) averaged over those samples */
  double c = sin(w * dt) / (2 * w * dt), s = 0;
  for (size_t i = 40; i + 40 < n; i++)
    s += sqrt(0.5 - c * cos(2 * w * (double)i / fs));
  assert_rel(m.rmsi_mean, amp * s / (double)(n - 80), 1e-4, "RMSI mean");
  free(a);
  free(r);
}

/* RMSI peak and mean over the full windows only: a steady unit sine starting at t = 0, whose
 * cut windows at the record ends read up to 0.7632 for 40 Hz (4.9 % over the steady peak),
 * gives the closed form A [1/2 + |sin w dT| / (2 w dT)]^(1/2) (0.72748 for 40 Hz, 1.6 periods
 * in dT = 0.04 s) and its RMS 1/sqrt(2) for 50 Hz (2 periods). */
static void test_rmsi_full_windows(void **state) {
  (void)state;
  double fs = 2000, dt = 0.04, f[2] = {40, 50};
  size_t n = 20001;
  double *a = malloc(n * sizeof *a);
  assert_non_null(a);
  frError err;
  for (int j = 0; j < 2; j++) {
    double w = 2 * PI * f[j];
    for (size_t i = 0; i < n; i++)
      a[i] = sin(w * (double)i / fs);
    frChannelMetrics m;
    assert_int_equal(fr_metrics_weighted(a, a, n, fs, dt, &m, &err), FR_OK);
    double want = sqrt(0.5 + fabs(sin(w * dt)) / (2 * w * dt));
    assert_rel(m.rmsi_peak, want, 1e-3, "RMSI peak of a steady sine");
    if (j == 1) {
      assert_rel(m.rmsi_peak, sqrt(0.5), 1e-3, "RMSI peak = RMS");
      assert_rel(m.rmsi_mean, sqrt(0.5), 1e-3, "RMSI mean = RMS");
    }
  }
  free(a);
}

/* At the record ends the window is the part inside the record: a constant stays constant. */
static void test_rmsi_ends(void **state) {
  (void)state;
  double a[100], r[100];
  for (int i = 0; i < 100; i++)
    a[i] = -3.0;
  frError err;
  assert_int_equal(fr_rmsi(a, 100, 1000, 0.04, r, &err), FR_OK);
  for (int i = 0; i < 100; i++)
    assert_rel(r[i], 3.0, 1e-14, "RMSI of a constant");
  /* a linear ramp a = t: at t = 0 the window is [0, dT/2], mean square (dT/2)^2 / 3 */
  for (int i = 0; i < 100; i++)
    a[i] = (double)i / 1000;
  assert_int_equal(fr_rmsi(a, 100, 1000, 0.04, r, &err), FR_OK);
  assert_rel(r[0], 0.02 / sqrt(3.0), 1e-3, "RMSI at the start of a ramp");
  assert_int_equal(fr_rmsi(a, 1, 1000, 0.04, r, &err), FR_ERR_INPUT);
}

/* Linear running RMS of a step: sqrt(t / tau) while the window fills, then 1. */
static void test_running_rms(void **state) {
  (void)state;
  size_t n = 3000;
  double fs = 1000, *a = malloc(n * sizeof *a), *r = malloc(n * sizeof *r);
  assert_non_null(a);
  assert_non_null(r);
  for (size_t i = 0; i < n; i++)
    a[i] = 2.0;
  frError err;
  assert_int_equal(fr_running_rms_linear(a, n, fs, 1.0, r, &err), FR_OK);
  assert_rel(r[499], 2.0 * sqrt(0.5), 1e-12, "half-filled window");
  assert_rel(r[2500], 2.0, 1e-12, "full window");
  assert_int_equal(fr_running_rms_exp(a, n, fs, 1.0, r, &err), FR_OK);
  /* exponential: s = 4 (1 - exp(-(i+1)/(tau fs))) */
  assert_rel(r[999], 2.0 * sqrt(1 - exp(-1.0)), 1e-12, "exponential at tau");
  free(a);
  free(r);
}

static void test_total_value_and_bands(void **state) {
  (void)state;
  double aw[3] = {1, 2, 2}, k1[3] = {1, 1, 1}, kh[3] = {1.4, 1.4, 1};
  assert_rel(fr_total_value(aw, k1), 3.0, 1e-15, "a_v, comfort k");
  assert_rel(fr_total_value(aw, kh), sqrt(1.96 + 4 * 1.96 + 4), 1e-15, "a_v, health k");
  assert_string_equal(fr_comfort_band(0.2), "not uncomfortable");
  assert_string_equal(fr_comfort_band(0.4), "a little uncomfortable");
  assert_string_equal(fr_comfort_band(0.55), "a little uncomfortable / fairly uncomfortable");
  assert_string_equal(fr_comfort_band(0.7), "fairly uncomfortable");
  assert_string_equal(fr_comfort_band(0.9), "fairly uncomfortable / uncomfortable");
  assert_string_equal(fr_comfort_band(1.1), "uncomfortable");
  assert_string_equal(fr_comfort_band(1.4), "uncomfortable / very uncomfortable");
  assert_string_equal(fr_comfort_band(1.8), "very uncomfortable");
  assert_string_equal(fr_comfort_band(2.2), "very uncomfortable / extremely uncomfortable");
  assert_string_equal(fr_comfort_band(3.0), "extremely uncomfortable");
  assert_string_equal(fr_comfort_band(0.315), "a little uncomfortable");
}

/* A 1 m/s^2 sine through Wk: a_w = |Wk(f)| / sqrt 2 once the filter has settled. */
static void test_weighted_sine(void **state) {
  (void)state;
  double fs = 1000;
  size_t n = 100000; /* 100 s: the start transient of the filter weighs < 0.05 % */
  double *a = malloc(n * sizeof *a);
  assert_non_null(a);
  for (size_t i = 0; i < n; i++)
    a[i] = sin(2 * PI * 4 * (double)i / fs);
  frChannelMetrics m;
  frError err;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &m, &err), FR_OK);
  assert_rel(m.a_w, fr_weighting_analog(FR_W_K, 4) / sqrt(2.0), 1e-3, "a_w of Wk 4 Hz sine");
  assert_rel(m.a_w, 0.967 / sqrt(2.0), 2e-3, "a_w vs ISO table");
  assert_rel(m.rmsi_peak, 0.95913 * 1.0 * sqrt(1.0), 1e-3, "RMSI on the unweighted signal");
  a[7] = NAN;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &m, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "sample 7"));
  free(a);
}

/* The range the metrics take: a sine just below FR_METRICS_MAX_ABS gives every metric the
 * unit sine's times its amplitude (VDV's fourth powers and the running RMS's squares finite);
 * one of 1e300 (whose squares overflow: a_w and VDV inf, RMSI and crest factor 0 before) is
 * refused with the sample named. */
static void test_range(void **state) {
  (void)state;
  double fs = 500;
  size_t n = 5000;
  double *a = malloc(n * sizeof *a);
  assert_non_null(a);
  frChannelMetrics m1, mb;
  frError err;
  for (size_t i = 0; i < n; i++)
    a[i] = sin(2 * PI * 4 * (double)i / fs);
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &m1, &err), FR_OK);
  double amp = ldexp(1.0, 199); /* 8.0e59: a power of 2, so the scaled sums round alike */
  assert_true(amp < FR_METRICS_MAX_ABS);
  for (size_t i = 0; i < n; i++)
    a[i] *= amp;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &mb, &err), FR_OK);
  assert_rel(mb.a_w / amp, m1.a_w, 1e-12, "a_w scaled");
  assert_rel(mb.vdv / amp, m1.vdv, 1e-12, "VDV scaled");
  assert_rel(mb.mtvv / amp, m1.mtvv, 1e-12, "MTVV scaled");
  assert_rel(mb.rmsi_peak / amp, m1.rmsi_peak, 1e-12, "RMSI peak scaled");
  assert_rel(mb.crest_factor, m1.crest_factor, 1e-12, "crest factor");
  a[10] = 1e300;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &mb, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "sample 10"));
  assert_non_null(strstr(err.msg, "expected |a| < 1e+60"));
  a[10] = -FR_METRICS_MAX_ABS;
  assert_int_equal(fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &mb, &err), FR_ERR_INPUT);
  free(a);
}

/* ISO 2631-1 6.2.1 and 6.3.3 at their thresholds: crest factor 9, MTVV / a_w 1.5,
 * VDV / (a_w T^1/4) 1.75, each "above", not "at"; nothing for a_w 0. */
static void test_iso_check_thresholds(void **state) {
  (void)state;
  double T = 16; /* T^1/4 = 2 */
  frChannelMetrics m = {0};
  m.a_w = 0.5, m.mtvv = 0.75, m.vdv = 1.75, m.crest_factor = 9;
  frIsoCheck c = fr_metrics_iso_check(&m, T);
  assert_rel(c.mtvv_ratio, 1.5, 1e-15, "MTVV ratio");
  assert_rel(c.vdv_ratio, 1.75, 1e-15, "VDV ratio");
  assert_false(c.report_mtvv || c.report_vdv || c.crest_high);
  m.mtvv = nextafter(0.75, 1), m.vdv = nextafter(1.75, 2), m.crest_factor = nextafter(9, 10);
  c = fr_metrics_iso_check(&m, T);
  assert_true(c.report_mtvv && c.report_vdv && c.crest_high);
  m.a_w = 0;
  c = fr_metrics_iso_check(&m, T);
  assert_false(c.report_mtvv || c.report_vdv || c.crest_high);
  assert_true(c.mtvv_ratio == 0 && c.vdv_ratio == 0);
}

/* A steady sine passes the checks (crest factor sqrt 2, VDV ratio (3/8)^1/4 sqrt 2, MTVV
 * ratio 1); a rectangular shock of amplitude A and length d in a record of length T (taken as
 * weighted) has a_w = A sqrt(d/T), crest factor sqrt(T/d), VDV = A d^1/4 and, for d <= tau
 * = 1 s, MTVV = A sqrt(d / tau): ratios (T/d)^1/4 and sqrt(T / tau), above 9, 1.75 and 1.5. */
static void test_iso_check_signals(void **state) {
  (void)state;
  size_t n = 10000;
  double fs = 100, T = (double)n / fs, d = 0.25, *a = sine_new(n, fs, 2.5);
  frChannelMetrics m;
  frError err;
  assert_int_equal(fr_metrics_weighted(a, a, n, fs, 0.04, &m, &err), FR_OK);
  frIsoCheck c = fr_metrics_iso_check(&m, T);
  assert_false(c.report_mtvv || c.report_vdv || c.crest_high);
  assert_rel(c.vdv_ratio, pow(3.0 / 8, 0.25) * sqrt(2.0), 1e-3, "sine VDV ratio");
  assert_rel(c.mtvv_ratio, 1, 1e-3, "sine MTVV ratio");
  for (size_t i = 0; i < n; i++)
    a[i] = i >= 5000 && i < 5000 + (size_t)(d * fs) ? 3.0 : 0.0;
  assert_int_equal(fr_metrics_weighted(a, a, n, fs, 0.04, &m, &err), FR_OK);
  c = fr_metrics_iso_check(&m, T);
  assert_rel(m.crest_factor, sqrt(T / d), 1e-12, "shock crest factor");
  assert_rel(c.vdv_ratio, pow(T / d, 0.25), 1e-12, "shock VDV ratio");
  assert_rel(c.mtvv_ratio, sqrt(T), 1e-12, "shock MTVV ratio");
  assert_true(c.crest_high && c.report_vdv && c.report_mtvv);
  free(a);
}

/* Metrics of part of a record: a_w, VDV, crest factor and peak those of the part alone; MTVV
 * the largest linear running RMS (1 s trailing window, summed directly here) of the whole
 * record at the part's samples; the same with the histories given; the whole record
 * fr_metrics_weighted's; an empty part or one past the record refused. */
static void test_metrics_window(void **state) {
  (void)state;
  size_t n = 1000, i0 = 420, i1 = 800, win = 100;
  double fs = 100, *a = malloc(n * sizeof *a);
  assert_non_null(a);
  for (size_t i = 0; i < n; i++) /* a burst just before the part, then a sine */
    a[i] = (i >= 380 && i < 420 ? 4.0 : 0.0) + 0.5 * sin(2 * PI * 3 * (double)i / fs);
  frChannelMetrics w, p, h, whole, m;
  frError err;
  assert_int_equal(fr_metrics_window(a, a, n, fs, i0, i1, 0.04, NULL, &w, &err), FR_OK);
  assert_int_equal(fr_metrics_weighted(a + i0, a + i0, i1 - i0, fs, 0.04, &p, &err), FR_OK);
  assert_true(w.a_w == p.a_w && w.vdv == p.vdv && w.crest_factor == p.crest_factor &&
              w.peak == p.peak);
  double mtvv = 0;
  for (size_t i = i0; i < i1; i++) {
    double s = 0;
    for (size_t j = i + 1 > win ? i + 1 - win : 0; j <= i; j++)
      s += a[j] * a[j];
    mtvv = fmax(mtvv, sqrt(s / (double)win));
  }
  assert_rel(w.mtvv, mtvv, 1e-12, "MTVV with the history");
  assert_true(w.mtvv > 2 * p.mtvv); /* the burst before the part */
  double *buf = malloc(3 * n * sizeof *buf);
  assert_non_null(buf);
  assert_int_equal(fr_running_rms_linear(a, n, fs, 1.0, buf, &err), FR_OK);
  assert_int_equal(fr_running_rms_exp(a, n, fs, 1.0, buf + n, &err), FR_OK);
  assert_int_equal(fr_rmsi(a, n, fs, 0.04, buf + 2 * n, &err), FR_OK);
  const frMetricsHistory hist = {buf, buf + n, buf + 2 * n};
  assert_int_equal(fr_metrics_window(a, a, n, fs, i0, i1, 0.04, &hist, &h, &err), FR_OK);
  assert_memory_equal(&h, &w, sizeof h);
  assert_int_equal(fr_metrics_window(a, a, n, fs, 0, n, 0.04, NULL, &whole, &err), FR_OK);
  assert_int_equal(fr_metrics_weighted(a, a, n, fs, 0.04, &m, &err), FR_OK);
  assert_memory_equal(&whole, &m, sizeof m);
  assert_int_equal(fr_metrics_window(a, a, n, fs, 5, 5, 0.04, NULL, &m, &err), FR_ERR_INPUT);
  assert_int_equal(fr_metrics_window(a, a, n, fs, 5, n + 1, 0.04, NULL, &m, &err), FR_ERR_INPUT);
  free(buf);
  free(a);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_vector_a),
      cmocka_unit_test(test_vector_b),
      cmocka_unit_test(test_vector_c_rmsi),
      cmocka_unit_test(test_rmsi_ends),
      cmocka_unit_test(test_running_rms),
      cmocka_unit_test(test_total_value_and_bands),
      cmocka_unit_test(test_weighted_sine),
      cmocka_unit_test(test_rmsi_full_windows),
      cmocka_unit_test(test_range),
      cmocka_unit_test(test_iso_check_thresholds),
      cmocka_unit_test(test_iso_check_signals),
      cmocka_unit_test(test_metrics_window),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
