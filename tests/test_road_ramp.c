/* Tests of src/road_ramp.c: linear rise over its length, constant after. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_ramp(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  memset(&f, 0, sizeof f);
  f.ops = &fr_road_ramp_ops;
  f.p[0] = 1.0, f.p[1] = 4.0, f.p[2] = -0.2;
  fr_assert_near(f.ops->height(&f, 0.5, 0, 0), 0.0, 0);
  fr_assert_near(f.ops->height(&f, 2.0, 0, 0), -0.05, 1e-15);
  fr_assert_near(f.ops->height(&f, 9.0, 0, 1), -0.2, 0);
  double b[2];
  assert_int_equal(f.ops->breaks(&f, 0, 0, 10, b, 2), 2);
  fr_assert_near(b[1], 5.0, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_ramp)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
