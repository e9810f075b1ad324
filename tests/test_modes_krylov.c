/* Tests of flexbody/modes/modes_krylov.c (the shift-invert block Krylov eigensolver): a fixed-fixed
 * and a free-free spring-mass chain against their closed-form eigenvalues (the free one through
 * the shift, with its rigid mode), a random symmetric positive definite pair against LAPACKE
 * dsygv (eigenvalues and M-normalised vectors), and the fallback and error cases. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/fb_math.h"
#include "modes_internal.h"

/* Spring-mass chain of n masses m [kg] and springs k [N/m] between them, with a spring to the
 * ground at each end when fixed: K and M (n x n, row-major, new arrays). */
static void fb_chain(size_t n, double k, double m, int fixed, double **K, double **M) {
  *K = calloc(n * n, sizeof **K), *M = calloc(n * n, sizeof **M);
  assert_true(*K && *M);
  for (size_t i = 0; i < n; i++) {
    (*M)[i * n + i] = m;
    int left = i > 0 || fixed, right = i + 1 < n || fixed;
    (*K)[i * n + i] = k * (double)(left + right);
    if (i + 1 < n) (*K)[i * n + i + 1] = (*K)[(i + 1) * n + i] = -k;
  }
}

/* max over the columns of |X^T M X - I| and of the relative residual
 * ||K x - lambda M x|| / (||K x|| + (|lambda| + shift) ||M x||), the solver's own measure. */
static void fb_check_pairs(const double *K, const double *M, size_t n, size_t nw, double shift,
                           const double *lambda, const double *X, double *ortho, double *resid) {
  *ortho = 0.0, *resid = 0.0;
  for (size_t a = 0; a < nw; a++) {
    for (size_t b = 0; b < nw; b++) {
      double s = 0.0;
      for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
          s += X[i * nw + a] * M[i * n + j] * X[j * nw + b];
      *ortho = fmax(*ortho, fabs(s - (a == b ? 1.0 : 0.0)));
    }
    double r = 0.0, kn = 0.0, mn = 0.0;
    for (size_t i = 0; i < n; i++) {
      double kx = 0.0, mx = 0.0;
      for (size_t j = 0; j < n; j++)
        kx += K[i * n + j] * X[j * nw + a], mx += M[i * n + j] * X[j * nw + a];
      r += (kx - lambda[a] * mx) * (kx - lambda[a] * mx), kn += kx * kx, mn += mx * mx;
    }
    *resid = fmax(*resid, sqrt(r) / (sqrt(kn) + (fabs(lambda[a]) + shift) * sqrt(mn)));
  }
}

/* Fixed-fixed chain: lambda_j = 4 k / m sin^2(j pi / (2 (n + 1))), j = 1.. */
static void test_chain_fixed(void **state) {
  (void)state;
  const size_t n = 200, nw = 6;
  const double k = 1.0e5, m = 2.0;
  double *K, *M, lambda[6], *X = malloc(n * nw * sizeof *X);
  fb_chain(n, k, m, 1, &K, &M);
  int conv = 0;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_eig_lowest_krylov(K, M, n, nw, 0.0, lambda, X, &conv, &err), FB_OK);
  assert_int_equal(conv, 1);
  double worst = 0.0, ortho, resid;
  for (size_t j = 0; j < nw; j++) {
    double s = sin((double)(j + 1) * FB_PI / (2.0 * (double)(n + 1)));
    double exact = 4.0 * k / m * s * s;
    worst = fmax(worst, fabs(lambda[j] / exact - 1.0));
  }
  fb_check_pairs(K, M, n, nw, 0.0, lambda, X, &ortho, &resid);
  printf("  fixed chain of %zu: lowest %zu eigenvalues within %.2e of the closed form; "
         "|X^T M X - I| %.2e, residual %.2e\n",
         n, nw, worst, ortho, resid);
  assert_true(worst < 1e-9);
  assert_true(ortho < 1e-9);
  assert_true(resid < 1e-8);
  free(K), free(M), free(X);
}

/* Free-free chain: a rigid mode (lambda 0) and lambda_j = 4 k / m sin^2(j pi / (2 n)); the
 * shift makes K + s M definite. */
static void test_chain_free(void **state) {
  (void)state;
  const size_t n = 300, nw = 5;
  const double k = 3.0e4, m = 0.5, shift = 10.0;
  double *K, *M, lambda[5], *X = malloc(n * nw * sizeof *X);
  fb_chain(n, k, m, 0, &K, &M);
  int conv = 0;
  fbError err;
  assert_int_equal(fb_eig_lowest_krylov(K, M, n, nw, shift, lambda, X, &conv, &err), FB_OK);
  assert_int_equal(conv, 1);
  double scale = 4.0 * k / m, worst = 0.0, ortho, resid;
  assert_true(fabs(lambda[0]) < 1e-9 * scale);
  for (size_t j = 1; j < nw; j++) {
    double s = sin((double)j * FB_PI / (2.0 * (double)n)), exact = scale * s * s;
    worst = fmax(worst, fabs(lambda[j] / exact - 1.0));
  }
  /* the rigid mode is the uniform translation, 1 / sqrt(n m) at every mass */
  double dev = 0.0;
  for (size_t i = 0; i < n; i++)
    dev = fmax(dev, fabs(fabs(X[i * nw]) - 1.0 / sqrt((double)n * m)));
  fb_check_pairs(K, M, n, nw, shift, lambda, X, &ortho, &resid);
  printf("  free chain of %zu: rigid lambda %.2e (scale %.3g), elastic within %.2e, rigid shape "
         "within %.2e; |X^T M X - I| %.2e, residual %.2e\n",
         n, lambda[0], scale, worst, dev, ortho, resid);
  assert_true(worst < 1e-9);
  assert_true(dev < 1e-9);
  assert_true(ortho < 1e-9);
  assert_true(resid < 1e-8);
  free(K), free(M), free(X);
}

/* Uniform in [-1, 1) from the xorshift state s. */
static double fb_uniform(unsigned long long *s) {
  *s ^= *s << 13, *s ^= *s >> 7, *s ^= *s << 17;
  return 2.0 * ((double)(*s >> 11) / 9007199254740992.0) - 1.0;
}

/* A random symmetric positive definite pair, dense, with a spread spectrum (as stiffness and
 * mass matrices have): K = G^T D G with D = diag(i^2) and G = I + 0.3 R / sqrt(n), and
 * M = I + 0.3 C C^T / n; R and C uniform in [-1, 1). New arrays. */
static void fb_random_pair(size_t n, unsigned long long *s, double **K, double **M) {
  double *G = malloc(n * n * sizeof *G), *C = malloc(n * n * sizeof *C);
  *K = calloc(n * n, sizeof **K), *M = calloc(n * n, sizeof **M);
  assert_true(G && C && *K && *M);
  for (size_t i = 0; i < n * n; i++)
    G[i] = (i % (n + 1) == 0) + 0.3 * fb_uniform(s) / sqrt((double)n);
  for (size_t i = 0; i < n * n; i++)
    C[i] = fb_uniform(s);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double k = 0.0, m = 0.0;
      for (size_t l = 0; l < n; l++) {
        k += G[l * n + i] * (double)((l + 1) * (l + 1)) * G[l * n + j];
        m += C[i * n + l] * C[j * n + l];
      }
      (*K)[i * n + j] = k, (*M)[i * n + j] = (i == j) + 0.3 * m / (double)n;
    }
  free(G), free(C);
}

/* A random pair against LAPACKE_dsygv (all eigenpairs of K x = lambda M x, ascending, M-normal
 * vectors): the lowest eigenvalues to 1e-9 and the vectors up to sign. */
static void test_random_pair_dsygv(void **state) {
  (void)state;
  const size_t n = 240, nw = 8;
  unsigned long long seed = 0x9E3779B97F4A7C15ULL;
  double *K, *M;
  fb_random_pair(n, &seed, &K, &M);
  double lambda[8], *X = malloc(n * nw * sizeof *X);
  int conv = 0;
  fbError err;
  assert_int_equal(fb_eig_lowest_krylov(K, M, n, nw, 0.0, lambda, X, &conv, &err), FB_OK);
  assert_int_equal(conv, 1);
  double *A = malloc(n * n * sizeof *A), *B = malloc(n * n * sizeof *B), *w = malloc(n * sizeof *w);
  memcpy(A, K, n * n * sizeof *A), memcpy(B, M, n * n * sizeof *B);
  assert_int_equal(LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', (lapack_int)n, A, (lapack_int)n, B,
                                 (lapack_int)n, w),
                   0);
  double worst = 0.0, vec = 0.0;
  for (size_t j = 0; j < nw; j++) {
    worst = fmax(worst, fabs(lambda[j] / w[j] - 1.0));
    /* |x_krylov^T M x_dsygv| = 1 for the same M-normal vector (either sign) */
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
      for (size_t l = 0; l < n; l++)
        s += X[i * nw + j] * M[i * n + l] * A[l * n + j];
    vec = fmax(vec, fabs(fabs(s) - 1.0));
  }
  double gap = 1.0;
  for (size_t j = 0; j < nw; j++)
    gap = fmin(gap, (w[j + 1] - w[j]) / w[j + 1]);
  printf("  random SPD pair n = %zu: lowest %zu eigenvalues %.6g .. %.6g (smallest relative gap "
         "%.3g), within %.2e of dsygv; vectors within %.2e\n",
         n, nw, w[0], w[nw - 1], gap, worst, vec);
  assert_true(worst < 1e-9);
  assert_true(vec < 1e-6);
  free(K), free(M), free(X), free(A), free(B), free(w);
}

/* A model too small for the Krylov space is left to the dense solver (FB_OK, not converged);
 * an indefinite K + s M is a numerical error that names the cause. */
static void test_fallback_and_errors(void **state) {
  (void)state;
  double *K, *M, lambda[6], *X = malloc(200 * 6 * sizeof *X);
  fb_chain(40, 1.0, 1.0, 1, &K, &M);
  int conv = 1;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_eig_lowest_krylov(K, M, 40, 6, 0.0, lambda, X, &conv, &err), FB_OK);
  assert_int_equal(conv, 0);
  free(K), free(M);
  const size_t n = 200;
  fb_chain(n, 1.0, 1.0, 0, &K, &M);
  K[0] = -1.0; /* negative stiffness at the first mass */
  assert_int_equal(fb_eig_lowest_krylov(K, M, n, 6, 0.0, lambda, X, &conv, &err), FB_ERR_NUMERIC);
  assert_int_equal(conv, 0);
  assert_non_null(strstr(err.msg, "K + s M is not positive definite"));
  free(K), free(M), free(X);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_chain_fixed),
      cmocka_unit_test(test_chain_free),
      cmocka_unit_test(test_random_pair_dsygv),
      cmocka_unit_test(test_fallback_and_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
