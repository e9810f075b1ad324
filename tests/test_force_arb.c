/* Tests of src/vehicle/force_arb.c: link force k (dz_l - dz_r) / arm^2 for the torsion bar, zero in
 * parallel travel. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "force_test.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_arb(void **state) {
  (void)state;
  frArbModel a;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_ARB, "{stiffness: 9000, damping: 50, arm: 0.5}", &a,
                                      sizeof a, &err),
                   FR_OK);
  fr_assert_near(fr_arb_force(&a, 0.03, 0.03, 0.1, 0.1), 0.0, 1e-12);
  fr_assert_near(fr_arb_force(&a, 0.02, -0.02, 0, 0), -9000.0 * 0.04 / 0.25, 1e-9);
  fr_assert_near(fr_arb_force(&a, 0, 0, 0.5, 0), -50.0 * 0.5 / 0.25, 1e-9);
  fr_force_elem_free(&a.e);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_arb)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
