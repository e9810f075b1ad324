/* Residual modes of a truncated free-free modal model (NASTRAN's RESVEC, carried to higher
 * order and split by the damping law).
 *
 * The dropped modes' response at the load points is represented by a few extra modes: Krylov
 * vectors of the dropped part of the elastic flexibility, G_d F, G_d M G_d F, ..., reduced by
 * Rayleigh-Ritz on their span. One block reproduces the dropped modes' static flexibility
 * between the points; each further block matches two more terms of their response in w^2.
 * A residual mode stands for many dropped modes at once and takes one damping ratio, so the
 * dropped spectrum is split where the damping law jumps (100 Hz and 1 kHz by default): the
 * dropped modes below the highest jump are solved for (a Sturm count of K - w^2 M says how
 * many) and reduced band by band in their own modal coordinates, where the flexibility is
 * Lambda^-1; only those above it come from G_d. Each residual mode then lies in one band of
 * uniform damping and the reduced model converges to the full one as blocks are added. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"
#include "frf_internal.h"
#include "modes_internal.h"

/* Residual modes found so far: frequencies and shapes at the model's nnode nodes. */
typedef struct fbResAcc {
  size_t cap, n, nnode;
  double *f;   /* [Hz] (cap) */
  double *phi; /* (cap x nnode x 6) */
} fbResAcc;

/* Eigenvalues of K x = lambda M x below w2: the negative pivots of K - w2 M = L D L^T. */
static fbStatus fb_sturm_count(const fbFeModel *fe, double w2, size_t *count, fbError *err) {
  if (!fe->K) { /* sparse: the inertia of MUMPS's LDL^T */
    fbSpFactor *f = NULL;
    fbStatus st = fb_sp_factor_new(fe, w2, &f, count, err);
    fb_sp_factor_free(f);
    return st;
  }
  size_t n = fe->n, neg = 0;
  double *A = malloc(n * n * sizeof *A);
  lapack_int *ipiv = malloc(n * sizeof *ipiv);
  fbStatus st = A && ipiv ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t i = 0; st == FB_OK && i < n * n; i++)
    A[i] = fe->K[i] - w2 * fe->M[i];
  if (st == FB_OK &&
      LAPACKE_dsytrf(LAPACK_ROW_MAJOR, 'L', (lapack_int)n, A, (lapack_int)n, ipiv) < 0)
    st = fb_error_set(err, FB_ERR_NUMERIC, "residual modes: Sturm count failed");
  for (size_t i = 0; st == FB_OK && i < n; i++) {
    double a = A[i * n + i];
    if (ipiv[i] > 0 || i + 1 == n) { /* 1 x 1 pivot */
      neg += a < 0;
      continue;
    }
    double b = A[(i + 1) * n + i], c = A[(i + 1) * n + i + 1], det = a * c - b * b;
    neg += det < 0 ? 1 : (a + c < 0 ? 2 : 0); /* 2 x 2: one negative if det < 0 */
    i++;
  }
  free(A), free(ipiv);
  *count = neg;
  return st;
}

/* y = M x (is_mass) or K x: dense where fe has the dense matrices, else sparse. */
static void fb_mv(const fbFeModel *fe, int is_mass, const double *x, double *y) {
  const double *A = is_mass ? fe->M : fe->K;
  if (A)
    cblas_dsymv(CblasRowMajor, CblasLower, (int)fe->n, 1.0, A, (int)fe->n, x, 1, 0.0, y, 1);
  else
    fb_fe_spmv(fe, is_mass, x, y);
}

/* Kr (nv x nv) = V^T K V, V: columns 0..nv-1 of n x cap; KV (n x nv) scratch; w: 2 n. */
static void fb_kr(const fbFeModel *fe, const double *V, size_t cap, size_t nv, double *KV,
                  double *Kr, double *w) {
  int n = (int)fe->n;
  if (fe->K)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, (int)nv, n, 1.0, fe->K, n, V,
                (int)cap, 0.0, KV, (int)nv);
  for (size_t c = 0; !fe->K && c < nv; c++) {
    for (size_t i = 0; i < fe->n; i++)
      w[i] = V[i * cap + c];
    fb_fe_spmv(fe, 0, w, w + fe->n);
    for (size_t i = 0; i < fe->n; i++)
      KV[i * nv + c] = w[fe->n + i];
  }
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)nv, (int)nv, n, 1.0, V, (int)cap, KV,
              (int)nv, 0.0, Kr, (int)nv);
}

/* Rayleigh-Ritz of the symmetric nv x nv Kr in place: eigenvalues mu ascending, vectors in Kr. */
static fbStatus fb_ritz(double *Kr, size_t nv, double *mu, fbError *err) {
  if (LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'V', 'L', (lapack_int)nv, Kr, (lapack_int)nv, mu) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "residual modes: Rayleigh-Ritz eigenproblem failed");
  return FB_OK;
}

/* Gram-Schmidt, twice, of v (len) against the nv columns of Q (len x cap, row-major) in the
 * inner product x^T M y of fe's mass (fe NULL: Euclidean, modified Gram-Schmidt); if what is
 * left is new (its norm above 1e-8 of v's) it becomes column nv of Q, normalised, and 1 is
 * returned, else 0. Wv: scratch (len). */
static int fb_orth_add(const fbFeModel *fe, size_t len, double *Q, size_t cap, size_t nv, double *v,
                       double *Wv) {
  double before = 0, after = 0;
  for (int pass = 0; pass <= 2; pass++) {
    if (fe)
      fb_mv(fe, 1, v, Wv);
    else
      memcpy(Wv, v, len * sizeof *Wv);
    double nrm = sqrt(fmax(cblas_ddot((int)len, v, 1, Wv, 1), 0.0));
    if (pass == 0) before = nrm;
    if (pass == 2) {
      after = nrm;
      break;
    }
    for (size_t k = 0; k < nv; k++) {
      double s = 0;
      for (size_t i = 0; i < len; i++)
        s += Q[i * cap + k] * Wv[i];
      for (size_t i = 0; i < len; i++)
        v[i] -= s * Q[i * cap + k];
      if (fe) continue;
      for (size_t i = 0; i < len; i++) /* Euclidean: keep Wv = v current */
        Wv[i] = v[i];
    }
  }
  if (!(after > 1e-8 * before) || !(after > 0)) return 0;
  for (size_t i = 0; i < len; i++)
    Q[i * cap + nv] = v[i] / after;
  return 1;
}

/* The dropped modes j0..j1-1 of mb (absolute indices) reduced in their modal coordinates:
 * flexibility Lambda^-1, loads phi_j(point); shapes at m's nodes (their indices in mb: nidx). */
static fbStatus fb_band_modes(const fbModal *mb, size_t j0, size_t j1, const long *pidx,
                              const fbFrfPoint *pts, size_t npt, size_t nblock, const long *nidx,
                              fbResAcc *acc, fbError *err) {
  size_t J = j1 - j0, cap = npt * nblock < J ? npt * nblock : J, nv = 0;
  double *Q = calloc(J * cap + 1, sizeof *Q), *v = malloc((J + 1) * sizeof *v);
  double *Wv = malloc((J + 1) * sizeof *Wv), *lam = malloc((J + 1) * sizeof *lam);
  double *Kr = malloc((cap * cap + 1) * sizeof *Kr), *mu = malloc((cap + 1) * sizeof *mu);
  fbStatus st = Q && v && Wv && lam && Kr && mu
                    ? FB_OK
                    : fb_error_set(err, FB_ERR_NOMEM, "out of memory for residual modes");
  for (size_t j = 0; st == FB_OK && j < J; j++)
    lam[j] = pow(FB_TWO_PI * mb->freq_hz[j0 + j], 2);
  size_t b0 = 0;
  for (size_t b = 0; st == FB_OK && b < nblock && nv < cap; b++) {
    size_t b1 = nv;
    for (size_t p = 0; p < (b == 0 ? npt : b1 - b0) && nv < cap; p++) {
      for (size_t j = 0; j < J; j++)
        v[j] =
            (b == 0 ? fb_modal_phi(mb, j0 + j, (size_t)pidx[p], pts[p].dof) : Q[j * cap + b0 + p]) /
            lam[j];
      nv += (size_t)fb_orth_add(NULL, J, Q, cap, nv, v, Wv);
    }
    b0 = b1;
    if (nv == b0) break;
  }
  /* Kr = Q^T Lambda Q */
  for (size_t a = 0; st == FB_OK && a < nv; a++)
    for (size_t c = 0; c <= a; c++) {
      double s = 0;
      for (size_t j = 0; j < J; j++)
        s += Q[j * cap + a] * lam[j] * Q[j * cap + c];
      Kr[a * nv + c] = Kr[c * nv + a] = s;
    }
  if (st == FB_OK && nv) st = fb_ritz(Kr, nv, mu, err);
  for (size_t r = 0; st == FB_OK && r < nv; r++) {
    for (size_t j = 0; j < J; j++) { /* modal coordinates of Ritz vector r */
      double s = 0;
      for (size_t a = 0; a < nv; a++)
        s += Q[j * cap + a] * Kr[a * nv + r];
      v[j] = s;
    }
    double *phi = &acc->phi[acc->n * acc->nnode * 6];
    for (size_t k = 0; k < acc->nnode; k++)
      for (int d = 0; d < 6; d++) {
        double s = 0;
        for (size_t j = 0; j < J; j++)
          s += v[j] * fb_modal_phi(mb, j0 + j, (size_t)nidx[k], d);
        phi[k * 6 + (size_t)d] = s;
      }
    acc->f[acc->n++] = sqrt(fmax(mu[r], 0.0)) / FB_TWO_PI;
  }
  free(Q), free(v), free(Wv), free(lam), free(Kr), free(mu);
  return st;
}

/* The elastic modes of mp (all of them) in fe's independent DOFs (n x nk, row-major). */
static fbStatus fb_full_modes(const fbFeModel *fe, const fbModal *mp, double *P, fbError *err) {
  size_t n = fe->n, nk = mp->nmode;
  for (size_t i = 0; i < n; i++) {
    int gid = fe->grid_id[fe->dof_grid[i]];
    long at = fb_modal_node_index(mp, gid);
    if (at < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "residual modes: grid %d has no mode shape (they need the shapes "
                          "at every grid)",
                          gid);
    for (size_t r = 0; r < nk; r++) {
      double u[6]; /* the grid's basic shape, to the DOF's CD-frame direction */
      for (int c = 0; c < 6; c++)
        u[c] = fb_modal_phi(mp, mp->nrigid + r, (size_t)at, c);
      P[i * nk + r] = fb_fe_dof_value(fe, i, u);
    }
  }
  return FB_OK;
}

/* The modes above all of mp's: Krylov vectors of G_d, projected off mp's elastic modes. */
static fbStatus fb_high_modes(const fbFeModel *fe, const fbModal *mp, const fbFrfPoint *pts,
                              size_t npt, size_t nblock, fbResAcc *acc, const fbModal *m,
                              fbError *err) {
  size_t n = fe->n, nk = mp->nmode, cap = npt * nblock < n ? npt * nblock : n, nv = 0;
  fbElasticFlex g = {0};
  double *P = malloc((n * nk + 1) * sizeof *P), *V = calloc(n * cap + 1, sizeof *V);
  double *v = malloc(2 * n * sizeof *v), *Mv = malloc(2 * n * sizeof *Mv),
         *y = malloc((nk + 1) * sizeof *y);
  double *KV = malloc((n * cap + 1) * sizeof *KV), *Kr = malloc((cap * cap + 1) * sizeof *Kr);
  double *mu = malloc((cap + 1) * sizeof *mu);
  fbStatus st = P && V && v && Mv && y && KV && Kr && mu
                    ? FB_OK
                    : fb_error_set(err, FB_ERR_NOMEM, "out of memory for residual modes");
  if (st == FB_OK) st = fb_full_modes(fe, mp, P, err);
  if (st == FB_OK)
    st = fe->K ? fb_eflex_init(fe, mp, &g, err) : fb_eflex_init_sparse(fe, mp, &g, err);
  size_t b0 = 0;
  for (size_t b = 0; st == FB_OK && b < nblock && nv < cap; b++) {
    size_t b1 = nv;
    for (size_t p = 0; st == FB_OK && p < (b == 0 ? npt : b1 - b0) && nv < cap; p++) {
      if (b == 0) {
        if (!fb_term_vec(fe, pts[p], v, err)) {
          st = err->status;
          break;
        }
      } else { /* v = M V[:, b0 + p] */
        for (size_t i = 0; i < n; i++)
          Mv[i] = V[i * cap + b0 + p];
        fb_mv(fe, 1, Mv, v);
      }
      st = fb_eflex_apply(&g, v, err);
      for (int pass = 0; st == FB_OK && nk && pass < 2; pass++) { /* off mp's modes */
        fb_mv(fe, 1, v, Mv);
        cblas_dgemv(CblasRowMajor, CblasTrans, (int)n, (int)nk, 1.0, P, (int)nk, Mv, 1, 0.0, y, 1);
        cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n, (int)nk, -1.0, P, (int)nk, y, 1, 1.0, v,
                    1);
      }
      if (st == FB_OK) nv += (size_t)fb_orth_add(fe, n, V, cap, nv, v, Mv);
    }
    b0 = b1;
    if (nv == b0) break;
  }
  if (st == FB_OK && nv) { /* Kr = V^T K V */
    fb_kr(fe, V, cap, nv, KV, Kr, v);
    st = fb_ritz(Kr, nv, mu, err);
  }
  if (st == FB_OK && nv) /* Ritz vectors V q into KV (n x nv), shapes at m's nodes */
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)nv, (int)nv, 1.0, V,
                (int)cap, Kr, (int)nv, 0.0, KV, (int)nv);
  for (size_t r = 0; st == FB_OK && r < nv; r++) {
    double *phi = &acc->phi[acc->n * acc->nnode * 6];
    for (size_t k = 0; k < acc->nnode; k++) {
      long gi = fb_fe_grid_index(fe, m->node_id[k]);
      for (int d = 0; d < 6; d++) {
        double s = 0;
        const fbFeTerm *t =
            gi < 0 ? NULL : &fe->terms[((size_t)gi * 6 + (size_t)d) * FB_FE_MAXTERM];
        for (int q = 0; t && q < FB_FE_MAXTERM; q++)
          if (t[q].idx >= 0) s += t[q].c * KV[(size_t)t[q].idx * nv + r];
        phi[k * 6 + (size_t)d] = s;
      }
    }
    acc->f[acc->n++] = sqrt(fmax(mu[r], 0.0)) / FB_TWO_PI;
  }
  fb_eflex_free(&g);
  free(P), free(V), free(v), free(Mv), free(y), free(KV), free(Kr), free(mu);
  return st;
}

/* The kept model m with the acc residual modes appended. */
static fbStatus fb_append_modes(const fbModal *m, const fbResAcc *acc, fbModal **out,
                                fbError *err) {
  size_t nt0 = m->nrigid + m->nmode;
  fbModal *a = fb_modal_alloc(m->nrigid, m->nmode + acc->n, m->nnode, err);
  if (!a) return err->status;
  memcpy(a->freq_hz, m->freq_hz, nt0 * sizeof *a->freq_hz);
  memcpy(a->zeta, m->zeta, nt0 * sizeof *a->zeta);
  memcpy(a->node_id, m->node_id, m->nnode * sizeof *a->node_id);
  memcpy(a->xyz, m->xyz, 3 * m->nnode * sizeof *a->xyz);
  memcpy(a->phi, m->phi, 6 * m->nnode * nt0 * sizeof *a->phi);
  memcpy(&a->phi[6 * m->nnode * nt0], acc->phi, 6 * m->nnode * acc->n * sizeof *a->phi);
  for (size_t r = 0; r < acc->n; r++) {
    a->freq_hz[nt0 + r] = acc->f[r];
    a->zeta[nt0 + r] = fb_modal_default_zeta(acc->f[r]);
  }
  a->nresidual = acc->n;
  fb_modal_copy_props(a, m);
  *out = a;
  return FB_OK;
}

static fbStatus fb_resvec(const fbFeModel *fe, const fbModal *m, const fbFrfPoint *pts, size_t npt,
                          size_t nblock, fbModal **out, size_t *nadded, fbError *err);

fbStatus fb_modal_residual_modes(const fbFeModel *fe, const fbModal *m, const fbFrfPoint *pts,
                                 size_t npt, size_t nblock, fbModal **out, size_t *nadded,
                                 fbError *err) {
  return fb_modal_residual_modes_solver(fe, m, pts, npt, nblock, FB_SOLVER_AUTO, out, nadded, err);
}

fbStatus fb_modal_residual_modes_solver(const fbFeModel *fe, const fbModal *m,
                                        const fbFrfPoint *pts, size_t npt, size_t nblock,
                                        fbModesSolver solver, fbModal **out, size_t *nadded,
                                        fbError *err) {
  *out = NULL;
  if (nadded) *nadded = 0;
  if (solver == FB_SOLVER_DENSE && fb_fe_need_dense(fe, "residual modes", err) != FB_OK)
    return err->status;
  fbFeModel fs = *fe; /* sparse: the same model without its dense matrices */
  if (solver == FB_SOLVER_SPARSE || !(fe->K && fe->M)) fs.K = fs.M = NULL;
  return fb_resvec(&fs, m, pts, npt, nblock, out, nadded, err);
}

/* The residual modes on fe's dense matrices, or its sparse ones where it has no dense. */
static fbStatus fb_resvec(const fbFeModel *fe, const fbModal *m, const fbFrfPoint *pts, size_t npt,
                          size_t nblock, fbModal **out, size_t *nadded, fbError *err) {
  *out = NULL;
  if (nadded) *nadded = 0;
  if (npt == 0 || nblock == 0 || m->nmode == 0 || m->nresidual || m->nrigid != 6)
    return fb_error_set(err, FB_ERR_INPUT,
                        "residual modes: need a free-free model of normal modes (6 rigid, "
                        "elastic > 0, no residual modes yet) and load points");
  double ftop = m->freq_hz[m->nrigid + m->nmode - 1];
  const double *brk;
  size_t nbrk = fb_modal_default_zeta_breaks(&brk), nb = 0;
  while (nb < nbrk && !(brk[nb] > ftop))
    nb++;
  /* the dropped modes below the highest jump of the damping law above ftop */
  fbModal *mb = NULL;
  size_t nel = m->nmode;
  fbStatus st = FB_OK;
  if (nb < nbrk) {
    size_t below = 0;
    st = fb_sturm_count(fe, pow(FB_TWO_PI * brk[nbrk - 1], 2), &below, err);
    if (st == FB_OK && below < m->nrigid + m->nmode)
      st = fb_error_set(err, FB_ERR_NUMERIC,
                        "residual modes: %zu eigenvalues below %g Hz, the model has %zu modes "
                        "below %g Hz",
                        below, brk[nbrk - 1], m->nrigid + m->nmode, ftop);
    if (st == FB_OK) nel = below - m->nrigid;
  }
  if (st == FB_OK && nel > m->nmode) {
    fbModesOptions o = fb_modes_options_default();
    o.nmodes = nel;
    o.solver = fe->K ? FB_SOLVER_DENSE : FB_SOLVER_SPARSE;
    st = fb_modes_solve(fe, &o, &mb, err);
    for (size_t r = m->nrigid; st == FB_OK && r < m->nrigid + m->nmode; r++)
      if (!(fabs(mb->freq_hz[r] - m->freq_hz[r]) <= 1e-6 * mb->freq_hz[r]))
        st = fb_error_set(err, FB_ERR_INPUT,
                          "residual modes: mode %zu is %.6g Hz in the modal model, %.6g Hz in "
                          "the FE model (not its modes)",
                          r + 1, m->freq_hz[r], mb->freq_hz[r]);
    /* a repeated eigenvalue split by the cut: m's last mode may be any vector of the pair,
       not the one mb keeps, and the band modes would not be orthogonal to it */
    size_t c = m->nrigid + m->nmode;
    if (st == FB_OK && fabs(mb->freq_hz[c] - mb->freq_hz[c - 1]) <= 1e-6 * mb->freq_hz[c])
      st = fb_error_set(err, FB_ERR_INPUT,
                        "residual modes: modes %zu and %zu are a repeated pair (%.6g Hz) split "
                        "by the cut between kept and dropped modes: keep one more or one fewer",
                        c, c + 1, mb->freq_hz[c]);
  }
  fbResAcc acc = {0};
  acc.nnode = m->nnode;
  acc.cap = npt * nblock * (nbrk + 1);
  acc.f = malloc((acc.cap + 1) * sizeof *acc.f);
  acc.phi = malloc((acc.cap * m->nnode * 6 + 1) * sizeof *acc.phi);
  long *pidx = malloc((npt + 1) * sizeof *pidx), *nidx = malloc((m->nnode + 1) * sizeof *nidx);
  if (st == FB_OK && !(acc.f && acc.phi && pidx && nidx))
    st = fb_error_set(err, FB_ERR_NOMEM, "out of memory for residual modes");
  if (st == FB_OK && mb) { /* the bands of uniform damping between ftop and the highest jump */
    for (size_t p = 0; p < npt && st == FB_OK; p++)
      if ((pidx[p] = fb_modal_node_index(mb, pts[p].node)) < 0)
        st = fb_error_set(err, FB_ERR_INPUT, "residual modes: node %d is not a grid", pts[p].node);
    for (size_t k = 0; k < m->nnode && st == FB_OK; k++)
      if ((nidx[k] = fb_modal_node_index(mb, m->node_id[k])) < 0)
        st =
            fb_error_set(err, FB_ERR_INPUT, "residual modes: node %d is not a grid", m->node_id[k]);
    size_t j = m->nrigid + m->nmode, jend = mb->nrigid + mb->nmode;
    for (size_t b = nb; st == FB_OK && b < nbrk; b++) {
      size_t j1 = j;
      while (j1 < jend && mb->freq_hz[j1] < brk[b])
        j1++;
      if (b + 1 == nbrk) j1 = jend; /* whatever the Sturm count put below the last jump */
      if (j1 > j) st = fb_band_modes(mb, j, j1, pidx, pts, npt, nblock, nidx, &acc, err);
      j = j1;
    }
  }
  if (st == FB_OK) st = fb_high_modes(fe, mb ? mb : m, pts, npt, nblock, &acc, m, err);
  if (st == FB_OK && acc.n == 0)
    st = fb_error_set(err, FB_ERR_INPUT, "residual modes: the points excite no dropped mode");
  if (st == FB_OK) st = fb_append_modes(m, &acc, out, err);
  if (st == FB_OK && nadded) *nadded = acc.n;
  fb_modal_free(mb);
  free(acc.f), free(acc.phi), free(pidx), free(nidx);
  return st;
}

fbStatus fb_modes_solve_residual(const fbFeModel *fe, const fbModesOptions *opt,
                                 const fbFrfPoint *pts, size_t npt, size_t nblock, fbModal **out,
                                 int *solved, fbError *err) {
  *out = NULL;
  if (solved) *solved = 0;
  fbModal *m = NULL;
  fbStatus st = fb_modes_solve(fe, opt, &m, err);
  if (st != FB_OK) return st;
  if (solved) *solved = 1;
  if (nblock == 0 || npt == 0) {
    *out = m;
    return FB_OK;
  }
  st = fb_modal_residual_modes_solver(fe, m, pts, npt, nblock, opt->solver, out, NULL, err);
  fb_modal_free(m);
  return st;
}

size_t fb_frf_points_xyz(const int *nodes, size_t n, fbFrfPoint *pts) {
  for (size_t i = 0; i < n; i++)
    for (int d = 0; d < 3; d++)
      pts[3 * i + (size_t)d] = (fbFrfPoint){nodes[i], d};
  return 3 * n;
}
