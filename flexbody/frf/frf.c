/* Inertance FRFs of a flexible body: modal superposition over the modal model, and the direct
 * FE solve (K - w^2 M + i w C) x = F with C = M Phi diag(2 zeta_r w_r) Phi^T M built from all
 * modes with mass (the damping the modal model assumes), by LAPACKE zgesv per frequency (LU:
 * faster here than the symmetric zsysv, whose threaded OpenBLAS zgemv read out of bounds for
 * the sedan's 1542 DOF under AddressSanitizer; the two agree to 1.5e-10). */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "flexbody/fb_math.h"
#include "flexbody/frf.h"

int fb_frf_point_parse(const char *s, fbFrfPoint *p) {
  static const char *const names[6] = {"x", "y", "z", "rx", "ry", "rz"};
  const char *c = strchr(s, ':');
  if (!c || c == s) return 0;
  char *end;
  long id = strtol(s, &end, 10);
  if (end != c || id <= 0 || id > 2147483647L) return 0;
  for (int d = 0; d < 6; d++) {
    char num[2] = {(char)('1' + d), 0};
    if (!strcasecmp(c + 1, names[d]) || !strcmp(c + 1, num)) {
      p->node = (int)id;
      p->dof = d;
      return 1;
    }
  }
  return 0;
}

fbStatus fb_frf_modal(const fbModal *m, fbFrfPoint in, const fbFrfPoint *out, size_t nout,
                      const double *f_hz, size_t nf, int include_rigid, size_t nmax, double *re,
                      double *im, fbError *err) {
  long ia = fb_modal_node_index(m, in.node);
  if (ia < 0)
    return fb_error_set(err, FB_ERR_INPUT, "FRF input node %d has no mode shape", in.node);
  long *ib = malloc((nout + 1) * sizeof *ib);
  if (!ib) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t o = 0; o < nout; o++) {
    ib[o] = fb_modal_node_index(m, out[o].node);
    if (ib[o] < 0) {
      int id = out[o].node;
      free(ib);
      return fb_error_set(err, FB_ERR_INPUT, "FRF output node %d has no mode shape", id);
    }
  }
  size_t ne = nmax && nmax < m->nmode ? nmax : m->nmode;
  for (size_t k = 0; k < nf; k++) {
    double w = FB_TWO_PI * f_hz[k], w2 = w * w;
    for (size_t o = 0; o < nout; o++) {
      double sr = 0, si = 0;
      for (size_t r = include_rigid ? 0 : m->nrigid; r < m->nrigid + ne; r++) {
        double pp =
            fb_modal_phi(m, r, (size_t)ia, in.dof) * fb_modal_phi(m, r, (size_t)ib[o], out[o].dof);
        if (r < m->nrigid) { /* -w^2 / (0 - w^2) */
          sr += pp;
          continue;
        }
        double wr = FB_TWO_PI * m->freq_hz[r];
        double dr = wr * wr - w2, di = 2.0 * m->zeta[r] * wr * w, d2 = dr * dr + di * di;
        sr += -w2 * pp * dr / d2;
        si += w2 * pp * di / d2;
      }
      re[k * nout + o] = sr;
      im[k * nout + o] = si;
    }
  }
  free(ib);
  return FB_OK;
}

fbStatus fb_frf_direct_init(const fbFeModel *fe, fbFrfDirect *d, fbError *err) {
  memset(d, 0, sizeof *d);
  d->fe = fe;
  if (fb_fe_need_dense(fe, "direct FRF", err) != FB_OK) return err->status;
  size_t n = fe->n;
  double shift = pow(FB_TWO_PI * 10.0, 2);
  double *A = malloc(n * n * sizeof *A), *B = malloc(n * n * sizeof *B);
  double *w = malloc(n * sizeof *w), *Y = malloc(n * n * sizeof *Y),
         *Yc = malloc(n * n * sizeof *Yc);
  d->C = calloc(n * n, sizeof *d->C);
  fbStatus st = FB_OK;
  if (!A || !B || !w || !Y || !Yc || !d->C) {
    st = fb_error_set(err, FB_ERR_NOMEM, "out of memory for the direct FRF of %zu DOFs", n);
    goto done;
  }
  for (size_t i = 0; i < n * n; i++)
    A[i] = fe->M[i], B[i] = fe->K[i] + shift * fe->M[i];
  lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'L', (lapack_int)n, A, (lapack_int)n,
                                   B, (lapack_int)n, w);
  if (info != 0) {
    st = fb_error_set(err, FB_ERR_SOLVER,
                      "direct FRF: full eigen solution failed (LAPACKE_dsygvd "
                      "info %d)",
                      (int)info);
    goto done;
  }
  /* Y = M Phi for the modes with mass (mu > 0), Yc = Y diag(2 zeta w) */
  double mumax = w[n - 1];
  size_t k = 0;
  for (size_t j = 0; j < n; j++) {
    double mu = w[j];
    if (!(mu > 1e-12 * mumax)) continue;
    double lam = 1.0 / mu - shift, wr = sqrt(fmax(lam, 0.0)), f = wr / FB_TWO_PI;
    double c = f < 0.5 ? 0.0 : 2.0 * fb_modal_default_zeta(f) * wr, s = 1.0 / sqrt(mu);
    for (size_t i = 0; i < n; i++)
      Yc[i * n + k] = A[j * n + i] * s; /* phi into Yc for now */
    B[k] = c;                           /* B is free after the solve: holds the damping factors */
    k++;
  }
  d->nmodes = k;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)k, (int)n, 1.0, fe->M, (int)n,
              Yc, (int)n, 0.0, Y, (int)n);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < k; j++)
      Yc[i * n + j] = Y[i * n + j] * B[j];
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)n, (int)k, 1.0, Yc, (int)n, Y,
              (int)n, 0.0, d->C, (int)n);
done:
  free(A), free(B), free(w), free(Y), free(Yc);
  if (st != FB_OK) fb_frf_direct_free(d);
  return st;
}

void fb_frf_direct_free(fbFrfDirect *d) {
  free(d->C);
  d->C = NULL;
}

/* Terms of a grid DOF, or an error if the node is not in the model. */
static fbStatus fb_frf_terms(const fbFeModel *fe, fbFrfPoint p, const fbFeTerm **t, fbError *err) {
  long g = fb_fe_grid_index(fe, p.node);
  if (g < 0) return fb_error_set(err, FB_ERR_INPUT, "FRF node %d is not a grid", p.node);
  *t = &fe->terms[((size_t)g * 6 + (size_t)p.dof) * FB_FE_MAXTERM];
  return FB_OK;
}

fbStatus fb_frf_direct(const fbFrfDirect *d, fbFrfPoint in, const fbFrfPoint *out, size_t nout,
                       const double *f_hz, size_t nf, double *re, double *im, fbError *err) {
  const fbFeModel *fe = d->fe;
  size_t n = fe->n;
  const fbFeTerm *ti = NULL, *to = NULL;
  fbStatus st = fb_frf_terms(fe, in, &ti, err);
  for (size_t o = 0; st == FB_OK && o < nout; o++)
    st = fb_frf_terms(fe, out[o], &to, err);
  if (st != FB_OK) return st;
  lapack_complex_double *Z = malloc(n * n * sizeof *Z), *b = malloc(n * sizeof *b);
  lapack_int *ipiv = malloc(n * sizeof *ipiv);
  if (!Z || !b || !ipiv) {
    free(Z), free(b), free(ipiv);
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory for the direct FRF");
  }
  for (size_t k = 0; k < nf && st == FB_OK; k++) {
    double w = FB_TWO_PI * f_hz[k];
    for (size_t i = 0; i < n * n; i++)
      Z[i] = lapack_make_complex_double(fe->K[i] - w * w * fe->M[i], w * d->C[i]);
    memset(b, 0, n * sizeof *b);
    for (int t = 0; t < FB_FE_MAXTERM; t++)
      if (ti[t].idx >= 0) b[ti[t].idx] = lapack_make_complex_double(ti[t].c, 0.0);
    lapack_int info =
        LAPACKE_zgesv(LAPACK_ROW_MAJOR, (lapack_int)n, 1, Z, (lapack_int)n, ipiv, b, 1);
    if (info != 0) {
      st = fb_error_set(err, FB_ERR_NUMERIC,
                        "direct FRF: singular dynamic stiffness at %g Hz "
                        "(LAPACKE_zgesv info %d)",
                        f_hz[k], (int)info);
      break;
    }
    for (size_t o = 0; o < nout; o++) {
      fb_frf_terms(fe, out[o], &to, err);
      double ur = 0, ui = 0;
      for (int t = 0; t < FB_FE_MAXTERM; t++)
        if (to[t].idx >= 0) {
          ur += to[t].c * creal(b[to[t].idx]);
          ui += to[t].c * cimag(b[to[t].idx]);
        }
      re[k * nout + o] = -w * w * ur;
      im[k * nout + o] = -w * w * ui;
    }
  }
  free(Z), free(b), free(ipiv);
  return st;
}
