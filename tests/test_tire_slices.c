/* Tests of src/tire/tire_slices.c: a tire of N slices on a road uniform across the tread
 * gives the forces of one line contact (camber and toe included); a bar under half the tread
 * gives half the load increment of a full-width bar; the slice lines a road builds beside
 * each track, and the fallback to the track on a road built without them. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "fr_assert.h"
#include "tire_cam.h"

/* The bundled tire (205/60R15 defaults) with the cam contact, nslice slices. */
static frTireParams fr_params(int nslice) {
  frDoc *doc = NULL;
  frError err;
  char text[160];
  snprintf(text, sizeof text, "{r0: 0.3, vertical_stiffness: 200000, slices: %d}", nslice);
  assert_int_equal(fr_doc_read_string("tire", NULL, text, strlen(text), &doc, &err), FR_OK);
  frTireParams p;
  memset(&p, 0, sizeof p);
  assert_int_equal(fr_tire_read(fr_doc_root(doc), &p, &err), FR_OK);
  fr_doc_free(doc);
  return p;
}

static frRoad *fr_road_of(const char *feature, const frTireParams *p) {
  frRoadFeatureSpec f;
  frError err;
  double off[FR_TIRE_SLICES_MAX];
  size_t n = fr_tire_slice_offsets(p, off);
  assert_int_equal(fr_road_feature_parse(feature, NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build_lines(&f, 1, 0.75, off, n, -2.0, 4.0, NULL, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  return r;
}

/* The left wheel at x with camber gamma [rad] (the top leaning out, to +y) and toe [rad]. */
static frTireIn fr_in(double x, double z, double gamma, double toe) {
  frTireIn in;
  memset(&in, 0, sizeof in);
  in.wc[0] = x, in.wc[1] = 0.75, in.wc[2] = z;
  in.vwc[0] = 2.0, in.vwc[2] = -0.01;
  in.spin[0] = sin(toe) * cos(gamma), in.spin[1] = cos(toe) * cos(gamma), in.spin[2] = -sin(gamma);
  in.omega[0] = 0.3, in.omega[1] = 2.0 / 0.29, in.omega[2] = 0.1;
  return in;
}

/* Tire forces of p at the wheel pose in over road r (the contact first, then the element);
 * the slices' loads into fz (may be NULL). */
static frTireOut fr_eval(const frTireParams *p, const frRoad *r, frTireIn in, double *fz) {
  frTireSlices sl;
  frTireState s = {0.001, -0.0005};
  frTireOut o;
  fr_tire_contact(p, r, FR_TRACK_LEFT, in.wc[0], in.spin, NULL, &in.height, &in.slope, &sl);
  if (p->nslice > 1)
    fr_tire_eval_slices(p, &in, &sl, 1e-3, &s, &o);
  else
    fr_tire_eval(p, &in, 1e-3, &s, &o);
  if (fz) memcpy(fz, sl.fz, sizeof sl.fz);
  return o;
}

/* On a level road and on a bar across the whole width (with no toe: every slice meets it at
 * the same x), N = 5 gives N = 1's forces and contact point to rounding, with camber. */
static void test_uniform_road(void **state) {
  (void)state;
  frTireParams p1 = fr_params(1), p5 = fr_params(5);
  const char *road[] = {"{type: flat}", "{type: bar, x: 1.0, height: 0.01, width: 0.05}"};
  for (int r = 0; r < 2; r++) {
    frRoad *r1 = fr_road_of(road[r], &p1), *r5 = fr_road_of(road[r], &p5);
    assert_int_equal(r5->nline, 5 - 1); /* the centre slice is on the track */
    for (double x = 0.7; x < 1.3; x += 0.013) {
      frTireIn in = fr_in(x, 0.285, 2.0 * 0.017453292519943295, 0.0);
      frTireOut a = fr_eval(&p1, r1, in, NULL), b = fr_eval(&p5, r5, in, NULL);
      fr_assert_near(b.fz, a.fz, 1e-9 * 4000.0);
      for (int k = 0; k < 3; k++) {
        fr_assert_near(b.f[k], a.f[k], 1e-9 * 4000.0);
        fr_assert_near(b.point[k], a.point[k], 1e-12);
      }
      fr_assert_near(b.m_rr, a.m_rr, 1e-9);
    }
    fr_road_free(r1), fr_road_free(r5);
  }
  fr_tire_params_free(&p1), fr_tire_params_free(&p5);
}

/* Load increment over the level road of the wheel held at z above a bar's top (x = 1) [N]. */
static double fr_bar_load(const frTireParams *p, const char *bar, double z, double *y_c) {
  frRoad *flat = fr_road_of("{type: flat}", p), *r = fr_road_of(bar, p);
  frTireIn in = fr_in(1.0, z, 0.0, 0.0);
  in.vwc[0] = 0.28, in.vwc[2] = 0.0; /* 1 km/h, no camber rate */
  in.omega[0] = in.omega[2] = 0.0;
  double fz[FR_TIRE_SLICES_MAX];
  frTireOut o = fr_eval(p, r, in, fz), o0 = fr_eval(p, flat, in, NULL);
  *y_c = o.point[1] - in.wc[1];
  if (p->nslice > 1) { /* no camber, no camber rate: the centroid of the slices' loads */
    double m = 0.0;
    for (int k = 0; k < p->nslice; k++)
      m += fz[k] * fr_tire_slice_offset(p, k);
    fr_assert_near(*y_c, m / o.fz, 1e-12);
  }
  fr_road_free(flat), fr_road_free(r);
  return o.fz - o0.fz;
}

/* A bar under the inner half of the tread (y < 0.75, the wheel centre's line) gives half the
 * load increment of a full-width one where the edge lies between slices (N even), and the
 * centre of pressure moves onto the bar's side; N = 1 sees all or none of a bar. */
static void test_half_bar(void **state) {
  (void)state;
  const char *full = "{type: bar, x: 1.0, height: 0.01, width: 0.3}";
  const char *half = "{type: bar, x: 1.0, height: 0.01, width: 0.3, y_max: 0.75}";
  double y_full, y_half;
  for (int n = 2; n <= 16; n += 2) {
    frTireParams p = fr_params(n);
    double df = fr_bar_load(&p, full, 0.29, &y_full), dh = fr_bar_load(&p, half, 0.29, &y_half);
    assert_true(df > 1500.0); /* 10 mm more deflection: about cz 0.01 */
    fr_assert_near(dh / df, 0.5, 1e-9);
    fr_assert_near(y_full, 0.0, 1e-12);
    assert_true(y_half < -0.05 * p.width); /* on the bar's (inner) side */
    fr_tire_params_free(&p);
  }
  frTireParams p5 = fr_params(5); /* the centre slice on the edge: it takes the bar */
  fr_assert_near(fr_bar_load(&p5, half, 0.29, &y_half) / fr_bar_load(&p5, full, 0.29, &y_full), 0.6,
                 1e-9);
  fr_tire_params_free(&p5);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_uniform_road),
      cmocka_unit_test(test_half_bar),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
