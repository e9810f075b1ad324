/* Tests of src/vehicle/force_arb.c: link force k (dz_l - dz_r) / arm^2 for the torsion bar, zero in
 * parallel travel. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_arb(void **state) {
  (void)state;
  frArbModel a = {9000.0, 50.0, 0.5};
  fr_assert_near(fr_arb_force(&a, 0.03, 0.03, 0.1, 0.1), 0.0, 1e-12);
  fr_assert_near(fr_arb_force(&a, 0.02, -0.02, 0, 0), -9000.0 * 0.04 / 0.25, 1e-9);
  fr_assert_near(fr_arb_force(&a, 0, 0, 0.5, 0), -50.0 * 0.5 / 0.25, 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_arb)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
