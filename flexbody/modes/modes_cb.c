/* Craig-Bampton reduction: interface DOFs b (all six DOFs of the interface nodes), interior i.
 * Basis T = [I 0; Psi Phi_k] with the constraint modes Psi = -K_ii^-1 K_ib and nk
 * fixed-interface modes Phi_k; reduced K_r = T^T K T, M_r = T^T M T; the secondary
 * eigenproblem of (K_r, M_r) gives mass-orthonormal modes (six rigid, then elastic). */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "modes_internal.h"

/* Interface DOFs: the independent DOFs the interface nodes' DOFs are made of. */
static fbStatus fb_cb_sets(const fbFeModel *fe, const fbModesOptions *o, int *is_b, size_t *nb,
                           fbError *err) {
  memset(is_b, 0, fe->n * sizeof *is_b);
  for (size_t k = 0; k < o->ninterface; k++) {
    long g = fb_fe_grid_index(fe, o->interface_ids[k]);
    if (g < 0)
      return fb_error_set(err, FB_ERR_INPUT, "interface node %d is not a grid of the model",
                          o->interface_ids[k]);
    for (int c = 0; c < 6; c++)
      for (int t = 0; t < FB_FE_MAXTERM; t++) {
        int idx = fe->terms[((size_t)g * 6 + (size_t)c) * FB_FE_MAXTERM + (size_t)t].idx;
        if (idx >= 0) is_b[idx] = 1;
      }
  }
  *nb = 0;
  for (size_t i = 0; i < fe->n; i++)
    *nb += (size_t)is_b[i];
  if (*nb == 0) return fb_error_set(err, FB_ERR_INPUT, "Craig-Bampton: no interface DOF");
  return FB_OK;
}

/* The CB basis T (n x r, row-major) and the cut-off frequency of the fixed-interface modes. */
static fbStatus fb_cb_basis(const fbFeModel *fe, const int *is_b, size_t nb, size_t nk,
                            double shift, double *T, double *cutoff_hz, fbError *err) {
  size_t n = fe->n, ni = n - nb, r = nb + nk;
  size_t *bi = malloc(n * sizeof *bi), *ii = malloc((ni + 1) * sizeof *ii);
  double *Kii = malloc((ni * ni + 1) * sizeof *Kii), *Mii = malloc((ni * ni + 1) * sizeof *Mii);
  double *Psi = malloc((ni * nb + 1) * sizeof *Psi), *Phi = malloc((ni * nk + 1) * sizeof *Phi);
  double *lam = malloc((nk + 1) * sizeof *lam);
  fbStatus st = FB_OK;
  if (!bi || !ii || !Kii || !Mii || !Psi || !Phi || !lam) {
    st = fb_error_set(err, FB_ERR_NOMEM, "out of memory for the Craig-Bampton basis");
    goto done;
  }
  size_t kb = 0, ki = 0;
  for (size_t i = 0; i < n; i++) {
    if (is_b[i])
      bi[kb++] = i;
    else
      ii[ki++] = i;
  }
  for (size_t p = 0; p < ni; p++) {
    for (size_t q = 0; q < ni; q++) {
      Kii[p * ni + q] = fe->K[ii[p] * n + ii[q]];
      Mii[p * ni + q] = fe->M[ii[p] * n + ii[q]];
    }
    for (size_t q = 0; q < nb; q++)
      Psi[p * nb + q] = -fe->K[ii[p] * n + bi[q]];
  }
  st = fb_eig_lowest(Kii, Mii, ni, nk, shift, lam, Phi, err);
  if (st != FB_OK) goto done;
  *cutoff_hz = sqrt(fmax(lam[nk - 1], 0.0)) / FB_TWO_PI;
  /* constraint modes: K_ii Psi = -K_ib (Cholesky; fails if the interface does not hold) */
  lapack_int info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)ni, Kii, (lapack_int)ni);
  if (info == 0)
    info = LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', (lapack_int)ni, (lapack_int)nb, Kii,
                          (lapack_int)ni, Psi, (lapack_int)nb);
  if (info != 0) {
    st = fb_error_set(err, FB_ERR_NUMERIC,
                      "Craig-Bampton: the interface nodes do not hold the "
                      "body (K_ii not positive definite, LAPACK info %d)",
                      (int)info);
    goto done;
  }
  memset(T, 0, n * r * sizeof *T);
  for (size_t q = 0; q < nb; q++)
    T[bi[q] * r + q] = 1.0;
  for (size_t p = 0; p < ni; p++) {
    memcpy(&T[ii[p] * r], &Psi[p * nb], nb * sizeof *T);
    memcpy(&T[ii[p] * r + nb], &Phi[p * nk], nk * sizeof *T);
  }
done:
  free(bi), free(ii), free(Kii), free(Mii), free(Psi), free(Phi), free(lam);
  return st;
}

/* A_r = T^T A T (r x r). */
static void fb_cb_project(const double *A, const double *T, size_t n, size_t r, double *tmp,
                          double *Ar) {
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)r, (int)n, 1.0, A, (int)n, T,
              (int)r, 0.0, tmp, (int)r);
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)r, (int)r, (int)n, 1.0, T, (int)r, tmp,
              (int)r, 0.0, Ar, (int)r);
  for (size_t p = 0; p < r; p++) /* symmetrise round-off */
    for (size_t q = p + 1; q < r; q++)
      Ar[p * r + q] = Ar[q * r + p] = 0.5 * (Ar[p * r + q] + Ar[q * r + p]);
}

fbStatus fb_modes_craig_bampton(const fbFeModel *fe, const fbModesOptions *opt, fbModal **out,
                                double *cutoff_hz, fbError *err) {
  FB_ASSERT(fe && opt && out);
  *out = NULL;
  if (fb_fe_need_dense(fe, "Craig-Bampton", err) != FB_OK) return err->status;
  fbModesOptions o = *opt;
  o.free_free = 1;
  size_t n = fe->n, nb = 0;
  int *is_b = malloc((n + 1) * sizeof *is_b);
  if (!is_b) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  fbStatus st = fb_cb_sets(fe, &o, is_b, &nb, err);
  size_t nk = o.nmodes;
  if (st == FB_OK && (nk == 0 || nb + nk > n))
    st = fb_error_set(err, FB_ERR_INPUT,
                      "Craig-Bampton: %zu interface DOFs and %zu fixed-"
                      "interface modes do not fit a %zu-DOF model",
                      nb, nk, n);
  size_t r = nb + nk;
  double *T = NULL, *tmp = NULL, *Kr = NULL, *Mr = NULL, *lam = NULL, *Q = NULL, *X = NULL;
  double cut = 0, s = FB_TWO_PI * o.shift_hz;
  if (st == FB_OK) {
    T = malloc(n * r * sizeof *T), tmp = malloc(n * r * sizeof *tmp);
    Kr = malloc(r * r * sizeof *Kr), Mr = malloc(r * r * sizeof *Mr);
    lam = malloc(r * sizeof *lam), Q = malloc(r * r * sizeof *Q), X = malloc(n * r * sizeof *X);
    if (!T || !tmp || !Kr || !Mr || !lam || !Q || !X)
      st = fb_error_set(err, FB_ERR_NOMEM, "out of memory for the Craig-Bampton model");
  }
  if (st == FB_OK) st = fb_cb_basis(fe, is_b, nb, nk, s * s, T, &cut, err);
  if (st == FB_OK) {
    fb_cb_project(fe->K, T, n, r, tmp, Kr);
    fb_cb_project(fe->M, T, n, r, tmp, Mr);
    st = fb_eig_lowest(Kr, Mr, r, r, s * s, lam, Q, err);
    if (st == FB_ERR_INPUT && err) { /* the reduced model has less mass than DOFs */
      char m[sizeof err->msg];
      snprintf(m, sizeof m, "%s", err->msg);
      fb_error_set(err, st,
                   "Craig-Bampton, the reduced model of %zu interface DOFs and %zu "
                   "fixed-interface modes: %.900s",
                   nb, nk, m);
    }
  }
  size_t nr = 0;
  if (st == FB_OK) st = fb_modes_rigid_count(lam, r, &o, &nr, err);
  if (st == FB_OK) {
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)r, (int)r, 1.0, T, (int)r,
                Q, (int)r, 0.0, X, (int)r);
    st = fb_modes_pack(fe, &o, lam, X, r, nr, "cb", out, err);
  }
  if (cutoff_hz) *cutoff_hz = cut;
  free(is_b), free(T), free(tmp), free(Kr), free(Mr), free(lam), free(Q), free(X);
  return st;
}
