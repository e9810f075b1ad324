/* The obstacles' heights from libccd: the solid's support function (box, cylinder, point
 * hull) against a thin vertical probe from z upward; GJK and MPR tell whether they meet,
 * which holds exactly while z is at most the top, so the top is found by bisection on z
 * (to FR_CCD_TOL; fr_ccd_meets says why both). The supports are in units of
 * 1 / FR_CCD_SCALE m. */
#include <ccd/ccd.h>
#include <math.h>

#include "road_obstacle.h"

#define FR_CCD_TOL 1e-12      /* bisection's end [m] */
#define FR_CCD_SCALE 1e4      /* libccd's units per metre */
#define FR_PROBE_RADIUS 1e-11 /* the probe a thin vertical cylinder [m] */

/* The vertical probe: x, y and z in [z0, z1], of radius FR_PROBE_RADIUS (a segment without
 * one, a solid of no volume, makes libccd report meetings millimetres off a flat face). */
typedef struct frProbe {
  double x, y, z0, z1;
} frProbe;

static void fr_probe_support(const void *obj, const ccd_vec3_t *d, ccd_vec3_t *v) {
  const frProbe *p = obj;
  double k = FR_CCD_SCALE, dx = ccdVec3X(d), dy = ccdVec3Y(d), n = sqrt(dx * dx + dy * dy);
  double r = n > 0.0 ? FR_PROBE_RADIUS / n : 0.0;
  ccdVec3Set(v, k * (p->x + r * dx), k * (p->y + r * dy), k * (ccdVec3Z(d) > 0.0 ? p->z1 : p->z0));
}

static void fr_probe_centre(const void *obj, ccd_vec3_t *c) {
  const frProbe *p = obj;
  double k = FR_CCD_SCALE;
  ccdVec3Set(c, k * p->x, k * p->y, k * 0.5 * (p->z0 + p->z1));
}

/* A box: the corner on d's side, in its frame (length along yaw, width across, z up). */
static void fr_box_support(const frRoadObstacle *o, const double d[3], double v[3]) {
  double u = d[0] * o->c + d[1] * o->s, w = -d[0] * o->s + d[1] * o->c;
  double hu = u >= 0.0 ? 0.5 * o->length : -0.5 * o->length;
  double hw = w >= 0.0 ? 0.5 * o->width : -0.5 * o->width;
  v[0] = o->x + hu * o->c - hw * o->s;
  v[1] = o->y + hu * o->s + hw * o->c;
  v[2] = d[2] >= 0.0 ? o->height : 0.0;
}

/* A cylinder: the end on d's side along the axis (-s, c, 0), plus the radius along d's part
 * across the axis. */
static void fr_cylinder_support(const frRoadObstacle *o, const double d[3], double v[3]) {
  double ax[3] = {-o->s, o->c, 0.0};
  double da = d[0] * ax[0] + d[1] * ax[1];
  double q[3] = {d[0] - da * ax[0], d[1] - da * ax[1], d[2]};
  double nq = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  double h = da >= 0.0 ? 0.5 * o->length : -0.5 * o->length;
  double c[3] = {o->x, o->y, o->z};
  for (int k = 0; k < 3; k++)
    v[k] = c[k] + h * ax[k] + (nq > 0.0 ? o->radius * q[k] / nq : 0.0);
}

static void fr_solid_support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out) {
  const frRoadObstacle *o = obj;
  double d[3] = {ccdVec3X(dir), ccdVec3Y(dir), ccdVec3Z(dir)}, v[3];
  if (o->shape == FR_OBSTACLE_BOX)
    fr_box_support(o, d, v);
  else if (o->shape == FR_OBSTACLE_CYLINDER)
    fr_cylinder_support(o, d, v);
  else { /* a hull: its farthest point along d */
    size_t best = 0;
    double bd = -1e300;
    for (size_t i = 0; i < o->np; i++) {
      double t = o->p[i][0] * d[0] + o->p[i][1] * d[1] + o->p[i][2] * d[2];
      if (t > bd) bd = t, best = i;
    }
    v[0] = o->p[best][0], v[1] = o->p[best][1], v[2] = o->p[best][2];
  }
  ccdVec3Set(out, FR_CCD_SCALE * v[0], FR_CCD_SCALE * v[1], FR_CCD_SCALE * v[2]);
}

static void fr_solid_centre(const void *obj, ccd_vec3_t *c) {
  const frRoadObstacle *o = obj;
  double k = FR_CCD_SCALE;
  ccdVec3Set(c, k * o->centre[0], k * o->centre[1], k * o->centre[2]);
}

/* 1 if the vertical meets the solid: GJK (its test relative, to about 1e-8 m) and MPR (to its
 * boundary tolerance) both say so. Along a vertical that meets the solid MPR alone finds the
 * top: GJK stops short of a curved top by 2e-8 m. */
static int fr_ccd_meets(const frRoadObstacle *o, const frProbe *p, const ccd_t *ccd) {
  return ccdGJKIntersect(o, p, ccd) && ccdMPRIntersect(o, p, ccd);
}

double fr_obstacle_top_ccd(const frRoadObstacle *o, double x, double y, int *hit) {
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = fr_solid_support, ccd.support2 = fr_probe_support;
  ccd.center1 = fr_solid_centre, ccd.center2 = fr_probe_centre;
  ccd.max_iterations = 1000;
  ccd.mpr_tolerance = 1e-13 * FR_CCD_SCALE;
  double lo = o->zmin - 1.0, hi = o->zmax + 1.0;
  frProbe p = {x, y, lo, hi};
  *hit = fr_ccd_meets(o, &p, &ccd);
  if (!*hit) return 0.0;
  /* invariant: the probe from lo up meets the solid, the one from hi does not */
  while (hi - lo > FR_CCD_TOL) {
    p.z0 = 0.5 * (lo + hi);
    if (ccdMPRIntersect(o, &p, &ccd))
      lo = p.z0;
    else
      hi = p.z0;
  }
  return 0.5 * (lo + hi);
}
