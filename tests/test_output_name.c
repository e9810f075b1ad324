/* Tests of src/io/output_name.c: the file-name rule for names that input gives, and paths
 * built from such names (refused, never built, for a name that would leave its folder). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <string.h>

#include "flexride/output.h"

static void test_name_rule(void **state) {
  (void)state;
  static const char *const ok[] = {
      "a",   "A-1",  "00017",
      "x.y", "a..b", "v_1.5+x-y",
      "Z.",  "a-",   "012345678901234567890123456789012345678901234567890123456789012"};
  static const char *const bad[] = {
      "",         ".",
      "..",       "../x",
      "/abs",     "a/b",
      ".hidden",  "-rf",
      "a b",      "a\\b",
      "tab\t",    "x:y",
      "a,b",      "\"q\"",
      "\xc3\xa9", "0123456789012345678901234567890123456789012345678901234567890123"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++)
    if (!fr_name_ok(ok[i])) fail_msg("'%s' refused", ok[i]);
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    if (fr_name_ok(bad[i])) fail_msg("'%s' accepted", bad[i]);
  assert_false(fr_name_ok(NULL));
}

static void test_join_name(void **state) {
  (void)state;
  char buf[64];
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_path_join_name(buf, sizeof buf, "out/cases", ".", "A1", ".tmp.7", &err),
                   FR_OK);
  assert_string_equal(buf, "out/cases/.A1.tmp.7");
  assert_int_equal(fr_path_join_name(buf, sizeof buf, "d/", "effect_", "x", ".png", &err), FR_OK);
  assert_string_equal(buf, "d/effect_x.png");
  strcpy(buf, "untouched");
  assert_int_equal(fr_path_join_name(buf, sizeof buf, "out/cases", "", "../../evil", "", &err),
                   FR_ERR_INPUT);
  assert_string_equal(err.msg, "out/cases: expected a name of 1 to 63 letters, digits and _ . + - "
                               "(the first neither '.' nor '-'), found '../../evil'");
  assert_string_equal(buf, "untouched");
  assert_int_equal(fr_path_join_name(buf, 16, "a-long-folder", "", "name", ".png", &err),
                   FR_ERR_IO);
  assert_int_equal(fr_path_join_name(buf, sizeof buf, "d", "", NULL, "", NULL), FR_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_name_rule),
                                     cmocka_unit_test(test_join_name)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
