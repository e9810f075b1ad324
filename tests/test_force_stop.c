/* Tests of src/vehicle/force_stop.c: no force inside the clearance, k1 d + k3 d^3 + c d' beyond,
 * never pulling. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_stop(void **state) {
  (void)state;
  frStopModel s = {0.05, 2e4, 5e7, 100.0};
  fr_assert_near(fr_stop_force(&s, 0.04, 1.0), 0.0, 0);
  double d = 0.01;
  fr_assert_near(fr_stop_force(&s, 0.06, 0.5), 2e4 * d + 5e7 * d * d * d + 50.0, 1e-9);
  fr_assert_near(fr_stop_force(&s, 0.0501, -10.0), 0.0, 0); /* never pulls */
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_stop)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
