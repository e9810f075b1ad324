/* Residual flexibility (static correction) of a truncated free-free modal model:
 * R_ab = G_ab - sum_retained phi_ar phi_br / w_r^2, with the elastic (inertia-relief)
 * flexibility G = (K + a M Phi_R Phi_R^T M)^-1 - Phi_R Phi_R^T / a (Phi_R the mass-normalised
 * rigid modes: the shifted matrix has the elastic eigenvalues w^2 and a for the rigid modes;
 * a = the first elastic w^2 keeps the rigid part of the solution the size of the elastic one,
 * where a = 1 buried G under R R^T / a in the solve's rounding: 37 % of a beam's residual).
 * The residual vector psi = G f - sum_kept phi_r phi_r^T f / w_r^2 of the input f is
 * M-orthogonal to every kept mode; its stiffness is f^T psi = R_aa and its mass, by the
 * modes' M-orthonormality, psi^T M psi = (G f)^T M (G f) - sum_kept (phi_r^T f)^2 / w_r^4. As
 * one more mode it adds R_ab w_psi^2 / (w_psi^2 - w^2 + 2 i zeta w w_psi) to the receptance. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/frf.h"

/* Mass-normalised rigid-body modes in the independent DOFs (n x 6, row-major). */
static fbStatus fb_rigid_modes(const fbFeModel *fe, double *R, fbError *err) {
  size_t n = fe->n;
  for (size_t i = 0; i < n; i++) {
    const double *x = &fe->xyz[3 * (size_t)fe->dof_grid[i]];
    int c = fe->dof_comp[i] - 1;
    double *D = &R[6 * i];
    memset(D, 0, 6 * sizeof *D);
    D[c] = 1.0;
    if (c == 0) D[4] = x[2], D[5] = -x[1];
    if (c == 1) D[5] = x[0], D[3] = -x[2];
    if (c == 2) D[3] = x[1], D[4] = -x[0];
  }
  double G[36] = {0};
  for (size_t i = 0; i < n; i++)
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

static size_t fb_term_vec(const fbFeModel *fe, fbFrfPoint p, double *v, fbError *err) {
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

fbStatus fb_frf_residual(const fbFeModel *fe, const fbModal *m, fbFrfPoint in,
                         const fbFrfPoint *out, size_t nout, double *res, double *w_res,
                         fbError *err) {
  size_t n = fe->n;
  double *Kt = malloc(n * n * sizeof *Kt), *R = malloc(6 * n * sizeof *R);
  double *x = malloc(n * sizeof *x), *v = malloc(n * sizeof *v), *MR = malloc(6 * n * sizeof *MR);
  fbStatus st =
      (Kt && R && x && v && MR) ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  long ia = fb_modal_node_index(m, in.node);
  if (st == FB_OK && ia < 0)
    st = fb_error_set(err, FB_ERR_INPUT, "FRF input node %d has no mode shape", in.node);
  if (st == FB_OK) st = fb_rigid_modes(fe, R, err);
  double a = 0; /* the rigid modes' shift: the first elastic w^2, else tr K / tr M */
  if (m->nmode > 0) a = pow(6.28318530717958647692 * m->freq_hz[m->nrigid], 2);
  if (!(a > 0)) {
    double tk = 0, tm = 0;
    for (size_t i = 0; i < n; i++)
      tk += fe->K[i * n + i], tm += fe->M[i * n + i];
    a = tm > 0 ? tk / tm : 1.0;
  }
  if (st == FB_OK) { /* K~ = K + a (M R)(M R)^T, factorised */
    for (size_t i = 0; i < n; i++)
      for (int p = 0; p < 6; p++) {
        double s = 0;
        for (size_t j = 0; j < n; j++)
          s += fe->M[i * n + j] * R[6 * j + (size_t)p];
        MR[6 * i + (size_t)p] = s;
      }
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        double s = fe->K[i * n + j];
        for (int p = 0; p < 6; p++)
          s += a * MR[6 * i + (size_t)p] * MR[6 * j + (size_t)p];
        Kt[i * n + j] = s;
      }
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, Kt, (lapack_int)n) != 0)
      st = fb_error_set(err, FB_ERR_NUMERIC,
                        "residual flexibility: K + M R R^T M is not "
                        "positive definite (a mechanism)");
  }
  if (st == FB_OK && !fb_term_vec(fe, in, x, err)) st = err->status;
  double ra[6] = {0};
  if (st == FB_OK) {
    for (int p = 0; p < 6; p++)
      for (size_t i = 0; i < n; i++)
        ra[p] += R[6 * i + (size_t)p] * x[i];
    if (LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, 1, Kt, (lapack_int)n, x, 1) != 0)
      st = fb_error_set(err, FB_ERR_NUMERIC, "residual flexibility: solve failed");
  }
  if (st == FB_OK && w_res) { /* the residual vector's stiffness f^T psi and mass psi^T M psi */
    double *gf = malloc(n * sizeof *gf), fgf = 0, gmg = 0, wtop = 0;
    if (!gf) st = fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    else if (!fb_term_vec(fe, in, v, err)) st = err->status;
    for (size_t i = 0; st == FB_OK && i < n; i++) { /* G f = x - R R^T f / a */
      double g = x[i];
      for (int p = 0; p < 6; p++)
        g -= R[6 * i + (size_t)p] * ra[p] / a;
      gf[i] = g;
      fgf += v[i] * g;
    }
    for (size_t i = 0; st == FB_OK && i < n; i++) {
      double s = 0;
      for (size_t j = 0; j < n; j++)
        s += fe->M[i * n + j] * gf[j];
      gmg += gf[i] * s;
    }
    free(gf);
    for (size_t r = m->nrigid; st == FB_OK && r < m->nrigid + m->nmode; r++) {
      double w2 = pow(6.28318530717958647692 * m->freq_hz[r], 2);
      double pa = fb_modal_phi(m, r, (size_t)ia, in.dof);
      fgf -= pa * pa / w2;
      gmg -= pa * pa / (w2 * w2);
      wtop = fmax(wtop, sqrt(w2));
    }
    /* a weighted mean of the dropped modes' w^2, so above the retained ones; where rounding
       says otherwise (nothing the input excites was dropped): the static correction */
    double w = fgf > 0 && gmg > 0 ? sqrt(fgf / gmg) : 0.0;
    *w_res = w > wtop ? w : INFINITY;
  }
  for (size_t o = 0; st == FB_OK && o < nout; o++) {
    long ib = fb_modal_node_index(m, out[o].node);
    if (ib < 0 || !fb_term_vec(fe, out[o], v, err)) {
      st = ib < 0 ? fb_error_set(err, FB_ERR_INPUT, "FRF output node %d has no mode shape",
                                 out[o].node)
                  : err->status;
      break;
    }
    double g = 0;
    for (size_t i = 0; i < n; i++)
      g += v[i] * x[i];
    for (int p = 0; p < 6; p++) { /* minus the rigid part */
      double rb = 0;
      for (size_t i = 0; i < n; i++)
        rb += R[6 * i + (size_t)p] * v[i];
      g -= ra[p] * rb / a;
    }
    for (size_t r = m->nrigid; r < m->nrigid + m->nmode; r++) {
      double w = 6.28318530717958647692 * m->freq_hz[r];
      g -= fb_modal_phi(m, r, (size_t)ia, in.dof) * fb_modal_phi(m, r, (size_t)ib, out[o].dof) /
           (w * w);
    }
    res[o] = g;
  }
  free(Kt), free(R), free(x), free(v), free(MR);
  return st;
}

void fb_frf_residual_term(double res, double w_res, double zeta, double w, double *re,
                          double *im) {
  if (isinf(w_res)) {
    *re = -w * w * res, *im = 0.0;
    return;
  }
  double p = w_res * w_res - w * w, q = 2.0 * zeta * w * w_res, d = p * p + q * q;
  double k = -w * w * res * w_res * w_res;
  *re = k * p / d, *im = -k * q / d;
}
