/* The exact method in the coupled system's eigen-coordinates: A = [0 I; -Kt -Ct] = S T S^-1
 * with T block diagonal (a block per real eigenvalue, per complex pair, and per cluster of
 * close eigenvalues, whose eigenvectors are orthonormalised together: the near-defective pairs
 * of critically damped modes), x = S z. Each block's first-order hold is exact (the Van Loan
 * exponential of the block alone), so the step is the one of modal_body_exact.c for the same
 * system, in other coordinates. With the inputs u = [r, v, loads at the load points] (m) and
 * z1 = F z0 + (G0 - G1) Bz u0 + G1 Bz u1 (Bz = S^-1 [0; B]), the state xi = z - G1 Bz u steps
 * as xi1 = F xi0 + D u0, D = (F G1 + G0 - G1) Bz: one (2 nq x m) product, F block diagonal,
 * and the attachments' motion y = Cy S xi1 + Cy S G1 Bz u1 (12 natt x (2 nq + m)). */
#include <cblas.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dyn_internal.h"
#include "flexbody/fb_math.h"

/* The cluster tolerances tried (relative distance of eigenvalues), and the largest relative
 * off-block residual of S^-1 A S accepted. */
static const double fb_blk_delta[] = {1e-6, 1e-3, 1e-2, 1e-1};
#define FB_BLK_RESIDUAL 1e-12

static size_t fb_blk_find(size_t *p, size_t i) {
  while (p[i] != i)
    i = p[i] = p[p[i]];
  return i;
}

/* Clusters of the eigenvalues (wr, wi; a complex pair one unit) within delta relative of
 * each other: the order of the columns of S into perm, the block sizes into k->n. */
static void fb_blk_cluster(fbModalBodyBlocks *k, size_t n2, const double *wr, const double *wi,
                           double delta, size_t *perm, size_t *par) {
  for (size_t i = 0; i < n2; i++)
    par[i] = i;
  for (size_t i = 0; i < n2; i++) {
    if (wi[i] < 0.0) continue; /* the second of a pair: with the first */
    double complex li = wr[i] + I * wi[i];
    for (size_t j = i + 1; j < n2; j++) {
      double complex lj = wr[j] + I * wi[j];
      if (wi[j] >= 0.0 && cabs(li - lj) <= delta * fmax(cabs(li), cabs(lj)))
        par[fb_blk_find(par, j)] = fb_blk_find(par, i);
    }
  }
  size_t c = 0;
  k->nblk = 0;
  for (size_t r = 0; r < n2; r++) {
    if (wi[r] < 0.0 || fb_blk_find(par, r) != r) continue;
    size_t start = c;
    for (size_t i = r; i < n2; i++)
      if (wi[i] >= 0.0 && fb_blk_find(par, i) == r) {
        perm[c++] = i;
        if (wi[i] > 0.0) perm[c++] = i + 1;
      }
    k->n[k->nblk++] = c - start;
  }
}

/* S from the eigenvectors VR (dgeev's real form) in the order perm, each block's columns
 * orthonormalised (modified Gram-Schmidt); 0, or 1 where a block's columns are dependent. */
static int fb_blk_basis(fbModalBodyBlocks *k, size_t n2, const double *VR, const size_t *perm) {
  double *S = k->S;
  for (size_t i = 0; i < n2; i++)
    for (size_t c = 0; c < n2; c++)
      S[i * n2 + c] = VR[i * n2 + perm[c]];
  size_t c0 = 0;
  for (size_t j = 0; j < k->nblk; c0 += k->n[j++])
    for (size_t c = c0; c < c0 + k->n[j]; c++) {
      for (size_t d = c0; d < c; d++) {
        double s = 0.0;
        for (size_t i = 0; i < n2; i++)
          s += S[i * n2 + d] * S[i * n2 + c];
        for (size_t i = 0; i < n2; i++)
          S[i * n2 + c] -= s * S[i * n2 + d];
      }
      double s = 0.0;
      for (size_t i = 0; i < n2; i++)
        s += S[i * n2 + c] * S[i * n2 + c];
      if (!(s > 1e-28)) return 1;
      s = 1.0 / sqrt(s);
      for (size_t i = 0; i < n2; i++)
        S[i * n2 + c] *= s;
    }
  return 0;
}

/* Solve S X = B for X (row-major n2 x nc, B on entry) through the LU of S^T. */
static void fb_blk_solve(fbModalBodyBlocks *k, size_t n2, double *X, size_t nc) {
  double *w = k->work;
  for (size_t i = 0; i < n2; i++)
    for (size_t c = 0; c < nc; c++)
      w[c * n2 + i] = X[i * nc + c];
  LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', (lapack_int)n2, (lapack_int)nc, k->S_lu,
                      (lapack_int)n2, k->piv, w, (lapack_int)n2);
  for (size_t i = 0; i < n2; i++)
    for (size_t c = 0; c < nc; c++)
      X[i * nc + c] = w[c * n2 + i];
}

/* T = S^-1 A S (A in k->T on entry), its diagonal blocks packed into k->T; the largest
 * off-block entry relative to the largest of A (+inf where S is singular); k->cond: the
 * condition number of S (infinity norm). AS: work (n2 x n2). */
static double fb_blk_reduce(fbModalBodyBlocks *k, size_t n2, double *AS) {
  lapack_int n = (lapack_int)n2;
  double anorm = 0.0, amax = 0.0, rcond = 0.0;
  for (size_t i = 0; i < n2 * n2; i++)
    amax = fmax(amax, fabs(k->T[i]));
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, n, n, n, 1.0, k->T, n, k->S, n, 0.0, AS,
              n);
  memcpy(k->S_lu, k->S, n2 * n2 * sizeof *AS); /* column-major: S^T */
  for (size_t i = 0; i < n2; i++) {
    double s = 0.0;
    for (size_t j = 0; j < n2; j++)
      s += fabs(k->S[i * n2 + j]);
    anorm = fmax(anorm, s);
  }
  if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, k->S_lu, n, k->piv) ||
      LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', n, k->S_lu, n, anorm, &rcond) || !(rcond > 0.0))
    return INFINITY;
  k->cond = 1.0 / rcond;
  fb_blk_solve(k, n2, AS, n2);
  double off = 0.0;
  size_t c0 = 0, p = 0;
  for (size_t j = 0; j < k->nblk; c0 += k->n[j++])
    for (size_t r = c0; r < c0 + k->n[j]; r++)
      for (size_t c = 0; c < n2; c++) {
        if (c >= c0 && c < c0 + k->n[j])
          k->T[p++] = AS[r * n2 + c];
        else
          off = fmax(off, fabs(AS[r * n2 + c]));
      }
  return off / amax;
}

/* A = [0 I; -Kt -Ct] into T (row-major 2 nq x 2 nq). */
static void fb_blk_state_matrix(const fbModalBody *b, double *A) {
  size_t nq = b->nq, n2 = 2 * nq;
  memset(A, 0, n2 * n2 * sizeof *A);
  for (size_t k = 0; k < nq; k++) {
    A[k * n2 + nq + k] = 1.0;
    for (size_t l = 0; l < nq; l++) {
      A[(nq + k) * n2 + l] = -b->Kt[k * nq + l];
      A[(nq + k) * n2 + nq + l] = -b->Ct[k * nq + l];
    }
  }
}

void fb_modal_body_blocks_free(fbModalBodyBlocks *k) {
  if (!k) return;
  double *a[] = {k->S,   k->S_lu, k->T,  k->F, k->Bz, k->D,  k->Z1,  k->X,    k->Y,   k->xu,
                 k->xu0, k->u,    k->xn, k->y, k->l0, k->l1, k->aug, k->expw, k->work};
  for (size_t i = 0; i < sizeof a / sizeof *a; i++)
    free(a[i]);
  free(k->n);
  free(k->piv);
  free(k);
}

/* The eigen-decomposition and the blocks (k->n, k->S, its LU, k->T): 1 where accepted. */
static int fb_blk_decompose(const fbModalBody *b, fbModalBodyBlocks *k, double cond_max, double *A,
                            double *VR, double *wr, size_t *perm) {
  size_t n2 = 2 * b->nq;
  lapack_int n = (lapack_int)n2;
  fb_lapack_deterministic();
  fb_blk_state_matrix(b, A);
  if (LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, A, n, wr, wr + n2, NULL, 1, VR, n)) return 0;
  for (size_t d = 0; d < sizeof fb_blk_delta / sizeof *fb_blk_delta; d++) {
    fb_blk_cluster(k, n2, wr, wr + n2, fb_blk_delta[d], perm, perm + n2);
    if (fb_blk_basis(k, n2, VR, perm)) continue;
    fb_blk_state_matrix(b, k->T);
    k->resid = fb_blk_reduce(k, n2, A);
    if (k->resid <= FB_BLK_RESIDUAL && k->cond <= cond_max) return 1;
  }
  return 0;
}

static fbStatus fb_blk_alloc(fbModalBodyBlocks *k, const fbModalBody *b, fbError *err) {
  size_t n2 = 2 * b->nq, m = k->m, nc = n2 + m, kk = k->kmax, sq = 0;
  for (size_t j = 0; j < k->nblk; j++)
    sq += k->n[j] * k->n[j];
  struct {
    double **p;
    size_t n;
  } a[] = {{&k->F, sq},
           {&k->Bz, n2 * m},
           {&k->D, n2 * m},
           {&k->Z1, n2 * m},
           {&k->X, n2 * nc},
           {&k->Y, (12 * b->natt + 6 * b->nout) * nc},
           {&k->xu, nc},
           {&k->xu0, nc},
           {&k->u, 2 * m},
           {&k->xn, n2},
           {&k->y, 12 * b->natt + 6 * b->nout},
           {&k->l0, 6 * b->npt},
           {&k->l1, 6 * b->npt},
           {&k->aug, 21 * kk * kk},
           {&k->expw, fb_expm_work_size(3 * kk)}};
  for (size_t i = 0; i < sizeof a / sizeof *a; i++)
    if (!(*a[i].p = fb_calloc(a[i].n + 1, sizeof(double), err))) return FB_ERR_NOMEM;
  return FB_OK;
}

fbStatus fb_modal_body_blocks_make(fbModalBody *b, double cond_max, fbError *err) {
  size_t n2 = 2 * b->nq;
  fbModalBodyBlocks *k = fb_calloc(1, sizeof *k, err);
  if (!k) return FB_ERR_NOMEM;
  k->m = 12 * b->natt + 6 * b->nlpt;
  double *A = fb_calloc(n2 * n2, sizeof *A, err), *VR = fb_calloc(n2 * n2, sizeof *VR, err);
  double *wr = fb_calloc(2 * n2, sizeof *wr, err);
  size_t *perm = fb_calloc(2 * n2, sizeof *perm, err);
  k->n = fb_calloc(n2, sizeof *k->n, err);
  k->piv = fb_calloc(n2, sizeof *k->piv, err);
  k->S = fb_calloc(n2 * n2, sizeof *k->S, err);
  k->S_lu = fb_calloc(n2 * n2, sizeof *k->S_lu, err);
  k->T = fb_calloc(n2 * n2, sizeof *k->T, err);
  k->work = fb_calloc(n2 * (n2 > k->m ? n2 : k->m), sizeof *k->work, err);
  fbStatus s = A && VR && wr && perm && k->n && k->piv && k->S && k->S_lu && k->T && k->work
                   ? FB_OK
                   : FB_ERR_NOMEM;
  int ok = !s && fb_blk_decompose(b, k, cond_max, A, VR, wr, perm);
  for (size_t j = 0; ok && j < k->nblk; j++)
    if (k->n[j] > k->kmax) k->kmax = k->n[j];
  if (ok) s = fb_blk_alloc(k, b, err);
  free(A), free(VR), free(wr), free(perm);
  if (s || !ok) {
    b->blk_cond = k->cond, b->blk_resid = k->resid;
    fb_modal_body_blocks_free(k);
    return s;
  }
  b->blk = k;
  b->blk_cond = k->cond, b->blk_resid = k->resid;
  return FB_OK;
}

/* One block's exact first-order hold: F, G0, G1 (n x n each) from the exponential of
 * h [T I 0; 0 0 I/h; 0 0 0] (modal_body_exact.c, the block alone). */
static fbStatus fb_blk_hold(fbModalBodyBlocks *k, size_t n, const double *T, double h, double *f,
                            double *g0, double *g1, fbError *err) {
  size_t n3 = 3 * n;
  double *M = k->aug, *E = M + n3 * n3;
  memset(M, 0, n3 * n3 * sizeof *M);
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j < n; j++)
      M[i * n3 + j] = h * T[i * n + j];
    M[i * n3 + n + i] = h;
    M[(n + i) * n3 + 2 * n + i] = 1.0;
  }
  fbStatus s = fb_expm(n3, M, E, k->expw, err);
  for (size_t i = 0; !s && i < n; i++)
    for (size_t j = 0; j < n; j++) {
      f[i * n + j] = E[i * n3 + j];
      g0[i * n + j] = E[i * n3 + n + j];
      g1[i * n + j] = E[i * n3 + 2 * n + j];
    }
  return s;
}

/* Bz = S^-1 [0; B], B = [PK PC Phi_L^T] (nq x m). */
static void fb_blk_input(const fbModalBody *b, fbModalBodyBlocks *k) {
  size_t nq = b->nq, na6 = 6 * b->natt, m = k->m;
  double *Z = k->Bz;
  memset(Z, 0, nq * m * sizeof *Z);
  for (size_t q = 0; q < nq; q++) {
    double *z = Z + (nq + q) * m;
    for (size_t c = 0; c < na6; c++)
      z[c] = b->PK[q * na6 + c], z[na6 + c] = b->PC[q * na6 + c];
    for (size_t i = 0; i < b->nlpt; i++)
      for (size_t d = 0; d < 6; d++)
        z[2 * na6 + 6 * i + d] = b->phi[(6 * b->lpt[i] + d) * nq + q];
  }
  fb_blk_solve(k, 2 * nq, Z, m);
}

/* Block j's rows (from c0, n of them) of D = (F G1 + G0 - G1) Bz and Z1 = G1 Bz. */
static void fb_blk_rows(fbModalBodyBlocks *k, size_t c0, size_t n, const double *f,
                        const double *g0, const double *g1, double *t) {
  size_t m = k->m;
  for (size_t i = 0; i < n; i++)
    for (size_t l = 0; l < n; l++) {
      double a = g0[i * n + l] - g1[i * n + l];
      for (size_t p = 0; p < n; p++)
        a += f[i * n + p] * g1[p * n + l];
      t[i * n + l] = a;
    }
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < m; c++) {
      double d = 0.0, z = 0.0;
      for (size_t p = 0; p < n; p++) {
        double bz = k->Bz[(c0 + p) * m + c];
        d += t[i * n + p] * bz, z += g1[i * n + p] * bz;
      }
      k->D[(c0 + i) * m + c] = d, k->Z1[(c0 + i) * m + c] = z;
    }
}

/* F, D, Z1, X and Y for step h. */
fbStatus fb_modal_body_blocks_prepare(fbModalBody *b, double h, fbError *err) {
  fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, m = k->m, kk = k->kmax, nc = n2 + m, na6 = 6 * b->natt;
  double *f = k->F, *g0 = k->aug + 18 * kk * kk, *g1 = g0 + kk * kk, *t = g1 + kk * kk;
  const double *T = k->T;
  k->h = 0.0;
  fb_blk_input(b, k);
  size_t c0 = 0;
  for (size_t j = 0; j < k->nblk; c0 += k->n[j++]) {
    size_t n = k->n[j];
    fbStatus s = fb_blk_hold(k, n, T, h, f, g0, g1, err);
    if (s) return s;
    fb_blk_rows(k, c0, n, f, g0, g1, t);
    T += n * n, f += n * n;
  }
  for (size_t i = 0; i < n2; i++) /* X = [S, S Z1] */
    memcpy(k->X + i * nc, k->S + i * n2, n2 * sizeof *k->S);
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n2, (int)m, (int)n2, 1.0, k->S,
              (int)n2, k->Z1, (int)m, 0.0, k->X + n2, (int)nc);
  /* Y: Phi_a q, Phi_a q' rows, then the outputs' translations Phi_o q, Phi_o q' (3 each) */
  for (size_t r = 0; r < 2 * na6 + 6 * b->nout; r++) {
    size_t row, half;
    if (r < 2 * na6)
      half = r >= na6, row = r - half * na6;
    else {
      size_t o = r - 2 * na6, n3 = 3 * b->nout;
      half = o >= n3, o -= half * n3, row = na6 + 6 * (o / 3) + o % 3;
    }
    cblas_dgemv(CblasRowMajor, CblasTrans, (int)nq, (int)nc, 1.0, k->X + half * nq * nc, (int)nc,
                b->phi + row * nq, 1, 0.0, k->Y + r * nc, 1);
  }
  k->pts = 0;
  k->h = h;
  return FB_OK;
}

/* The inputs u (m) from r, v and the loads at the load points (NULL: 0); 1 if one is not
 * finite. loads: the points' loads kept (6 npt, zero elsewhere) where load is given. */
static int fb_blk_u(const fbModalBody *b, const double *r, const double *v, const double *load,
                    double *u, double *keep) {
  size_t na6 = 6 * b->natt;
  int bad = 0;
  for (size_t c = 0; c < na6; c++)
    u[c] = r ? r[c] : 0.0, u[na6 + c] = v ? v[c] : 0.0;
  for (size_t i = 0; i < b->nlpt; i++)
    for (size_t d = 0; d < 6; d++) {
      size_t e = 6 * b->lpt[i] + d;
      u[2 * na6 + 6 * i + d] = keep[e] = load ? load[e] : 0.0;
    }
  for (size_t c = 0; c < b->blk->m; c++)
    bad |= !isfinite(u[c]);
  return bad;
}

/* xi = S^-1 x - Z1 u0 from x = [q, q'] (q, q' current). */
static void fb_blk_sync(fbModalBody *b, const double *u0) {
  fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq;
  double *xi = k->xu;
  memcpy(xi, b->q, nq * sizeof *xi);
  memcpy(xi + nq, b->qd, nq * sizeof *xi);
  LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', (lapack_int)n2, 1, k->S_lu, (lapack_int)n2, k->piv, xi,
                      (lapack_int)n2);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)k->m, -1.0, k->Z1, (int)k->m, u0, 1, 1.0,
              xi, 1);
  memcpy(xi + n2, u0, k->m * sizeof *xi);
  k->xh = k->h;
}

/* xn = F xi + D u0 (block by block). */
static void fb_blk_advance(fbModalBodyBlocks *k, size_t n2, const double *xi, const double *u0) {
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)k->m, 1.0, k->D, (int)k->m, u0, 1, 0.0,
              k->xn, 1);
  const double *f = k->F;
  size_t c0 = 0;
  for (size_t j = 0; j < k->nblk; c0 += k->n[j], f += k->n[j] * k->n[j], j++)
    for (size_t i = 0; i < k->n[j]; i++) {
      double s = 0.0;
      for (size_t p = 0; p < k->n[j]; p++)
        s += f[i * k->n[j] + p] * xi[c0 + p];
      k->xn[c0 + i] += s;
    }
}

fbStatus fb_modal_body_blocks_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                   fbError *err) {
  fbModalBodyBlocks *k = b->blk;
  size_t n2 = 2 * b->nq, m = k->m, na6 = 6 * b->natt, nc = n2 + m;
  fbStatus s;
  if (k->xh != 0.0 && k->xh != h) { /* xi of another step's Z1: set again from q, q' */
    fb_modal_body_fresh(b, FB_STALE_X);
    k->xh = 0.0;
  }
  if (h != k->h && (s = fb_modal_body_blocks_prepare(b, h, err))) return s;
  double *u0 = k->u, *u1 = k->u + m, *xi = k->xu;
  if (fb_blk_u(b, in->r0, in->v0, in->load0, u0, k->l0) |
      fb_blk_u(b, in->r1, in->v1, in->load1, u1, k->l1))
    return fb_error_set(err, FB_ERR_INPUT,
                        "modal body step at t = %.9g s: expected finite inputs, found a "
                        "non-finite input",
                        t);
  if (k->xh == 0.0)
    fb_blk_sync(b, u0);
  else if (memcmp(xi + n2, u0, m * sizeof *u0)) { /* xi to this step's start inputs */
    for (size_t c = 0; c < m; c++)
      k->work[c] = xi[n2 + c] - u0[c];
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)m, 1.0, k->Z1, (int)m, k->work, 1, 1.0,
                xi, 1);
  }
  fb_blk_advance(k, n2, xi, u0);
  for (size_t i = 0; i < n2; i++)
    if (!isfinite(k->xn[i])) {
      memcpy(k->work, k->xn, n2 * sizeof *xi); /* name the mode from x; the state kept */
      memcpy(k->work + n2, u1, m * sizeof *xi);
      cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)nc, 1.0, k->X, (int)nc, k->work, 1,
                  0.0, b->x1, 1);
      s = fb_modal_body_check_finite(b, b->x1, t + h, err);
      return s ? s
               : fb_error_set(err, FB_ERR_NUMERIC, "modal body: non-finite at t = %.9g s", t + h);
    }
  memcpy(k->xu0, xi, n2 * sizeof *xi);
  memcpy(k->xu0 + n2, u0, m * sizeof *xi);
  memcpy(xi, k->xn, n2 * sizeof *xi);
  memcpy(xi + n2, u1, m * sizeof *xi);
  fb_modal_body_blocks_y(b, k->y);
  k->pts = 0;
  memcpy(b->r0s, u0, na6 * sizeof *u0);
  memcpy(b->v0s, u0 + na6, na6 * sizeof *u0);
  memcpy(b->r1, u1, na6 * sizeof *u1);
  memcpy(b->v1, u1 + na6, na6 * sizeof *u1);
  k->loads = b->nlpt && (in->load0 || in->load1);
  b->t = t + h, b->h_last = h, b->stale = FB_STALE_ALL | FB_STALE_X | FB_STALE_X0;
  return FB_OK;
}

void fb_modal_body_blocks_y(const fbModalBody *b, double *y) {
  const fbModalBodyBlocks *k = b->blk;
  size_t nc = 2 * b->nq + k->m;
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(12 * b->natt), (int)nc, 1.0, k->Y, (int)nc, k->xu,
              1, 0.0, y, 1);
}

void fb_modal_body_blocks_points(const fbModalBody *b) {
  fbModalBodyBlocks *k = b->blk;
  size_t nc = 2 * b->nq + k->m, na12 = 12 * b->natt;
  if (k->pts || !b->nout) return;
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(6 * b->nout), (int)nc, 1.0, k->Y + na12 * nc,
              (int)nc, k->xu, 1, 0.0, k->y + na12, 1);
  k->pts = 1;
}

void fb_modal_body_blocks_x(fbModalBody *b, int start) {
  fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, nc = n2 + k->m;
  double *x = b->x1;
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)nc, 1.0, k->X, (int)nc,
              start ? k->xu0 : k->xu, 1, 0.0, x, 1);
  memcpy(start ? b->q0 : b->q, x, nq * sizeof *x);
  memcpy(start ? b->qd0 : b->qd, x + nq, nq * sizeof *x);
}

const double *fb_modal_body_load0(const fbModalBody *b) {
  return b->blk && b->blk->loads ? b->blk->l0 : NULL;
}
const double *fb_modal_body_load1(const fbModalBody *b) {
  return b->blk && b->blk->loads ? b->blk->l1 : NULL;
}

int fb_modal_body_eigen_coords(const fbModalBody *b, double *z) {
  const fbModalBodyBlocks *k = b->blk;
  if (!k) return 0;
  size_t n2 = 2 * b->nq;
  if (k->xh != 0.0) { /* z = xi + Z1 u1 */
    memcpy(z, k->xu, n2 * sizeof *z);
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)n2, (int)k->m, 1.0, k->Z1, (int)k->m, k->xu + n2,
                1, 1.0, z, 1);
  } else { /* q, q' hold the state: z = S^-1 x */
    memcpy(z, b->q, b->nq * sizeof *z);
    memcpy(z + b->nq, b->qd, b->nq * sizeof *z);
    LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', (lapack_int)n2, 1, k->S_lu, (lapack_int)n2, k->piv,
                        z, (lapack_int)n2);
  }
  return 1;
}

void fb_modal_body_eigen_states(const fbModalBody *b, const double *z, size_t n, double *x) {
  size_t n2 = 2 * b->nq;
  if (b->blk && n)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)n2, (int)n2, 1.0, z, (int)n2,
                b->blk->S, (int)n2, 0.0, x, (int)n2);
}
