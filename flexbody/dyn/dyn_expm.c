/* The matrix exponential by scaling and squaring with the degree-13 Pade approximant
 * (N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
 * SIAM J. Matrix Anal. Appl. 26 (2005), Alg. 2.3), after diagonal balancing (LAPACK dgebal).
 * A row-major array read as column-major is A^T, and exp(A^T) = exp(A)^T, so the work runs
 * column-major throughout and LAPACKE needs no transposed copies (no allocation). */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "flexbody/modal_body.h"

size_t fb_expm_work_size(size_t n) { return 7 * n * n + 2 * n; }

/* C = a X + b Y + c Z + d I (n x n). */
static void fb_comb(size_t n, double *C, double a, const double *X, double b, const double *Y,
                    double c, const double *Z, double d) {
  for (size_t i = 0; i < n * n; i++)
    C[i] = a * X[i] + b * Y[i] + c * Z[i];
  for (size_t i = 0; i < n; i++)
    C[i * n + i] += d;
}

static void fb_mul(size_t n, const double *X, const double *Y, double *Z) {
  cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)n, (int)n, 1.0, X, (int)n, Y,
              (int)n, 0.0, Z, (int)n);
}

static double fb_norm1(size_t n, const double *A) {
  double m = 0.0;
  for (size_t j = 0; j < n; j++) {
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
      s += fabs(A[j * n + i]);
    m = fmax(m, s);
  }
  return m;
}

/* Higham's coefficients of the degree-13 Pade approximant and the norm bound theta13. */
static const double fb_b13[14] = {64764752532480000.0,
                                  32382376266240000.0,
                                  7771770303897600.0,
                                  1187353796428800.0,
                                  129060195264000.0,
                                  10559470521600.0,
                                  670442572800.0,
                                  33522128640.0,
                                  1323241920.0,
                                  40840800.0,
                                  960960.0,
                                  16380.0,
                                  182.0,
                                  1.0};
static const double fb_theta13 = 5.371920351148152;

/* Numerator U + V and denominator V - U of the approximant of X (its powers A2, A4, A6
 * computed here), into E and A2; U, V, T work. */
static void fb_pade13(size_t n, const double *X, double *A2, double *A4, double *A6, double *U,
                      double *V, double *T, double *E) {
  const double *b = fb_b13;
  size_t nn = n * n;
  fb_mul(n, X, X, A2);
  fb_mul(n, A2, A2, A4);
  fb_mul(n, A4, A2, A6);
  /* U = X [A6 (b13 A6 + b11 A4 + b9 A2) + b7 A6 + b5 A4 + b3 A2 + b1 I] */
  fb_comb(n, T, b[13], A6, b[11], A4, b[9], A2, 0.0);
  fb_mul(n, A6, T, U);
  fb_comb(n, T, 1.0, U, b[7], A6, b[5], A4, b[1]);
  for (size_t i = 0; i < nn; i++)
    T[i] += b[3] * A2[i];
  fb_mul(n, X, T, U);
  /* V = A6 (b12 A6 + b10 A4 + b8 A2) + b6 A6 + b4 A4 + b2 A2 + b0 I */
  fb_comb(n, T, b[12], A6, b[10], A4, b[8], A2, 0.0);
  fb_mul(n, A6, T, V);
  fb_comb(n, T, 1.0, V, b[6], A6, b[4], A4, b[0]);
  for (size_t i = 0; i < nn; i++) {
    V[i] = T[i] + b[2] * A2[i];
    A2[i] = V[i] - U[i];
    E[i] = V[i] + U[i];
  }
}

fbStatus fb_expm(size_t n, const double *A, double *E, double *work, fbError *err) {
  size_t nn = n * n;
  double *X = work, *A2 = X + nn, *A4 = A2 + nn, *A6 = A4 + nn, *U = A6 + nn, *V = U + nn;
  double *T = V + nn, *scale = T + nn;
  lapack_int *piv = (lapack_int *)(scale + n), ilo, ihi;
  fb_lapack_deterministic();
  memcpy(X, A, nn * sizeof *X);
  for (size_t i = 0; i < nn; i++)
    if (!isfinite(X[i])) return fb_error_set(err, FB_ERR_NUMERIC, "matrix exponential: non-finite");
  if (LAPACKE_dgebal_work(LAPACK_COL_MAJOR, 'S', (lapack_int)n, X, (lapack_int)n, &ilo, &ihi,
                          scale) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "matrix exponential: balancing failed");
  double nrm = fb_norm1(n, X);
  int s = nrm > fb_theta13 ? (int)ceil(log2(nrm / fb_theta13)) : 0;
  double f = ldexp(1.0, -s);
  for (size_t i = 0; i < nn; i++)
    X[i] *= f;
  fb_pade13(n, X, A2, A4, A6, U, V, T, E);
  if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)n, A2, (lapack_int)n, piv, E,
                         (lapack_int)n) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "matrix exponential: Pade denominator singular");
  for (int k = 0; k < s; k++) {
    fb_mul(n, E, E, T);
    memcpy(E, T, nn * sizeof *E);
  }
  /* undo the balancing: exp(A) = D exp(D^-1 A D) D^-1 */
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      E[j * n + i] *= scale[i] / scale[j];
  for (size_t i = 0; i < nn; i++)
    if (!isfinite(E[i])) return fb_error_set(err, FB_ERR_NUMERIC, "matrix exponential: overflow");
  return FB_OK;
}
