/* The lowest eigenpairs of K x = lambda M x for large dense models: a block Krylov space of
 * the shifted inverse A = (K + s M)^-1 M (one Cholesky factorisation, then block solves),
 * M-orthonormalised by block Gram-Schmidt (twice), and Rayleigh-Ritz on it. Every Ritz pair
 * is checked by its residual ||K x - lambda M x||; the caller falls back to the dense solver
 * when the space is too small. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "modes_internal.h"

#define FB_KRY_BLOCK 12

/* M-orthonormalise block X (n x p at column c0 of Q, ld) against Q[:, 0:c0] and itself; MX
 * (same layout in MQ) receives M X. 0 if the block is rank deficient. */
static int fb_kry_orth(const double *M, size_t n, double *Q, double *MQ, size_t ld, size_t c0,
                       size_t p, double *H) {
  double *X = Q + c0, *MX = MQ + c0;
  for (int pass = 0; pass < 2 && c0 > 0; pass++) {
    /* H = (M Q_prev)^T X ; X -= Q_prev H */
    cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)c0, (int)p, (int)n, 1.0, MQ, (int)ld,
                X, (int)ld, 0.0, H, (int)p);
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)p, (int)c0, -1.0, Q,
                (int)ld, H, (int)p, 1.0, X, (int)ld);
  }
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)p, (int)n, 1.0, M, (int)n, X,
              (int)ld, 0.0, MX, (int)ld);
  for (int pass = 0; pass < 2; pass++) { /* Cholesky QR in the M inner product, twice */
    double G[FB_KRY_BLOCK * FB_KRY_BLOCK];
    cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)p, (int)p, (int)n, 1.0, X, (int)ld,
                MX, (int)ld, 0.0, G, (int)p);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', (lapack_int)p, G, (lapack_int)p) != 0) return 0;
    for (size_t i = 0; i < p; i++)
      if (!(G[i * p + i] > 1e-12 * G[0])) return 0;
    cblas_dtrsm(CblasRowMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, (int)n, (int)p,
                1.0, G, (int)p, X, (int)ld);
    cblas_dtrsm(CblasRowMajor, CblasRight, CblasUpper, CblasNoTrans, CblasNonUnit, (int)n, (int)p,
                1.0, G, (int)p, MX, (int)ld);
  }
  return 1;
}

/* Build the k-vector Krylov basis and its Rayleigh-Ritz pairs; 1 if every wanted pair has a
 * small residual. */
static int fb_kry_try(const double *K, const double *M, const double *Lf, size_t n, size_t nwant,
                      double shift, size_t k, double *lambda, double *X, double *work) {
  size_t p = FB_KRY_BLOCK, ld = k;
  double *Q = work, *MQ = Q + n * k, *W = MQ + n * k, *T = W + n * k, *mu = T + k * k;
  double *H = mu + k;
  /* deterministic start block */
  unsigned long long s = 88172645463325252ULL;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < p; j++) {
      s ^= s << 13, s ^= s >> 7, s ^= s << 17;
      Q[i * ld + j] = (double)(s >> 11) / 9007199254740992.0 - 0.5;
    }
  for (size_t c = 0; c < k; c += p) {
    if (!fb_kry_orth(M, n, Q, MQ, ld, c, p, H)) return 0;
    /* W_c = B^-1 M Q_c ; the next block starts from it */
    for (size_t i = 0; i < n; i++)
      memcpy(&W[i * ld + c], &MQ[i * ld + c], p * sizeof *W);
    /* B = U^T U (U row-major upper): two triangular block solves */
    cblas_dtrsm(CblasRowMajor, CblasLeft, CblasUpper, CblasTrans, CblasNonUnit, (int)n, (int)p, 1.0,
                Lf, (int)n, W + c, (int)ld);
    cblas_dtrsm(CblasRowMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, (int)n, (int)p,
                1.0, Lf, (int)n, W + c, (int)ld);
    if (c + p < k)
      for (size_t i = 0; i < n; i++)
        memcpy(&Q[i * ld + c + p], &W[i * ld + c], p * sizeof *Q);
  }
  /* T = (M Q)^T W = Q^T M B^-1 M Q, symmetric */
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)k, (int)k, (int)n, 1.0, MQ, (int)ld, W,
              (int)ld, 0.0, T, (int)k);
  for (size_t a = 0; a < k; a++)
    for (size_t b = a + 1; b < k; b++)
      T[a * k + b] = T[b * k + a] = 0.5 * (T[a * k + b] + T[b * k + a]);
  if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'L', (lapack_int)k, T, (lapack_int)k, mu) != 0) return 0;
  /* the largest mu: S columns k-1, k-2, ... -> X = Q S, lambda = 1/mu - shift */
  for (size_t j = 0; j < nwant; j++) {
    size_t c = k - 1 - j;
    if (!(mu[c] > 0)) return 0;
    lambda[j] = 1.0 / mu[c] - shift;
    for (size_t a = 0; a < k; a++)
      H[a * nwant + j] = T[a * k + c];
  }
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nwant, (int)k, 1.0, Q,
              (int)ld, H, (int)nwant, 0.0, X, (int)nwant);
  /* residuals: ||K x - lambda M x|| <= 1e-8 (||K x|| + |lambda| ||M x||) */
  double *KX = W, *MX = MQ; /* reuse */
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nwant, (int)n, 1.0, K, (int)n,
              X, (int)nwant, 0.0, KX, (int)nwant);
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nwant, (int)n, 1.0, M, (int)n,
              X, (int)nwant, 0.0, MX, (int)nwant);
  for (size_t j = 0; j < nwant; j++) {
    double r = 0, a = 0, b = 0, l = lambda[j];
    for (size_t i = 0; i < n; i++) {
      double kx = KX[i * nwant + j], mx = MX[i * nwant + j];
      r += (kx - l * mx) * (kx - l * mx);
      a += kx * kx;
      b += mx * mx;
    }
    if (sqrt(r) > 1e-8 * (sqrt(a) + (fabs(l) + shift) * sqrt(b))) return 0;
  }
  return 1;
}

fbStatus fb_eig_lowest_krylov(const double *K, const double *M, size_t n, size_t nwant,
                              double shift, double *lambda, double *X, int *converged,
                              fbError *err) {
  *converged = 0;
  size_t p = FB_KRY_BLOCK, kmax = ((n / 2 < 720 ? n / 2 : 720) / FB_KRY_BLOCK) * FB_KRY_BLOCK;
  size_t k = ((3 * nwant + 2 * p) / p + 1) * p;
  if (k > kmax) return FB_OK; /* too small a model for this method */
  double *Lf = malloc(n * n * sizeof *Lf);
  double *work = malloc((3 * n * kmax + kmax * kmax + kmax + kmax * (kmax + nwant)) * sizeof *work);
  if (!Lf || !work) {
    free(Lf), free(work);
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory for the Krylov eigen solver");
  }
  for (size_t i = 0; i < n * n; i++)
    Lf[i] = K[i] + shift * M[i];
  fbStatus st = FB_OK;
  /* B is symmetric: its column-major lower factor L is, read row-major, U = L^T */
  if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', (lapack_int)n, Lf, (lapack_int)n) != 0) {
    st = fb_error_set(err, FB_ERR_NUMERIC,
                      "eigen solution: K + s M is not positive definite "
                      "(a mechanism or negative stiffness)");
  } else {
    for (; k <= kmax && !*converged; k = k * 2 > kmax && k < kmax ? kmax : k * 2)
      *converged = fb_kry_try(K, M, Lf, n, nwant, shift, k, lambda, X, work);
  }
  free(Lf);
  free(work);
  return st;
}
