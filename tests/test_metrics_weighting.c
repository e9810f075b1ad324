/* Tests of src/metrics/metrics_weighting.c: the analog weightings against the ISO 2631-1 Table 3
 * values and against a literal complex-arithmetic evaluation of the Annex A formulas; the
 * digital realisation against the analog definition, from its z-domain transfer function and
 * from the steady-state amplitude of filtered sines. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "flexride/metrics.h"

#define PI 3.14159265358979323846

static double db(double ratio) { return 20.0 * log10(ratio); }

/* ISO 2631-1 Table 3 (weight x 1000) as quoted in the reference notes. */
static const double tab_f[12] = {0.5, 1, 2, 4, 5, 8, 12.5, 16, 20, 31.5, 50, 80};
static const double tab_wk[12] = {418, 482, 531, 967, 1039, 1036, 902, 768, 636, 405, 246, 132};
static const double tab_wd[12] = {853, 1011, 890, 512, 409, 253, 161, 125, 100, 63.2, 38.8, 21.1};

static void test_analog_vs_iso_table(void **state) {
  (void)state;
  double worst = 0;
  for (int i = 0; i < 12; i++) {
    double ek = db(fr_weighting_analog(FR_W_K, tab_f[i]) / (tab_wk[i] / 1000));
    double ed = db(fr_weighting_analog(FR_W_D, tab_f[i]) / (tab_wd[i] / 1000));
    worst = fmax(worst, fmax(fabs(ek), fabs(ed)));
    if (fabs(ek) > 0.03 || fabs(ed) > 0.03)
      fail_msg("f = %g Hz: Wk off by %.4f dB, Wd off by %.4f dB", tab_f[i], ek, ed);
  }
  printf("analog vs ISO Table 3 (Wk, Wd): worst %.4f dB\n", worst);
  /* the standard's Wd at 10 Hz (0.212) is a misprint of its own filter, which gives 0.2017 */
  assert_true(fabs(fr_weighting_analog(FR_W_D, 10.0) - 0.2017) < 0.0005);
}

/* The Annex A formulas evaluated literally in complex arithmetic (an implementation
 * independent of the library's second-order sections). Zero means "stage absent". */
typedef struct {
  frWeighting w;
  double f1, f2, f3, f4, q4, f5, q5, f6, q6, k;
} Def;
static const Def defs[] = {
    {FR_W_K, 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1},
    {FR_W_D, 0.4, 100, 2.0, 2.0, 0.63, 0, 0, 0, 0, 1},
    {FR_W_C, 0.4, 100, 8.0, 8.0, 0.63, 0, 0, 0, 0, 1},
    {FR_W_E, 0.4, 100, 1.0, 1.0, 0.63, 0, 0, 0, 0, 1},
    {FR_W_J, 0.4, 100, 0, 0, 0, 3.75, 0.91, 5.32, 0.91, 1},
    {FR_W_F, 0.08, 0.63, 0, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1},
    {FR_W_B, 0.4, 100, 16, 16, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024},
};

static double complex literal_c(const Def *d, double f) {
  double complex s = I * 2 * PI * f;
  double w1 = 2 * PI * d->f1, w2 = 2 * PI * d->f2, q = 1 / sqrt(2.0);
  double complex h = 1 / (1 + w1 / (q * s) + (w1 / s) * (w1 / s));
  h *= 1 / (1 + s / (q * w2) + (s / w2) * (s / w2));
  if (d->f4 > 0) {
    double w4 = 2 * PI * d->f4;
    double complex num = d->f3 > 0 ? 1 + s / (2 * PI * d->f3) : 1;
    h *= d->k * num / (1 + s / (d->q4 * w4) + (s / w4) * (s / w4));
  }
  if (d->f6 > 0) {
    double w5 = 2 * PI * d->f5, w6 = 2 * PI * d->f6;
    h *= (1 + s / (d->q5 * w5) + (s / w5) * (s / w5)) /
         (1 + s / (d->q6 * w6) + (s / w6) * (s / w6)) * (w5 / w6) * (w5 / w6);
  }
  return h;
}

static double literal(const Def *d, double f) { return cabs(literal_c(d, f)); }

static void test_analog_vs_literal_formula(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof defs / sizeof defs[0]; i++)
    for (double f = 0.01; f < 1000; f *= 1.05) {
      double a = fr_weighting_analog(defs[i].w, f), b = literal(&defs[i], f);
      if (fabs(a / b - 1) > 1e-12)
        fail_msg("%s at %g Hz: %.15g vs %.15g", fr_weighting_name(defs[i].w), f, a, b);
    }
  assert_true(fr_weighting_analog(FR_W_NONE, 3.0) == 1.0);
}

/* z-domain magnitude of the realisation vs the analog definition, 0.5-80 Hz. */
static void test_digital_transfer_function(void **state) {
  (void)state;
  static const double fss[] = {500,  600,  804.2, 1000,  1200,  2048, 3000,
                               5000, 8000, 12000, 16000, 20000, 48000};
  double worst = 0;
  for (size_t k = 0; k < sizeof fss / sizeof fss[0]; k++)
    for (size_t i = 0; i < sizeof defs / sizeof defs[0]; i++)
      for (double f = 0.5; f <= 80.0 * (1 + 1e-12); f *= 1.01) {
        frWeighting w = defs[i].w;
        double e = db(fr_weighting_digital(w, f, fss[k]) / fr_weighting_analog(w, f));
        worst = fmax(worst, fabs(e));
        if (fabs(e) > 0.01)
          fail_msg("%s fs = %g Hz, f = %g Hz: %.5f dB", fr_weighting_name(w), fss[k], f, e);
      }
  printf("digital (z-domain) vs analog, 0.5-80 Hz, 13 rates 500-48000 Hz: worst %.5f dB\n", worst);
}

/* Steady-state amplitude of y at frequency f over its last `cycles` periods (least squares
 * on sin and cos), and its phase [rad] against sin(2 pi f t). */
static double amplitude(const double *y, size_t n, double fs, double f, double cycles,
                        double *phase) {
  size_t m = (size_t)(cycles * fs / f);
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  for (size_t i = n - m; i < n; i++) {
    double t = (double)i / fs, s = sin(2 * PI * f * t), c = cos(2 * PI * f * t);
    ss += s * s;
    cc += c * c;
    sc += s * c;
    ys += y[i] * s;
    yc += y[i] * c;
  }
  double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
  *phase = atan2(b, a);
  return hypot(a, b);
}

/* Filter long unit sines and compare the output amplitude with |W(f)| and its phase with
 * arg W(f) (which also checks that the interpolator delay is removed exactly). */
static void test_digital_sines(void **state) {
  (void)state;
  static const double fss[] = {500, 600, 2048, 5000, 20000};
  static const double fr[] = {0.5, 1, 2, 4, 8, 16, 31.5, 63, 80};
  double worst = 0, worst_deg = 0;
  for (size_t k = 0; k < sizeof fss / sizeof fss[0]; k++)
    for (size_t i = 0; i < sizeof defs / sizeof defs[0]; i++) {
      frWeighting w = defs[i].w;
      /* Wf: the 0.1 Hz stage rings for tens of seconds, and above 8 Hz its weight is
       * below 1e-5, so the transient of the start would swamp the steady state */
      double dur = w == FR_W_F ? 80 : 20, fmaxw = w == FR_W_F ? 8 : 80;
      size_t n = (size_t)(dur * fss[k]);
      double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
      assert_non_null(x);
      assert_non_null(y);
      for (size_t j = 0; j < sizeof fr / sizeof fr[0] && fr[j] <= fmaxw; j++) {
        for (size_t m = 0; m < n; m++)
          x[m] = sin(2 * PI * fr[j] * (double)m / fss[k]);
        frError err;
        assert_int_equal(fr_weighting_apply(w, x, n, fss[k], y, &err), FR_OK);
        double cyc = fr[j] < 2 ? 2 : floor(fr[j] * 2);
        double ph, e = db(amplitude(y, n, fss[k], fr[j], cyc, &ph) / fr_weighting_analog(w, fr[j]));
        double dph = remainder(ph - carg(literal_c(&defs[i], fr[j])), 2 * PI) * 180 / PI;
        worst = fmax(worst, fabs(e));
        worst_deg = fmax(worst_deg, fabs(dph));
        if (fabs(e) > 0.01 || fabs(dph) > 0.1)
          fail_msg("%s fs = %g Hz, sine %g Hz: %.5f dB, %.4f deg", fr_weighting_name(w), fss[k],
                   fr[j], e, dph);
      }
      free(x);
      free(y);
    }
  printf("digital (filtered sines) vs analog: worst %.5f dB, %.4f deg\n", worst, worst_deg);
}

/* A broadband transient (random-phase sines 0.3-90 Hz under a smooth envelope, then zeros
 * until the filters have rung out) through the realisation, against the exact analog
 * weighting applied in the frequency domain (FFT, times W(j 2 pi f), inverse FFT): an
 * independent second method that checks magnitude and phase together on a non-periodic
 * signal. */
static void test_digital_vs_fft_weighting(void **state) {
  (void)state;
  double fs = 500, worst = 0;
  for (size_t i = 0; i < sizeof defs / sizeof defs[0]; i++) {
    double tail = defs[i].w == FR_W_F ? 400 : 40, t_sig = 30;
    size_t n = (size_t)((t_sig + tail) * fs);
    double *x = calloc(n, sizeof *x), *y = malloc(n * sizeof *y), *re = malloc(n * sizeof *re),
           *im = calloc(n, sizeof *im);
    assert_true(x && y && re && im);
    uint64_t seed = 3;
    for (int k = 0; k < 60; k++) {
      seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
      double f = 0.3 * pow(300.0, k / 59.0),
             ph = 2 * PI * (double)(seed >> 11) / 9007199254740992.0;
      for (size_t m = 0; m < (size_t)(t_sig * fs); m++) {
        double t = (double)m / fs, env = sin(PI * t / t_sig);
        x[m] += env * env * sin(2 * PI * f * t + ph);
      }
    }
    frError err;
    assert_int_equal(fr_weighting_apply(defs[i].w, x, n, fs, y, &err), FR_OK);
    for (size_t m = 0; m < n; m++)
      re[m] = x[m];
    assert_int_equal(fr_fft_complex(re, im, n, -1, &err), FR_OK);
    for (size_t k = 0; k < n; k++) { /* W at +f, and its conjugate at the negative frequencies */
      double f = (double)(k <= n / 2 ? k : n - k) * fs / (double)n;
      double complex w = f > 0 ? literal_c(&defs[i], f) : 0;
      if (k > n / 2) w = conj(w);
      double complex v = (re[k] + I * im[k]) * w;
      re[k] = creal(v);
      im[k] = cimag(v);
    }
    assert_int_equal(fr_fft_complex(re, im, n, +1, &err), FR_OK);
    double e2 = 0, y2 = 0;
    for (size_t m = 0; m < n; m++) {
      double ref = re[m] / (double)n;
      e2 += (y[m] - ref) * (y[m] - ref);
      y2 += ref * ref;
    }
    double rel = sqrt(e2 / y2);
    worst = fmax(worst, rel);
    if (rel > 1e-3)
      fail_msg("%s: RMS difference %.3g of the RMS", fr_weighting_name(defs[i].w), rel);
    free(x);
    free(y);
    free(re);
    free(im);
  }
  printf("digital vs frequency-domain analog weighting, broadband transient: worst %.2g\n", worst);
}

/* In-place filtering gives the same result; "none" copies; bad arguments are refused. */
static void test_apply_in_place_and_errors(void **state) {
  (void)state;
  size_t n = 3000;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  assert_non_null(x);
  assert_non_null(y);
  for (size_t i = 0; i < n; i++)
    x[i] = sin(0.05 * (double)i) + 0.3 * cos(0.7 * (double)i);
  frError err;
  assert_int_equal(fr_weighting_apply(FR_W_K, x, n, 1000, y, &err), FR_OK);
  assert_int_equal(fr_weighting_apply(FR_W_K, x, n, 1000, x, &err), FR_OK);
  for (size_t i = 0; i < n; i++)
    assert_true(x[i] == y[i]);
  assert_int_equal(fr_weighting_apply(FR_W_NONE, x, n, 1000, y, &err), FR_OK);
  for (size_t i = 0; i < n; i++)
    assert_true(x[i] == y[i]);
  assert_int_equal(fr_weighting_apply(FR_W_K, x, n, 0.0, y, &err), FR_ERR_INPUT);
  free(x);
  free(y);
}

static void test_parse_names(void **state) {
  (void)state;
  static const char *names[] = {"none", "Wk", "Wd", "Wc", "We", "Wj", "Wf", "Wb"};
  for (int i = 0; i < FR_W_COUNT; i++) {
    frWeighting w;
    assert_int_equal(fr_weighting_parse(names[i], &w), FR_OK);
    assert_int_equal((int)w, i);
    assert_string_equal(fr_weighting_name(w), names[i]);
  }
  frWeighting w;
  assert_int_equal(fr_weighting_parse("wk", &w), FR_OK);
  assert_int_equal(w, FR_W_K);
  assert_int_equal(fr_weighting_parse("Wx", &w), FR_ERR_INPUT);
  assert_int_equal(fr_weighting_parse("", &w), FR_ERR_INPUT);
}

/* The rate rule: the band's upper edge at 0.16 of the lowest rate; at that rate each
 * weighting's realisation holds the top two decades of its band to 0.01 dB of the analog
 * definition. */
static void test_rate_rule(void **state) {
  (void)state;
  assert_true(fabs(fr_weighting_rate_min(FR_W_K) - 500.0) < 1e-9);
  assert_true(fabs(fr_weighting_rate_min(FR_W_D) - 500.0) < 1e-9);
  assert_true(fabs(fr_weighting_rate_min(FR_W_F) - 3.125) < 1e-9);
  assert_true(fabs(fr_weighting_band_hi(FR_W_B) - 80.0) < 1e-12);
  for (int w = FR_W_K; w < FR_W_COUNT; w++) {
    double fs = fr_weighting_rate_min((frWeighting)w), hi = fr_weighting_band_hi((frWeighting)w);
    double worst = 0.0;
    for (int i = 0; i <= 200; i++) {
      double f = hi * pow(10.0, -2.0 * (1.0 - i / 200.0)); /* two decades below the edge */
      double a = fr_weighting_analog((frWeighting)w, f);
      double d = fr_weighting_digital((frWeighting)w, f, fs);
      worst = fmax(worst, fabs(db(d / a)));
    }
    printf("  %s at %g Hz: %.2e dB over the band's top two decades\n",
           fr_weighting_name((frWeighting)w), fs, worst);
    assert_true(worst < 0.01);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_analog_vs_iso_table),
      cmocka_unit_test(test_analog_vs_literal_formula),
      cmocka_unit_test(test_digital_transfer_function),
      cmocka_unit_test(test_digital_sines),
      cmocka_unit_test(test_digital_vs_fft_weighting),
      cmocka_unit_test(test_apply_in_place_and_errors),
      cmocka_unit_test(test_parse_names),
      cmocka_unit_test(test_rate_rule),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
