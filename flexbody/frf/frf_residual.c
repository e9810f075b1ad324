/* Residual flexibility (static correction) of a truncated free-free modal model:
 * R_ab = G_ab - sum_retained phi_ar phi_br / w_r^2, with the elastic (inertia-relief)
 * flexibility G = (K + a M Phi_R Phi_R^T M)^-1 - Phi_R Phi_R^T / a (Phi_R the mass-normalised
 * rigid modes: the shifted matrix has the elastic eigenvalues w^2 and a for the rigid modes;
 * a = the first elastic w^2 keeps the rigid part of the solution the size of the elastic one,
 * where a = 1 buried G under R R^T / a in the solve's rounding: 37 % of a beam's residual).
 * G is shared with the residual modes (modal_resvec.c). */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/frf.h"
#include "frf_internal.h"
#include "modes_internal.h"

/* The sparse fixed point's convergence (relative change of y) and its iteration limit: it
 * contracts by s / (w1^2 + s) = 1/101 per step, 1e-13 in about 7. */
#define FB_EFLEX_TOL 1e-13
#define FB_EFLEX_MAXIT 60

/* Mass-normalised rigid-body modes in the independent DOFs (n x 6, row-major). */
static fbStatus fb_rigid_modes(const fbFeModel *fe, double *R, fbError *err) {
  size_t n = fe->n;
  for (size_t i = 0; i < n; i++) {
    fb_fe_dof_rigid(fe, i, &fe->xyz[3 * (size_t)fe->dof_grid[i]], &R[6 * i]);
  }
  double G[36] = {0};
  for (int q = 0; !fe->M && q < 6; q++) { /* sparse: G = R^T (M R) by columns */
    double *c = malloc(2 * n * sizeof *c);
    if (!c) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++)
      c[i] = R[6 * i + (size_t)q];
    fb_fe_spmv(fe, 1, c, c + n);
    for (size_t i = 0; i < n; i++)
      for (int p = 0; p < 6; p++)
        G[p * 6 + q] += R[6 * i + (size_t)p] * c[n + i];
    free(c);
  }
  for (size_t i = 0; fe->M && i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double mij = fe->M[i * n + j];
      if (mij == 0.0) continue;
      for (int p = 0; p < 6; p++)
        for (int q = 0; q < 6; q++)
          G[p * 6 + q] += R[6 * i + p] * mij * R[6 * j + q];
    }
  if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', 6, G, 6) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "residual flexibility: the rigid-body mass matrix "
                        "is singular (a constrained or massless body)");
  /* R <- D L^-T */
  for (size_t i = 0; i < n; i++) {
    double *r = &R[6 * i];
    for (int p = 0; p < 6; p++) {
      double s = r[p];
      for (int q = 0; q < p; q++)
        s -= G[p * 6 + q] * r[q];
      r[p] = s / G[p * 6 + p];
    }
  }
  return FB_OK;
}

size_t fb_term_vec(const fbFeModel *fe, fbFrfPoint p, double *v, fbError *err) {
  long g = fb_fe_grid_index(fe, p.node);
  if (g < 0) {
    fb_error_set(err, FB_ERR_INPUT, "FRF node %d is not a grid", p.node);
    return 0;
  }
  memset(v, 0, fe->n * sizeof *v);
  const fbFeTerm *t = &fe->terms[((size_t)g * 6 + (size_t)p.dof) * FB_FE_MAXTERM];
  for (int k = 0; k < FB_FE_MAXTERM; k++)
    if (t[k].idx >= 0) v[t[k].idx] += t[k].c;
  return 1;
}

void fb_eflex_free(fbElasticFlex *g) {
  free(g->Kt), free(g->R), free(g->w);
  fb_sp_factor_free(g->sp);
  g->Kt = g->R = g->w = NULL;
  g->sp = NULL;
}

fbStatus fb_eflex_init_sparse(const fbFeModel *fe, const fbModal *m, fbElasticFlex *g,
                              fbError *err) {
  size_t n = fe->n;
  fbFeModel fs = *fe; /* the sparse matrices alone */
  fs.K = fs.M = NULL;
  memset(g, 0, sizeof *g);
  g->n = n, g->fe = fe;
  g->R = malloc(6 * n * sizeof *g->R), g->w = malloc(3 * n * sizeof *g->w);
  fbStatus st = g->R && g->w ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  if (st == FB_OK) st = fb_rigid_modes(&fs, g->R, err);
  if (m->nmode > 0) g->a = pow(FB_TWO_PI * m->freq_hz[m->nrigid], 2);
  if (!(g->a > 0)) {
    double tk = 0, tm = 0;
    for (size_t i = 0; i < n; i++)
      tk += fb_fe_diag(fe, i, 0), tm += fb_fe_diag(fe, i, 1);
    g->a = tm > 0 ? tk / tm : 1.0;
  }
  if (st == FB_OK) st = fb_sp_factor_new(fe, -0.01 * g->a, &g->sp, NULL, err);
  if (st != FB_OK) fb_eflex_free(g);
  return st;
}

/* x (n) <- x - (M R) (R^T x) (is_load) or x - R (R^T M x): its rigid-body part removed. */
static void fb_rigid_off(const fbElasticFlex *g, double *x, int is_load, double *w) {
  size_t n = g->n;
  double r[6] = {0};
  if (!is_load) fb_fe_spmv(g->fe, 1, x, w);
  const double *y = is_load ? x : w;
  for (size_t i = 0; i < n; i++)
    for (int p = 0; p < 6; p++)
      r[p] += g->R[6 * i + (size_t)p] * y[i];
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (int p = 0; p < 6; p++)
      s += g->R[6 * i + (size_t)p] * r[p];
    w[i] = s;
  }
  if (is_load) { /* M R r */
    memcpy(w + n, w, n * sizeof *w);
    fb_fe_spmv(g->fe, 1, w + n, w);
  }
  for (size_t i = 0; i < n; i++)
    x[i] -= w[i];
}

/* Sparse G x: y = P B^-1 (x_e + s M y) iterated from y = 0 (P: off the rigid modes). */
static fbStatus fb_eflex_apply_sparse(const fbElasticFlex *g, double *x, fbError *err) {
  size_t n = g->n;
  double *y = g->w, *z = g->w + n, *w = malloc(2 * n * sizeof *w), s = 0.01 * g->a;
  if (!w) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  fb_rigid_off(g, x, 1, w);
  memset(y, 0, n * sizeof *y);
  fbStatus st = FB_OK;
  int it = 0;
  for (double d = 1; st == FB_OK && it < FB_EFLEX_MAXIT && d > FB_EFLEX_TOL; it++) {
    fb_fe_spmv(g->fe, 1, y, z);
    for (size_t i = 0; i < n; i++)
      z[i] = x[i] + s * z[i];
    st = fb_sp_factor_solve(g->sp, z, z, err);
    if (st == FB_OK) fb_rigid_off(g, z, 0, w);
    double dd = 0, zz = 0;
    for (size_t i = 0; st == FB_OK && i < n; i++)
      dd += (z[i] - y[i]) * (z[i] - y[i]), zz += z[i] * z[i], y[i] = z[i];
    d = zz > 0 ? sqrt(dd / zz) : 0;
  }
  free(w);
  if (st == FB_OK && it == FB_EFLEX_MAXIT)
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "residual flexibility: the sparse solve did not converge in %d steps",
                        FB_EFLEX_MAXIT);
  if (st == FB_OK) memcpy(x, y, n * sizeof *x);
  return st;
}

fbStatus fb_eflex_init(const fbFeModel *fe, const fbModal *m, fbElasticFlex *g, fbError *err) {
  if (fb_fe_need_dense(fe, "residual flexibility", err) != FB_OK) return err->status;
  size_t n = fe->n;
  g->n = n, g->fe = fe, g->sp = NULL, g->w = NULL;
  g->Kt = malloc(n * n * sizeof *g->Kt), g->R = malloc(6 * n * sizeof *g->R);
  double *MR = malloc(6 * n * sizeof *MR);
  fbStatus st = (g->Kt && g->R && MR) ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  if (st == FB_OK) st = fb_rigid_modes(fe, g->R, err);
  g->a = 0;
  if (m->nmode > 0) g->a = pow(FB_TWO_PI * m->freq_hz[m->nrigid], 2);
  if (!(g->a > 0)) {
    double tk = 0, tm = 0;
    for (size_t i = 0; i < n; i++)
      tk += fe->K[i * n + i], tm += fe->M[i * n + i];
    g->a = tm > 0 ? tk / tm : 1.0;
  }
  if (st == FB_OK) { /* K~ = K + a (M R)(M R)^T, factorised */
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, 6, (int)n, 1.0, fe->M, (int)n,
                g->R, 6, 0.0, MR, 6);
    memcpy(g->Kt, fe->K, n * n * sizeof *g->Kt);
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)n, 6, g->a, MR, 6, MR, 6, 1.0,
                g->Kt, (int)n);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, g->Kt, (lapack_int)n) != 0)
      st = fb_error_set(err, FB_ERR_NUMERIC,
                        "residual flexibility: K + M R R^T M is not "
                        "positive definite (a mechanism)");
  }
  free(MR);
  if (st != FB_OK) fb_eflex_free(g);
  return st;
}

fbStatus fb_eflex_apply(const fbElasticFlex *g, double *x, fbError *err) {
  if (g->sp) return fb_eflex_apply_sparse(g, x, err);
  double r[6] = {0};
  size_t n = g->n;
  for (size_t i = 0; i < n; i++)
    for (int p = 0; p < 6; p++)
      r[p] += g->R[6 * i + (size_t)p] * x[i];
  if (LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, 1, g->Kt, (lapack_int)n, x, 1) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "residual flexibility: solve failed");
  for (size_t i = 0; i < n; i++)
    for (int p = 0; p < 6; p++)
      x[i] -= g->R[6 * i + (size_t)p] * r[p] / g->a;
  return FB_OK;
}

fbStatus fb_frf_residual(const fbFeModel *fe, const fbModal *m, fbFrfPoint in,
                         const fbFrfPoint *out, size_t nout, double *res, fbError *err) {
  size_t n = fe->n;
  fbElasticFlex g = {0};
  double *x = malloc(n * sizeof *x), *v = malloc(n * sizeof *v);
  fbStatus st = (x && v) ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  long ia = fb_modal_node_index(m, in.node);
  if (st == FB_OK && ia < 0)
    st = fb_error_set(err, FB_ERR_INPUT, "FRF input node %d has no mode shape", in.node);
  if (st == FB_OK) st = fb_eflex_init(fe, m, &g, err);
  if (st == FB_OK && !fb_term_vec(fe, in, x, err)) st = err->status;
  if (st == FB_OK) st = fb_eflex_apply(&g, x, err); /* x = G f */
  for (size_t o = 0; st == FB_OK && o < nout; o++) {
    long ib = fb_modal_node_index(m, out[o].node);
    if (ib < 0 || !fb_term_vec(fe, out[o], v, err)) {
      st = ib < 0 ? fb_error_set(err, FB_ERR_INPUT, "FRF output node %d has no mode shape",
                                 out[o].node)
                  : err->status;
      break;
    }
    double s = cblas_ddot((int)n, v, 1, x, 1);
    for (size_t r = m->nrigid; r < m->nrigid + m->nmode; r++) {
      double w = FB_TWO_PI * m->freq_hz[r];
      s -= fb_modal_phi(m, r, (size_t)ia, in.dof) * fb_modal_phi(m, r, (size_t)ib, out[o].dof) /
           (w * w);
    }
    res[o] = s;
  }
  fb_eflex_free(&g);
  free(x), free(v);
  return st;
}
