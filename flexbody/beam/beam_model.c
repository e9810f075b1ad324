/* The 1-D beam model: validation of physical consistency, the section EI(x), m(x), break
 * points for meshes and members, rigid-body properties, the road impulse and RMSI. */
#include <math.h>
#include <stdlib.h>

#include "beam_internal.h"
#include "flexbody/fb_signal.h"

static fbStatus fb_beam_validate_regions(const fbBeamModel *m, fbError *err) {
  for (size_t i = 0; i < m->nregion; i++) {
    const fbBeamRegion *r = &m->region[i];
    if (!(r->x_a >= 0.0 && r->x_b <= m->L && r->x_a < r->x_b))
      return fb_error_set(err, FB_ERR_INPUT,
                          "region %zu: expected 0 <= x_a < x_b <= L = %g m, found [%g, %g]", i,
                          m->L, r->x_a, r->x_b);
    if (!(m->EI + r->d_EI > 0.0) || !(m->m + r->d_m > 0.0))
      return fb_error_set(err, FB_ERR_INPUT,
                          "region %zu: expected EI + d_EI > 0 and m + d_m > 0, found %g, %g", i,
                          m->EI + r->d_EI, m->m + r->d_m);
    for (size_t j = 0; j < i; j++) {
      const fbBeamRegion *q = &m->region[j];
      if (r->x_a < q->x_b && q->x_a < r->x_b)
        return fb_error_set(err, FB_ERR_INPUT,
                            "region %zu: expected no overlap, found [%g, %g] overlapping "
                            "region %zu [%g, %g]",
                            i, r->x_a, r->x_b, j, q->x_a, q->x_b);
    }
  }
  return FB_OK;
}

fbStatus fb_beam_validate(const fbBeamModel *m, fbError *err) {
  if (!(m->L > 0.0) || !isfinite(m->L))
    return fb_error_set(err, FB_ERR_INPUT, "L: expected > 0, found %g", m->L);
  if (!(m->EI > 0.0) || !isfinite(m->EI))
    return fb_error_set(err, FB_ERR_INPUT, "EI: expected > 0, found %g", m->EI);
  if (!(m->m > 0.0) || !isfinite(m->m))
    return fb_error_set(err, FB_ERR_INPUT, "m: expected > 0, found %g", m->m);
  if (m->nregion > FB_BEAM_MAX_REGIONS || m->nsupport > FB_BEAM_MAX_SUPPORTS ||
      m->npoint > FB_BEAM_MAX_POINTS)
    return fb_error_set(err, FB_ERR_INPUT, "too many regions, supports or points");
  fbStatus s = fb_beam_validate_regions(m, err);
  if (s) return s;
  for (size_t i = 0; i < m->nsupport; i++) {
    const fbBeamSupport *p = &m->support[i];
    if (!(p->x >= 0.0 && p->x <= m->L))
      return fb_error_set(err, FB_ERR_INPUT, "support %zu: x: expected in [0, %g], found %g", i,
                          m->L, p->x);
    if (!(p->k_s > 0.0 && p->m_u > 0.0 && p->k_t > 0.0 && p->c_s >= 0.0 && p->c_t >= 0.0))
      return fb_error_set(err, FB_ERR_INPUT,
                          "support %zu: expected k_s, m_u, k_t > 0 and c_s, c_t >= 0", i);
  }
  for (size_t i = 0; i < m->npoint; i++)
    if (!(m->point_x[i] >= 0.0 && m->point_x[i] <= m->L))
      return fb_error_set(err, FB_ERR_INPUT, "point %zu: expected in [0, %g], found %g", i, m->L,
                          m->point_x[i]);
  for (int i = 0; i < 3; i++)
    if (!(m->zeta[i] >= 0.0 && m->zeta[i] <= 10.0))
      return fb_error_set(err, FB_ERR_INPUT, "zeta %d: expected in [0, 10], found %g", i,
                          m->zeta[i]);
  return FB_OK;
}

double fb_beam_zeta(const fbBeamModel *m, double omega) {
  double f = omega / (2.0 * FB_PI);
  return f < 100.0 ? m->zeta[0] : f < 1000.0 ? m->zeta[1] : m->zeta[2];
}

void fb_beam_section(const fbBeamModel *m, double x, double *EI, double *mass) {
  double ei = m->EI, mm = m->m;
  for (size_t i = 0; i < m->nregion; i++) {
    const fbBeamRegion *r = &m->region[i];
    if (x >= r->x_a && x < r->x_b) {
      ei += r->d_EI;
      mm += r->d_m;
    }
  }
  if (EI) *EI = ei;
  if (mass) *mass = mm;
}

static int fb_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

size_t fb_beam_breaks(const fbBeamModel *m, int with_supports, int with_points, double *x,
                      size_t max) {
  double tmp[2 + 2 * FB_BEAM_MAX_REGIONS + FB_BEAM_MAX_SUPPORTS + FB_BEAM_MAX_POINTS];
  size_t n = 0;
  tmp[n++] = 0.0;
  tmp[n++] = m->L;
  for (size_t i = 0; i < m->nregion; i++) {
    tmp[n++] = m->region[i].x_a;
    tmp[n++] = m->region[i].x_b;
  }
  if (with_supports)
    for (size_t i = 0; i < m->nsupport; i++)
      tmp[n++] = m->support[i].x;
  if (with_points)
    for (size_t i = 0; i < m->npoint; i++)
      tmp[n++] = m->point_x[i];
  qsort(tmp, n, sizeof tmp[0], fb_cmp_double);
  /* Points closer than 1e-9 L are one point. */
  size_t k = 0;
  for (size_t i = 0; i < n && k < max; i++)
    if (k == 0 || tmp[i] - x[k - 1] > 1e-9 * m->L) x[k++] = tmp[i];
  return k;
}

void fb_beam_rigid_props(const fbBeamModel *m, double *mass, double *x_cg, double *inertia) {
  double xb[2 + 2 * FB_BEAM_MAX_REGIONS];
  size_t nb = fb_beam_breaks(m, 0, 0, xb, sizeof xb / sizeof xb[0]);
  double M = 0.0, S = 0.0, J = 0.0; /* moments of order 0, 1, 2 about x = 0 */
  for (size_t i = 0; i + 1 < nb; i++) {
    double a = xb[i], b = xb[i + 1], mu;
    fb_beam_section(m, 0.5 * (a + b), NULL, &mu);
    M += mu * (b - a);
    S += mu * (b * b - a * a) / 2.0;
    J += mu * (b * b * b - a * a * a) / 3.0;
  }
  double xc = S / M;
  if (mass) *mass = M;
  if (x_cg) *x_cg = xc;
  if (inertia) *inertia = J - M * xc * xc;
}

void fb_beam_road(const fbBeamModel *m, const fbBeamRoad *r, size_t i, double t, double *z,
                  double *zdot) {
  double x_front = m->support[0].x;
  for (size_t k = 1; k < m->nsupport; k++)
    if (m->support[k].x < x_front) x_front = m->support[k].x;
  /* Distance travelled past the impulse start by this tire. */
  double s = r->speed * (t - r->t0) - (m->support[i].x - x_front);
  double zz = 0.0, zd = 0.0;
  if (s > 0.0 && s < r->width) {
    double k = 2.0 * FB_PI / r->width;
    zz = 0.5 * r->height * (1.0 - cos(k * s));
    zd = 0.5 * r->height * k * sin(k * s) * r->speed;
  }
  if (z) *z = zz;
  if (zdot) *zdot = zd;
}

void fb_beam_rmsi(const double *a, size_t n, size_t stride, double fs, double window_s, double *out,
                  double *peak, double *mean) {
  double *buf = out ? out : malloc((n ? n : 1) * sizeof *buf);
  double pk = NAN, sum = NAN;
  if (buf && fb_rmsi(a, n, stride, fs, window_s, buf, NULL) == FB_OK)
    fb_rmsi_stats(buf, n, fs, window_s, 0, &pk, &sum);
  if (buf != out) free(buf);
  if (peak) *peak = pk;
  if (mean) *mean = sum;
}

fbStatus fb_beam_validate_road(const fbBeamModel *m, const fbBeamRoad *road, fbError *err) {
  fbStatus s = fb_beam_validate(m, err);
  if (s) return s;
  if (!(road->speed > 0.0) || !(road->width > 0.0) || !(road->t0 >= 0.0) || !m->nsupport)
    return fb_error_set(err, FB_ERR_INPUT,
                        "road: expected speed > 0, width > 0, t0 >= 0 and a support");
  return FB_OK;
}
