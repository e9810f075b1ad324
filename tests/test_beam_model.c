/* Tests of flexbody/beam/beam_model.c: validation of physical consistency, section and rigid
 * properties of a stepped beam against hand values, the haversine road, and RMSI of
 * signals with known running RMS. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "beam_test.h"
#include "flexbody/beam.h"

static fbBeamModel base_model(void) { return fr_test_paper_model(0); }

static void test_validate(void **state) {
  (void)state;
  fbError err;
  fbBeamModel m = base_model();
  assert_int_equal(fb_beam_validate(&m, &err), FB_OK);
  m.nregion = 1;
  m.region[0] = (fbBeamRegion){3.5, 4.2, 1e6, 10};
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "region 0"));
  m.nregion = 2;
  m.region[0] = (fbBeamRegion){0.0, 0.5, 1e6, 10};
  m.region[1] = (fbBeamRegion){0.4, 0.9, 1e6, 10};
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "overlap"));
  m = base_model();
  m.EI = 0.0;
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
  m = base_model();
  m.m = -1.0;
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
  m = base_model();
  m.nregion = 1;
  m.region[0] = (fbBeamRegion){1.0, 2.0, -4e6, 0}; /* EI + d_EI < 0 */
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
  m = base_model();
  m.support[1].k_t = 0.0;
  assert_int_equal(fb_beam_validate(&m, &err), FB_ERR_INPUT);
}

/* Mass, centre and inertia of a beam with one heavier region, by hand. */
static void test_rigid_props(void **state) {
  (void)state;
  fbBeamModel m = base_model();
  m.m = 100.0;
  m.nregion = 1;
  m.region[0] = (fbBeamRegion){0.0, 1.0, 0.0, 100.0};
  double M, xc, J;
  fb_beam_rigid_props(&m, &M, &xc, &J);
  assert_true(fabs(M - 500.0) < 1e-9);
  assert_true(fabs(xc - (400.0 * 2.0 + 100.0 * 0.5) / 500.0) < 1e-12);
  double Jo = 100.0 * 64.0 / 3.0 + 100.0 / 3.0; /* about x = 0 */
  assert_true(fabs(J - (Jo - M * xc * xc)) < 1e-9);
  double EI, mu;
  fb_beam_section(&m, 0.5, &EI, &mu);
  assert_true(mu == 200.0);
  fb_beam_section(&m, 1.0, &EI, &mu);
  assert_true(mu == 100.0);
}

/* The impulse: area h w / 2 under each tire, the rear one (x = L) L / v later. */
static void test_road(void **state) {
  (void)state;
  fbBeamModel m = base_model();
  fbBeamRoad r = {10.0, 0.01, 0.02, 0.1};
  double area[2] = {0, 0}, dt = 1e-7, tz[2] = {0, 0};
  for (double t = 0.0; t < 0.6; t += dt)
    for (size_t i = 0; i < 2; i++) {
      double z, zd;
      fb_beam_road(&m, &r, i, t, &z, &zd);
      area[i] += z * r.speed * dt;
      tz[i] += z * t * dt;
    }
  for (size_t i = 0; i < 2; i++)
    assert_true(fabs(area[i] - 0.5 * 0.02 * 0.01) < 1e-8);
  /* centroid in time of each pulse: t0 + w/(2v) (+ L/v for the rear) */
  double c0 = tz[0] * r.speed / area[0], c1 = tz[1] * r.speed / area[1];
  assert_true(fabs(c0 - (0.1 + 0.0005)) < 1e-6);
  assert_true(fabs(c1 - (0.1 + 0.4 + 0.0005)) < 1e-6);
}

/* RMSI of a sine with whole periods in the window is A / sqrt 2; a constant is itself. The
 * window of 0.04 s at 1 kHz spans 40 sample steps: 4 periods of 10 samples. */
static void test_rmsi(void **state) {
  (void)state;
  enum { N = 4001 };
  static double a[N], out[N];
  double fs = 1000.0;
  for (int k = 0; k < N; k++)
    a[k] = 3.0 * sin(2 * 3.14159265358979 * k / 10.0 + 0.3);
  double pk, mn;
  fb_beam_rmsi(a, N, 1, fs, 0.04, out, &pk, &mn);
  for (int k = 22; k < N - 22; k++)
    assert_true(fabs(out[k] - 3.0 * sqrt(0.5)) < 1e-9);
  assert_true(fabs(pk - 3.0 * sqrt(0.5)) < 0.3);
  for (int k = 0; k < N; k++)
    a[k] = -2.0;
  fb_beam_rmsi(a, N, 1, fs, 0.04, out, &pk, &mn);
  assert_true(fabs(pk - 2.0) < 1e-12 && fabs(mn - 2.0) < 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_validate),
      cmocka_unit_test(test_rigid_props),
      cmocka_unit_test(test_road),
      cmocka_unit_test(test_rmsi),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
