/* The exact method in the coupled system's eigen-coordinates: A = [0 I; -Kt -Ct] = S T S^-1
 * with T block diagonal (a block per real eigenvalue, per complex pair, and per cluster of
 * close eigenvalues, whose eigenvectors are orthonormalised together: the near-defective pairs
 * of critically damped modes), x = S z. Each block's first-order hold is exact (the Van Loan
 * exponential of the block alone), so the step is the one of modal_body_exact.c for the same
 * system, in other coordinates. With the inputs u = [r, v, loads at the load points] (m) and
 * z1 = F z0 + (G0 - G1) Bz u0 + G1 Bz u1 (Bz = S^-1 [0; B]), the state xi = z - G1 Bz u steps
 * as xi1 = F xi0 + D u0, D = (F G1 + G0 - G1) Bz: one (2 nq x m) product, F block diagonal,
 * and the attachments' motion y = Cy S xi1 + Cy S G1 Bz u1 (2 nact x (2 nq + m); the
 * attachment DOFs taken: every one, or those K or C holds, held_dofs_only).
 * Static condensation: a block whose eigenvalues all exceed the cutoff in magnitude (the
 * stiff residual modes on the mounts, well above the ride band) is not stepped; it takes its
 * quasi-static response z_c = Zs u, Zs = -T_c^-1 Bz_c (exact at zero frequency, its inertia
 * lost), which folds into the inputs' columns of X: x = S_s xi + (S_s Z1 + S_c Zs) u1. The
 * blocks stepped come first in S (ns coordinates), so the products are (ns x m) and
 * (2 nact x (ns + m)). */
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

/* The blocks whose eigenvalues all exceed wc in magnitude (wc 0: none) moved after the
 * others, both in their order (perm and k->n reordered; tmp: 2 n2 + nblk); k->nstep, k->ns. */
static void fb_blk_split(fbModalBodyBlocks *k, size_t n2, const double *wr, const double *wi,
                         double wc, size_t *perm, size_t *tmp) {
  size_t *pn = tmp + n2, *nn = tmp + 2 * n2, c = 0, nb = 0;
  memcpy(pn, perm, n2 * sizeof *perm);
  memcpy(nn, k->n, k->nblk * sizeof *nn);
  k->ns = 0, k->nstep = 0;
  for (int high = 0; high < 2; high++) {
    size_t c0 = 0;
    for (size_t j = 0; j < k->nblk; c0 += nn[j++]) {
      int above = wc > 0.0;
      for (size_t i = c0; i < c0 + nn[j]; i++)
        above &= cabs(wr[pn[i]] + I * wi[pn[i]]) > wc;
      if (above != high) continue;
      memcpy(perm + c, pn + c0, nn[j] * sizeof *perm);
      c += nn[j], k->n[nb++] = nn[j];
      if (!high) k->ns += nn[j], k->nstep++;
    }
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
  double *a[] = {k->S,      k->S_lu, k->T, k->F,  k->Bz, k->Zs, k->D,  k->Z1,  k->X,    k->Y,
                 k->xu_mem, k->xu0,  k->u, k->xn, k->y,  k->l0, k->l1, k->aug, k->expw, k->work};
  for (size_t i = 0; i < sizeof a / sizeof *a; i++)
    free(a[i]);
  free(k->Dp), free(k->Yp), free(k->Fd), free(k->Fl), free(k->Fr);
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
    fb_blk_split(k, n2, wr, wr + n2, k->cutoff, perm, perm + n2);
    if (fb_blk_basis(k, n2, VR, perm)) continue;
    fb_blk_state_matrix(b, k->T);
    k->resid = fb_blk_reduce(k, n2, A);
    if (k->resid <= FB_BLK_RESIDUAL && k->cond <= cond_max) return 1;
  }
  return 0;
}

static fbStatus fb_blk_alloc(fbModalBodyBlocks *k, const fbModalBody *b, fbError *err) {
  size_t n2 = 2 * b->nq, m = k->m, ns = k->ns, nc = ns + m, kk = k->kmax, sq = 0;
  for (size_t j = 0; j < k->nstep; j++)
    sq += k->n[j] * k->n[j];
  struct {
    double **p;
    size_t n;
  } a[] = {{&k->F, sq},
           {&k->Bz, n2 * m},
           {&k->Zs, (n2 - ns) * m},
           {&k->D, ns * m},
           {&k->Z1, ns * m},
           {&k->X, n2 * nc},
           {&k->Y, (12 * b->natt + 6 * b->nout) * nc},
           {&k->xu_mem, nc + FB_PANEL + 1},
           {&k->xu0, nc},
           {&k->u, 2 * m},
           {&k->xn, nc},
           {&k->y, 12 * b->natt + 6 * b->nout},
           {&k->l0, 6 * b->npt},
           {&k->l1, 6 * b->npt},
           {&k->aug, 21 * kk * kk},
           {&k->expw, fb_expm_work_size(3 * kk)}};
  for (size_t i = 0; i < sizeof a / sizeof *a; i++)
    if (!(*a[i].p = fb_calloc(a[i].n + 1, sizeof(double), err))) return FB_ERR_NOMEM;
  k->xu = k->xu_mem + 1;
  size_t np = fb_blk_panels(ns) * FB_PANEL;
  if (k->single &&
      (!(k->Dp = fb_calloc(np * m + 1, sizeof(float), err)) ||
       !(k->Yp = fb_calloc(fb_blk_panels(2 * b->nact) * FB_PANEL * nc + 1, sizeof(float), err))))
    return FB_ERR_NOMEM;
  if (k->single && kk <= 2 &&
      (!(k->Fd = fb_calloc(np + 1, sizeof(double), err)) ||
       !(k->Fl = fb_calloc(np + 1, sizeof(double), err)) ||
       !(k->Fr = fb_calloc(np + 1, sizeof(double), err))))
    return FB_ERR_NOMEM;
  return FB_OK;
}

fbStatus fb_modal_body_blocks_make(fbModalBody *b, double cond_max, double cutoff_hz, int single,
                                   fbError *err) {
  size_t n2 = 2 * b->nq;
  fbModalBodyBlocks *k = fb_calloc(1, sizeof *k, err);
  if (!k) return FB_ERR_NOMEM;
  k->m = 2 * b->nact + 6 * b->nlpt;
  k->single = single != 0;
  k->cutoff = cutoff_hz > 0.0 ? FB_TWO_PI * cutoff_hz : 0.0;
  double *A = fb_calloc(n2 * n2, sizeof *A, err), *VR = fb_calloc(n2 * n2, sizeof *VR, err);
  double *wr = fb_calloc(2 * n2, sizeof *wr, err);
  size_t *perm = fb_calloc(4 * n2, sizeof *perm, err);
  k->n = fb_calloc(n2, sizeof *k->n, err);
  k->piv = fb_calloc(n2, sizeof *k->piv, err);
  k->S = fb_calloc(n2 * n2, sizeof *k->S, err);
  k->S_lu = fb_calloc(n2 * n2, sizeof *k->S_lu, err);
  k->T = fb_calloc(n2 * n2, sizeof *k->T, err);
  k->work = fb_calloc(n2 * (n2 > k->m ? n2 : k->m) + 2 * (n2 + k->m), sizeof *k->work, err);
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

/* Bz = S^-1 [0; B], B = [PK PC Phi_L^T] (nq x m; the active DOFs' columns of PK, PC). */
static void fb_blk_input(const fbModalBody *b, fbModalBodyBlocks *k) {
  size_t nq = b->nq, na6 = 6 * b->natt, na = b->nact, m = k->m;
  double *Z = k->Bz;
  memset(Z, 0, nq * m * sizeof *Z);
  for (size_t q = 0; q < nq; q++) {
    double *z = Z + (nq + q) * m;
    for (size_t c = 0; c < na; c++)
      z[c] = b->PK[q * na6 + b->act[c]], z[na + c] = b->PC[q * na6 + b->act[c]];
    for (size_t i = 0; i < b->nlpt; i++)
      for (size_t d = 0; d < 6; d++)
        z[2 * na + 6 * i + d] = b->phi[(6 * b->lpt[i] + d) * nq + q];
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

/* The condensed block's quasi-static response Zs = -T^-1 Bz (n x n block T, its rows of Bz:
 * bz, n x m) into zs: Gaussian elimination with partial pivoting on a copy of T (a: n x n). */
static void fb_blk_static(size_t n, size_t m, const double *T, const double *bz, double *a,
                          double *zs) {
  memcpy(a, T, n * n * sizeof *a);
  for (size_t i = 0; i < n * m; i++)
    zs[i] = -bz[i];
  for (size_t c = 0; c < n; c++) {
    size_t p = c;
    for (size_t r = c + 1; r < n; r++)
      if (fabs(a[r * n + c]) > fabs(a[p * n + c])) p = r;
    for (size_t j = 0; p != c && j < n; j++) {
      double w = a[c * n + j];
      a[c * n + j] = a[p * n + j], a[p * n + j] = w;
    }
    for (size_t j = 0; p != c && j < m; j++) {
      double w = zs[c * m + j];
      zs[c * m + j] = zs[p * m + j], zs[p * m + j] = w;
    }
    for (size_t r = c + 1; r < n; r++) {
      double l = a[r * n + c] / a[c * n + c];
      for (size_t j = c; j < n; j++)
        a[r * n + j] -= l * a[c * n + j];
      for (size_t j = 0; j < m; j++)
        zs[r * m + j] -= l * zs[c * m + j];
    }
  }
  for (size_t c = n; c-- > 0;) {
    for (size_t r = c + 1; r < n; r++)
      for (size_t j = 0; j < m; j++)
        zs[c * m + j] -= a[c * n + r] * zs[r * m + j];
    for (size_t j = 0; j < m; j++)
      zs[c * m + j] /= a[c * n + c];
  }
}

/* X = [S_s, S_s Z1 + S_c Zs]: the condensed blocks' Zs (from T at Tc, their first row c0)
 * into k->Zs. */
static void fb_blk_states(fbModalBodyBlocks *k, size_t n2, size_t na, const double *Tc) {
  size_t m = k->m, ns = k->ns, nc = ns + m, c0 = ns;
  double *zs = k->Zs;
  for (size_t j = k->nstep; j < k->nblk; Tc += k->n[j] * k->n[j], c0 += k->n[j++])
    fb_blk_static(k->n[j], m, Tc, k->Bz + c0 * m, k->aug, zs + (c0 - ns) * m);
  for (size_t i = 0; i < n2; i++) {
    memcpy(k->X + i * nc, k->S + i * n2, ns * sizeof *k->S);
    memset(k->X + i * nc + ns, 0, m * sizeof *k->X);
  }
  if (ns)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n2, (int)m, (int)ns, 1.0, k->S,
                (int)n2, k->Z1, (int)m, 0.0, k->X + ns, (int)nc);
  if (ns == n2) return;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n2, (int)m, (int)(n2 - ns), 1.0,
              k->S + ns, (int)n2, zs, (int)m, 1.0, k->X + ns, (int)nc);
  /* the rate of the quasi-static state: q'_c += S_c,q Zs u' (S_c,q' = S_c,q T_c, so the
     first-order term -T_c^-2 Bz_c u' of z_c gives it), u' = [v, 0, 0] (r' = v exact; the
     rates of v and of the loads left out): S_c,q Zs_r onto the v columns' q' rows */
  size_t nq = n2 / 2;
  double *w = k->work;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)nq, (int)na, (int)(n2 - ns), 1.0,
              k->S + ns, (int)n2, zs, (int)m, 0.0, w, (int)na);
  for (size_t i = 0; i < nq; i++)
    for (size_t c = 0; c < na; c++)
      k->X[(nq + i) * nc + ns + na + c] += w[i * na + c];
}

/* F by rows where every stepped block is 1 x 1 or 2 x 2 (k->Fd set): its diagonal, and the
 * entries right (a pair's first row) and left (its second) of it. */
static void fb_blk_rows_of_f(fbModalBodyBlocks *k) {
  if (!k->Fd) return;
  const double *f = k->F;
  for (size_t j = 0, c0 = 0; j < k->nstep; f += k->n[j] * k->n[j], c0 += k->n[j++]) {
    k->Fd[c0] = f[0];
    if (k->n[j] == 2) k->Fr[c0] = f[1], k->Fl[c0 + 1] = f[2], k->Fd[c0 + 1] = f[3];
  }
}

/* F, D, Z1 (the blocks stepped), X and Y for step h. */
fbStatus fb_modal_body_blocks_prepare(fbModalBody *b, double h, fbError *err) {
  fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, m = k->m, kk = k->kmax, nc = k->ns + m, na = b->nact;
  double *f = k->F, *g0 = k->aug + 18 * kk * kk, *g1 = g0 + kk * kk, *t = g1 + kk * kk;
  const double *T = k->T;
  k->h = 0.0;
  fb_blk_input(b, k);
  size_t c0 = 0;
  for (size_t j = 0; j < k->nstep; c0 += k->n[j++]) {
    size_t n = k->n[j];
    fbStatus s = fb_blk_hold(k, n, T, h, f, g0, g1, err);
    if (s) return s;
    fb_blk_rows(k, c0, n, f, g0, g1, t);
    T += n * n, f += n * n;
  }
  fb_blk_states(k, n2, na, T);
  /* Y: Phi_a q, Phi_a q' rows (the active DOFs'), then the outputs' translations Phi_o q,
     Phi_o q' (3 each) */
  for (size_t r = 0; r < 2 * na + 6 * b->nout; r++) {
    size_t row, half;
    if (r < 2 * na)
      half = r >= na, row = b->act[r - half * na];
    else {
      size_t o = r - 2 * na, n3 = 3 * b->nout;
      half = o >= n3, o -= half * n3, row = 6 * b->natt + 6 * (o / 3) + o % 3;
    }
    cblas_dgemv(CblasRowMajor, CblasTrans, (int)nq, (int)nc, 1.0, k->X + half * nq * nc, (int)nc,
                b->phi + row * nq, 1, 0.0, k->Y + r * nc, 1);
  }
  if (k->single) {
    fb_blk_pack(k->D, k->ns, m, m, k->Dp);
    fb_blk_pack(k->Y, 2 * na, nc, nc, k->Yp);
    fb_blk_rows_of_f(k);
  }
  k->pts = 0;
  k->h = h;
  return FB_OK;
}

/* The inputs u (m) from r, v and the loads at the load points (NULL: 0); 1 if one is not
 * finite. loads: the points' loads kept (6 npt, zero elsewhere) where load is given. */
static int fb_blk_u(const fbModalBody *b, const double *r, const double *v, const double *load,
                    double *u, double *keep) {
  size_t na = b->nact;
  for (size_t c = 0; c < na; c++)
    u[c] = r ? r[b->act[c]] : 0.0, u[na + c] = v ? v[b->act[c]] : 0.0;
  for (size_t i = 0; i < b->nlpt; i++)
    for (size_t d = 0; d < 6; d++) {
      size_t e = 6 * b->lpt[i] + d;
      u[2 * na + 6 * i + d] = load ? load[e] : 0.0;
      if (keep) keep[e] = u[2 * na + 6 * i + d];
    }
  double inf = 0.0; /* not finite where any is (inf - inf, NaN) */
  for (size_t c = 0; c < b->blk->m; c++)
    inf += u[c] - u[c];
  return !isfinite(inf);
}

/* [xi, u] = [(S^-1 x)_s - Z1 u, u] from x = [q, q'] (q, q' current) into xi (ns + m); the
 * condensed coordinates of S^-1 x are left (their quasi-static part is Zs u). */
static void fb_blk_from_x(const fbModalBody *b, const double *u, double *xi) {
  const fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, ns = k->ns;
  double *z = k->work;
  memcpy(z, b->q, nq * sizeof *z);
  memcpy(z + nq, b->qd, nq * sizeof *z);
  LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'T', (lapack_int)n2, 1, k->S_lu, (lapack_int)n2, k->piv, z,
                      (lapack_int)n2);
  memmove(xi + ns, u, k->m * sizeof *xi);
  memcpy(xi, z, ns * sizeof *xi);
  if (ns)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)ns, (int)k->m, -1.0, k->Z1, (int)k->m, xi + ns, 1,
                1.0, xi, 1);
}

/* xn = F xi + D u0 (block by block, the blocks stepped: most are 1 x 1 or 2 x 2). */
static void fb_blk_advance(fbModalBodyBlocks *k, size_t ns, const double *restrict xi,
                           const double *u0) {
  double *restrict xn = k->xn;
  const double *restrict f = k->F;
  const size_t *restrict n = k->n;
  if (ns && k->single && k->Fd) { /* xn = D u0 + F xi in one pass, by rows */
    fbBlkDiag dg = {k->Fd, xi, k->Fr, xi + 1, k->Fl, xi - 1};
    fb_blk_pmv(k->Dp, ns, k->m, u0, &dg, xn);
    return;
  }
  if (ns && k->single)
    fb_blk_pmv(k->Dp, ns, k->m, u0, NULL, xn);
  else if (ns)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)ns, (int)k->m, 1.0, k->D, (int)k->m, u0, 1, 0.0,
                xn, 1);
  for (size_t j = 0, c0 = 0, nb = k->nstep; j < nb; c0 += n[j], f += n[j] * n[j], j++) {
    size_t nj = n[j];
    if (nj == 1) {
      xn[c0] += f[0] * xi[c0];
    } else if (nj == 2) {
      double a = xi[c0], b = xi[c0 + 1];
      xn[c0] += f[0] * a + f[1] * b;
      xn[c0 + 1] += f[2] * a + f[3] * b;
    } else {
      for (size_t i = 0; i < nj; i++) {
        double s = 0.0;
        for (size_t p = 0; p < nj; p++)
          s += f[i * nj + p] * xi[c0 + p];
        xn[c0 + i] += s;
      }
    }
  }
}

static void fb_blk_y(const fbModalBody *b, const double *x, double *y);

/* x into dst (n), zeros where x is NULL. */
static void fb_blk_keep(double *dst, const double *x, size_t n) {
  if (x)
    memcpy(dst, x, n * sizeof *dst);
  else
    memset(dst, 0, n * sizeof *dst);
}

fbStatus fb_modal_body_blocks_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                   fbError *err) {
  fbModalBodyBlocks *k = b->blk;
  size_t ns = k->ns, m = k->m, na6 = 6 * b->natt, nc = ns + m;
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
  if (k->xh == 0.0) {
    fb_blk_from_x(b, u0, xi);
    k->xh = k->h;
  } else if (ns && memcmp(xi + ns, u0, m * sizeof *u0)) { /* xi to this step's start inputs */
    for (size_t c = 0; c < m; c++)
      k->work[c] = xi[ns + c] - u0[c];
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)ns, (int)m, 1.0, k->Z1, (int)m, k->work, 1, 1.0,
                xi, 1);
  }
  fb_blk_advance(k, ns, xi, u0);
  double *xn = k->xn, *y = k->y, inf = 0.0; /* not finite where any is (inf - inf, NaN) */
  memcpy(xn + ns, u1, m * sizeof *xn);
  /* the attachments' motion of [xi1, u1] (each a product with every coordinate, so not finite
     where one is): checked in place of the coordinates, where there is one */
  size_t ny = 2 * b->nact, nchk = ny ? ny : ns;
  const double *chk = ny ? y : xn;
  if (ny) fb_blk_y(b, xn, y);
  for (size_t i = 0; i < nchk; i++)
    inf += chk[i] - chk[i];
  if (!isfinite(inf)) { /* name the mode from x; the state kept */
    if (ny) fb_blk_y(b, xi, y);
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(2 * b->nq), (int)nc, 1.0, k->X, (int)nc, xn, 1,
                0.0, b->x1, 1);
    s = fb_modal_body_check_finite(b, b->x1, t + h, err);
    return s ? s : fb_error_set(err, FB_ERR_NUMERIC, "modal body: non-finite at t = %.9g s", t + h);
  }
  memcpy(k->xu0, xi, ns * sizeof *xi);
  memcpy(k->xu0 + ns, u0, m * sizeof *xi);
  memcpy(xi, xn, nc * sizeof *xi);
  k->pts = 0;
  fb_blk_keep(b->r0s, in->r0, na6), fb_blk_keep(b->v0s, in->v0, na6);
  fb_blk_keep(b->r1, in->r1, na6), fb_blk_keep(b->v1, in->v1, na6);
  k->loads = b->nlpt && (in->load0 || in->load1);
  b->t = t + h, b->h_last = h, b->stale = FB_STALE_ALL | FB_STALE_X | FB_STALE_X0;
  return FB_OK;
}

/* The attachments' motion Y [xi, u] (2 nact) of x = [xi, u] (ns + m) into y. */
static void fb_blk_y(const fbModalBody *b, const double *x, double *y) {
  const fbModalBodyBlocks *k = b->blk;
  size_t nc = k->ns + k->m;
  if (k->single)
    fb_blk_pmv(k->Yp, 2 * b->nact, nc, x, NULL, y);
  else
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(2 * b->nact), (int)nc, 1.0, k->Y, (int)nc, x, 1,
                0.0, y, 1);
}

void fb_modal_body_blocks_y(const fbModalBody *b, double *y) { fb_blk_y(b, b->blk->xu, y); }

void fb_modal_body_blocks_points(const fbModalBody *b) {
  fbModalBodyBlocks *k = b->blk;
  size_t nc = k->ns + k->m, na12 = 2 * b->nact;
  if (k->pts || !b->nout) return;
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(6 * b->nout), (int)nc, 1.0, k->Y + na12 * nc,
              (int)nc, k->xu, 1, 0.0, k->y + na12, 1);
  k->pts = 1;
}

void fb_modal_body_blocks_x(fbModalBody *b, int start) {
  fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, nc = k->ns + k->m;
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

int fb_modal_body_blocks_qdd(const fbModalBody *b, double *qdd) {
  const fbModalBodyBlocks *k = b->blk;
  size_t nq = b->nq, n2 = 2 * nq, ns = k ? k->ns : 0, m = k ? k->m : 0, na = b->nact;
  if (!k || ns == n2 || k->xh == 0.0) return 0;
  double *z = k->work, *zd = z + ns; /* z_s = xi + Z1 u1, its rate T_s z_s + Bz_s u1 */
  double *du = zd + n2;              /* the inputs' rate over the last step */
  const double *T = k->T, *u1 = k->xu + ns, *u0 = k->xu0 + ns;
  for (size_t c = 0; c < m; c++)
    du[c] = (u1[c] - u0[c]) / k->xh;
  memcpy(z, k->xu, ns * sizeof *z);
  if (ns) {
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)ns, (int)m, 1.0, k->Z1, (int)m, u1, 1, 1.0, z, 1);
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)ns, (int)m, 1.0, k->Bz, (int)m, u1, 1, 0.0, zd,
                1);
  }
  for (size_t j = 0, c0 = 0; j < k->nstep; T += k->n[j] * k->n[j], c0 += k->n[j++])
    for (size_t i = 0; i < k->n[j]; i++)
      for (size_t p = 0; p < k->n[j]; p++)
        zd[c0 + i] += T[i * k->n[j] + p] * z[c0 + p];
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(n2 - ns), (int)m, 1.0, k->Zs, (int)m, du, 1, 0.0,
              zd + ns, 1); /* the condensed blocks' z_c' = Zs u' */
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)n2, 1.0, k->S + nq * n2, (int)n2, zd, 1,
              0.0, qdd, 1);
  double *w = du + m, *t = w + m; /* + S_c,q Zs [v', 0, 0], the rate of q'_c's own term */
  memset(w, 0, m * sizeof *w);
  memcpy(w, du + na, na * sizeof *w);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(n2 - ns), (int)m, 1.0, k->Zs, (int)m, w, 1, 0.0, t,
              1);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)(n2 - ns), 1.0, k->S + ns, (int)n2, t, 1,
              1.0, qdd, 1);
  return 1;
}

int fb_modal_body_eigen_coords(const fbModalBody *b, double *z) {
  const fbModalBodyBlocks *k = b->blk;
  if (!k || k->xh == 0.0) return 0;
  memcpy(z, k->xu, (k->ns + k->m) * sizeof *z);
  return 1;
}

void fb_modal_body_eigen_states(const fbModalBody *b, const double *z, size_t n, double *x) {
  size_t n2 = 2 * b->nq;
  if (b->blk && n)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)n2,
                (int)(b->blk->ns + b->blk->m), 1.0, z, (int)(b->blk->ns + b->blk->m), b->blk->X,
                (int)(b->blk->ns + b->blk->m), 0.0, x, (int)n2);
}

void fb_modal_body_eigen_q(const fbModalBody *b, const double *z, size_t n, double *q) {
  size_t nq = b->nq;
  if (b->blk && n)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)nq,
                (int)(b->blk->ns + b->blk->m), 1.0, z, (int)(b->blk->ns + b->blk->m), b->blk->X,
                (int)(b->blk->ns + b->blk->m), 0.0, q, (int)nq);
}

void fb_modal_body_eigen_rows(const fbModalBody *b, const double *c, size_t nr, int rate,
                              double *out) {
  const fbModalBodyBlocks *k = b->blk;
  if (!k || !nr) return;
  size_t nq = b->nq, ne = k->ns + k->m;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)nr, (int)ne, (int)nq, 1.0, c, (int)nq,
              k->X + (rate ? nq * ne : 0), (int)ne, 0.0, out, (int)ne);
}

void fb_modal_body_eigen_dot(const fbModalBody *b, const double *R, size_t nr, const double *z,
                             size_t n, double *out) {
  size_t ne = fb_modal_body_eigen_size(b);
  if (ne && nr && n)
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasTrans, (int)n, (int)nr, (int)ne, 1.0, z, (int)ne,
                R, (int)ne, 0.0, out, (int)nr);
}

void fb_modal_body_eigen_accumulate(const fbModalBody *b, const double *A, size_t nr,
                                    const double *W, size_t n, double *acc) {
  size_t ne = fb_modal_body_eigen_size(b);
  if (ne && nr && n)
    cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)nr, (int)ne, (int)n, 1.0, A, (int)nr,
                W, (int)ne, 1.0, acc, (int)ne);
}

size_t fb_modal_body_eigen_size(const fbModalBody *b) {
  return b->blk ? b->blk->ns + b->blk->m : 0;
}
const double *fb_modal_body_eigen_x(const fbModalBody *b) { return b->blk ? b->blk->X : NULL; }
size_t fb_modal_body_eigen_stepped(const fbModalBody *b) { return b->blk ? b->blk->ns : 2 * b->nq; }
