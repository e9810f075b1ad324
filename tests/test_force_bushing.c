/* Tests of src/vehicle/force_bushing.c: per-axis stiffness and damping, load on the second body. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "force_test.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_bushing(void **state) {
  (void)state;
  frBushingModel b;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_BUSHING,
                                      "{stiffness: [1e6, 2e6, 3e6, 10, 20, 30], "
                                      "damping: [100, 200, 300, 1, 2, 3]}",
                                      &b, sizeof b, &err),
                   FR_OK);
  fr_assert_near(b.k[2], 3e6, 0); /* the common part: the linear rates */
  fr_assert_near(b.c[5], 3, 0);
  double d[6] = {1e-3, -1e-3, 2e-3, 0.1, 0.0, -0.2}, w[6] = {0.1, 0, 0, 0, 1, 0}, f[6];
  fr_bushing_load(&b, d, w, f);
  fr_assert_near(f[0], -(1000 + 10), 1e-9);
  fr_assert_near(f[1], 2000, 1e-9);
  fr_assert_near(f[2], -6000, 1e-9);
  fr_assert_near(f[3], -1, 1e-12);
  fr_assert_near(f[4], -2, 1e-12);
  fr_assert_near(f[5], 6, 1e-12);
  fr_force_elem_free(&b.e);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_bushing)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
