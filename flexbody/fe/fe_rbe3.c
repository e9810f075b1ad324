/* RBE3 elimination: the reference grid's REFC DOFs become the weighted least-squares rigid
 * motion of the independent components, u_ref = (S^T W S)^-1 S^T W u_ind (MSC QRG, RBE3), S the
 * rigid-body rows of each independent component about the reference point, rotation weights
 * scaled by the mean squared distance Lc^2. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"

/* Mark the REFC DOFs dependent (value dep); the grids must be in basic displacement frames. */
fbStatus fb_fe_rbe3_mark(const fbBdfDeck *d, unsigned char *st, unsigned char dep, fbError *err) {
  for (size_t i = 0; i < d->nrbe3; i++) {
    const fbBdfRbe3 *r = &d->rbe3s[i];
    long g = fb_bdf_grid_index(d, r->refgrid);
    for (int k = -1; k < r->nind; k++) {
      int id = k < 0 ? r->refgrid : r->grid[k];
      fbBdfAt at = k < 0 ? r->at_ref : r->at_grid[k];
      if (d->grids[fb_bdf_grid_index(d, id)].cd)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:%d: RBE3 %d: grid %d: expected CD 0 (basic) for an RBE3 grid, "
                            "found CD %d",
                            r->loc.file, at.line, at.col, r->id, id,
                            d->grids[fb_bdf_grid_index(d, id)].cd);
    }
    for (int x = r->refc; x > 0; x /= 10) {
      size_t f = 6 * (size_t)g + (size_t)(x % 10 - 1);
      if (st[f] != 0)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:%d: RBE3 %d: reference grid %d component %d is already "
                            "dependent or constrained",
                            r->loc.file, r->at_ref.line, r->at_ref.col, r->id, r->refgrid, x % 10);
      st[f] = dep;
    }
  }
  for (size_t i = 0; i < d->nrbe3; i++) {
    const fbBdfRbe3 *r = &d->rbe3s[i];
    for (size_t j = 0; j < d->nrbe3; j++)
      for (int k = 0; k < d->rbe3s[j].nind; k++)
        if (d->rbe3s[j].grid[k] == r->refgrid)
          return fb_error_set(err, FB_ERR_INPUT,
                              "%s:%d:%d: RBE3 %d: independent grid %d is the reference grid of "
                              "RBE3 %d (chains unsupported)",
                              d->rbe3s[j].loc.file, d->rbe3s[j].at_grid[k].line,
                              d->rbe3s[j].at_grid[k].col, d->rbe3s[j].id, r->refgrid, r->id);
    for (size_t j = 0; j < d->nrbe2; j++)
      if (d->rbe2s[j].gn == r->refgrid)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:%d: %s %d: independent grid %d is the reference grid of "
                            "RBE3 %d (an RBE3 reference driving a rigid element is not "
                            "supported)",
                            d->rbe2s[j].loc.file, d->rbe2s[j].at_gn.line, d->rbe2s[j].at_gn.col,
                            d->rbe2s[j].is_rbar ? "RBAR" : "RBE2", d->rbe2s[j].id, r->refgrid,
                            r->id);
  }
  return FB_OK;
}

/* Row of S for component c (0..5) of a grid at r from the reference: u_c = (u + theta x r)_c. */
static void fb_rbe3_row(const double *r, int c, double *s) {
  memset(s, 0, 6 * sizeof *s);
  s[c] = 1.0;
  if (c == 0) s[4] = r[2], s[5] = -r[1];
  if (c == 1) s[5] = r[0], s[3] = -r[2];
  if (c == 2) s[3] = r[1], s[4] = -r[0];
}

/* Solve A X = B in place for 6x6 SPD A (Cholesky), nb right-hand columns of B (6 x nb,
 * row-major); 0 when A is singular relative to its diagonal. */
static int fb_rbe3_solve(double A[6][6], double *B, int nb) {
  double tr = 0;
  for (int i = 0; i < 6; i++)
    tr = fmax(tr, A[i][i]);
  for (int j = 0; j < 6; j++) {
    for (int k = 0; k < j; k++)
      A[j][j] -= A[j][k] * A[j][k];
    if (!(A[j][j] > 1e-10 * tr)) return 0;
    A[j][j] = sqrt(A[j][j]);
    for (int i = j + 1; i < 6; i++) {
      for (int k = 0; k < j; k++)
        A[i][j] -= A[i][k] * A[j][k];
      A[i][j] /= A[j][j];
    }
  }
  for (int b = 0; b < nb; b++) {
    double y[6];
    for (int i = 0; i < 6; i++) {
      y[i] = B[i * nb + b];
      for (int k = 0; k < i; k++)
        y[i] -= A[i][k] * y[k];
      y[i] /= A[i][i];
    }
    for (int i = 5; i >= 0; i--) {
      for (int k = i + 1; k < 6; k++)
        y[i] -= A[k][i] * y[k];
      y[i] /= A[i][i];
    }
    for (int i = 0; i < 6; i++)
      B[i * nb + b] = y[i];
  }
  return 1;
}

/* Add coefficient a times the terms src to out (n used of FB_FE_MAXTERM); 0 on overflow. */
static int fb_rbe3_add(fbFeTerm *out, int *n, const fbFeTerm *src, double a) {
  for (int t = 0; t < FB_FE_MAXTERM; t++) {
    if (src[t].idx < 0) continue;
    int j = 0;
    while (j < *n && out[j].idx != src[t].idx)
      j++;
    if (j == *n) {
      if (*n == FB_FE_MAXTERM) return 0;
      out[j].idx = src[t].idx, out[j].c = 0, (*n)++;
    }
    out[j].c += a * src[t].c;
  }
  return 1;
}

/* The terms of one RBE3's REFC DOFs; G (6 x nrow) holds (S^T W S)^-1 S^T W on return. */
static fbStatus fb_rbe3_one(const fbBdfDeck *d, const fbBdfRbe3 *r, fbFeModel *m, double *G,
                            int *rg, int *rc, fbError *err) {
  size_t g0 = (size_t)fb_bdf_grid_index(d, r->refgrid);
  double lc = 0, A[6][6] = {{0}};
  for (int k = 0; k < r->nind; k++) {
    double r2 = 0;
    for (int j = 0; j < 3; j++)
      r2 += pow(d->grids[fb_bdf_grid_index(d, r->grid[k])].x[j] - d->grids[g0].x[j], 2);
    lc += sqrt(r2) / r->nind;
  }
  int nrow = 0;
  for (int k = 0; k < r->nind; k++)
    for (int x = r->comp[k]; x > 0; x /= 10)
      rg[nrow] = k, rc[nrow++] = x % 10 - 1;
  for (int q = 0; q < nrow; q++) {
    size_t g = (size_t)fb_bdf_grid_index(d, r->grid[rg[q]]);
    double rr[3], s[6], w = r->wt[rg[q]] * (rc[q] >= 3 && lc > 0 ? lc * lc : 1.0);
    for (int j = 0; j < 3; j++)
      rr[j] = d->grids[g].x[j] - d->grids[g0].x[j];
    fb_rbe3_row(rr, rc[q], s);
    for (int i = 0; i < 6; i++) {
      G[i * nrow + q] = w * s[i];
      for (int j = 0; j < 6; j++)
        A[i][j] += w * s[i] * s[j];
    }
  }
  if (!fb_rbe3_solve(A, G, nrow))
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: RBE3 %d: the independent components do not determine a rigid "
                        "motion of reference grid %d (too few grids, or collinear with only "
                        "translations)",
                        r->loc.file, r->at_ref.line, r->at_ref.col, r->id, r->refgrid);
  for (int x = r->refc; x > 0; x /= 10) {
    int c = x % 10 - 1, n = 0;
    fbFeTerm *out = &m->terms[(6 * g0 + (size_t)c) * FB_FE_MAXTERM];
    for (int t = 0; t < FB_FE_MAXTERM; t++)
      out[t].idx = -1, out[t].c = 0;
    for (int q = 0; q < nrow; q++) {
      size_t g = (size_t)fb_bdf_grid_index(d, r->grid[rg[q]]);
      if (!fb_rbe3_add(out, &n, &m->terms[(6 * g + (size_t)rc[q]) * FB_FE_MAXTERM],
                       G[c * nrow + q]))
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d:%d: RBE3 %d: reference grid %d component %d depends on more "
                            "than %d independent DOFs (supported at most)",
                            r->loc.file, r->at_ref.line, r->at_ref.col, r->id, r->refgrid, c + 1,
                            FB_FE_MAXTERM);
    }
  }
  return FB_OK;
}

fbStatus fb_fe_rbe3_terms(const fbBdfDeck *d, fbFeModel *m, fbError *err) {
  fbStatus s = FB_OK;
  for (size_t i = 0; s == FB_OK && i < d->nrbe3; i++) {
    size_t nrow = 6 * (size_t)d->rbe3s[i].nind;
    double *G = calloc(6 * nrow, sizeof *G);
    int *rg = calloc(nrow, sizeof *rg), *rc = calloc(nrow, sizeof *rc);
    if (!G || !rg || !rc)
      s = fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    else
      s = fb_rbe3_one(d, &d->rbe3s[i], m, G, rg, rc, err);
    free(G), free(rg), free(rc);
  }
  return s;
}
