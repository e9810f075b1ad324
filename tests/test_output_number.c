/* Tests of src/io/output_number.c: fr_fmt_g17 gives the bytes of printf("%.17g") for special
 * values, exact ties (rounded half to even), decade boundaries, every exponent style, and
 * millions of random doubles of every magnitude; fr_parse_number gives strtod's double bit
 * for bit (and its end) wherever it takes a text: special texts, random doubles in five
 * formats, random digit strings, halfway points and their neighbours. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* ---- fr_parse_number against strtod ---- */

/* The text s: where fr_parse_number takes it, the same double as strtod bit for bit and the
 * same end; returns 1 if it took it. */
static int check_parse(const char *s) {
  double a, b;
  const char *ea = NULL;
  char *eb;
  int took = fr_parse_number(s, &ea, &a);
  b = strtod(s, &eb);
  if (took) {
    if (memcmp(&a, &b, sizeof a) != 0 || ea != eb)
      fail_msg("'%s': fr_parse_number %.17g (end +%td), strtod %.17g (end +%td)", s, a, ea - s, b,
               eb - s);
  }
  return took;
}

static void test_parse_special(void **state) {
  (void)state;
  static const char *const texts[] = {/* taken or left to strtod: the same either way */ "0",
                                      "-0",
                                      "+0",
                                      "0.0",
                                      "-0.000",
                                      "1",
                                      "-1",
                                      "1.",
                                      ".5",
                                      "-.5",
                                      "1e0",
                                      "1E+2",
                                      "1e-2",
                                      "0.1",
                                      "0.2",
                                      "0.3",
                                      "123456789012345678",
                                      "1234567890123456789",
                                      "9999999999999999999",
                                      "9007199254740993", /* 2^53 + 1: a tie, to even */
                                      "9007199254740995",
                                      "9007199254740992.5",
                                      "4503599627370496.5",
                                      "4503599627370497.5",
                                      "1e23",
                                      "8.98846567431158e307",
                                      "2.2250738585072014e-308",
                                      "2.2250738585072011e-308",
                                      "0.000000000000000000000000000000000000001",
                                      "5e-324",
                                      "1e-320",
                                      "1.7976931348623157e308",
                                      "1.7976931348623159e308",
                                      "1e309",
                                      "1e-400",
                                      "123.456e-3",
                                      "16.665538944757614",
                                      "-0.53553280000000003",
                                      "1e5x",
                                      "7,",
                                      "3 "};
  for (size_t i = 0; i < sizeof texts / sizeof *texts; i++)
    check_parse(texts[i]);
  /* the plain decimals a CSV of channels holds are taken by the fast path */
  assert_true(check_parse("16.665538944757614"));
  assert_true(check_parse("-0.53553280000000003"));
  assert_true(check_parse("9007199254740993"));
  assert_true(check_parse("1e23"));
  /* anything else is left to strtod */
  static const char *const left[] = {"",    "-",      ".",     "e5",    "1e",
                                     "1e+", "inf",    "nan",   "0x1p3", "12345678901234567890",
                                     "+-1", "1e-400", "5e-324"};
  for (size_t i = 0; i < sizeof left / sizeof *left; i++)
    if (check_parse(left[i])) fail_msg("'%s' should be left to strtod", left[i]);
}

/* Random doubles (any bits, and values from 1e-40 to 1e20) written as %.17g, %.16g, %.15g,
 * %.6g and %.3e, and random digit strings of 1 to 19 digits with a decimal point and
 * exponents over the table and beyond; every one within the table's range is taken. */
static void test_parse_random(void **state) {
  (void)state;
  uint64_t s = 0x9E3779B97F4A7C15ULL;
  char buf[64];
  static const char *const fmt[] = {"%.17g", "%.16g", "%.15g", "%.6g", "%.3e"};
  for (int i = 0; i < 100000; i++) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    double v;
    memcpy(&v, &s, sizeof v);
    double u = (double)(s >> 11) / 9007199254740992.0 * pow(10.0, (int)(s % 60) - 40);
    for (int f = 0; f < 5; f++) {
      snprintf(buf, sizeof buf, fmt[f], isfinite(v) ? v : 1.0);
      check_parse(buf);
      snprintf(buf, sizeof buf, fmt[f], u);
      if (!check_parse(buf)) fail_msg("'%s' (within the table's range) not taken", buf);
    }
    /* digits */
    int nd = 1 + (int)(s % 19), dot = (int)((s >> 8) % (unsigned)(nd + 1));
    uint64_t t = s * 0xBF58476D1CE4E5B9ULL;
    int o = 0;
    if (s & 0x100000) buf[o++] = '-';
    for (int d = 0; d < nd; d++) {
      if (d == dot) buf[o++] = '.';
      buf[o++] = (char)('0' + (t % 10));
      t /= 10;
      if (!t) t = s;
    }
    snprintf(buf + o, sizeof buf - (size_t)o, "e%d", (int)((s >> 20) % 80) - 60);
    if (!check_parse(buf)) fail_msg("'%s' (within the table's range) not taken", buf);
    /* and beyond the table: strtod's */
    snprintf(buf + o, sizeof buf - (size_t)o, "e%d", (int)((s >> 20) % 600) - 300);
    check_parse(buf);
  }
}

/* Exact halfway points between neighbouring doubles, and their neighbours one unit in the
 * 20th digit, for values 2^52..2^64 and at negative powers (tie rounding and the table's
 * truncation near a tie). */
static void test_parse_ties(void **state) {
  (void)state;
  char buf[64];
  for (int e = 53; e < 64; e++)
    for (uint64_t k = 1; k < 2000; k += 7) {
      uint64_t m = (1ULL << 52) + k;
      uint64_t half = (2 * m + 1) << (e - 53); /* (m + 1/2) 2^(e - 52), an integer */
      snprintf(buf, sizeof buf, "%llu", (unsigned long long)half);
      check_parse(buf);
      snprintf(buf, sizeof buf, "%llu", (unsigned long long)(half + 1));
      check_parse(buf);
      snprintf(buf, sizeof buf, "%llu", (unsigned long long)(half - 1));
      check_parse(buf);
    }
  /* halfway points below 1: (2m + 1) 2^-54 written out exactly has up to 54 digits; the
     first 19 or fewer with the exponent test the truncated table either side */
  for (uint64_t k = 1; k < 3000; k += 3) {
    double lo = 1.0 + (double)k * 0x1p-52;
    long double mid = (long double)lo + 0x1p-53L;
    snprintf(buf, sizeof buf, "%.18Le", mid);
    check_parse(buf);
    snprintf(buf, sizeof buf, "%.17Le", mid);
    check_parse(buf);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_parse_special), cmocka_unit_test(test_parse_random),
      cmocka_unit_test(test_parse_ties),    cmocka_unit_test(test_special_values),
      cmocka_unit_test(test_exact_ties),    cmocka_unit_test(test_decades),
      cmocka_unit_test(test_random),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
