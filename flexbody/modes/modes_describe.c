/* A short description of a mode from its shape, mass-weighted: global when most of its kinetic
 * energy is in the body's beam-like motion (slices along x moving rigidly: torsion, vertical or
 * lateral bending, longitudinal), else local and named by the body region where the energy
 * sits; the mirror about y = 0 checks the global part's symmetry. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "modes_describe_internal.h"

#define FB_DESC_GLOBAL_MIN 0.5 /* global: this share of the energy in the slices' motion */
#define FB_DESC_JOIN 0.5       /* two parts named: the second at least this of the first */
#define FB_DESC_MIN_NODES 40   /* a description not kept is made from this many nodes or more */

/* One slice's raw moments: mass, first and second moments of position, of the shape's
 * momentum and of its angular momentum, the rotary inertias and their rotations. */
typedef struct fbDescSlice {
  double m, mx[3], mxx[3][3], mu[3], mxu[3], jr[3], j;
} fbDescSlice;

static void fb_desc_add(fbDescSlice *s, const double *x, const double *u, const double *r,
                        double mk, double jk) {
  s->m += mk, s->j += jk;
  for (int a = 0; a < 3; a++) {
    s->mx[a] += mk * x[a], s->mu[a] += mk * u[a], s->jr[a] += jk * r[a];
    for (int b = 0; b < 3; b++)
      s->mxx[a][b] += mk * x[a] * x[b];
  }
  s->mxu[0] += mk * (x[1] * u[2] - x[2] * u[1]);
  s->mxu[1] += mk * (x[2] * u[0] - x[0] * u[2]);
  s->mxu[2] += mk * (x[0] * u[1] - x[1] * u[0]);
}

/* Solve the symmetric 3 x 3 system A th = b (Cramer; a singular A, a slice of nodes on a line
 * without rotary inertia, regularised by 1e-9 of its trace). */
static void fb_desc_solve3(double A[3][3], const double b[3], double th[3]) {
  double reg = 1e-9 * (A[0][0] + A[1][1] + A[2][2]) + 1e-300;
  for (int a = 0; a < 3; a++)
    A[a][a] += reg;
  double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  for (int c = 0; c < 3; c++) {
    double B[3][3];
    memcpy(B, A, sizeof B);
    for (int a = 0; a < 3; a++)
      B[a][c] = b[a];
    th[c] = (B[0][0] * (B[1][1] * B[2][2] - B[1][2] * B[2][1]) -
             B[0][1] * (B[1][0] * B[2][2] - B[1][2] * B[2][0]) +
             B[0][2] * (B[1][0] * B[2][1] - B[1][1] * B[2][0])) /
            det;
  }
}

/* A slice's rigid motion fitted to its nodes: mass m, mass centre c, translation t of c,
 * rotation th, the diagonal of its inertia about c. */
typedef struct fbDescFit {
  double m, c[3], t[3], th[3], J[3];
} fbDescFit;

static void fb_desc_fit(const fbDescSlice *s, fbDescFit *f) {
  memset(f, 0, sizeof *f);
  if (s->m <= 0 && s->j <= 0) return;
  double J[3][3], b[3];
  f->m = s->m;
  for (int a = 0; a < 3 && s->m > 0; a++)
    f->c[a] = s->mx[a] / s->m, f->t[a] = s->mu[a] / s->m;
  /* about the mass centre: J = sum m (|r|^2 I - r r') + j I, b = sum m r x u + sum j rot */
  const double *c = f->c;
  double rr[3][3], tr = 0;
  for (int a = 0; a < 3; a++)
    for (int d = 0; d < 3; d++)
      rr[a][d] = s->mxx[a][d] - s->m * c[a] * c[d];
  tr = rr[0][0] + rr[1][1] + rr[2][2];
  for (int a = 0; a < 3; a++)
    for (int d = 0; d < 3; d++)
      J[a][d] = (a == d ? tr + s->j : 0.0) - rr[a][d];
  b[0] = s->mxu[0] - (c[1] * s->mu[2] - c[2] * s->mu[1]) + s->jr[0];
  b[1] = s->mxu[1] - (c[2] * s->mu[0] - c[0] * s->mu[2]) + s->jr[1];
  b[2] = s->mxu[2] - (c[0] * s->mu[1] - c[1] * s->mu[0]) + s->jr[2];
  for (int a = 0; a < 3; a++)
    f->J[a] = J[a][a];
  fb_desc_solve3(J, b, f->th);
}

/* The slices' motion by part into e[4] (torsion, vertical, lateral, longitudinal) and its
 * energy. Torsion turns the slices about one axis along x at height za (y = 0), so it moves a
 * slice's mass centre sideways by th_x (zc - za): that sway is torsion, not lateral bending. za
 * fits that sway best, within the body's height [zlo, zhi]. */
static double fb_desc_parts(const fbDescFit *f, double zlo, double zhi, double e[4]) {
  double num = 0, den = 0, fit = 0;
  for (int i = 0; i < FB_DESC_NSLICE; i++) {
    num += f[i].m * f[i].th[0] * (f[i].t[1] + f[i].th[0] * f[i].c[2]);
    den += f[i].m * f[i].th[0] * f[i].th[0];
  }
  double za = den > 0 ? fmin(fmax(num / den, zlo), zhi) : 0.5 * (zlo + zhi);
  for (int i = 0; i < FB_DESC_NSLICE; i++) {
    const fbDescFit *s = &f[i];
    double sway = -s->th[0] * (s->c[2] - za), lat = s->t[1] - sway;
    e[0] += s->J[0] * s->th[0] * s->th[0] + s->m * sway * sway;
    e[1] += s->m * s->t[2] * s->t[2] + s->J[1] * s->th[1] * s->th[1];
    e[2] += s->m * lat * lat + s->J[2] * s->th[2] * s->th[2];
    e[3] += s->m * s->t[0] * s->t[0];
    fit += s->m * (s->t[0] * s->t[0] + s->t[1] * s->t[1] + s->t[2] * s->t[2]);
    for (int a = 0; a < 3; a++)
      fit += s->J[a] * s->th[a] * s->th[a];
  }
  return fit;
}

/* Symmetric and antisymmetric energy about y = 0 of a node and its mirror (or of a node on the
 * plane, r = k): translations x, z and rotation y keep their sign in a symmetric mode, the
 * others change it. */
static void fb_desc_mirror_energy(const fbModal *m, const fbDescGeom *g, size_t mode, size_t k,
                                  size_t r, double *sym, double *anti) {
  static const double keep[6] = {1, -1, 1, -1, 1, -1};
  for (int d = 0; d < 6; d++) {
    double w = d < 3 ? 0.5 * (g->mass[k] + g->mass[r]) : 0.5 * (g->rot[k] + g->rot[r]);
    double a = fb_modal_phi(m, mode, k, d), b = keep[d] * fb_modal_phi(m, mode, r, d);
    double f = r == k ? 2.0 : 1.0; /* a node on the plane counts as its own pair */
    *sym += f * w * 0.5 * (a + b) * (a + b), *anti += f * w * 0.5 * (a - b) * (a - b);
  }
}

/* The region with the most energy; named as a pair when its mirror holds at least half. */
static void fb_desc_region(const double *re, fbModeShape *s) {
  int best = 0;
  for (int i = 1; i < FB_REGION_COUNT; i++)
    if (re[i] > re[best]) best = i;
  int other = fb_desc_region_mirror(best);
  s->region = best;
  s->both_sides = other != best && re[other] >= 0.5 * re[best];
  double e = re[best] + (s->both_sides ? re[other] : 0.0);
  s->region_share = s->energy > 0 ? e / s->energy : 0.0;
}

void fb_desc_measure(const fbModal *m, const fbDescGeom *g, size_t mode, fbModeShape *s) {
  fbDescSlice sl[FB_DESC_NSLICE];
  double re[FB_REGION_COUNT] = {0}, e[4] = {0, 0, 0, 0}, sym = 0, anti = 0;
  memset(sl, 0, sizeof sl);
  memset(s, 0, sizeof *s);
  for (size_t k = 0; k < g->n; k++) {
    double u[3], r[3], ek = 0;
    for (int d = 0; d < 3; d++) {
      u[d] = fb_modal_phi(m, mode, k, d), r[d] = fb_modal_phi(m, mode, k, d + 3);
      ek += g->mass[k] * u[d] * u[d] + g->rot[k] * r[d] * r[d];
    }
    s->energy += ek, re[g->region[k]] += ek;
    fb_desc_add(&sl[g->slice[k]], &m->xyz[3 * k], u, r, g->mass[k], g->rot[k]);
    long q = g->mirror[k];
    if (fabs(m->xyz[3 * k + 1]) < 1e-4) q = (long)k;
    if (q >= (long)k) fb_desc_mirror_energy(m, g, mode, k, (size_t)q, &sym, &anti);
  }
  fbDescFit f[FB_DESC_NSLICE];
  for (int i = 0; i < FB_DESC_NSLICE; i++)
    fb_desc_fit(&sl[i], &f[i]);
  double fit = fb_desc_parts(f, g->lo[2], g->hi[2], e), sum = e[0] + e[1] + e[2] + e[3];
  s->global = s->energy > 0 ? fmin(fit / s->energy, 1.0) : 0.0;
  for (int i = 0; i < 4; i++)
    s->part[i] = sum > 0 ? e[i] / sum : 0.0;
  s->anti = sym + anti > 0 ? anti / (sym + anti) : 0.0;
  s->paired = s->energy > 0 ? fmin((sym + anti) / s->energy, 1.0) : 0.0;
  fb_desc_region(re, s);
}

/* The name of a global mode: its largest part, or its two largest when the second is at least
 * FB_DESC_JOIN of the first; a mirrored body's clearly (anti)symmetric mode takes only parts of
 * its symmetry (torsion and lateral bending antisymmetric, the others symmetric). */
static void fb_desc_global_name(const fbModeShape *s, char *buf, size_t size) {
  static const char *name[4] = {"torsion", "vertical bending", "lateral bending", "longitudinal"};
  static const char *short_name[4] = {"torsion", "vertical", "lateral", "longitudinal"};
  static const int antisym[4] = {1, 0, 1, 0};
  int only = -1; /* 1: antisymmetric parts only, 0: symmetric ones */
  if (s->paired > 0.8 && s->anti > 0.75) only = 1;
  if (s->paired > 0.8 && s->anti < 0.25) only = 0;
  int a = -1, b = -1;
  for (int i = 0; i < 4; i++) {
    if (only >= 0 && antisym[i] != only) continue;
    if (a < 0 || s->part[i] > s->part[a])
      b = a, a = i;
    else if (b < 0 || s->part[i] > s->part[b])
      b = i;
  }
  if (b < 0 || s->part[b] < FB_DESC_JOIN * s->part[a]) {
    snprintf(buf, size, "%s", name[a]);
  } else if ((a == 1 || a == 2) && (b == 1 || b == 2)) {
    snprintf(buf, size, "%s + %s", short_name[a], name[b]);
  } else {
    snprintf(buf, size, "%s + %s", name[a], name[b]);
  }
}

static void fb_desc_name(const fbModal *m, const fbDescGeom *g, size_t mode, char *buf,
                         size_t size) {
  if (mode < m->nrigid) {
    snprintf(buf, size, "rigid body");
    return;
  }
  if (mode >= m->nrigid + m->nmode - m->nresidual) {
    snprintf(buf, size, "residual");
    return;
  }
  fbModeShape s;
  fb_desc_measure(m, g, mode, &s);
  if (!(s.energy > 0) || !isfinite(s.energy) || !isfinite(s.global)) /* no motion, or not finite */
    snprintf(buf, size, "elastic");
  else if (s.global < FB_DESC_GLOBAL_MIN)
    snprintf(buf, size, "local: %s", fb_modal_region_name(s.region, s.both_sides));
  else
    fb_desc_global_name(&s, buf, size);
}

void fb_modal_describe(const fbModal *m, size_t mode, char *buf, size_t size) {
  if (m->desc && m->desc[mode][0]) { /* from the shapes at every node, before a cut */
    snprintf(buf, size, "%s", m->desc[mode]);
    return;
  }
  /* shapes at a few nodes only (a file cut to the vehicle's nodes, without descriptions): too
     few to tell a mode's shape by */
  fbDescGeom g;
  if (mode >= m->nrigid && mode < m->nrigid + m->nmode - m->nresidual &&
      m->nnode >= FB_DESC_MIN_NODES && fb_desc_geom_make(m, NULL, NULL, &g) == 0) {
    fb_desc_name(m, &g, mode, buf, size);
    fb_desc_geom_free(&g);
    return;
  }
  snprintf(buf, size,
           mode < m->nrigid                             ? "rigid body"
           : mode < m->nrigid + m->nmode - m->nresidual ? "elastic"
                                                        : "residual");
}

/* Every mode's description on the geometry of the masses given (NULL: unit). */
static fbStatus fb_desc_keep(fbModal *m, const double *mass, const double *rot, fbError *err) {
  size_t nt = m->nrigid + m->nmode;
  fbDescGeom g;
  if (fb_desc_geom_make(m, mass, rot, &g) != 0)
    return err ? fb_error_set(err, FB_ERR_NOMEM, "mode descriptions: out of memory") : FB_ERR_NOMEM;
  for (size_t j = 0; j < nt; j++) {
    char d[FB_MODAL_DESC_MAX];
    fb_desc_name(m, &g, j, d, sizeof d);
    memcpy(m->desc[j], d, sizeof d);
  }
  fb_desc_geom_free(&g);
  return FB_OK;
}

void fb_modal_describe_keep(fbModal *m) {
  for (size_t j = 0; j < m->nrigid + m->nmode; j++)
    m->desc[j][0] = '\0';
  if (fb_desc_keep(m, NULL, NULL, NULL) != FB_OK) /* out of memory: described when asked */
    for (size_t j = 0; j < m->nrigid + m->nmode; j++)
      m->desc[j][0] = '\0';
}

fbStatus fb_modal_describe_keep_fe(fbModal *m, const fbFeModel *fe, fbError *err) {
  size_t n = m->nnode ? m->nnode : 1;
  double *mass = malloc(n * sizeof *mass), *rot = malloc(n * sizeof *rot);
  fbStatus st =
      mass && rot ? FB_OK : fb_error_set(err, FB_ERR_NOMEM, "mode descriptions: out of memory");
  if (st == FB_OK) st = fb_modal_node_masses(m, fe, mass, rot, err);
  if (st == FB_OK) st = fb_desc_keep(m, mass, rot, err);
  free(mass), free(rot);
  return st;
}

fbStatus fb_modal_mode_shape(const fbModal *m, const double *mass, const double *rot, size_t mode,
                             fbModeShape *s, fbError *err) {
  fbDescGeom g;
  if (fb_desc_geom_make(m, mass, rot, &g) != 0)
    return fb_error_set(err, FB_ERR_NOMEM, "mode descriptions: out of memory");
  fb_desc_measure(m, &g, mode, s);
  fb_desc_geom_free(&g);
  return FB_OK;
}
