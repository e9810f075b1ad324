/* Tests of src/base.c and flexbody/fb_base.c: status codes, exit codes, errors, ODE check. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/flexride.h"

static void test_exit_codes(void **state) {
  (void)state;
  assert_int_equal(fr_status_exit_code(FR_OK), 0);
  assert_int_equal(fr_status_exit_code(FR_ERR_INPUT), 2);
  assert_int_equal(fr_status_exit_code(FR_ERR_USAGE), 2);
  assert_int_equal(fr_status_exit_code(FR_ERR_DIVERGED), 1);
  assert_int_equal(fr_status_exit_code(FR_ERR_IO), 1);
}

static void test_error_from_fb(void **state) {
  (void)state;
  fbError fb;
  fb_error_set(&fb, FB_ERR_INPUT, "deck.bdf:%d: GRID: bad", 12);
  frError err;
  assert_int_equal(fr_error_from_fb(&err, &fb), FR_ERR_INPUT);
  assert_string_equal(err.msg, "deck.bdf:12: GRID: bad");
  fb_error_set(&fb, FB_ERR_SOLVER, "x");
  assert_int_equal(fr_error_from_fb(&err, &fb), FR_ERR_SOLVER);
}

static void test_ode_double(void **state) {
  (void)state;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_check_ode(&err), FR_OK);
  char buf[512];
  fr_library_versions(buf, sizeof buf);
  assert_non_null(strstr(buf, "ode="));
  assert_non_null(strstr(buf, "sundials=6."));
}

static int g_logged;
static void count_log(frLogLevel level, const char *msg, void *user) {
  (void)msg;
  (void)user;
  if (level == FR_LOG_WARNING) g_logged++;
}

static void test_log_routes_flexbody(void **state) {
  (void)state;
  g_logged = 0;
  fr_log_set_handler(count_log, NULL);
  fr_log(FR_LOG_WARNING, "a %d", 1);
  fb_log(FB_LOG_WARNING, "b %d", 2);
  assert_int_equal(g_logged, 2);
  fr_log_set_handler(NULL, NULL);
  fr_log(FR_LOG_WARNING, "c");
  assert_int_equal(g_logged, 2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exit_codes),
      cmocka_unit_test(test_error_from_fb),
      cmocka_unit_test(test_ode_double),
      cmocka_unit_test(test_log_routes_flexbody),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
