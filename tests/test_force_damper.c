/* Tests of src/vehicle/force_damper.c: an asymmetric curve interpolated and extended linearly; the
 * loader rejects a curve whose force opposes its velocity. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "force_test.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

static void test_curve(void **state) {
  (void)state;
  frDamperModel d;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_DAMPER,
                                      "{curve: [[-1.0, -1000.0], [0.0, 0.0], [0.2, 600.0], "
                                      "[1.0, 2200.0]]}",
                                      &d, sizeof d, &err),
                   FR_OK);
  fr_assert_near(d.slope_max, 3000.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, -0.5), -500.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 0.1), 300.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 0.6), 1400.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, 2.0), 4200.0, 1e-9);
  fr_assert_near(fr_damper_force(&d, -2.0), -2000.0, 1e-9);
  fr_force_elem_free(&d.e);
  /* a linear coefficient */
  assert_int_equal(fr_force_test_read(FR_FORCE_DAMPER, "{coefficient: 1500}", &d, sizeof d, &err),
                   FR_OK);
  fr_assert_near(fr_damper_force(&d, -0.3), -450.0, 1e-9);
  fr_assert_near(d.slope_max, 1500.0, 1e-9);
  fr_force_elem_free(&d.e);
}

static void test_bad_curve(void **state) {
  (void)state;
  const char *y = "damper:\n  curve: [[-1, -100], [0, 0], [1, -50]]\n";
  frDoc *doc = NULL;
  frError err;
  assert_int_equal(fr_doc_read_string("d.yaml", NULL, y, strlen(y), &doc, &err), FR_OK);
  frCfg m;
  fr_cfg_map(fr_doc_root(doc), "damper", FR_REQUIRED, &m, &err);
  frDamperModel d = {0};
  assert_int_equal(fr_damper_read(m, &d, &err), FR_ERR_INPUT);
  fr_force_elem_free(&d.e);
  assert_non_null(strstr(err.msg, "d.yaml:2:"));
  assert_non_null(strstr(err.msg, "curve"));
  fr_doc_free(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_curve),
                                     cmocka_unit_test(test_bad_curve)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
