/* Tests of src/road/road_track.c and src/road/road_flat.c: tracks are the sum of their features,
 * the segment search and interpolation, the feature table read from YAML. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "road_internal.h"
#include "vehicle_test.h"

static void test_flat_and_sum(void **state) {
  (void)state;
  frRoadFeatureSpec f[2];
  frError err;
  assert_int_equal(fr_road_feature_parse("{type: flat, height: 0.02}", NULL, &f[0], &err), FR_OK);
  assert_int_equal(
      fr_road_feature_parse("{type: ramp, x: 1, length: 2, height: 0.1}", NULL, &f[1], &err),
      FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(f, 2, 0.75, -5.0, 10.0, &r, &err), FR_OK);
  fr_road_specs_free(f, 2);
  fr_assert_near(fr_road_track_y(r, FR_TRACK_LEFT), 0.75, 0);
  fr_assert_near(fr_road_track_y(r, FR_TRACK_RIGHT), -0.75, 0);
  for (int k = 0; k < 2; k++) {
    fr_assert_near(fr_road_height(r, k, -3.0), 0.02, 1e-15);
    fr_assert_near(fr_road_height(r, k, 2.0), 0.02 + 0.05, 1e-15);
    fr_assert_near(fr_road_height(r, k, 5.0), 0.12, 1e-15);
    fr_assert_near(fr_road_height(r, k, 50.0), 0.12, 1e-15); /* clamped beyond the end */
  }
  const frRoadTrack *t = &r->track[0];
  for (size_t i = 0; i + 1 < t->n; i++)
    assert_true(t->x[i + 1] > t->x[i]);
  assert_int_equal(fr_road_segment(t, 1.5), 1);
  fr_road_free(r);
}

static void test_load_yaml(void **state) {
  (void)state;
  const char *y = "road:\n  - {type: flat}\n  - {type: bar, x: 5.0, height: 0.01, width: 0.01}\n";
  frDoc *doc = NULL;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_doc_read_string("s.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  frCfg seq;
  size_t n = 0;
  assert_int_equal(fr_cfg_seq(fr_doc_root(doc), "road", FR_REQUIRED, &seq, &n, &err), FR_OK);
  assert_int_equal(n, 2);
  frRoadFeatureSpec f[2];
  assert_int_equal(fr_road_features_read(seq, n, f, &err), FR_OK);
  assert_ptr_equal(f[1].ops, &fr_road_bar_ops);
  assert_int_equal(fr_doc_check_unknown(doc, &err), FR_OK);
  fr_road_specs_free(f, 2);
  fr_doc_free(doc);
  /* an unknown feature type names the file, line and key */
  const char *bad = "road:\n  - {type: speedbump, x: 1}\n";
  assert_int_equal(fr_doc_read_string("s.yaml", NULL, bad, strlen(bad), &doc, &err), FR_OK);
  fr_cfg_seq(fr_doc_root(doc), "road", FR_REQUIRED, &seq, &n, &err);
  assert_int_equal(fr_road_features_read(seq, n, f, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "s.yaml:2:"));
  assert_non_null(strstr(err.msg, "type"));
  fr_road_specs_free(f, 1);
  fr_doc_free(doc);
  /* a feature made from one flow mapping refuses keys its type does not have */
  assert_int_equal(fr_road_feature_parse("{type: flat, x: 1}", NULL, f, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "feature:1:"));
  assert_null(f[0].content);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_flat_and_sum),
      cmocka_unit_test(test_load_yaml),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
