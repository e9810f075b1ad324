/* Tests of src/road/road_bar.c: cross-section areas against geometry (rectangle, trapezoid,
 * circular segment), the angle to the track, the lateral extent. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "road_internal.h"
#include "vehicle_test.h"

static double fr_area(const frRoadTrack *t) {
  double a = 0.0;
  for (size_t i = 0; i + 1 < t->n; i++)
    a += 0.5 * (t->z[i] + t->z[i + 1]) * (t->x[i + 1] - t->x[i]);
  return a;
}

static frRoad *fr_bar_road(int shape, double h, double w, double top, double angle, double ymin,
                           double ymax) {
  static const char *const shapes[] = {"rectangular", "trapezoidal", "half_round"};
  char y[256], tw[64] = "";
  if (shape == 1) snprintf(tw, sizeof tw, ", top_width: %.17g", top);
  snprintf(y, sizeof y,
           "{type: bar, x: 2, height: %.17g, width: %.17g, shape: %s, angle: %.17g, y_min: %.17g, "
           "y_max: %.17g%s}",
           h, w, shapes[shape], angle, ymin, ymax, tw);
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(fr_road_feature_parse(y, NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 5.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  return r;
}

static void test_areas(void **state) {
  (void)state;
  frRoad *r = fr_bar_road(0, 0.01, 0.01, 0, 0, -1e9, 1e9);
  /* rectangle with 0.1 mm edge ramps: area h (w - 1e-4) */
  fr_assert_near(fr_area(&r->track[0]), 0.01 * (0.01 - 1e-4), 1e-12);
  fr_assert_near(fr_road_height(r, 0, 2.0), 0.01, 1e-14);
  fr_assert_near(fr_road_height(r, 1, 2.006), 0.0, 1e-14);
  fr_road_free(r);
  r = fr_bar_road(1, 0.02, 0.10, 0.04, 0, -1e9, 1e9);
  fr_assert_near(fr_area(&r->track[1]), 0.5 * (0.10 + 0.04) * 0.02, 1e-12);
  fr_road_free(r);
  /* half-round: circular segment of chord w and height h, 32 chords within 0.3 % */
  double h = 0.02, w = 0.08, R = (w * w / 4 + h * h) / (2 * h);
  double exact = R * R * acos((R - h) / R) - (R - h) * sqrt(2 * R * h - h * h);
  r = fr_bar_road(2, h, w, 0, 0, -1e9, 1e9);
  fr_assert_near(fr_area(&r->track[0]) / exact, 1.0, 3e-3);
  fr_assert_near(fr_road_height(r, 0, 2.0), h, 1e-12);
  fr_road_free(r);
}

static void test_angle_and_extent(void **state) {
  (void)state;
  /* 30 deg: the bar crosses the left track 0.75 tan 30 ahead, the right one as far behind,
     and is 1/cos 30 wider along each track */
  frRoad *r = fr_bar_road(0, 0.01, 0.02, 0, 30.0, -1e9, 1e9);
  double dx = 0.75 * tan(30.0 * FB_DEG);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.0 + dx), 0.01, 1e-14);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 2.0 - dx), 0.01, 1e-14);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.0), 0.0, 1e-14);
  double half = 0.01 / cos(30.0 * FB_DEG);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.0 + dx + half - 2e-4), 0.01, 1e-14);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.0 + dx + half + 1e-6), 0.0, 1e-14);
  fr_road_free(r);
  /* a bar under the left side only */
  r = fr_bar_road(0, 0.01, 0.02, 0, 0, 0.0, 2.0);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.0), 0.01, 1e-14);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 2.0), 0.0, 1e-14);
  fr_road_free(r);
}

static void test_bad_input(void **state) {
  (void)state;
  const char *y = "bar: {x: 1, height: 0.01, width: 0.05, shape: trapezoidal, top_width: 0.06}\n";
  frDoc *doc = NULL;
  frError err;
  assert_int_equal(fr_doc_read_string("b.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  frCfg m;
  fr_cfg_map(fr_doc_root(doc), "bar", FR_REQUIRED, &m, &err);
  frRoadFeatureSpec f;
  memset(&f, 0, sizeof f);
  assert_int_equal(fr_road_bar_ops.read(m, &f, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "b.yaml:1:"));
  assert_non_null(strstr(err.msg, "top_width"));
  fr_road_specs_free(&f, 1);
  fr_doc_free(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_areas),
      cmocka_unit_test(test_angle_and_extent),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
