/* FE assembly: element matrices (beams, shells, scalar springs, CBUSH, CONM2) in the basic frame
 * scattered through the DOF terms (the CD-frame transformation T^T K T) into sparse K and M over
 * the independent DOFs (fe_sparse.c; dense copies for small models); singular DOFs removed as
 * AUTOSPC does; mass properties from the rigid-body motions of the unconstrained model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "fe_internal.h"
#include "flexbody/fb_math.h"

fbFeOptions fb_fe_options_default(void) {
  fbFeOptions o;
  memset(&o, 0, sizeof o);
  o.spc_set = -1;
  o.coupmass = -1;
  o.dense = -1;
  return o;
}

void fb_fe_rigid_row(const double *x, int c, double *D) {
  memset(D, 0, 6 * sizeof *D);
  D[c] = 1.0;
  if (c == 0) D[4] = x[2], D[5] = -x[1];
  if (c == 1) D[5] = x[0], D[3] = -x[2];
  if (c == 2) D[3] = x[1], D[4] = -x[0];
}

typedef struct fbAsm {
  fbFeModel *m;
  fbSpAsm sp;       /* the sparse assembly and its pass */
  double Mrr[6][6]; /* rigid-body mass about the origin, accumulated (last pass) */
} fbAsm;

/* Scatter an element matrix over full grid DOFs fd[nd] (nd <= FB_FE_MAXND) into the sparse K or
 * M through the DOF terms; mass matrices also feed the rigid-body mass. ke NULL (the counting
 * pass only): every entry counted, an upper bound of the entries the listing pass lists, so
 * that the element matrices need not be computed for it. */
static void fb_scatter(fbAsm *a, const size_t *fd, int nd, const double *ke, int is_mass) {
  FB_ASSERT(nd <= FB_FE_MAXND);
  fbFeModel *m = a->m;
  /* each DOF's used terms, in term order (the sums run in the same order as over all terms) */
  fbFeTerm t[FB_FE_MAXND][FB_FE_MAXTERM];
  int nt[FB_FE_MAXND];
  for (int i = 0; i < nd; i++) {
    const fbFeTerm *ti = &m->terms[fd[i] * FB_FE_MAXTERM];
    nt[i] = 0;
    for (int p = 0; p < FB_FE_MAXTERM; p++)
      if (ti[p].idx >= 0) t[i][nt[i]++] = ti[p];
  }
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      double v = ke ? ke[i * nd + j] : 1.0;
      if (v == 0.0) continue;
      for (int p = 0; p < nt[i]; p++)
        for (int q = 0; q < nt[j]; q++)
          fb_sp_add(&a->sp, t[i][p].idx, t[j][q].idx, t[i][p].c * t[j][q].c * v, is_mass);
    }
  FB_ASSERT(ke || a->sp.pass == FB_SP_COUNT);
  if (!is_mass || a->sp.pass != FB_SP_ADD) return;
  double D[FB_FE_MAXND][6];
  for (int i = 0; i < nd; i++)
    fb_fe_rigid_row(&m->xyz[3 * (fd[i] / 6)], (int)(fd[i] % 6), D[i]);
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      double v = ke[i * nd + j];
      if (v == 0.0) continue;
      for (int p = 0; p < 6; p++)
        for (int q = 0; q < 6; q++)
          a->Mrr[p][q] += D[i][p] * v * D[j][q];
    }
}

static void fb_grid_dofs(size_t ga, size_t gb, size_t *fd) {
  for (int c = 0; c < 6; c++)
    fd[c] = 6 * ga + (size_t)c, fd[6 + c] = 6 * gb + (size_t)c;
}

/* Per group, 1 + the index of its factor in names/f (0: none); an unknown group or a factor
 * that is not > 0 and finite is FB_ERR_INPUT. */
static fbStatus fb_group_factors(const fbBdfDeck *d, size_t n, const char *const *names,
                                 const double *f, const char *what, long *gi_of, fbError *err) {
  for (size_t s = 0; s < n; s++) {
    long gi = fb_bdf_group_index(d, names[s]);
    if (gi < 0 || !(f[s] > 0) || f[s] > 1e300)
      return fb_error_set(err, FB_ERR_INPUT, "%s scaling: %s '%s'", what,
                          gi < 0 ? "no $GROUP named" : "factor must be > 0 and finite for group",
                          names[s]);
    gi_of[gi] = (long)s + 1;
  }
  return FB_OK;
}

/* The section of beam b: its property's, or scaled for its group. */
static fbStatus fb_beam_section(const fbBdfDeck *d, const fbFeOptions *o, const long *gs,
                                const long *gt, const fbBdfBeam *b, fbBeamSection *s,
                                fbError *err) {
  const fbBdfBeamProp *p = d->props;
  while (p->id != b->pid)
    p++;
  const fbBdfMat *mt = d->mats;
  while (mt->id != p->mid)
    mt++;
  double f = b->group >= 0 && gs[b->group] ? o->scale_E[gs[b->group] - 1] : 1.0;
  *s = (fbBeamSection){mt->E * f,
                       mt->G * f,
                       mt->rho * d->wtmass,
                       p->A,
                       p->I1,
                       p->I2,
                       p->I12,
                       p->J,
                       p->K1,
                       p->K2,
                       p->nsm * d->wtmass,
                       p->nsi * d->wtmass,
                       b->is_beam};
  if (b->group < 0 || !gt[b->group]) return FB_OK;
  return fb_fe_section_scaled(p, o->section_t[gt[b->group] - 1], s, err);
}

/* Both group tables of the options (stiffness gs, section gt; see fb_group_factors), gt inside
 * gs's block: free gs alone. On an error gs is NULL or still to be freed. */
static fbStatus fb_group_tables(const fbBdfDeck *d, const fbFeOptions *o, long **gs, long **gt,
                                fbError *err) {
  *gs = calloc(2 * (d->ngroup + 1), sizeof **gs);
  if (!*gs) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  *gt = *gs + d->ngroup + 1;
  fbStatus st = fb_group_factors(d, o->nscale, o->scale_group, o->scale_E, "stiffness", *gs, err);
  if (st == FB_OK)
    st = fb_group_factors(d, o->nsection, o->section_group, o->section_t, "section", *gt, err);
  return st;
}

static fbStatus fb_asm_beams(fbAsm *a, const fbBdfDeck *d, const fbFeOptions *o, fbError *err) {
  int consistent = o->coupmass < 0 ? d->coupmass > 0 : o->coupmass > 0;
  long *gs, *gt;
  fbStatus st = fb_group_tables(d, o, &gs, &gt, err);
  for (size_t i = 0; i < d->nbeam && st == FB_OK; i++) {
    const fbBdfBeam *b = &d->beams[i];
    size_t ga = (size_t)fb_bdf_grid_index(d, b->ga), gb = (size_t)fb_bdf_grid_index(d, b->gb);
    size_t fd[12];
    fb_grid_dofs(ga, gb, fd);
    if (a->sp.pass == FB_SP_COUNT) { /* the pattern pass needs the DOFs only */
      fb_scatter(a, fd, 12, NULL, 0);
      fb_scatter(a, fd, 12, NULL, 1);
      continue;
    }
    fbBeamSection s;
    fbError sub;
    if (fb_beam_section(d, o, gs, gt, b, &s, &sub) != FB_OK) {
      st = fb_error_set(err, FB_ERR_INPUT, "%s:%d: %s %d: %s", b->loc.file, b->loc.line,
                        b->is_beam ? "CBEAM" : "CBAR", b->id, sub.msg);
      break;
    }
    double v[3];
    if (b->g0) {
      const double *x0 = d->grids[fb_bdf_grid_index(d, b->g0)].x;
      for (int k = 0; k < 3; k++)
        v[k] = x0[k] - d->grids[ga].x[k];
    } else {
      memcpy(v, b->v, sizeof v);
    }
    double ke[144], me[144];
    if (fb_fe_beam_matrices(&s, d->grids[ga].x, d->grids[gb].x, v, b->wa, b->wb, consistent, ke, me,
                            &sub) != FB_OK) {
      st = fb_error_set(err, FB_ERR_INPUT, "%s:%d: %s %d: %s", b->loc.file, b->loc.line,
                        b->is_beam ? "CBEAM" : "CBAR", b->id, sub.msg);
      break;
    }
    fb_scatter(a, fd, 12, ke, 0);
    fb_scatter(a, fd, 12, me, 1);
  }
  free(gs);
  return st;
}

/* CQUAD4 / CTRIA3 (fe_shell.c), their group factors as the beams': E and the thickness T. */
static fbStatus fb_asm_shells(fbAsm *a, const fbBdfDeck *d, const fbFeOptions *o, fbError *err) {
  if (!d->nshell) return FB_OK;
  int consistent = o->coupmass < 0 ? d->coupmass > 0 : o->coupmass > 0;
  long *gs, *gt;
  fbStatus st = fb_group_tables(d, o, &gs, &gt, err);
  for (size_t i = 0; i < d->nshell && st == FB_OK; i++) {
    int g = d->shells[i].group, nd;
    double fE = g >= 0 && gs[g] ? o->scale_E[gs[g] - 1] : 1.0;
    double ft = g >= 0 && gt[g] ? o->section_t[gt[g] - 1] : 1.0;
    double ke[FB_FE_MAXND * FB_FE_MAXND], me[FB_FE_MAXND * FB_FE_MAXND];
    size_t fd[FB_FE_MAXND];
    int count = a->sp.pass == FB_SP_COUNT; /* the DOFs only */
    st = fb_fe_shell_element(d, i, fE, ft, consistent, count ? NULL : ke, me, fd, &nd, err);
    if (st != FB_OK) break;
    fb_scatter(a, fd, nd, count ? NULL : ke, 0);
    fb_scatter(a, fd, nd, count ? NULL : me, 1);
  }
  free(gs);
  return st;
}

/* Terms of component c (0..5, in the grid's CD frame) of grid g: the independent DOF itself
 * when it is one (exact, so that AUTOSPC still sees the untouched components as empty), none
 * when it is constrained, else (an RBE2 dependent grid) the projection of its basic terms. */
static int fb_cd_terms(const fbFeModel *m, const fbBdfGrid *q, size_t g, int c, fbFeTerm *out) {
  const fbFeTerm *tb = &m->terms[(6 * g + (size_t)(c / 3 * 3)) * FB_FE_MAXTERM];
  if (!q->cd) {
    memcpy(out, &tb[(size_t)(c % 3) * FB_FE_MAXTERM], FB_FE_MAXTERM * sizeof *out);
    return FB_FE_MAXTERM;
  }
  size_t lo = 0, hi = m->n;
  while (lo < hi) { /* the grid's first independent DOF */
    size_t mid = (lo + hi) / 2;
    if ((size_t)m->dof_grid[mid] < g)
      lo = mid + 1;
    else
      hi = mid;
  }
  int own = lo < m->n && (size_t)m->dof_grid[lo] == g;
  for (size_t i = lo; own && i < m->n && (size_t)m->dof_grid[i] == g; i++)
    if (m->dof_comp[i] == c + 1) {
      out[0].idx = (int)i, out[0].c = 1.0;
      return 1;
    }
  if (own) return 0;
  int n = 0;
  for (int k = 0; k < 3; k++)
    for (int t = 0; t < FB_FE_MAXTERM; t++)
      if (tb[k * FB_FE_MAXTERM + t].idx >= 0 && n < 3 * FB_FE_MAXTERM) {
        out[n] = tb[k * FB_FE_MAXTERM + t];
        out[n++].c *= q->cd_axes[c % 3][k];
      }
  return n;
}

/* Scalar springs on components in the grids' CD frames: K = k a a^T, a the terms of
 * component C1 of G1 minus those of C2 of G2. */
static void fb_asm_springs(fbAsm *a, const fbBdfDeck *d) {
  fbFeModel *m = a->m;
  for (size_t i = 0; i < d->nspring; i++) {
    const fbBdfSpring *s = &d->springs[i];
    long g1 = fb_bdf_grid_index(d, s->g1), g2 = s->g2 ? fb_bdf_grid_index(d, s->g2) : -1;
    if (!d->grids[g1].cd && (g2 < 0 || !d->grids[g2].cd)) { /* basic components */
      size_t fd[2] = {6 * (size_t)g1 + (size_t)s->c1 - 1, 0};
      double ke[4] = {s->k, -s->k, -s->k, s->k};
      if (g2 >= 0) fd[1] = 6 * (size_t)g2 + (size_t)s->c2 - 1;
      fb_scatter(a, fd, g2 < 0 ? 1 : 2, ke, 0);
      continue;
    }
    fbFeTerm t[6 * FB_FE_MAXTERM];
    int nt = 0;
    for (int e = 0; e < 2; e++) {
      int gid = e ? s->g2 : s->g1;
      if (!gid) continue;
      size_t g = (size_t)fb_bdf_grid_index(d, gid);
      int n = fb_cd_terms(m, &d->grids[g], g, (e ? s->c2 : s->c1) - 1, &t[nt]);
      for (int k = 0; k < n; k++)
        t[nt + k].c *= e ? -1.0 : 1.0;
      nt += n;
    }
    for (int p = 0; p < nt; p++)
      for (int q = 0; q < nt; q++)
        if (t[p].idx >= 0 && t[q].idx >= 0)
          fb_sp_add(&a->sp, t[p].idx, t[q].idx, t[p].c * t[q].c * s->k, 0);
  }
}

/* CBUSH: the basic-frame element matrix (fe_bush.c) over GA's and GB's DOFs. */
static void fb_asm_bushes(fbAsm *a, const fbBdfDeck *d) {
  for (size_t i = 0; i < d->nbush; i++) {
    const fbBdfBush *b = &d->bushes[i];
    size_t ga = (size_t)fb_bdf_grid_index(d, b->ga), gb = ga, fd[12];
    if (b->gb) gb = (size_t)fb_bdf_grid_index(d, b->gb);
    double ke[144];
    int nd = fb_fe_bush_matrix(b, d->grids[ga].x, d->grids[gb].x, ke);
    fb_grid_dofs(ga, gb, fd);
    fb_scatter(a, fd, nd, ke, 0);
  }
}

/* CONM2: M = T^T m T + diag(0, I_cg), T = [I, -S(r)], r the offset of the centre of mass;
 * I_cg = [I11 -I21 -I31; -I21 I22 -I32; -I31 -I32 I33] (NASTRAN's convention). */
static void fb_asm_conm2(fbAsm *a, const fbBdfDeck *d) {
  for (size_t i = 0; i < d->nconm2; i++) {
    const fbBdfConm2 *c = &d->conm2s[i];
    double w = d->wtmass, mm = c->m * w, T[3][6] = {{0}}, me[36];
    const double *r = c->off;
    double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
    for (int p = 0; p < 3; p++) {
      T[p][p] = 1.0;
      for (int q = 0; q < 3; q++)
        T[p][3 + q] = -S[p][q];
    }
    double Ic[3][3] = {{c->inertia[0], -c->inertia[1], -c->inertia[3]},
                       {-c->inertia[1], c->inertia[2], -c->inertia[4]},
                       {-c->inertia[3], -c->inertia[4], c->inertia[5]}};
    for (int p = 0; p < 6; p++)
      for (int q = 0; q < 6; q++) {
        double s = 0;
        for (int k = 0; k < 3; k++)
          s += T[k][p] * mm * T[k][q];
        if (p >= 3 && q >= 3) s += Ic[p - 3][q - 3] * w;
        me[p * 6 + q] = s;
      }
    size_t g = (size_t)fb_bdf_grid_index(d, c->grid), fd[6];
    for (int k = 0; k < 6; k++)
      fd[k] = 6 * g + (size_t)k;
    fb_scatter(a, fd, 6, me, 1);
  }
}

/* CONM1: the 6x6 mass matrix at its grid, times WTMASS. */
static void fb_asm_conm1(fbAsm *a, const fbBdfDeck *d) {
  for (size_t i = 0; i < d->nconm1; i++) {
    const fbBdfConm1 *c = &d->conm1s[i];
    double me[36];
    for (int p = 0; p < 36; p++)
      me[p] = c->m[p / 6][p % 6] * d->wtmass;
    size_t g = (size_t)fb_bdf_grid_index(d, c->grid), fd[6];
    for (int k = 0; k < 6; k++)
      fd[k] = 6 * g + (size_t)k;
    fb_scatter(a, fd, 6, me, 1);
  }
}

/* Remove independent DOFs with no stiffness and no mass (AUTOSPC), or report them. */
static fbStatus fb_compact(fbFeModel *m, int autospc, fbError *err) {
  size_t n = m->n, k = 0;
  int *map = malloc((n + 1) * sizeof *map);
  if (!map) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t i = 0; i < n; i++) {
    int dead = fb_fe_diag(m, i, 0) == 0.0 && fb_fe_diag(m, i, 1) == 0.0;
    if (dead && !autospc) {
      free(map);
      return fb_error_set(err, FB_ERR_INPUT,
                          "grid %d component %d has no stiffness and no "
                          "mass (set PARAM,AUTOSPC,YES or constrain it)",
                          m->grid_id[m->dof_grid[i]], m->dof_comp[i]);
    }
    map[i] = dead ? -1 : (int)k++;
  }
  if (k == n) {
    free(map);
    return FB_OK;
  }
  fb_fe_sparse_compact(&m->S, n, map);
  for (size_t i = 0; i < n; i++) {
    if (map[i] < 0) continue;
    m->dof_grid[map[i]] = m->dof_grid[i];
    m->dof_comp[map[i]] = m->dof_comp[i];
    memmove(&m->dof_axis[3 * (size_t)map[i]], &m->dof_axis[3 * i], 3 * sizeof *m->dof_axis);
  }
  for (size_t t = 0; t < 6 * m->ngrid * FB_FE_MAXTERM; t++)
    if (m->terms[t].idx >= 0) m->terms[t].idx = map[m->terms[t].idx];
  m->nautospc += n - k;
  m->n = k;
  free(map);
  return FB_OK;
}

/* K and M are finite: a diagonal term that overflowed (a coordinate, modulus, mass or WTMASS
 * out of range) is bad input at its grid, not a model to solve. Off-diagonal terms of the
 * positive semi-definite element matrices are bounded by the diagonal ones. */
static fbStatus fb_check_finite(const fbFeModel *m, const fbBdfDeck *d, fbError *err) {
  for (size_t i = 0; i < m->n; i++) {
    double k = fb_fe_diag(m, i, 0), mm = fb_fe_diag(m, i, 1);
    if (isfinite(k) && isfinite(mm)) continue;
    const fbBdfGrid *g = &d->grids[m->dof_grid[i]];
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d: GRID %d component %d: expected a finite stiffness and mass, found "
                        "K %g, M %g (a coordinate, modulus, stiffness, mass or PARAM WTMASS out "
                        "of range)",
                        g->loc.file, g->loc.line, g->id, m->dof_comp[i], k, mm);
  }
  return FB_OK;
}

/* The mass properties are finite (grid coordinates or masses out of range overflow them). */
static fbStatus fb_check_mass(const fbMassProps *mp, const fbBdfDeck *d, fbError *err) {
  double sum = mp->mass + mp->cg[0] + mp->cg[1] + mp->cg[2];
  for (int p = 0; p < 9; p++)
    sum += mp->I_cg[p / 3][p % 3];
  if (isfinite(sum)) return FB_OK;
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s: expected finite mass properties, found mass %g, centre of mass (%g, %g, "
                      "%g), inertia trace %g (grid coordinates or masses out of range)",
                      d->nfiles ? d->files[0] : "deck", mp->mass, mp->cg[0], mp->cg[1], mp->cg[2],
                      mp->I_cg[0][0] + mp->I_cg[1][1] + mp->I_cg[2][2]);
}

void fb_mass_props_from_rigid(const double Mrr[6][6], fbMassProps *mp) {
  memset(mp, 0, sizeof *mp);
  double m = Mrr[0][0];
  mp->mass = m;
  if (!(m > 0)) return;
  mp->cg[0] = Mrr[1][5] / m;
  mp->cg[1] = Mrr[2][3] / m;
  mp->cg[2] = Mrr[0][4] / m;
  const double *c = mp->cg;
  double c2 = fb_dot3(c, c);
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++)
      mp->I_cg[p][q] = Mrr[3 + p][3 + q] - m * ((p == q ? c2 : 0.0) - c[p] * c[q]);
}

/* Every element's matrices, through fb_scatter (one pass of the sparse assembly). */
static fbStatus fb_asm_elements(fbAsm *a, const fbBdfDeck *d, const fbFeOptions *o, fbError *err) {
  fbStatus st = fb_asm_beams(a, d, o, err);
  if (st == FB_OK) st = fb_asm_shells(a, d, o, err);
  if (st != FB_OK) return st;
  fb_asm_springs(a, d);
  fb_asm_bushes(a, d);
  fb_asm_conm2(a, d);
  fb_asm_conm1(a, d);
  return FB_OK;
}

static fbStatus fb_lines(fbFeModel *m, const fbBdfDeck *d, fbError *err) {
  size_t n = d->nbeam + d->nspring + d->nbush;
  for (size_t i = 0; i < d->nshell; i++)
    n += (size_t)d->shells[i].nn;
  for (size_t i = 0; i < d->nrbe2; i++)
    n += (size_t)d->rbe2s[i].ndep;
  m->lines = calloc(n + 1, sizeof *m->lines);
  if (!m->lines) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
#define LINE(a, b)                                                                                 \
  (m->lines[m->nline][0] = (int)fb_bdf_grid_index(d, (a)),                                         \
   m->lines[m->nline][1] = (int)fb_bdf_grid_index(d, (b)), m->nline++)
  for (size_t i = 0; i < d->nbeam; i++)
    LINE(d->beams[i].ga, d->beams[i].gb);
  for (size_t i = 0; i < d->nspring; i++)
    if (d->springs[i].g2 && d->springs[i].g2 != d->springs[i].g1)
      LINE(d->springs[i].g1, d->springs[i].g2);
  for (size_t i = 0; i < d->nbush; i++)
    if (d->bushes[i].gb) LINE(d->bushes[i].ga, d->bushes[i].gb);
  for (size_t i = 0; i < d->nrbe2; i++)
    for (int k = 0; k < d->rbe2s[i].ndep; k++)
      LINE(d->rbe2s[i].gn, d->rbe2s[i].dep[k]);
  for (size_t i = 0; i < d->nshell; i++) /* element edges */
    for (int k = 0; k < d->shells[i].nn; k++)
      LINE(d->shells[i].g[k], d->shells[i].g[(k + 1) % d->shells[i].nn]);
#undef LINE
  return FB_OK;
}

fbStatus fb_fe_build(const fbBdfDeck *d, const fbFeOptions *opt, fbFeModel **out, fbError *err) {
  FB_ASSERT(d && out);
  *out = NULL;
  fbFeOptions o = opt ? *opt : fb_fe_options_default();
  if (d->ngrid == 0) return fb_error_set(err, FB_ERR_INPUT, "deck has no GRID");
  fbFeModel *m = calloc(1, sizeof *m);
  if (!m) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  m->ngrid = d->ngrid;
  m->checksum = d->checksum;
  m->grid_id = calloc(d->ngrid, sizeof *m->grid_id);
  m->xyz = calloc(3 * d->ngrid, sizeof *m->xyz);
  m->grid_axes = calloc(9 * d->ngrid, sizeof *m->grid_axes);
  fbStatus st = (m->grid_id && m->xyz && m->grid_axes)
                    ? FB_OK
                    : fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  for (size_t g = 0; st == FB_OK && g < d->ngrid; g++) {
    m->grid_id[g] = d->grids[g].id;
    memcpy(&m->xyz[3 * g], d->grids[g].x, sizeof d->grids[g].x);
    memcpy(&m->grid_axes[9 * g], d->grids[g].cd_axes, sizeof d->grids[g].cd_axes);
  }
  if (st == FB_OK) st = fb_fe_dofs(d, &o, m, err);
  if (st == FB_OK && m->n == 0) st = fb_error_set(err, FB_ERR_INPUT, "model has no free DOF");
  fbAsm a;
  memset(&a, 0, sizeof a);
  a.m = m;
  if (st == FB_OK) st = fb_sp_begin(&a.sp, &m->S, m->n, err);
  for (int pass = FB_SP_COUNT; st == FB_OK && pass <= FB_SP_ADD; pass++) {
    memset(a.Mrr, 0, sizeof a.Mrr);
    st = fb_asm_elements(&a, d, &o, err);
    if (st == FB_OK) st = fb_sp_next(&a.sp, err);
  }
  fb_sp_end(&a.sp);
  if (st == FB_OK) st = fb_compact(m, d->autospc, err);
  if (st == FB_OK) st = fb_check_finite(m, d, err);
  if (st == FB_OK && (o.dense > 0 || (o.dense < 0 && m->n <= FB_FE_DENSE_MAX_DOF)))
    st = fb_fe_sparse_dense(&m->S, m->n, &m->K, &m->M, err);
  if (st == FB_OK) st = fb_lines(m, d, err);
  if (st != FB_OK) {
    fb_fe_free(m);
    return st;
  }
  fb_mass_props_from_rigid((const double(*)[6])a.Mrr, &m->mass);
  if (fb_check_mass(&m->mass, d, err) != FB_OK) {
    fb_fe_free(m);
    return FB_ERR_INPUT;
  }
  *out = m;
  return FB_OK;
}

void fb_fe_free(fbFeModel *m) {
  if (!m) return;
  free(m->grid_id);
  free(m->xyz);
  free(m->grid_axes);
  free(m->terms);
  free(m->dof_grid);
  free(m->dof_comp);
  free(m->dof_axis);
  free(m->K);
  free(m->M);
  fb_fe_sparse_free(&m->S);
  free(m->lines);
  free(m);
}

long fb_fe_grid_index(const fbFeModel *m, int id) {
  size_t lo = 0, hi = m->ngrid;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (m->grid_id[mid] < id)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo < m->ngrid && m->grid_id[lo] == id ? (long)lo : -1;
}

void fb_fe_dof_rigid(const fbFeModel *m, size_t i, const double r[3], double *D) {
  int b = (m->dof_comp[i] - 1) / 3 * 3;
  const double *e = &m->dof_axis[3 * i];
  memset(D, 0, 6 * sizeof *D);
  for (int k = 0; k < 3; k++) {
    if (e[k] == 0.0) continue;
    double Dk[6];
    fb_fe_rigid_row(r, b + k, Dk);
    for (int p = 0; p < 6; p++)
      D[p] += e[k] * Dk[p];
  }
}

double fb_fe_dof_value(const fbFeModel *m, size_t i, const double u[6]) {
  int b = (m->dof_comp[i] - 1) / 3 * 3;
  const double *e = &m->dof_axis[3 * i];
  double s = 0;
  for (int k = 0; k < 3; k++)
    if (e[k] != 0.0) s += e[k] * u[b + k];
  return s;
}

void fb_fe_grid_frame(const fbFeModel *m, size_t g, int to_cd, double u[6]) {
  const double *A = &m->grid_axes[9 * g];
  static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (!memcmp(A, I, sizeof I)) return; /* basic: the values untouched (signed zeros too) */
  for (int b = 0; b < 6; b += 3) {
    double v[3];
    for (int i = 0; i < 3; i++)
      v[i] = to_cd ? A[3 * i] * u[b] + A[3 * i + 1] * u[b + 1] + A[3 * i + 2] * u[b + 2]
                   : A[i] * u[b] + A[3 + i] * u[b + 1] + A[6 + i] * u[b + 2];
    memcpy(&u[b], v, sizeof v);
  }
}

void fb_fe_expand(const fbFeModel *m, const double *x, double *u) {
  for (size_t f = 0; f < 6 * m->ngrid; f++) {
    double s = 0;
    const fbFeTerm *t = &m->terms[f * FB_FE_MAXTERM];
    for (int p = 0; p < FB_FE_MAXTERM; p++)
      if (t[p].idx >= 0) s += t[p].c * x[t[p].idx];
    u[f] = s;
  }
}
