/* Dense LU factorisation and solve (row-major, partial pivoting) for the small systems of the
 * hosts (the static equilibrium of the vehicle) and of the beam's Newton solve. Written out in
 * plain C, not through LAPACK: OpenBLAS picks its kernels by CPU, and a rounding difference in
 * these solves moves a Newton iterate and with it an adaptive integrator's step choices, so the
 * results would differ between machines by far more than rounding. Loops in one fixed order give
 * the same bits wherever the same build runs. */
#include <math.h>

#include "flexbody/fb_base.h"

int fb_lu_factor(size_t n, double *A, int *piv) {
  int info = 0;
  for (size_t k = 0; k < n; k++) {
    size_t p = k;
    double big = fabs(A[k * n + k]);
    int nan = isnan(big);
    for (size_t i = k + 1; i < n; i++) {
      if (fabs(A[i * n + k]) > big) big = fabs(A[i * n + k]), p = i;
      nan |= isnan(A[i * n + k]);
    }
    piv[k] = (int)p + 1; /* 1-based, as dgetrf */
    if (nan) return -1;  /* not a number in the column: no factors to trust */
    if (big == 0.0) {    /* a zero column: noted, and the factorisation goes on (as dgetrf) */
      if (!info) info = (int)k + 1;
      continue;
    }
    if (p != k)
      for (size_t j = 0; j < n; j++) {
        double t = A[k * n + j];
        A[k * n + j] = A[p * n + j], A[p * n + j] = t;
      }
    double inv = 1.0 / A[k * n + k];
    for (size_t i = k + 1; i < n; i++) {
      double l = A[i * n + k] * inv;
      A[i * n + k] = l;
      if (l == 0.0) continue;
      for (size_t j = k + 1; j < n; j++)
        A[i * n + j] -= l * A[k * n + j];
    }
  }
  return info;
}

void fb_lu_solve(size_t n, const double *A, const int *piv, double *b) {
  for (size_t k = 0; k < n; k++) {
    size_t p = (size_t)piv[k] - 1;
    if (p != k) {
      double t = b[k];
      b[k] = b[p], b[p] = t;
    }
  }
  for (size_t i = 1; i < n; i++) {
    double s = b[i];
    for (size_t j = 0; j < i; j++)
      s -= A[i * n + j] * b[j];
    b[i] = s;
  }
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t j = i + 1; j < n; j++)
      s -= A[i * n + j] * b[j];
    b[i] = s / A[i * n + i];
  }
}
