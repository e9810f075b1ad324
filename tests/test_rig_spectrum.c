/* Tests of the H1 estimator fr_h1_welch (src/metrics/spectrum.c, the four-poster rig's
 * transmissibility): white noise through a known linear filter (a damped resonator, biquad)
 * gives its magnitude within 1.5 % and phase within 1.5 deg, coherence above 0.99; a delay
 * with gain gives that within 0.5 % (the phase's sign: a lag is negative); noise on the output
 * leaves H1 unbiased and lowers the coherence to its known value; the last samples of a
 * record are covered by a segment; bad arguments are refused. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"

#define PI 3.14159265358979323846
#define N 65536
#define NSEG 1024
#define NB (NSEG / 2 + 1)

static double lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

typedef struct H1 {
  double f[NB], re[2 * NB], im[2 * NB], coh[2 * NB];
} H1;

/* A resonator at f_n = fs / 16 with zeta 0.2 (bilinear, pre-warped): its response at f. */
typedef struct Biquad {
  double b[3], a[3];
} Biquad;
static Biquad fr_resonator(double fs) {
  double wn = 2 * PI * fs / 16, zeta = 0.2, K = wn / tan(wn / (2 * fs));
  double a0 = K * K + 2 * zeta * wn * K + wn * wn;
  Biquad q = {{wn * wn / a0, 2 * wn * wn / a0, wn * wn / a0},
              {1.0, (2 * wn * wn - 2 * K * K) / a0, (K * K - 2 * zeta * wn * K + wn * wn) / a0}};
  return q;
}
static void fr_biquad_h(const Biquad *q, double f, double fs, double *re, double *im) {
  double w = 2 * PI * f / fs;
  double nr = q->b[0] + q->b[1] * cos(w) + q->b[2] * cos(2 * w);
  double ni = -q->b[1] * sin(w) - q->b[2] * sin(2 * w);
  double dr = q->a[0] + q->a[1] * cos(w) + q->a[2] * cos(2 * w);
  double di = -q->a[1] * sin(w) - q->a[2] * sin(2 * w);
  double dd = dr * dr + di * di;
  *re = (nr * dr + ni * di) / dd, *im = (ni * dr - nr * di) / dd;
}

static void test_h1_filter(void **state) {
  (void)state;
  double fs = 1000.0, *x = malloc(N * sizeof *x), *y = malloc(2 * N * sizeof *y);
  uint64_t s = 7;
  Biquad q = fr_resonator(fs);
  double y1 = 0, y2 = 0, x1 = 0, x2 = 0;
  for (size_t k = 0; k < N; k++) {
    x[k] = lcg(&s);
    double v = q.b[0] * x[k] + q.b[1] * x1 + q.b[2] * x2 - q.a[1] * y1 - q.a[2] * y2;
    x2 = x1, x1 = x[k], y2 = y1, y1 = v;
    y[k] = v;
    y[N + k] = k >= 3 ? 2.0 * x[k - 3] : 0.0; /* the delay */
  }
  const double *ys[2] = {y, y + N};
  H1 *h = malloc(sizeof *h);
  frError err;
  assert_int_equal(fr_h1_welch(x, ys, 2, N, fs, NSEG, NSEG / 2, h->f, h->re, h->im, h->coh, &err),
                   FR_OK);
  double worst_mag = 0, worst_ph = 0, min_coh = 1;
  for (size_t k = 4; k < NB - 4; k++) {
    double hr, hi;
    fr_biquad_h(&q, h->f[k], fs, &hr, &hi);
    double m = hypot(h->re[k], h->im[k]) / hypot(hr, hi) - 1.0;
    double dp = atan2(h->im[k] * hr - h->re[k] * hi, h->re[k] * hr + h->im[k] * hi) * 180 / PI;
    if (hypot(hr, hi) < 1e-3) continue; /* near the filter's zero at Nyquist */
    worst_mag = fmax(worst_mag, fabs(m)), worst_ph = fmax(worst_ph, fabs(dp));
    min_coh = fmin(min_coh, h->coh[k]);
    /* the delay: 2 e^{-i w 3 / fs} (the segments' first 3 samples of y come from x before
       them: an error of order 3 / NSEG, as noise) */
    double w = 2 * PI * h->f[k] * 3 / fs;
    assert_true(fabs(h->re[NB + k] - 2 * cos(w)) < 1e-2);
    assert_true(fabs(h->im[NB + k] + 2 * sin(w)) < 1e-2);
    assert_true(h->coh[NB + k] > 0.99);
  }
  if (worst_mag > 0.015 || worst_ph > 1.5 || min_coh < 0.99)
    fail_msg("resonator: |H| within %.3g %%, phase within %.3g deg, coherence >= %.4g",
             100 * worst_mag, worst_ph, min_coh);
  free(h), free(x), free(y);
}

/* Output noise n of rms equal to the response's: H1 unbiased (the noise is uncorrelated
 * with the input), the coherence S_yy,signal / (S_yy,signal + S_nn) = 1/2 for a flat gain. */
static void test_h1_output_noise(void **state) {
  (void)state;
  double fs = 100.0, *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
  uint64_t s = 11, t = 99;
  for (size_t k = 0; k < N; k++) {
    x[k] = lcg(&s);
    y[k] = 0.5 * x[k] + 0.5 * lcg(&t);
  }
  const double *ys[1] = {y};
  H1 *h = malloc(sizeof *h);
  frError err;
  assert_int_equal(fr_h1_welch(x, ys, 1, N, fs, NSEG, NSEG / 2, h->f, h->re, h->im, h->coh, &err),
                   FR_OK);
  double mr = 0, mc = 0;
  for (size_t k = 1; k < NB - 1; k++)
    mr += h->re[k], mc += h->coh[k];
  mr /= NB - 2, mc /= NB - 2;
  assert_true(fabs(mr - 0.5) < 0.005);
  assert_true(fabs(mc - 0.5) < 0.02);
  free(h), free(x), free(y);
}

/* A record whose input lives in its last quarter only: the last segment ends at the record's
 * end (the segments' starts spread to n - nseg), so the estimate sees it. */
static void test_h1_covers_end(void **state) {
  (void)state;
  size_t n = 10 * NSEG + NSEG / 3;
  double *x = calloc(n, sizeof *x), *y = calloc(n, sizeof *y);
  uint64_t s = 3;
  for (size_t k = n - NSEG / 2; k < n; k++)
    x[k] = lcg(&s), y[k] = -3.0 * x[k];
  const double *ys[1] = {y};
  H1 *h = malloc(sizeof *h);
  frError err;
  assert_int_equal(
      fr_h1_welch(x, ys, 1, n, 100.0, NSEG, NSEG / 2, h->f, h->re, h->im, h->coh, &err), FR_OK);
  for (size_t k = 1; k < NB; k++) {
    assert_true(fabs(h->re[k] + 3.0) < 1e-9 && fabs(h->im[k]) < 1e-9);
    assert_true(h->coh[k] > 1.0 - 1e-9);
  }
  free(h), free(x), free(y);
}

static void test_h1_bad_args(void **state) {
  (void)state;
  double x[16] = {0}, f[9], re[9], im[9], coh[9];
  const double *ys[1] = {x};
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_h1_welch(x, ys, 1, 16, 10.0, 32, 16, f, re, im, coh, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "segment"));
  assert_int_equal(fr_h1_welch(x, ys, 1, 16, 10.0, 16, 0, f, re, im, coh, &err), FR_ERR_INPUT);
  assert_int_equal(fr_h1_welch(x, ys, 1, 16, 0.0, 16, 8, f, re, im, coh, &err), FR_ERR_INPUT);
  /* no input: H and coherence 0, not NaN */
  assert_int_equal(fr_h1_welch(x, ys, 1, 16, 10.0, 16, 8, f, re, im, coh, &err), FR_OK);
  for (int k = 0; k < 9; k++)
    assert_true(re[k] == 0.0 && im[k] == 0.0 && coh[k] == 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_h1_filter),
      cmocka_unit_test(test_h1_output_noise),
      cmocka_unit_test(test_h1_covers_end),
      cmocka_unit_test(test_h1_bad_args),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
