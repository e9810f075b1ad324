/* The frequency-domain core of the linear model: the damped modes of M q'' + C q' + K q = f
 * (eigenvalues and vectors of the state-space matrix by LAPACKE_dgeev) and the receptance
 * (K - w^2 M + i w C)^-1 B by LAPACKE_zgesv. Plain row-major matrices; no vehicle here. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/linear.h"
/* last: complex.h's I would clash with ODE's dMass field */
#include <complex.h>
#include <lapacke.h>
#undef I

/* A = [0 I; -M^-1 K  -M^-1 C] (2n x 2n, row-major) into A; FR_ERR_NUMERIC if M is singular. */
static frStatus fr_lin_state_matrix(size_t n, const double *M, const double *C, const double *K,
                                    double *A, frError *err) {
  size_t m = 2 * n;
  double *Mf = malloc(n * n * sizeof *Mf), *R = malloc(n * m * sizeof *R);
  lapack_int *piv = malloc(n * sizeof *piv);
  frStatus st = FR_OK;
  if (!Mf || !R || !piv) st = fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) {
    memcpy(Mf, M, n * n * sizeof *Mf);
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) { /* R = -[K C] */
        R[i * m + j] = -K[i * n + j];
        R[i * m + n + j] = C ? -C[i * n + j] : 0.0;
      }
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)m, Mf,
                                    (lapack_int)n, piv, R, (lapack_int)m);
    if (info != 0)
      st = fr_error_set(err, FR_ERR_NUMERIC, "linear: the mass matrix is singular (dgesv %d)",
                        (int)info);
  }
  if (st == FR_OK) {
    memset(A, 0, m * m * sizeof *A);
    for (size_t i = 0; i < n; i++) {
      A[i * m + n + i] = 1.0;
      memcpy(A + (n + i) * m, R + i * m, m * sizeof *A);
    }
  }
  free(Mf), free(R), free(piv);
  return st;
}

typedef struct frLinEig {
  double re, im;
  size_t col; /* the eigenvector's first column in dgeev's V */
} frLinEig;

static int fr_lin_eig_cmp(const void *a, const void *b) {
  const frLinEig *x = a, *y = b;
  double fx = hypot(x->re, x->im), fy = hypot(y->re, y->im);
  return fx < fy ? -1 : fx > fy;
}

/* A mode's shape: the first nshape entries of its eigenvector (column col of dgeev's V, ns x ns,
 * the pair's real and imaginary parts in col, col + 1), scaled to a largest component of 1. */
static void fr_lin_shape(size_t ns, size_t nshape, const double *V, size_t col, double *out) {
  size_t big = 0;
  double complex *z = (double complex *)out;
  for (size_t i = 0; i < nshape; i++) {
    z[i] = V[i * ns + col] + _Complex_I * V[i * ns + col + 1];
    if (cabs(z[i]) > cabs(z[big])) big = i;
  }
  double complex s = cabs(z[big]) > 0.0 ? conj(z[big]) / (cabs(z[big]) * cabs(z[big])) : 1.0;
  for (size_t i = 0; i < nshape; i++)
    z[i] *= s;
}

frStatus fr_lin_modes_state(size_t ns, const double *A, size_t nshape, frLinMode *modes,
                            double *shapes, size_t *nmode, size_t *nreal, frError *err) {
  size_t m = ns, cap = ns / 2;
  *nmode = 0;
  if (nreal) *nreal = 0;
  double *Aw = malloc(m * m * sizeof *Aw), *wr = malloc(m * sizeof *wr),
         *wi = malloc(m * sizeof *wi);
  double *V = malloc(m * m * sizeof *V);
  frLinEig *e = malloc(m * sizeof *e);
  frStatus st =
      Aw && wr && wi && V && e ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) {
    memcpy(Aw, A, m * m * sizeof *Aw);
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', (lapack_int)m, Aw, (lapack_int)m,
                                    wr, wi, NULL, 1, V, (lapack_int)m);
    if (info != 0)
      st = fr_error_set(err, FR_ERR_NUMERIC, "linear: the eigenvalues did not converge (dgeev %d)",
                        (int)info);
  }
  size_t ne = 0, nr = 0;
  for (size_t j = 0; st == FR_OK && j < m; j++) {
    if (wi[j] > 0.0) e[ne++] = (frLinEig){wr[j], wi[j], j}; /* the pair's upper one */
    if (wi[j] == 0.0) nr++;
  }
  if (st == FR_OK) {
    qsort(e, ne, sizeof *e, fr_lin_eig_cmp);
    for (size_t j = 0; j < ne && j < cap; j++) {
      double a = hypot(e[j].re, e[j].im);
      modes[j] = (frLinMode){a / (2 * M_PI), e[j].im / (2 * M_PI), -e[j].re / a, e[j].re, e[j].im};
      if (shapes) fr_lin_shape(m, nshape, V, e[j].col, shapes + 2 * nshape * j);
    }
    *nmode = ne < cap ? ne : cap;
    if (nreal) *nreal = nr;
  }
  free(Aw), free(wr), free(wi), free(V), free(e);
  return st;
}

frStatus fr_lin_modes(size_t n, const double *M, const double *C, const double *K, frLinMode *modes,
                      double *shapes, size_t *nmode, size_t *nreal, frError *err) {
  double *A = malloc(4 * n * n * sizeof *A);
  if (!A) return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  frStatus st = fr_lin_state_matrix(n, M, C, K, A, err);
  *nmode = 0;
  if (st == FR_OK) st = fr_lin_modes_state(2 * n, A, n, modes, shapes, nmode, nreal, err);
  free(A);
  return st;
}

frStatus fr_lin_frf_state(size_t ns, const double *A, size_t nin, const double *B0,
                          const double *B1, double w, double *Z, frError *err) {
  double complex *S = malloc(ns * ns * sizeof *S), *b = (double complex *)Z;
  lapack_int *piv = malloc(ns * sizeof *piv);
  if (!S || !piv) {
    free(S), free(piv);
    return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  }
  for (size_t i = 0; i < ns; i++)
    for (size_t j = 0; j < ns; j++)
      S[i * ns + j] = (i == j ? _Complex_I * w : 0.0) - A[i * ns + j];
  for (size_t i = 0; i < ns * nin; i++)
    b[i] = B0[i] + _Complex_I * w * (B1 ? B1[i] : 0.0);
  lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, (lapack_int)ns, (lapack_int)nin, S,
                                  (lapack_int)ns, piv, b, (lapack_int)nin);
  free(S), free(piv);
  if (info != 0)
    return fr_error_set(err, FR_ERR_NUMERIC,
                        "linear: the state matrix is singular at %g Hz (zgesv %d)", w / (2 * M_PI),
                        (int)info);
  return FR_OK;
}

frStatus fr_lin_frf(size_t n, const double *M, const double *C, const double *K, size_t nin,
                    const double *Bk, const double *Bc, double w, double *X, frError *err) {
  double complex *Z = malloc(n * n * sizeof *Z), *b = (double complex *)X;
  lapack_int *piv = malloc(n * sizeof *piv);
  if (!Z || !piv) {
    free(Z), free(piv);
    return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  }
  for (size_t i = 0; i < n * n; i++)
    Z[i] = K[i] - w * w * M[i] + _Complex_I * w * (C ? C[i] : 0.0);
  for (size_t i = 0; i < n * nin; i++)
    b[i] = Bk[i] + _Complex_I * w * (Bc ? Bc[i] : 0.0);
  lapack_int info = LAPACKE_zgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)nin, Z,
                                  (lapack_int)n, piv, b, (lapack_int)nin);
  free(Z), free(piv);
  if (info != 0)
    return fr_error_set(err, FR_ERR_NUMERIC,
                        "linear: the dynamic stiffness is singular at %g Hz (zgesv %d)",
                        w / (2 * M_PI), (int)info);
  return FR_OK;
}
