/* DOF sets of the FE model: each grid DOF, in the grid's CD frame, becomes an independent DOF,
 * a combination of independent DOFs (RBE2 dependent: u_d = u_n + theta_n x (x_d - x_n),
 * theta_d = theta_n), or is removed (SPC, GRID PS, AUTOSPC of unconnected grids); the basic
 * DOFs of each grid are expressed through them. */
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"

/* Per grid DOF status while building: 0 free, 1 fixed, 2 dependent. */
enum { FB_FREE = 0, FB_FIXED = 1, FB_DEP = 2, FB_DEP3 = 3 }; /* FB_DEP3: RBE3 reference */

/* Mark SPC (chosen set) and PS constraints. */
static fbStatus fb_mark_spc(const fbBdfDeck *d, const fbFeOptions *o, unsigned char *st,
                            fbError *err) {
  int set = o->spc_set < 0 ? d->case_spc : o->spc_set;
  for (size_t i = 0; set > 0 && i < d->nspc; i++) {
    const fbBdfSpc *s = &d->spcs[i];
    if (s->sid != set) continue;
    if (s->grid_thru) { /* a THRU range: the defined grids in it */
      for (size_t g = 0; g < d->ngrid; g++)
        if (d->grids[g].id >= s->grid && d->grids[g].id <= s->grid_thru)
          for (int x = s->dofs; x > 0; x /= 10)
            st[6 * g + x % 10 - 1] = FB_FIXED;
      continue;
    }
    long g = fb_bdf_grid_index(d, s->grid);
    if (g < 0)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d: SPC %d: grid %d is not defined", s->loc.file,
                          s->loc.line, s->sid, s->grid);
    for (int x = s->dofs; x > 0; x /= 10)
      st[6 * (size_t)g + x % 10 - 1] = FB_FIXED;
  }
  if (o->ignore_ps) return FB_OK;
  for (size_t g = 0; g < d->ngrid; g++)
    for (int x = d->grids[g].ps; x > 0; x /= 10)
      st[6 * g + x % 10 - 1] = FB_FIXED;
  return FB_OK;
}

/* AUTOSPC: grids that no element, spring, mass or RBE2 touches lose all six DOFs. */
static size_t fb_mark_unconnected(const fbBdfDeck *d, unsigned char *st, fbError *err) {
  unsigned char *used = calloc(d->ngrid + 1, 1);
  if (!used) {
    fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    return (size_t)-1;
  }
#define USE(id) (used[fb_bdf_grid_index(d, (id))] = 1)
  for (size_t i = 0; i < d->nbeam; i++)
    USE(d->beams[i].ga), USE(d->beams[i].gb);
  for (size_t i = 0; i < d->nspring; i++) {
    USE(d->springs[i].g1);
    if (d->springs[i].g2) USE(d->springs[i].g2);
  }
  for (size_t i = 0; i < d->nbush; i++) {
    USE(d->bushes[i].ga);
    if (d->bushes[i].gb) USE(d->bushes[i].gb);
  }
  for (size_t i = 0; i < d->nconm2; i++)
    USE(d->conm2s[i].grid);
  for (size_t i = 0; i < d->nconm1; i++)
    USE(d->conm1s[i].grid);
  for (size_t i = 0; i < d->nrbe2; i++) {
    USE(d->rbe2s[i].gn);
    for (int k = 0; k < d->rbe2s[i].ndep; k++)
      USE(d->rbe2s[i].dep[k]);
  }
  for (size_t i = 0; i < d->nshell; i++)
    for (int k = 0; k < d->shells[i].nn; k++)
      USE(d->shells[i].g[k]);
  for (size_t i = 0; i < d->nrbe3; i++) {
    USE(d->rbe3s[i].refgrid);
    for (int k = 0; k < d->rbe3s[i].nind; k++)
      USE(d->rbe3s[i].grid[k]);
  }
#undef USE
  size_t n = 0;
  for (size_t g = 0; g < d->ngrid; g++)
    if (!used[g])
      for (int c = 0; c < 6; c++)
        if (st[6 * g + c] != FB_FIXED) st[6 * g + c] = FB_FIXED, n++;
  free(used);
  return n;
}

/* Terms of grid g's DOF c in independent DOFs, given the terms of every independent grid. */
static void fb_dep_terms(const fbFeModel *m, size_t gn, size_t gd, int c, fbFeTerm *out) {
  for (int t = 0; t < FB_FE_MAXTERM; t++)
    out[t].idx = -1, out[t].c = 0;
  const fbFeTerm *tn = m->terms;
  double r[3];
  for (int k = 0; k < 3; k++)
    r[k] = m->xyz[3 * gd + k] - m->xyz[3 * gn + k];
  /* u_d = u_n + theta_n x r: x: ry*rz_ - rz*ry_ ; contributions (component, factor) */
  int comp[3] = {c, -1, -1};
  double fac[3] = {1, 0, 0};
  if (c == 0) comp[1] = 4, fac[1] = r[2], comp[2] = 5, fac[2] = -r[1];
  if (c == 1) comp[1] = 5, fac[1] = r[0], comp[2] = 3, fac[2] = -r[2];
  if (c == 2) comp[1] = 3, fac[1] = r[1], comp[2] = 4, fac[2] = -r[0];
  int n = 0;
  for (int q = 0; q < 3; q++) {
    if (comp[q] < 0 || fac[q] == 0.0) continue;
    const fbFeTerm *src = &tn[(6 * gn + (size_t)comp[q]) * FB_FE_MAXTERM];
    for (int t = 0; t < FB_FE_MAXTERM; t++) {
      if (src[t].idx < 0) continue;
      int j = 0;
      while (j < n && out[j].idx != src[t].idx)
        j++;
      if (j == n) {
        FB_ASSERT(n < FB_FE_MAXTERM);
        out[n].idx = src[t].idx, out[n].c = 0, n++;
      }
      out[j].c += fac[q] * src[t].c;
    }
  }
}

/* Mark RBE2 dependent DOFs; an RBE2 whose independent grid is dependent is an error. */
static fbStatus fb_mark_rbe2(const fbBdfDeck *d, unsigned char *st, int *master, fbError *err) {
  for (size_t i = 0; i < d->nrbe2; i++) {
    const fbBdfRbe2 *r = &d->rbe2s[i];
    for (int k = 0; k < r->ndep; k++) {
      long g = fb_bdf_grid_index(d, r->dep[k]);
      if (r->dep[k] == r->gn)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d: RBE2 %d: grid %d is both independent "
                            "and dependent",
                            r->loc.file, r->loc.line, r->id, r->gn);
      if (d->grids[g].cd && r->cm != 123456 && r->cm != 654321) {
        int cm = 0; /* the digits in any order: all six make the CD frame irrelevant */
        for (int x = r->cm; x > 0; x /= 10)
          cm |= 1 << (x % 10);
        if (cm != 0x7e)
          return fb_error_set(err, FB_ERR_INPUT,
                              "%s:%d: RBE2 %d: dependent grid %d has CD %d: expected CM 123456 "
                              "for a grid in a displacement frame other than basic, found %d",
                              r->loc.file, r->loc.line, r->id, r->dep[k], d->grids[g].cd, r->cm);
      }
      for (int x = r->cm; x > 0; x /= 10) {
        size_t f = 6 * (size_t)g + (size_t)(x % 10 - 1);
        if (st[f] == FB_DEP)
          return fb_error_set(err, FB_ERR_INPUT,
                              "%s:%d: RBE2 %d: grid %d component %d is "
                              "already dependent",
                              r->loc.file, r->loc.line, r->id, r->dep[k], x % 10);
        if (st[f] == FB_FIXED)
          return fb_error_set(err, FB_ERR_INPUT,
                              "%s:%d: RBE2 %d: grid %d component %d is "
                              "constrained by an SPC and dependent",
                              r->loc.file, r->loc.line, r->id, r->dep[k], x % 10);
        st[f] = FB_DEP;
        master[f] = (int)fb_bdf_grid_index(d, r->gn);
      }
    }
  }
  for (size_t i = 0; i < d->nrbe2; i++) {
    long gn = fb_bdf_grid_index(d, d->rbe2s[i].gn);
    for (int c = 0; c < 6; c++)
      if (st[6 * gn + c] == FB_DEP)
        return fb_error_set(err, FB_ERR_INPUT,
                            "%s:%d: RBE2 %d: independent grid %d is "
                            "dependent in another RBE2 (chains unsupported)",
                            d->rbe2s[i].loc.file, d->rbe2s[i].loc.line, d->rbe2s[i].id,
                            d->rbe2s[i].gn);
  }
  return FB_OK;
}

/* Independent DOFs: the free components in each grid's CD frame; the terms of the basic DOFs
 * of grids that are not dependent, u_basic = sum_j u_cd[j] * axis_j (T^T K T in the assembly). */
static void fb_free_terms(const fbBdfDeck *d, const unsigned char *st, fbFeModel *m) {
  for (size_t f = 0; f < 6 * d->ngrid * FB_FE_MAXTERM; f++)
    m->terms[f].idx = -1;
  m->n = 0;
  for (size_t g = 0; g < d->ngrid; g++) {
    const fbBdfGrid *q = &d->grids[g];
    const unsigned char *s = &st[6 * g];
    int pos[6];
    for (int c = 0; c < 6; c++) {
      if (s[c] != FB_FREE) continue;
      m->dof_grid[m->n] = (int)g;
      m->dof_comp[m->n] = c + 1;
      memcpy(&m->dof_axis[3 * m->n], q->cd_axes[c % 3], 3 * sizeof(double));
      pos[c] = (int)m->n++;
    }
    for (int c = 0; c < 6; c++) {
      fbFeTerm *t = &m->terms[(6 * g + (size_t)c) * FB_FE_MAXTERM];
      int b = c / 3 * 3, k = c % 3, nt = 0;
      for (int j = 0; j < 3; j++) {
        double w = q->cd ? q->cd_axes[j][k] : (double)(j == k);
        if (s[b + j] == FB_FREE && w != 0.0) t[nt].idx = pos[b + j], t[nt].c = w, nt++;
      }
    }
  }
}

fbStatus fb_fe_dofs(const fbBdfDeck *d, const fbFeOptions *o, fbFeModel *m, fbError *err) {
  size_t nf = 6 * d->ngrid;
  unsigned char *st = calloc(nf + 1, 1);
  int *master = calloc(nf + 1, sizeof *master);
  m->terms = calloc(nf * FB_FE_MAXTERM + 1, sizeof *m->terms);
  m->dof_grid = calloc(nf + 1, sizeof *m->dof_grid);
  m->dof_comp = calloc(nf + 1, sizeof *m->dof_comp);
  m->dof_axis = calloc(3 * nf + 1, sizeof *m->dof_axis);
  fbStatus s = FB_OK;
  if (!st || !master || !m->terms || !m->dof_grid || !m->dof_comp || !m->dof_axis)
    s = fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  if (s == FB_OK) s = fb_mark_spc(d, o, st, err);
  if (s == FB_OK && d->autospc) {
    size_t n = fb_mark_unconnected(d, st, err);
    if (n == (size_t)-1)
      s = err->status;
    else
      m->nautospc = n;
  }
  if (s == FB_OK) s = fb_mark_rbe2(d, st, master, err);
  if (s == FB_OK) s = fb_fe_rbe3_mark(d, st, FB_DEP3, err);
  if (s == FB_OK) {
    fb_free_terms(d, st, m);
    for (size_t f = 0; f < nf; f++)
      if (st[f] == FB_DEP)
        fb_dep_terms(m, (size_t)master[f], f / 6, (int)(f % 6), &m->terms[f * FB_FE_MAXTERM]);
    s = fb_fe_rbe3_terms(d, m, err);
  }
  free(st);
  free(master);
  return s;
}
