/* Tests of src/tire/tire_point.c: the point follower returns the road height and slope below the
 * wheel centre. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "tire_internal.h"
#include "vehicle_test.h"

static void test_point(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(
      fr_road_feature_parse("{type: ramp, x: 1, length: 2, height: 0.1}", NULL, &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 5.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  frTireParams p;
  memset(&p, 0, sizeof p);
  double h, s;
  fr_tire_point_ops.effective_road(&p, &r->track[1], 1.5, &h, &s);
  fr_assert_near(h, 0.025, 1e-15);
  fr_assert_near(s, 0.05, 1e-15);
  fr_tire_point_ops.effective_road(&p, &r->track[1], 4.0, &h, &s);
  fr_assert_near(h, 0.1, 1e-15);
  fr_assert_near(s, 0.0, 1e-15);
  assert_ptr_equal(fr_tire_ops_find("point"), &fr_tire_point_ops);
  assert_ptr_equal(fr_tire_ops_find("cam"), &fr_tire_cam_ops);
  assert_null(fr_tire_ops_find("ftire"));
  fr_road_free(r);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_point)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
