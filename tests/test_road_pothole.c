/* Tests of src/road/road_pothole.c: depth, edge ramps, volume per width, lateral extent. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "flexride/config.h"

#include "road_internal.h"
#include "vehicle_test.h"

static void test_pothole(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(fr_road_feature_parse("{type: pothole, x: 2, length: 0.5, depth: 0.05, edge: "
                                         "0.05, y_min: -1, y_max: 0}",
                                         NULL, &f, &err),
                   FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 4.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 2.25), -0.05, 1e-15);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 2.025), -0.025, 1e-15);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 2.25), 0.0, 0); /* outside its extent */
  const frRoadTrack *t = &r->track[FR_TRACK_RIGHT];
  double a = 0.0;
  for (size_t i = 0; i + 1 < t->n; i++)
    a += 0.5 * (t->z[i] + t->z[i + 1]) * (t->x[i + 1] - t->x[i]);
  fr_assert_near(a, -0.05 * (0.5 - 0.05), 1e-15); /* trapezoid: depth (length - edge) */
  fr_road_free(r);
}

static void test_bad_extent(void **state) {
  (void)state;
  const char *y = "p: {x: 1, length: 0.5, depth: 0.05, y_min: 0.5, y_max: -0.5}\n";
  frDoc *doc = NULL;
  frError err;
  assert_int_equal(fr_doc_read_string("p.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  frCfg m;
  fr_cfg_map(fr_doc_root(doc), "p", FR_REQUIRED, &m, &err);
  frRoadFeatureSpec f;
  memset(&f, 0, sizeof f);
  assert_int_equal(fr_road_pothole_ops.read(m, &f, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "p.yaml:1:56: p.y_max: expected a value > y_min = 0.5, found -0.5");
  fr_road_specs_free(&f, 1);
  fr_doc_free(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_pothole),
                                     cmocka_unit_test(test_bad_extent)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
