/* Tests of src/tire/tire_cam.c: the tandem cam on a flat road, on a rectangular bar against the
 * closed form (cam lift minimised over the bar's top), continuity of the effective road over
 * a 10 mm bar, the pulse length against the contact length, and the run's path with its work
 * (hints, cache) against the full scan, bit for bit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tire_cam.h"
#include "vehicle_test.h"

#define R0 0.3186
/* The MF-Swift 205/60R15 tire (the loader's defaults for the cam factors and contact length). */
static frTireParams fr_params(void) {
  const char *y = "{model: cam, r0: 0.3186, vertical_stiffness: 310500, ellips_shift: 0.8328, "
                  "ellips_length: 1.4634, ellips_height: 0.9551, ellips_order: 1.5257}";
  frDoc *doc = NULL;
  frError err;
  frTireParams p;
  memset(&p, 0, sizeof p);
  assert_int_equal(fr_doc_read_string("t.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  assert_int_equal(fr_tire_read(fr_doc_root(doc), &p, &err), FR_OK);
  fr_doc_free(doc);
  assert_ptr_equal(p.ops, &fr_tire_cam_ops);
  return p;
}

/* Independent closed form: super-ellipse lift (a_e = ELLIPS_LENGTH r0, b_e = ELLIPS_HEIGHT r0,
   c_e = ELLIPS_ORDER), minimised over [u0, u1]. */
static double fr_lift(double u) {
  double a_e = 1.4634 * R0, b_e = 0.9551 * R0, c_e = 1.5257, v = fabs(u) / a_e;
  return b_e * (1.0 - pow(1.0 - pow(v, c_e), 1.0 / c_e));
}
static double fr_cam_on_box(double xc, double xa, double xb, double h) {
  double u0 = xa - xc, u1 = xb - xc, zmin;
  if (u0 <= 0.0 && u1 >= 0.0)
    zmin = 0.0;
  else
    zmin = fr_lift(u0 > 0.0 ? u0 : u1);
  return fmax(0.0, h - zmin);
}

static frRoad *fr_bar(double x, double h, double w) {
  char y[128];
  snprintf(y, sizeof y, "{type: bar, x: %.17g, height: %.17g, width: %.17g}", x, h, w);
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(fr_road_feature_parse(y, NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -5.0, 10.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  return r;
}

static void test_flat(void **state) {
  (void)state;
  frTireParams p = fr_params();
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(fr_road_feature_parse("{type: flat}", NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -5.0, 10.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  double h, s;
  p.ops->effective_road(&p, &r->track[0], 1.234, &h, &s);
  fr_assert_near(h, 0.0, 1e-15);
  fr_assert_near(s, 0.0, 1e-15);
  fr_road_free(r);
  fr_tire_params_free(&p);
}

static void test_bar_closed_form(void **state) {
  (void)state;
  frTireParams p = fr_params();
  frRoad *r = fr_bar(2.0, 0.01, 0.01);
  double xa = 2.0 - 0.005 + 1e-4, xb = 2.0 + 0.005 - 1e-4; /* the bar's top */
  for (double xc = 1.7; xc < 2.3; xc += 0.00137) {
    double got = fr_cam_height(&p, &r->track[0], xc);
    fr_assert_near(got, fr_cam_on_box(xc, xa, xb, 0.01), 1e-12);
  }
  fr_road_free(r);
  fr_tire_params_free(&p);
}

static void test_pulse_smooth_and_long(void **state) {
  (void)state;
  frTireParams p = fr_params();
  frRoad *r = fr_bar(2.0, 0.01, 0.01);
  double prev = 0.0, jump = 0.0, first = 1e9, last = -1e9, dx = 1e-5;
  for (double x = 1.5; x < 2.5; x += dx) {
    double h, s;
    p.ops->effective_road(&p, &r->track[0], x, &h, &s);
    jump = fmax(jump, fabs(h - prev));
    prev = h;
    if (h > 1e-3) first = fmin(first, x), last = fmax(last, x);
  }
  /* no step: successive samples 10 um apart differ by far less than the bar height */
  assert_true(jump < 2e-5);
  /* the enveloped pulse (above 10 % of the bar height) is longer than the bar by about the
     contact length 2a: 1.49 (2a) with the MF-Swift 205/60R15 cam factors */
  double two_a = 2.0 * fr_tire_half_length(&p, p.fz_nom / p.cz), len = last - first;
  printf("pulse length (h > 1 mm) %.4f m, bar 0.010 m, contact length %.4f m\n", len, two_a);
  assert_true(len > 0.01 + 1.0 * two_a && len < 0.01 + 1.6 * two_a);
  fr_road_free(r);
  fr_tire_params_free(&p);
}

static frRoad *fr_road_of(const char *spec, double x0, double x1) {
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(fr_road_feature_parse(spec, NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, x0, x1, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  return r;
}

/* The effective road with the work equals the one without, bit for bit, at x: counts the
   differences. */
static int fr_work_differs(const frTireParams *p, const frRoadTrack *t, double x, void *w) {
  double h0, s0, h1, s1;
  p->ops->effective_road(p, t, x, &h0, &s0);
  p->ops->effective_road_work(p, t, x, w, &h1, &s1);
  int d = memcmp(&h0, &h1, sizeof h0) != 0 || memcmp(&s0, &s1, sizeof s0) != 0;
  if (d) printf("x = %.17g: %.17g %.17g against %.17g %.17g\n", x, h0, s0, h1, s1);
  return d;
}

/* A wheel rolling along (4.2 mm a step, as at 60 km/h and dt = 0.25 ms), then jumping back
   and forth at random, over and beyond the road's ends, for several cam orders. */
static void fr_check_work(const char *cam, const frRoad *r, double x0, double x1) {
  frTireParams p = fr_params();
  if (cam) {
    frDoc *doc = NULL;
    frError err;
    assert_int_equal(fr_doc_read_string("t.yaml", NULL, cam, strlen(cam), &doc, &err), FR_OK);
    fr_tire_params_free(&p);
    assert_int_equal(fr_tire_read(fr_doc_root(doc), &p, &err), FR_OK);
    fr_doc_free(doc);
  }
  void *w = fr_tire_work_new(&p);
  assert_non_null(w);
  int bad = 0;
  for (int k = 0; k < 2; k++)
    for (double x = x0; x < x1; x += 0.0041666)
      bad += fr_work_differs(&p, &r->track[k], x, w);
  unsigned long long s = 7;
  for (int i = 0; i < 4000; i++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double x = x0 - 1.0 + (x1 - x0 + 2.0) * (double)(s >> 11) / 9007199254740992.0;
    bad += fr_work_differs(&p, &r->track[i & 1], x, w);
  }
  const double odd[] = {NAN, INFINITY, -INFINITY, -1e300, 1e300};
  for (size_t i = 0; i < sizeof odd / sizeof *odd; i++)
    bad += fr_work_differs(&p, &r->track[0], odd[i], w);
  assert_int_equal(bad, 0);
  fr_tire_work_free(w);
  fr_tire_params_free(&p);
}

static void test_work_bit_identical(void **state) {
  (void)state;
  frRoad *iso = fr_road_of("{type: iso8608, class: C, seed: 1, x: 5.0, fade_in: 5.0, "
                           "spacing: 0.02}",
                           -2.0, 80.0);
  frRoad *rough =
      fr_road_of("{type: iso8608, class: H, seed: 3, x: 0.0, spacing: 0.005}", 0.0, 20.0);
  frRoad *bar = fr_bar(2.0, 0.01, 0.01);
  const char *orders[] = {
      NULL, "{model: cam, r0: 0.3186, vertical_stiffness: 310500, ellips_order: 1.01}",
      "{model: cam, r0: 0.3186, vertical_stiffness: 310500, ellips_order: 2.5}",
      "{model: cam, r0: 0.3186, vertical_stiffness: 310500, ellips_order: 9}"};
  for (size_t i = 0; i < sizeof orders / sizeof *orders; i++) {
    fr_check_work(orders[i], iso, -1.0, 80.0);
    fr_check_work(orders[i], rough, -1.0, 9.0);
    fr_check_work(orders[i], bar, 1.0, 3.0);
  }
  fr_road_free(iso);
  fr_road_free(rough);
  fr_road_free(bar);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_flat),
      cmocka_unit_test(test_bar_closed_form),
      cmocka_unit_test(test_pulse_smooth_and_long),
      cmocka_unit_test(test_work_bit_identical),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
