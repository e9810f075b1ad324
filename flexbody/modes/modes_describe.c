/* A short description of a mode from its shape: local (motion concentrated at a few nodes) or
 * global, and for global modes torsion, vertical or lateral bending from the symmetric and
 * antisymmetric parts about the body's x-z plane (nodes paired with their mirror y -> -y). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/modes.h"

static int fb_dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x < y) - (x > y); /* descending */
}

/* Index of the mirror node of k (same x, z, opposite y), or -1. */
static long fb_mirror(const fbModal *m, size_t k) {
  const double *p = &m->xyz[3 * k];
  for (size_t i = 0; i < m->nnode; i++) {
    const double *q = &m->xyz[3 * i];
    if (fabs(q[0] - p[0]) < 1e-4 && fabs(q[1] + p[1]) < 1e-4 && fabs(q[2] - p[2]) < 1e-4)
      return (long)i;
  }
  return -1;
}

void fb_modal_describe(const fbModal *m, size_t mode, char *buf, size_t size) {
  if (m->desc && m->desc[mode][0]) { /* from the shapes at every node, before a cut */
    snprintf(buf, size, "%s", m->desc[mode]);
    return;
  }
  if (mode < m->nrigid) {
    snprintf(buf, size, "rigid body");
    return;
  }
  if (mode >= m->nrigid + m->nmode - m->nresidual) {
    snprintf(buf, size, "residual");
    return;
  }
  size_t n = m->nnode;
  double *e = malloc((n + 1) * sizeof *e), tot = 0, emax = 0;
  size_t kmax = 0;
  if (!e) {
    snprintf(buf, size, "elastic");
    return;
  }
  for (size_t k = 0; k < n; k++) {
    double s = 0;
    for (int d = 0; d < 3; d++)
      s += pow(fb_modal_phi(m, mode, k, d), 2);
    e[k] = s;
    tot += s;
    if (s > emax) emax = s, kmax = k;
  }
  /* local: the top 5 % of nodes carry more than half the motion */
  double top = 0;
  size_t ntop = n / 20 > 0 ? n / 20 : 1;
  qsort(e, n, sizeof *e, fb_dcmp);
  for (size_t k = 0; k < ntop; k++)
    top += e[k];
  free(e);
  if (tot > 0 && top > 0.5 * tot && n >= 40) {
    snprintf(buf, size, "local (node %d)", m->node_id[kmax]);
    return;
  }
  double sym_w = 0, sym_u = 0, sym_v = 0, anti_w = 0, anti_v = 0, anti_u = 0;
  for (size_t k = 0; k < n; k++) {
    double y = m->xyz[3 * k + 1];
    double u = fb_modal_phi(m, mode, k, 0), v = fb_modal_phi(m, mode, k, 1);
    double w = fb_modal_phi(m, mode, k, 2);
    if (fabs(y) < 1e-4) { /* on the plane: u, w symmetric, v antisymmetric */
      sym_u += u * u, sym_w += w * w, anti_v += v * v;
      continue;
    }
    if (y < 0) continue;
    long r = fb_mirror(m, k);
    if (r < 0) continue;
    double ur = fb_modal_phi(m, mode, (size_t)r, 0), vr = fb_modal_phi(m, mode, (size_t)r, 1);
    double wr = fb_modal_phi(m, mode, (size_t)r, 2);
    sym_u += pow(u + ur, 2) / 2, anti_u += pow(u - ur, 2) / 2;
    sym_v += pow(v - vr, 2) / 2, anti_v += pow(v + vr, 2) / 2;
    sym_w += pow(w + wr, 2) / 2, anti_w += pow(w - wr, 2) / 2;
  }
  /* a mode of rotations only (e.g. a straight beam's torsion): compare with the rotations
   * times the body's size squared */
  double rx = 0, ryz = 0, lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (size_t k = 0; k < n; k++) {
    rx += pow(fb_modal_phi(m, mode, k, 3), 2);
    ryz += pow(fb_modal_phi(m, mode, k, 4), 2) + pow(fb_modal_phi(m, mode, k, 5), 2);
    for (int d = 0; d < 3; d++)
      lo[d] = fmin(lo[d], m->xyz[3 * k + d]), hi[d] = fmax(hi[d], m->xyz[3 * k + d]);
  }
  double L2 = pow(hi[0] - lo[0], 2) + pow(hi[1] - lo[1], 2) + pow(hi[2] - lo[2], 2);
  if (tot < 1e-3 * (rx + ryz) * L2) {
    snprintf(buf, size, rx >= ryz ? "torsion" : "rotation");
    return;
  }
  double sym = sym_u + sym_v + sym_w, anti = anti_u + anti_v + anti_w;
  if (anti > sym) {
    snprintf(buf, size, anti_w >= anti_v ? "torsion" : "lateral bending");
  } else {
    if (sym_w >= sym_u && sym_w >= sym_v)
      snprintf(buf, size, "vertical bending");
    else if (sym_v >= sym_u)
      snprintf(buf, size, "breathing (lateral)");
    else
      snprintf(buf, size, "longitudinal");
  }
}

void fb_modal_describe_keep(fbModal *m) {
  size_t nt = m->nrigid + m->nmode;
  for (size_t j = 0; j < nt; j++)
    m->desc[j][0] = '\0';
  for (size_t j = 0; j < nt; j++) {
    char d[FB_MODAL_DESC_MAX];
    fb_modal_describe(m, j, d, sizeof d);
    memcpy(m->desc[j], d, sizeof d);
  }
}
