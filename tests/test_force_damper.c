/* Tests of src/vehicle/force_damper.c: an asymmetric curve interpolated and extended linearly; the
 * loader rejects a curve whose force opposes its velocity. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_curve(void **state) {
  (void)state;
  frDamperModel d;
  memset(&d, 0, sizeof d);
  double c[] = {-1.0, -1000.0, 0.0, 0.0, 0.2, 600.0, 1.0, 2200.0};
  memcpy(d.curve, c, sizeof c);
  d.n = 4;
  fr_assert_near(fr_damper_force(&d, -0.5), -500.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 0.1), 300.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 0.6), 1400.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 2.0), 4200.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, -2.0), -2000.0, 1e-9);
}

static void test_bad_curve(void **state) {
  (void)state;
  const char *y = "damper:\n  curve: [[-1, -100], [0, 0], [1, -50]]\n";
  frDoc *doc = NULL;
  frError err;
  assert_int_equal(fr_doc_read_string("d.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  frCfg m;
  fr_cfg_map(fr_doc_root(doc), "damper", FR_REQUIRED, &m, &err);
  frDamperModel d;
  assert_int_equal(fr_damper_read(m, &d, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "d.yaml:2:"));
  assert_non_null(strstr(err.msg, "curve"));
  fr_doc_free(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_curve),
                                     cmocka_unit_test(test_bad_curve)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
