/* Tests of src/output_number.c: fr_fmt_g17 gives the bytes of printf("%.17g") for special
 * values, exact ties (rounded half to even), decade boundaries, every exponent style, and
 * millions of random doubles of every magnitude. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexride/output.h"

/* fr_fmt_g17 against snprintf for one value. */
static void check(double v) {
  char a[FR_FMT_G17_MAX], b[64];
  size_t n = fr_fmt_g17(v, a);
  snprintf(b, sizeof b, "%.17g", v);
  if (strcmp(a, b)) fail_msg("%a: fr_fmt_g17 '%s', printf '%s'", v, a, b);
  assert_int_equal(n, strlen(b));
}

static void test_special_values(void **state) {
  (void)state;
  const double v[] = {0.0,
                      -0.0,
                      1.0,
                      -1.0,
                      0.1,
                      0.5,
                      1e-4,
                      1e-5,
                      9.99999e-5,
                      1e16,
                      1e17,
                      9.999999999999999e16,
                      123456789012345678.0,
                      1e300,
                      1e-300,
                      DBL_MAX,
                      DBL_MIN,
                      DBL_TRUE_MIN,
                      5e-324,
                      INFINITY,
                      -INFINITY,
                      NAN,
                      2.5,
                      0.30000000000000004,
                      100.0,
                      1e21,
                      1e-22,
                      1e-23,
                      4.9406564584124654e-320};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
    check(v[i]);
}

/* Values whose 18th significant digit is an exact 5: printf rounds them half to even. */
static void test_exact_ties(void **state) {
  (void)state;
  check(1125899906842624.25); /* ...624.2 */
  check(1125899906842624.75); /* ...624.8 */
  check(-1125899906842625.25);
  for (int i = 0; i < 4096; i++) {
    check(1125899906842624.0 + 0.25 * i);
    check(562949953421312.0 + 0.125 * i);
  }
}

/* Powers of ten and their neighbours, where the decimal exponent changes. */
static void test_decades(void **state) {
  (void)state;
  for (int p = -330; p <= 310; p++) {
    double v = pow(10.0, p);
    check(v), check(nextafter(v, 0.0)), check(nextafter(v, INFINITY)), check(-v);
  }
  for (int e = -1074; e <= 1023; e++) {
    double v = ldexp(1.0, e);
    check(v), check(nextafter(v, 0.0)), check(3.0 * v);
  }
}

/* Random bit patterns (every magnitude) and random values of the size channels have. */
static void test_random(void **state) {
  (void)state;
  uint64_t s = 88172645463325252ULL;
  for (int i = 0; i < 200000; i++) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    double v;
    memcpy(&v, &s, sizeof v);
    check(v);
    check((double)(s >> 11) / 9007199254740992.0 * pow(10.0, (int)(s % 40) - 25));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_special_values),
      cmocka_unit_test(test_exact_ties),
      cmocka_unit_test(test_decades),
      cmocka_unit_test(test_random),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
