/* Tests of flexbody/fb_signal.c: the RMSI (paper Eq. 10) against its closed form on a sine,
 * strided input, window edges between samples, the record ends, bad arguments; and that
 * fr_rmsi (src/metrics/metrics.c) is the same computation bit for bit. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/fb_signal.h"
#include "flexride/metrics.h"

#define PI 3.14159265358979323846

/* RMSI^2 of A sin(w t) over the centred window dT: A^2 [1/2 - cos(2wt) sin(w dT)/(2 w dT)]
 * (exact), checked away from the ends, for a window that holds a whole number of samples
 * and one whose edges fall between samples. */
static void test_sine_closed_form(void **state) {
  (void)state;
  enum { N = 6000 };
  static double a[2 * N], r[N];
  double fs = 2000, amp = 1.7, w = 2 * PI * 4.0;
  for (size_t i = 0; i < N; i++) {
    a[2 * i] = amp * sin(w * (double)i / fs);
    a[2 * i + 1] = 1e9; /* the other channel of an interleaved record: must not be read */
  }
  const double windows[] = {0.04, 0.04321};
  for (int k = 0; k < 2; k++) {
    double dt = windows[k];
    assert_int_equal(fb_rmsi(a, N, 2, fs, dt, r, NULL), FB_OK);
    double worst = 0;
    for (size_t i = 100; i + 100 < N; i++) {
      double t = (double)i / fs;
      double want = amp * sqrt(0.5 - cos(2 * w * t) * sin(w * dt) / (2 * w * dt));
      worst = fmax(worst, fabs(r[i] / want - 1));
    }
    assert_true(worst < 1e-6);
  }
}

/* Whole periods in the window: exactly A / sqrt 2; a constant is itself up to the record
 * ends (the window cut to the part inside the record). */
static void test_whole_periods_and_ends(void **state) {
  (void)state;
  enum { N = 4001 };
  static double a[N], r[N];
  for (int k = 0; k < N; k++)
    a[k] = 3.0 * sin(2 * PI * k / 10.0 + 0.3); /* 100 Hz at 1 kHz */
  assert_int_equal(fb_rmsi(a, N, 1, 1000.0, 0.04, r, NULL), FB_OK);
  for (int k = 22; k < N - 22; k++)
    assert_true(fabs(r[k] - 3.0 * sqrt(0.5)) < 1e-12);
  for (int k = 0; k < N; k++)
    a[k] = -2.0;
  assert_int_equal(fb_rmsi(a, N, 1, 1000.0, 0.04, r, NULL), FB_OK);
  for (int k = 0; k < N; k++)
    assert_true(fabs(r[k] - 2.0) < 1e-13);
}

static void test_bad_arguments(void **state) {
  (void)state;
  double a[4] = {1, 2, 3, 4}, r[4];
  fbError err;
  assert_int_equal(fb_rmsi(a, 1, 1, 1000.0, 0.04, r, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "at least 2 samples"));
  assert_int_equal(fb_rmsi(a, 4, 1, 0.0, 0.04, r, &err), FB_ERR_INPUT);
  assert_int_equal(fb_rmsi(a, 4, 1, 1000.0, -1.0, r, &err), FB_ERR_INPUT);
  assert_int_equal(fb_rmsi(a, 4, 1, 1000.0, NAN, r, &err), FB_ERR_INPUT);
}

/* One RMSI in the program: the metrics' fr_rmsi gives the same bits. */
static void test_same_as_fr_rmsi(void **state) {
  (void)state;
  enum { N = 3000 };
  static double a[N], r1[N], r2[N];
  for (int k = 0; k < N; k++)
    a[k] = sin(0.013 * k * k / N) + 0.2 * cos(0.7 * k);
  frError err;
  assert_int_equal(fr_rmsi(a, N, 1000.0, 0.04, r1, &err), FR_OK);
  assert_int_equal(fb_rmsi(a, N, 1, 1000.0, 0.04, r2, NULL), FB_OK);
  assert_memory_equal(r1, r2, sizeof r1);
  assert_int_equal(fr_rmsi(a, 1, 1000.0, 0.04, r1, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "at least 2 samples"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sine_closed_form),
      cmocka_unit_test(test_whole_periods_and_ends),
      cmocka_unit_test(test_bad_arguments),
      cmocka_unit_test(test_same_as_fr_rmsi),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
