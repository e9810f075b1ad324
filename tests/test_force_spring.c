/* Tests of src/vehicle/force_spring.c, force_spring_curve.c, force_spring_progressive.c: a
 * linear rate with free length and preload; a curve; the rising rate in closed form; the
 * default implementation by the keys, and "model:" choosing one. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "force_test.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_spring(void **state) {
  (void)state;
  frSpringModel s;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING,
                                      "{rate: 30000, free_length: 0.5, preload: 200}", &s, sizeof s,
                                      &err),
                   FR_OK);
  assert_ptr_equal(s.e.ops, &fr_spring_linear_ops);
  fr_assert_near(s.rate, 30000, 0);
  fr_assert_near(fr_spring_force(&s, 0.4), 200 + 3000, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.5), 200, 1e-12);
  fr_force_elem_free(&s.e);
  /* progressive: 20 kN/m to 0.05 m, then 60 kN/m */
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING,
                                      "{free_length: 0.5, preload: 200, curve: [[0.0, 0.0], "
                                      "[0.05, 1000.0], [0.10, 4000.0]]}",
                                      &s, sizeof s, &err),
                   FR_OK);
  assert_ptr_equal(s.e.ops, &fr_spring_curve_ops);
  fr_assert_near(s.rate, 0, 0); /* not linear */
  fr_assert_near(fr_spring_force(&s, 0.475), 200 + 500, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.42), 200 + 1000 + 60000 * 0.03, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.38), 200 + 1000 + 60000 * 0.07, 1e-9); /* beyond */
  fr_force_elem_free(&s.e);
}

/* The rising rate: k(x) = k0 + (k1 - k0) |x| / x1, F = preload + k0 x + (k1 - k0) x |x| / (2 x1):
 * at x1 the force is (k0 + k1) x1 / 2 (the mean rate's), odd in x. */
static void test_progressive(void **state) {
  (void)state;
  frSpringModel s;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING,
                                      "{model: progressive, free_length: 0.5, preload: 100, "
                                      "rate: 20000, rate_end: 60000, deflection_end: 0.1}",
                                      &s, sizeof s, &err),
                   FR_OK);
  assert_ptr_equal(s.e.ops, &fr_spring_progressive_ops);
  fr_assert_near(fr_spring_force(&s, 0.5), 100, 1e-12);
  fr_assert_near(fr_spring_force(&s, 0.4), 100 + 0.5 * (20000 + 60000) * 0.1, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.6), 100 - 0.5 * (20000 + 60000) * 0.1, 1e-9);
  double x = 0.05, v = 0, k, c;
  fr_force_deriv(&s.e, &x, &v, &k, &c);
  fr_assert_near(k, 40000, 1e-9);
  fr_force_elem_free(&s.e);
  /* a falling rate is refused at its key */
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING,
                                      "{model: progressive, free_length: 0.5, rate: 20000, "
                                      "rate_end: 10000, deflection_end: 0.1}",
                                      &s, sizeof s, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "f.yaml:1:"));
  assert_non_null(strstr(err.msg, "rate_end"));
  fr_force_elem_free(&s.e);
  /* a model of another kind is no spring's */
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING, "{model: table, free_length: 0.5, rate: 1}",
                                      &s, sizeof s, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "model"));
  fr_force_elem_free(&s.e);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_spring),
                                     cmocka_unit_test(test_progressive)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
