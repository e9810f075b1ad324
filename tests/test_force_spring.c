/* Tests of src/vehicle/force_spring.c: linear rate with free length and preload; a curve. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_spring(void **state) {
  (void)state;
  frSpringModel s;
  memset(&s, 0, sizeof s);
  s.rate = 30000, s.free_length = 0.5, s.preload = 200;
  fr_assert_near(fr_spring_force(&s, 0.4), 200 + 3000, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.5), 200, 1e-12);
  s.ncurve = 3; /* progressive: 20 kN/m to 0.05 m, then 60 kN/m */
  double c[] = {0.0, 0.0, 0.05, 1000.0, 0.10, 4000.0};
  memcpy(s.curve, c, sizeof c);
  fr_assert_near(fr_spring_force(&s, 0.475), 200 + 500, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.42), 200 + 1000 + 60000 * 0.03, 1e-9);
  fr_assert_near(fr_spring_force(&s, 0.38), 200 + 1000 + 60000 * 0.07, 1e-9); /* beyond */
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_spring)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
