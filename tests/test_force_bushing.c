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

/* The suspension stage evaluates a "linear" bushing in line from the model's k and c (the
 * step's hot path): that must be the op's force bit for bit, as read and as set by hand. */
static void test_bushing_inline_law(void **state) {
  (void)state;
  frBushingModel b;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_BUSHING,
                                      "{stiffness: [1.3e6, 2.7e6, 3.1e5, 17.3, 23.9, 31.1], "
                                      "damping: [101.7, 233.3, 307.9, 1.13, 2.71, 3.37]}",
                                      &b, sizeof b, &err),
                   FR_OK);
  assert_ptr_equal(b.e.ops, &fr_bushing_linear_ops);
  for (int pass = 0; pass < 2; pass++) {
    unsigned s = 12345u;
    for (int n = 0; n < 200; n++) {
      double d[6], w[6], f[6], g[6];
      for (int k = 0; k < 6; k++) {
        s = s * 1103515245u + 12345u, d[k] = ((double)(s >> 8) / 16777216.0 - 0.5) * 1e-2;
        s = s * 1103515245u + 12345u, w[k] = ((double)(s >> 8) / 16777216.0 - 0.5) * 3.0;
      }
      fr_bushing_load(&b, d, w, f);
      for (int k = 0; k < 6; k++)
        g[k] = -(b.k[k] * d[k] + b.c[k] * w[k]);
      assert_memory_equal(f, g, sizeof f);
    }
    b.k[2] = 4.4e5, b.c[4] = 7.5; /* by hand: the op's copy follows */
    assert_int_equal(fr_bushing_linear_set(&b, &err), FR_OK);
  }
  fr_force_elem_free(&b.e);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_bushing),
                                     cmocka_unit_test(test_bushing_inline_law)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
