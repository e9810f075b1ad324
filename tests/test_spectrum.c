/* Tests of src/metrics/spectrum.c: the FFT (radix 2 and Bluestein) against a direct DFT
 * summed in long double, the radix-2 transform bit for bit against the plain stage-by-stage
 * loop, inverse round trip, Parseval for the DFT and for the Welch PSD, the PSD of a sine and
 * of white noise against their known levels, the Welch segment rule and the weighted PSD. */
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

/* Deterministic uniform numbers in [-1, 1). */
static double lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

/* Bin k of x's DFT (long double, direct sum) against (re, im), within 1e-12 sqrt(n). */
static void fr_check_bin(const double *x, size_t n, size_t k, double re, double im,
                         const char *what) {
  long double sr = 0, si = 0;
  for (size_t j = 0; j < n; j++) {
    long double ang = -2.0L * 3.14159265358979323846264338L * (long double)((j * k) % n) / n;
    sr += x[j] * cosl(ang);
    si += x[j] * sinl(ang);
  }
  double tol = 1e-12 * sqrt((double)n) + 1e-14;
  if (fabs(re - (double)sr) > tol || fabs(im - (double)si) > tol)
    fail_msg("%s, n = %zu, k = %zu: (%g, %g) vs (%g, %g)", what, n, k, re, im, (double)sr,
             (double)si);
}

static void test_fft_vs_direct_dft(void **state) {
  (void)state;
  static const size_t lens[] = {1, 2, 3, 5, 7, 8, 12, 16, 17, 31, 64, 97, 100, 128, 255, 1000};
  uint64_t seed = 1;
  frError err;
  for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
    size_t n = lens[li];
    double *x = malloc(n * sizeof *x), *re = malloc((n / 2 + 1) * sizeof *re),
           *im = malloc((n / 2 + 1) * sizeof *im);
    assert_non_null(x);
    assert_non_null(re);
    assert_non_null(im);
    for (size_t j = 0; j < n; j++)
      x[j] = lcg(&seed);
    assert_int_equal(fr_fft_real(x, n, re, im, &err), FR_OK);
    for (size_t k = 0; k <= n / 2; k++)
      fr_check_bin(x, n, k, re[k], im[k], "single");
    free(x);
    free(re);
    free(im);
  }
}

/* Two real signals at once (fr_fft_real_pair_run) against the direct DFT of each, odd and
 * even lengths, one signal a thousand times smaller than the other (as a weighted signal
 * beside its input at high frequencies): each within the tolerance of the larger one's scale;
 * for an even length the same bits as fr_fft_real_run. */
static void test_fft_pair(void **state) {
  (void)state;
  static const size_t lens[] = {1, 2, 3, 7, 16, 31, 97, 100, 255, 1001};
  uint64_t seed = 7;
  frError err;
  for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++) {
    size_t n = lens[li], nb = n / 2 + 1;
    double *x = malloc(2 * n * sizeof *x), *y = x + n, *v = malloc(6 * nb * sizeof *v);
    assert_non_null(x);
    assert_non_null(v);
    double *xr = v, *xi = v + nb, *yr = v + 2 * nb, *yi = v + 3 * nb, *sr = v + 4 * nb,
           *si = v + 5 * nb;
    for (size_t j = 0; j < n; j++)
      x[j] = lcg(&seed), y[j] = 1e-3 * lcg(&seed);
    frFftPlan *p;
    assert_int_equal(fr_fft_plan_make(n, &p, &err), FR_OK);
    fr_fft_real_pair_run(p, x, y, xr, xi, yr, yi);
    for (int s = 0; s < 2; s++) {
      const double *u = s ? y : x, *ur = s ? yr : xr, *ui = s ? yi : xi;
      if (n % 2 == 0) { /* the bits of the single transform */
        fr_fft_real_run(p, u, sr, si);
        assert_memory_equal(ur, sr, nb * sizeof *sr);
        assert_memory_equal(ui, si, nb * sizeof *si);
      }
      for (size_t k = 0; k < nb; k++)
        fr_check_bin(u, n, k, ur[k], ui[k], s ? "pair, second" : "pair, first");
    }
    fr_fft_plan_free(p);
    free(x);
    free(v);
  }
}

/* The textbook radix-2 loop: bit reversal, then stage after stage, group after group. */
static void fr_fft_plain(double *re, double *im, size_t n, int sign) {
  double *tw = malloc(n * sizeof *tw);
  assert_non_null(tw);
  for (size_t j = 0; j < n / 2; j++) {
    tw[2 * j] = cos(2.0 * PI * (double)j / (double)n);
    tw[2 * j + 1] = sin(2.0 * PI * (double)j / (double)n);
  }
  for (size_t i = 1, j = 0; i < n; i++) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j], re[j] = t;
      t = im[i];
      im[i] = im[j], im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1)
    for (size_t s = 0; s < n; s += len)
      for (size_t k = 0; k < len / 2; k++) {
        double wr = tw[2 * k * (n / len)], wi = sign * tw[2 * k * (n / len) + 1];
        size_t a = s + k, b = a + len / 2;
        double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
  free(tw);
}

/* The library's radix-2 transform gives the plain loop's bits (the spectra the metrics write
   stay the same bytes whatever order a faster transform runs its butterflies in). */
static void test_fft_pow2_bits(void **state) {
  (void)state;
  static const size_t lens[] = {2, 64, 2048, 4096, 1 << 15};
  uint64_t seed = 5;
  frError err;
  for (size_t li = 0; li < sizeof lens / sizeof lens[0]; li++)
    for (int sign = -1; sign <= 1; sign += 2) {
      size_t n = lens[li];
      double *b = malloc(4 * n * sizeof *b), *re = b, *im = b + n, *pr = b + 2 * n, *pi = b + 3 * n;
      assert_non_null(b);
      for (size_t j = 0; j < n; j++)
        re[j] = pr[j] = lcg(&seed), im[j] = pi[j] = lcg(&seed);
      assert_int_equal(fr_fft_complex(re, im, n, sign, &err), FR_OK);
      fr_fft_plain(pr, pi, n, sign);
      if (memcmp(re, pr, n * sizeof *re) || memcmp(im, pi, n * sizeof *im))
        fail_msg("n = %zu, sign %d: not the plain loop's bits", n, sign);
      free(b);
    }
}

/* Forward then inverse (unscaled) returns n x; sum |x|^2 = sum |X|^2 / n. */
static void test_round_trip_and_parseval(void **state) {
  (void)state;
  static const size_t lens[] = {1024, 1000, 4099};
  uint64_t seed = 7;
  frError err;
  for (size_t li = 0; li < 3; li++) {
    size_t n = lens[li];
    double *re = malloc(n * sizeof *re), *im = malloc(n * sizeof *im), *x0 = malloc(n * sizeof *x0);
    assert_non_null(re);
    assert_non_null(im);
    assert_non_null(x0);
    double e_t = 0, e_f = 0;
    for (size_t j = 0; j < n; j++) {
      re[j] = x0[j] = lcg(&seed);
      im[j] = 0;
      e_t += x0[j] * x0[j];
    }
    assert_int_equal(fr_fft_complex(re, im, n, -1, &err), FR_OK);
    for (size_t k = 0; k < n; k++)
      e_f += re[k] * re[k] + im[k] * im[k];
    assert_true(fabs(e_f / (double)n / e_t - 1) < 1e-12);
    assert_int_equal(fr_fft_complex(re, im, n, +1, &err), FR_OK);
    for (size_t j = 0; j < n; j++) {
      assert_true(fabs(re[j] / (double)n - x0[j]) < 1e-12);
      assert_true(fabs(im[j] / (double)n) < 1e-12);
    }
    free(re);
    free(im);
    free(x0);
  }
  double z = 0;
  assert_int_equal(fr_fft_complex(&z, &z, 0, -1, &err), FR_ERR_INPUT);
}

/* A sine of amplitude A on a bin of the segment: the PSD integrates to A^2/2 exactly (Hann
 * spreads it over three bins), and peaks at its frequency. */
static void test_welch_sine(void **state) {
  (void)state;
  double fs = 1000, amp = 3.0, f0 = 62.5; /* bin 64 of a 1024-sample segment */
  size_t n = 10000, nseg = 1024, nb = nseg / 2 + 1;
  double *x = malloc(n * sizeof *x), *f = malloc(nb * sizeof *f), *p = malloc(nb * sizeof *p);
  assert_non_null(x);
  assert_non_null(f);
  assert_non_null(p);
  for (size_t i = 0; i < n; i++)
    x[i] = amp * sin(2 * PI * f0 * (double)i / fs);
  frError err;
  assert_int_equal(fr_psd_welch(x, n, fs, nseg, f, p, &err), FR_OK);
  double s = 0;
  size_t kmax = 0;
  for (size_t k = 0; k < nb; k++) {
    s += p[k] * fs / (double)nseg;
    if (p[k] > p[kmax]) kmax = k;
  }
  assert_true(fabs(s / (amp * amp / 2) - 1) < 1e-10);
  assert_true(fabs(f[kmax] - f0) < 1e-12);
  assert_int_equal(fr_psd_welch(x, 10, fs, 20, f, p, &err), FR_ERR_INPUT);
  free(x);
  free(f);
  free(p);
}

/* Uniform white noise on [-1, 1): variance 1/3, flat one-sided PSD (1/3) / (fs/2). */
static void test_welch_white_noise(void **state) {
  (void)state;
  double fs = 2000;
  size_t n = 400000, nseg = 500, nb = nseg / 2 + 1;
  double *x = malloc(n * sizeof *x), *f = malloc(nb * sizeof *f), *p = malloc(nb * sizeof *p);
  assert_non_null(x);
  assert_non_null(f);
  assert_non_null(p);
  uint64_t seed = 99;
  double ms = 0;
  for (size_t i = 0; i < n; i++) {
    x[i] = lcg(&seed);
    ms += x[i] * x[i];
  }
  ms /= (double)n;
  frError err;
  assert_int_equal(fr_psd_welch(x, n, fs, nseg, f, p, &err), FR_OK);
  double s = 0, level = (1.0 / 3.0) / (fs / 2), mean_mid = 0;
  for (size_t k = 0; k < nb; k++)
    s += p[k] * fs / (double)nseg;
  for (size_t k = 10; k < 240; k++)
    mean_mid += p[k] / 230.0;
  assert_true(fabs(s / ms - 1) < 0.01);           /* Parseval, to the estimator's scatter */
  assert_true(fabs(mean_mid / level - 1) < 0.01); /* flat level */
  free(x);
  free(f);
  free(p);
}

/* The Welch segment rule: the smallest power of two of at least 4 s, halved until 3 segments
 * fit (50 % overlap), at most the record; a given length rounded, at least 2 samples. */
static void test_psd_segment(void **state) {
  (void)state;
  assert_int_equal(fr_psd_segment(10000, 100, 0), 512);
  assert_int_equal(fr_psd_segment(1000, 100, 0), 256); /* 2 x 1000 < 4 x 512 */
  assert_int_equal(fr_psd_segment(5, 100, 0), 5);
  assert_int_equal(fr_psd_segment(10000, 1024, 0), 4096);
  assert_int_equal(fr_psd_segment(10000, 100, 2.5), 250);
  assert_int_equal(fr_psd_segment(10000, 100, 0.001), 2);
  assert_int_equal(fr_psd_segment(100, 100, 3), 100);
}

/* The weighted PSD: unweighted it is fr_psd_welch's, bit for bit; a Wk-weighted sine's mean
 * square is |Wk(f0)|^2 of the sine's (digital realisation; the filters' start-up aside). */
static void test_psd_weighted(void **state) {
  (void)state;
  double fs = 512, f0 = 8;
  size_t n = 20480, nseg = fr_psd_segment(n, fs, 0), nb = nseg / 2 + 1;
  double *x = malloc(n * sizeof *x), *f = malloc(nb * sizeof *f), *p = malloc(2 * nb * sizeof *p);
  assert_non_null(x);
  assert_non_null(f);
  assert_non_null(p);
  for (size_t i = 0; i < n; i++)
    x[i] = sin(2 * PI * f0 * (double)i / fs);
  frError err;
  assert_int_equal(fr_psd_welch(x, n, fs, nseg, f, p, &err), FR_OK);
  assert_int_equal(fr_psd_weighted(x, n, fs, FR_W_NONE, nseg, f, p + nb, &err), FR_OK);
  assert_memory_equal(p, p + nb, nb * sizeof *p);
  assert_int_equal(fr_psd_weighted(x, n, fs, FR_W_K, nseg, f, p + nb, &err), FR_OK);
  double s = 0, sw = 0, g = fr_weighting_digital(FR_W_K, f0, fs);
  for (size_t k = 0; k < nb; k++)
    s += p[k], sw += p[nb + k];
  assert_true(fabs(sw / s / (g * g) - 1) < 0.01);
  assert_int_equal(fr_psd_weighted(x, 10, fs, FR_W_K, 20, f, p, &err), FR_ERR_INPUT);
  free(x);
  free(f);
  free(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fft_vs_direct_dft), cmocka_unit_test(test_fft_pair),
      cmocka_unit_test(test_fft_pow2_bits),     cmocka_unit_test(test_round_trip_and_parseval),
      cmocka_unit_test(test_welch_sine),        cmocka_unit_test(test_welch_white_noise),
      cmocka_unit_test(test_psd_segment),       cmocka_unit_test(test_psd_weighted),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
