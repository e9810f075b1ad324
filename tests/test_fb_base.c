/* Tests of flexbody/fb_base.c not covered by test_base.c: the single-thread BLAS setting
 * that keeps LAPACK results independent of the machine, and the checked allocation. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "flexbody/fb_base.h"

extern int openblas_get_num_threads(void); /* OpenBLAS */
extern void openblas_set_num_threads(int num_threads);

static void test_lapack_deterministic(void **state) {
  (void)state;
  openblas_set_num_threads(4);
  fb_lapack_deterministic();
  assert_int_equal(openblas_get_num_threads(), 1);
  fb_lapack_deterministic(); /* idempotent */
  assert_int_equal(openblas_get_num_threads(), 1);
}

static void test_checked_alloc(void **state) {
  (void)state;
  fbError err;
  fb_error_clear(&err);
  double *p = fb_calloc(8, sizeof *p, &err);
  assert_non_null(p);
  for (int i = 0; i < 8; i++)
    assert_true(p[i] == 0.0);
  free(p);
  assert_int_equal(err.status, FB_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_lapack_deterministic),
      cmocka_unit_test(test_checked_alloc),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
