/* The obstacles' closed forms: the footprint a road line crosses (two slabs for a box and a
 * cylinder; the crossings of the point pairs for a hull) and the top of the solid on a
 * vertical: a box's height, a cylinder's z + sqrt(r^2 - d^2), a hull's lowest upper-face
 * plane (the upper hull is the lower envelope of the planes through three points with every
 * point on or below). */
#include <math.h>
#include <stdlib.h>

#include "road_obstacle.h"

#define FR_SPAN_EPS 1e-12 /* footprint tolerance [m] */

/* The x where |k x + m| <= h intersected into [*lo, *hi]: 0 if that is empty. */
static int fr_slab(double k, double m, double h, double *lo, double *hi) {
  if (fabs(k) < 1e-15) return fabs(m) <= h + FR_SPAN_EPS;
  double a = (-h - m) / k, b = (h - m) / k;
  if (a > b) {
    double t = a;
    a = b, b = t;
  }
  if (a > *lo) *lo = a;
  if (b < *hi) *hi = b;
  return *lo <= *hi;
}

/* A hull's footprint on the line y: the range of the crossings of its point pairs (a point on
 * the line is its own crossing). */
static int fr_hull_span(const frRoadObstacle *o, double y, double *lo, double *hi) {
  int any = 0;
  *lo = 1e300, *hi = -1e300;
  for (size_t i = 0; i < o->np; i++)
    for (size_t j = i; j < o->np; j++) {
      const double *p = o->p[i], *q = o->p[j];
      double x;
      if (p[1] == y)
        x = p[0];
      else if (q[1] == y || (p[1] - y) * (q[1] - y) > 0.0)
        continue; /* q's own pair counts it; or both on one side */
      else
        x = p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
      *lo = fmin(*lo, x), *hi = fmax(*hi, x);
      any = 1;
    }
  return any;
}

int fr_obstacle_span(const frRoadObstacle *o, double y, double *lo, double *hi) {
  double ky = y - o->y;
  *lo = -1e300, *hi = 1e300;
  if (o->shape == FR_OBSTACLE_HULL) return fr_hull_span(o, y, lo, hi);
  /* along the length (box) or across the axis (cylinder): c x + m1; the other: -s x + m2 */
  double m1 = -o->x * o->c + ky * o->s, m2 = o->x * o->s + ky * o->c;
  if (o->shape == FR_OBSTACLE_BOX)
    return fr_slab(o->c, m1, 0.5 * o->length, lo, hi) && fr_slab(-o->s, m2, 0.5 * o->width, lo, hi);
  /* a cylinder: where its top is above the road */
  double r = o->radius;
  if (o->z < 0.0) r = o->z > -o->radius ? sqrt(o->radius * o->radius - o->z * o->z) : 0.0;
  return r > 0.0 && fr_slab(o->c, m1, r, lo, hi) && fr_slab(-o->s, m2, 0.5 * o->length, lo, hi);
}

double fr_obstacle_top_exact(const frRoadObstacle *o, double x, double y, int *hit) {
  double dx = x - o->x, dy = y - o->y;
  double u = dx * o->c + dy * o->s, v = -dx * o->s + dy * o->c, lo, hi;
  *hit = 0;
  if (o->shape == FR_OBSTACLE_BOX) {
    if (fabs(u) > 0.5 * o->length + FR_SPAN_EPS || fabs(v) > 0.5 * o->width + FR_SPAN_EPS)
      return 0.0;
    *hit = 1;
    return o->height;
  }
  if (o->shape == FR_OBSTACLE_CYLINDER) { /* u across the axis, v along it */
    if (fabs(u) > o->radius || fabs(v) > 0.5 * o->length + FR_SPAN_EPS) return 0.0;
    *hit = 1;
    return o->z + sqrt(o->radius * o->radius - u * u);
  }
  if (!fr_hull_span(o, y, &lo, &hi) || x < lo - FR_SPAN_EPS || x > hi + FR_SPAN_EPS) return 0.0;
  double top = 1e300;
  for (size_t i = 0; i < o->nplane; i++) {
    double z = o->plane[i][0] * x + o->plane[i][1] * y + o->plane[i][2];
    top = z < top ? z : top;
  }
  *hit = 1;
  return top;
}

/* The plane through points i, j, k as z = a x + b y + c, if it is not vertical and every
 * point lies on or below it: 1. */
static int fr_hull_plane(const frRoadObstacle *o, size_t i, size_t j, size_t k, double tol,
                         double pl[3]) {
  const double *p = o->p[i], *q = o->p[j], *r = o->p[k];
  double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
  double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
  double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                 e1[0] * e2[1] - e1[1] * e2[0]};
  double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(fabs(n[2]) > 1e-9 * nn)) return 0;
  pl[0] = -n[0] / n[2], pl[1] = -n[1] / n[2];
  pl[2] = p[2] - pl[0] * p[0] - pl[1] * p[1];
  for (size_t m = 0; m < o->np; m++)
    if (o->p[m][2] > pl[0] * o->p[m][0] + pl[1] * o->p[m][1] + pl[2] + tol) return 0;
  return 1;
}

/* 1 if the points span a volume: one lies off the plane of some three. */
static int fr_hull_solid(const frRoadObstacle *o, double tol) {
  for (size_t i = 0; i < o->np; i++)
    for (size_t j = i + 1; j < o->np; j++)
      for (size_t k = j + 1; k < o->np; k++) {
        const double *p = o->p[i], *q = o->p[j], *r = o->p[k];
        double e1[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        double e2[3] = {r[0] - p[0], r[1] - p[1], r[2] - p[2]};
        double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                       e1[0] * e2[1] - e1[1] * e2[0]};
        double nn = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (nn < tol * tol) continue;
        for (size_t m = 0; m < o->np; m++) {
          double d =
              (o->p[m][0] - p[0]) * n[0] + (o->p[m][1] - p[1]) * n[1] + (o->p[m][2] - p[2]) * n[2];
          if (fabs(d) > tol * nn) return 1;
        }
      }
  return 0;
}

int fr_obstacle_hull_prepare(frRoadObstacle *o) {
  double ext = 0.0;
  o->centre[0] = o->centre[1] = o->centre[2] = 0.0;
  o->zmin = 1e300, o->zmax = -1e300;
  for (size_t m = 0; m < o->np; m++) {
    for (int k = 0; k < 3; k++) {
      o->centre[k] += o->p[m][k] / (double)o->np;
      ext = fmax(ext, fabs(o->p[m][k]));
    }
    o->zmin = fmin(o->zmin, o->p[m][2]), o->zmax = fmax(o->zmax, o->p[m][2]);
  }
  double tol = 1e-12 * (1.0 + ext);
  if (!fr_hull_solid(o, 1e-9 * (1.0 + ext))) return -1;
  size_t cap = o->np * (o->np - 1) * (o->np - 2) / 6;
  o->plane = malloc(cap * sizeof *o->plane);
  if (!o->plane) return 0;
  o->nplane = 0;
  for (size_t i = 0; i < o->np; i++)
    for (size_t j = i + 1; j < o->np; j++)
      for (size_t k = j + 1; k < o->np; k++)
        if (fr_hull_plane(o, i, j, k, tol, o->plane[o->nplane])) o->nplane++;
  return 1;
}
