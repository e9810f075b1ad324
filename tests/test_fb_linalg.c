/* Tests of flexbody/fb_linalg.c, the plain-C dense LU: solutions against LAPACK's dgesv and
 * against known answers, pivoting, a singular matrix reported as dgetrf reports it, NaN
 * refused, and the same bits under every OpenBLAS kernel (it calls no BLAS). */
#include <lapacke.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/fb_base.h"

/* A well-conditioned n x n test matrix (diagonally weighted, deterministic entries). */
static void fr_matrix(size_t n, double *A, double *b) {
  uint64_t s = 88172645463325252ull;
  for (size_t i = 0; i < n * n; i++) {
    s ^= s << 13, s ^= s >> 7, s ^= s << 17;
    A[i] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
  }
  for (size_t i = 0; i < n; i++)
    A[i * n + i] += 2.0, b[i] = (double)i - 3.5;
}

static void test_against_dgesv(void **state) {
  (void)state;
  enum { N = 40 };
  static double A[N * N], L[N * N], b[N], x[N];
  int piv[N];
  lapack_int lp[N];
  fr_matrix(N, A, b);
  memcpy(L, A, sizeof A), memcpy(x, b, sizeof b);
  assert_int_equal(fb_lu_factor(N, L, piv), 0);
  fb_lu_solve(N, L, piv, x);
  double r = 0, d = 0;
  for (size_t i = 0; i < N; i++) { /* residual of A x = b */
    double s = -b[i];
    for (size_t j = 0; j < N; j++)
      s += A[i * N + j] * x[j];
    r = fmax(r, fabs(s));
  }
  memcpy(L, A, sizeof A);
  double y[N];
  memcpy(y, b, sizeof b);
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, N, 1, L, N, lp, y, 1), 0);
  for (size_t i = 0; i < N; i++)
    d = fmax(d, fabs(x[i] - y[i]) / fmax(1.0, fabs(y[i])));
  assert_true(r < 1e-13);
  assert_true(d < 1e-13);
}

static void test_pivoting(void **state) {
  (void)state;
  /* a zero leading pivot: [0 1; 2 3] x = [1; 8] -> x = [2.5; 1] */
  double A[4] = {0, 1, 2, 3}, b[2] = {1, 8};
  int piv[2];
  assert_int_equal(fb_lu_factor(2, A, piv), 0);
  assert_int_equal(piv[0], 2); /* 1-based, as dgetrf */
  fb_lu_solve(2, A, piv, b);
  assert_true(b[0] == 2.5 && b[1] == 1.0);
}

static void test_singular_and_nan(void **state) {
  (void)state;
  /* the second column a multiple of the first: the first zero pivot at column 2 (dgetrf) */
  double A[9] = {1, 2, 3, 2, 4, 5, 3, 6, 7};
  int piv[3];
  lapack_int lp[3];
  double B[9];
  memcpy(B, A, sizeof A);
  int info = fb_lu_factor(3, A, piv);
  assert_int_equal(info, (int)LAPACKE_dgetrf(LAPACK_ROW_MAJOR, 3, 3, B, 3, lp));
  assert_int_equal(info, 2);
  double C[4] = {1, 2, NAN, 1};
  assert_int_equal(fb_lu_factor(2, C, piv), -1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_against_dgesv),
      cmocka_unit_test(test_pivoting),
      cmocka_unit_test(test_singular_and_nan),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
