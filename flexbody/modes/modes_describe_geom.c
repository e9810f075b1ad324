/* The geometry a mode's description is made on: the nodes' masses (from the FE model's mass
 * matrix, lumped by rows), their slices along x, their mirror nodes about y = 0 (by a sort,
 * O(n log n)) and the body regions they lie in. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "modes_describe_internal.h"

#define FB_DESC_MIRROR_TOL 1e-4 /* mirror nodes' coordinates agree to this [m] */

/* Row-sum lumped translational mass and diagonal rotary inertia of the FE model's grids at the
 * modal model's nodes: mass[k] = trace of the grid's block of M r (r the rigid translations) / 3,
 * rot[k] = mean of its rotational diagonal. A grid with no independent DOFs (an RBE2 dependent)
 * gets 0: its mass is on its independent grid. */
fbStatus fb_modal_node_masses(const fbModal *m, const fbFeModel *fe, double *mass, double *rot,
                              fbError *err) {
  size_t n = fe->n;
  double *x = malloc((n ? n : 1) * sizeof *x), *y = malloc((n ? n : 1) * sizeof *y);
  double *gm = calloc(fe->ngrid + 1, sizeof *gm), *gr = calloc(fe->ngrid + 1, sizeof *gr);
  if (!x || !y || !gm || !gr) {
    free(x), free(y), free(gm), free(gr);
    return fb_error_set(err, FB_ERR_NOMEM, "mode descriptions: out of memory");
  }
  for (int d = 0; d < 3; d++) {
    for (size_t i = 0; i < n; i++)
      x[i] = fe->dof_comp[i] <= 3 ? fe->dof_axis[3 * i + (size_t)d] : 0.0;
    fb_fe_spmv(fe, 1, x, y);
    for (size_t i = 0; i < n; i++)
      gm[fe->dof_grid[i]] += y[i] * x[i] / 3.0;
  }
  for (size_t i = 0; i < n; i++)
    if (fe->dof_comp[i] > 3) gr[fe->dof_grid[i]] += fb_fe_diag(fe, i, 1) / 3.0;
  for (size_t k = 0; k < m->nnode; k++) {
    long g = fb_fe_grid_index(fe, m->node_id[k]);
    mass[k] = g >= 0 ? fmax(gm[g], 0.0) : 0.0;
    rot[k] = g >= 0 ? fmax(gr[g], 0.0) : 0.0;
  }
  free(x), free(y), free(gm), free(gr);
  return FB_OK;
}

/* A node's sort key: x, then z, then |y|, then y. */
typedef struct fbDescKey {
  double k[4];
  size_t node;
} fbDescKey;

static int fb_desc_cmp(const void *a, const void *b) {
  const double *p = ((const fbDescKey *)a)->k, *q = ((const fbDescKey *)b)->k;
  for (int i = 0; i < 4; i++)
    if (p[i] != q[i]) return p[i] < q[i] ? -1 : 1;
  return 0;
}

/* Mirror pairs: sorted by (x, z, |y|), a node's mirror is among the next nodes whose x and z
 * agree within the tolerance and whose |y| does (a short scan). */
static int fb_desc_mirror(const fbModal *m, long *mirror) {
  size_t n = m->nnode;
  fbDescKey *key = malloc((n ? n : 1) * sizeof *key);
  if (!key) return -1;
  for (size_t k = 0; k < n; k++) {
    const double *p = &m->xyz[3 * k];
    key[k] = (fbDescKey){{p[0], p[2], fabs(p[1]), p[1]}, k};
    for (int i = 0; i < 4; i++) /* a total order: no NaN in the keys */
      if (isnan(key[k].k[i])) key[k].k[i] = HUGE_VAL;
    mirror[k] = -1;
  }
  qsort(key, n, sizeof *key, fb_desc_cmp);
  const double tol = FB_DESC_MIRROR_TOL;
  for (size_t a = 0; a < n; a++) {
    const double *p = key[a].k;
    if (mirror[key[a].node] >= 0 || p[2] < tol) continue;
    for (size_t b = a + 1; b < n && key[b].k[0] - p[0] < tol; b++) {
      const double *q = key[b].k;
      if (fabs(q[1] - p[1]) >= tol || fabs(q[2] - p[2]) >= tol) continue;
      if (mirror[key[b].node] < 0 && fabs(q[3] + p[3]) < tol) {
        mirror[key[a].node] = (long)key[b].node, mirror[key[b].node] = (long)key[a].node;
        break;
      }
    }
  }
  free(key);
  return 0;
}

/* A node's region from its place in the bounding box: s 0 rear to 1 front, h 0 bottom to 1 top,
 * q -1 right to 1 left. */
static int fb_desc_region_of(double s, double h, double q) {
  int left = q > 0;
  if (s > 0.78)
    return fabs(q) > 0.45 ? (left ? FB_REGION_FRONT_L : FB_REGION_FRONT_R) : FB_REGION_FRONT;
  if (s < 0.2)
    return fabs(q) > 0.45 ? (left ? FB_REGION_REAR_L : FB_REGION_REAR_R) : FB_REGION_REAR;
  if (h > 0.75) return FB_REGION_ROOF;
  if (fabs(q) > 0.8)
    return h < 0.35 ? (left ? FB_REGION_SILL_L : FB_REGION_SILL_R)
                    : (left ? FB_REGION_SIDE_L : FB_REGION_SIDE_R);
  if (h < 0.3) return FB_REGION_FLOOR;
  return s > 0.55 ? FB_REGION_DASH : FB_REGION_BULKHEAD;
}

const char *fb_modal_region_name(int region, int both_sides) {
  static const char *one[FB_REGION_COUNT] = {
      "roof",        "floor",         "sill L",        "sill R",  "door ring L",
      "door ring R", "firewall/dash", "rear bulkhead", "front L", "front R",
      "front end",   "rear L",        "rear R",        "rear end"};
  static const char *pair[FB_REGION_COUNT] = {
      "roof",       "floor",         "sills",         "sills",       "door rings",
      "door rings", "firewall/dash", "rear bulkhead", "front sides", "front sides",
      "front end",  "rear sides",    "rear sides",    "rear end"};
  if (region < 0 || region >= FB_REGION_COUNT) return "?";
  return both_sides ? pair[region] : one[region];
}

int fb_desc_region_mirror(int region) {
  static const int side[FB_REGION_COUNT] = {
      FB_REGION_ROOF,   FB_REGION_FLOOR,  FB_REGION_SILL_R,   FB_REGION_SILL_L,  FB_REGION_SIDE_R,
      FB_REGION_SIDE_L, FB_REGION_DASH,   FB_REGION_BULKHEAD, FB_REGION_FRONT_R, FB_REGION_FRONT_L,
      FB_REGION_FRONT,  FB_REGION_REAR_R, FB_REGION_REAR_L,   FB_REGION_REAR};
  return region >= 0 && region < FB_REGION_COUNT ? side[region] : region;
}

/* Slices and regions from the bounding box. */
static void fb_desc_place(const fbModal *m, fbDescGeom *g) {
  for (int d = 0; d < 3; d++)
    g->lo[d] = HUGE_VAL, g->hi[d] = -HUGE_VAL;
  for (size_t k = 0; k < g->n; k++)
    for (int d = 0; d < 3; d++)
      g->lo[d] = fmin(g->lo[d], m->xyz[3 * k + d]), g->hi[d] = fmax(g->hi[d], m->xyz[3 * k + d]);
  double len[3], ymid = 0.5 * (g->lo[1] + g->hi[1]);
  for (int d = 0; d < 3; d++)
    len[d] = g->hi[d] - g->lo[d] > 0 && isfinite(g->hi[d] - g->lo[d]) ? g->hi[d] - g->lo[d] : 1.0;
  for (size_t k = 0; k < g->n; k++) {
    const double *p = &m->xyz[3 * k];
    double s = (p[0] - g->lo[0]) / len[0], f = s * FB_DESC_NSLICE;
    g->slice[k] = !(f >= 0) ? 0 : f >= FB_DESC_NSLICE ? FB_DESC_NSLICE - 1 : (int)f; /* NaN: 0 */
    g->region[k] = (unsigned char)fb_desc_region_of(s, (p[2] - g->lo[2]) / len[2],
                                                    2.0 * (p[1] - ymid) / len[1]);
  }
}

int fb_desc_geom_make(const fbModal *m, const double *mass, const double *rot, fbDescGeom *g) {
  memset(g, 0, sizeof *g);
  size_t n = m->nnode, nb = n ? n : 1;
  g->n = n;
  g->mass = malloc(nb * sizeof *g->mass), g->rot = malloc(nb * sizeof *g->rot);
  g->slice = malloc(nb * sizeof *g->slice), g->mirror = malloc(nb * sizeof *g->mirror);
  g->region = malloc(nb);
  if (!g->mass || !g->rot || !g->slice || !g->mirror || !g->region ||
      fb_desc_mirror(m, g->mirror)) {
    fb_desc_geom_free(g);
    return -1;
  }
  fb_desc_place(m, g);
  double size2 = 0;
  for (int d = 0; d < 3; d++)
    size2 += pow(g->hi[d] - g->lo[d], 2);
  for (size_t k = 0; k < n; k++) {
    g->mass[k] = mass ? mass[k] : 1.0;
    g->rot[k] = rot ? rot[k] : size2 / 2500.0;
  }
  return 0;
}

void fb_desc_geom_free(fbDescGeom *g) {
  free(g->mass), free(g->rot), free(g->slice), free(g->mirror), free(g->region);
  memset(g, 0, sizeof *g);
}
