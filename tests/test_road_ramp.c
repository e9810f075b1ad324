/* Tests of src/road/road_ramp.c: linear rise over its length, constant after. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "road_internal.h"
#include "vehicle_test.h"

static void test_ramp(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(
      fr_road_feature_parse("{type: ramp, x: 1, length: 4, height: -0.2}", NULL, &f, &err), FR_OK);
  fr_assert_near(f.ops->height(&f, 0.5, 0, 0), 0.0, 0);
  fr_assert_near(f.ops->height(&f, 2.0, 0, 0), -0.05, 1e-15);
  fr_assert_near(f.ops->height(&f, 9.0, 0, 1), -0.2, 0);
  double b[2];
  assert_int_equal(f.ops->breaks(&f, 0, 0, 10, b, 2), 2);
  fr_assert_near(b[1], 5.0, 0);
  double x = 0.0;
  assert_int_equal(fr_road_feature_position(&f, &x), 1);
  fr_assert_near(x, 1.0, 0);
  fr_road_specs_free(&f, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_ramp)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
