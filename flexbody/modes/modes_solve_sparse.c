/* The sparse path of the normal modes: the six rigid-body modes exact from the geometry (the
 * rigid motions about the centre of mass at the independent DOFs, M-orthonormalised), the
 * elastic ones from the sparse eigen solver M-orthogonal to them; signs fixed (largest entry
 * positive) so that one and several MPI ranks give the same shapes; residuals checked, then
 * packed as the dense path packs its modes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "modes_internal.h"

/* Column k of X (n x m row-major) into v. */
static void fb_col_get(const double *X, size_t n, size_t m, size_t k, double *v) {
  for (size_t i = 0; i < n; i++)
    v[i] = X[i * m + k];
}

static double fb_vdot(const double *a, const double *b, size_t n) {
  double s = 0;
  for (size_t i = 0; i < n; i++)
    s += a[i] * b[i];
  return s;
}

/* The rigid motions R (n x 6) about the centre of mass, modified Gram-Schmidt in M (twice);
 * lam their Rayleigh quotients r'K r. w: 2 n scratch. */
static fbStatus fb_rigid_basis(const fbFeModel *fe, double *R, double *lam, double *w,
                               fbError *err) {
  size_t n = fe->n;
  double *v = w, *Mv = w + n;
  for (size_t i = 0; i < n; i++) {
    const double *x = &fe->xyz[3 * (size_t)fe->dof_grid[i]];
    double r[3] = {x[0] - fe->mass.cg[0], x[1] - fe->mass.cg[1], x[2] - fe->mass.cg[2]};
    fb_fe_dof_rigid(fe, i, r, &R[6 * i]);
  }
  for (size_t k = 0; k < 6; k++) {
    fb_col_get(R, n, 6, k, v);
    for (int pass = 0; pass < 2; pass++) {
      fb_fe_spmv(fe, 1, v, Mv);
      for (size_t j = 0; j < k; j++) {
        double c = 0;
        for (size_t i = 0; i < n; i++)
          c += R[6 * i + j] * Mv[i];
        for (size_t i = 0; i < n; i++)
          v[i] -= c * R[6 * i + j];
      }
    }
    fb_fe_spmv(fe, 1, v, Mv);
    double g = fb_vdot(v, Mv, n);
    if (!(g > 1e-14 * (fe->mass.mass > 0 ? fe->mass.mass : 1.0)))
      return fb_error_set(err, FB_ERR_NUMERIC,
                          "rigid-body mode %zu has no mass (the model's mass lies on a line or "
                          "a point without rotary inertia)",
                          k + 1);
    double s = 1.0 / sqrt(g);
    for (size_t i = 0; i < n; i++)
      R[6 * i + k] = v[i] * s;
    fb_col_get(R, n, 6, k, v);
    fb_fe_spmv(fe, 0, v, Mv);
    lam[k] = fb_vdot(v, Mv, n);
  }
  return FB_OK;
}

/* Sign of each elastic mode: its largest entry (the first of equal ones) positive. */
static void fb_fix_signs(double *X, size_t n, size_t m, size_t j0) {
  for (size_t j = j0; j < m; j++) {
    size_t at = 0;
    for (size_t i = 1; i < n; i++)
      if (fabs(X[i * m + j]) > fabs(X[at * m + j])) at = i;
    if (X[at * m + j] < 0)
      for (size_t i = 0; i < n; i++)
        X[i * m + j] = -X[i * m + j];
  }
}

/* KR and MR (n x j0 each, row-major with stride 6): K and M times the rigid vectors R. */
static void fb_rigid_products(const fbFeModel *fe, const double *R, size_t j0, double *KR,
                              double *MR, double *w) {
  size_t n = fe->n;
  for (size_t k = 0; k < j0; k++) {
    fb_col_get(R, n, 6, k, w);
    fb_fe_spmv_km(fe, w, w + n, w + 2 * n);
    for (size_t i = 0; i < n; i++)
      KR[6 * i + k] = w[n + i], MR[6 * i + k] = w[2 * n + i];
  }
}

/* Each elastic mode made M-orthogonal to the rigid ones (R, n x j0; the solver's deflation
 * leaves round-off of the factor there), mass-normalised, its eigenvalue the Rayleigh quotient,
 * and its residual checked (relative to the shift where lambda is about 0). One sweep of K and
 * M per mode: K x and M x of the projected x from those of x and KR, MR (n x 6, K R and M R).
 * w: 3 n scratch. */
static fbStatus fb_check_modes(const fbFeModel *fe, const double *R, const double *KR,
                               const double *MR, double *X, size_t m, size_t j0, double shift,
                               double *lambda, double *w, fbError *err) {
  size_t n = fe->n;
  double *x = w, *Kx = w + n, *Mx = w + 2 * n;
  for (size_t j = j0; j < m; j++) {
    fb_col_get(X, n, m, j, x);
    fb_fe_spmv_km(fe, x, Kx, Mx);
    if (j0) { /* x -= R R'M x (R M-orthonormal), once: the remainder is of round-off size */
      double c[6] = {0};
      for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < j0; k++)
          c[k] += R[6 * i + k] * Mx[i];
      for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < j0; k++)
          x[i] -= c[k] * R[6 * i + k], Kx[i] -= c[k] * KR[6 * i + k], Mx[i] -= c[k] * MR[6 * i + k];
    }
    double g = fb_vdot(x, Mx, n), s = g > 0 ? 1.0 / sqrt(g) : 0.0;
    for (size_t i = 0; i < n; i++)
      X[i * m + j] = x[i] * s, x[i] *= s, Kx[i] *= s, Mx[i] *= s;
    lambda[j] = fb_vdot(x, Kx, n); /* the Rayleigh quotient: error of the order residual^2 */
    double r = 0, a = 0, b = 0;
    for (size_t i = 0; i < n; i++) {
      double e = Kx[i] - lambda[j] * Mx[i];
      r += e * e, a += Kx[i] * Kx[i], b += Mx[i] * Mx[i];
    }
    double rel = sqrt(r) / (sqrt(a) + (fabs(lambda[j]) + shift) * sqrt(b));
    if (!(g > 0) || !(rel <= FB_SPARSE_RESIDUAL))
      return fb_error_set(err, FB_ERR_NUMERIC,
                          "sparse eigen solver: mode %zu (%.6g Hz): relative residual "
                          "||K x - lambda M x|| = %.3g, expected at most %.0e",
                          j + 1, sqrt(fmax(lambda[j], 0.0)) / FB_TWO_PI, rel, FB_SPARSE_RESIDUAL);
  }
  return FB_OK;
}

fbStatus fb_modes_solve_sparse(const fbFeModel *fe, const fbModesOptions *o, fbModal **out,
                               fbError *err) {
  size_t n = fe->n, nr = o->free_free ? 6 : 0, nmass = 0;
  for (size_t i = 0; i < n; i++)
    nmass += fb_fe_diag(fe, i, 1) > 0;
  size_t want = o->nmodes + nr > n ? n : o->nmodes + nr;
  if (want > nmass)
    return fb_error_set(err, FB_ERR_INPUT,
                        "expected at most %zu modes: the model has %zu DOFs with mass (of %zu), "
                        "found %zu asked for",
                        nmass, nmass, n, want);
  if (want <= nr)
    return fb_error_set(err, FB_ERR_INPUT, "asked for %zu modes of a %zu-DOF model", want, n);
  double *lambda = calloc(want, sizeof *lambda), *X = calloc(n * want, sizeof *X);
  double *R = calloc(6 * n + 1, sizeof *R), *w = calloc(3 * n, sizeof *w), *KR = NULL;
  fbStatus st = lambda && X && R && w ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  if (st == FB_OK && nr) st = fb_rigid_basis(fe, R, lambda, w, err);
  double tol = FB_TWO_PI * o->rigid_tol_hz;
  for (size_t k = 0; st == FB_OK && k < nr; k++)
    if (!(lambda[k] < tol * tol))
      st = fb_error_set(err, FB_ERR_NUMERIC,
                        "rigid-body motion %zu of the model strains it (%.4g Hz, above %g Hz): "
                        "the model is constrained or grounded; use a free-free model",
                        k + 1, sqrt(fmax(lambda[k], 0.0)) / FB_TWO_PI, o->rigid_tol_hz);
  for (size_t i = 0; st == FB_OK && i < n; i++)
    for (size_t k = 0; k < nr; k++)
      X[i * want + k] = R[6 * i + k];
  double s = FB_TWO_PI * o->shift_hz;
  if (st == FB_OK) st = fb_eig_sparse(fe, want - nr, s * s, R, nr, lambda, X, err);
  size_t nrigid = 0;
  if (st == FB_OK) st = fb_modes_rigid_count(lambda, want, o, &nrigid, err);
  if (st == FB_OK) {
    fb_fix_signs(X, n, want, nr);
    KR = calloc(12 * n + 1, sizeof *KR); /* K R and M R, once the factor is freed */
    if (!KR) st = fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  }
  if (st == FB_OK) {
    fb_rigid_products(fe, R, nr, KR, KR + 6 * n, w);
    st = fb_check_modes(fe, R, KR, KR + 6 * n, X, want, nr, s * s, lambda, w, err);
  }
  if (st == FB_OK) st = fb_modes_pack(fe, o, lambda, X, want, nrigid, "free", out, err);
  free(lambda), free(X), free(R), free(w), free(KR);
  return st;
}
