/* Road feature "obstacle": a convex solid on the road, `shape: box` (x, y, yaw_deg, length,
 * width, height: a cleat at any angle and lateral extent), `shape: cylinder` (x, y, yaw_deg of
 * the axis to y, radius, length, z of the axis: a log, or a round kerb with its axis below
 * the road), `shape: hull` (points: the convex hull of [x, y, z] points). Its height on a road
 * line is the top of the solid above the road there (`method: exact`, the closed form, or
 * `ccd`, libccd's GJK/MPR probe: the default for a hull); the line's breaks resolve the walls
 * with FR_OBSTACLE_EDGE ramps, a cylinder's top with FR_ROAD_CHORDS chords (equal angles), a
 * hull's faces
 * at every crossing of its point pairs (exact: the top is linear between them). */
#include <math.h>
#include <stdlib.h>

#include "flexbody/fb_math.h"
#include "road_internal.h"
#include "road_obstacle.h"

/* The solid's top above the road at (x, y) by the obstacle's method (0 off the solid). */
static double fr_obstacle_top(const frRoadObstacle *o, double x, double y) {
  int hit;
  double top = o->method == FR_OBSTACLE_CCD ? fr_obstacle_top_ccd(o, x, y, &hit)
                                            : fr_obstacle_top_exact(o, x, y, &hit);
  return hit && top > 0.0 ? top : 0.0;
}

/* The top on the line y, its walls at the footprint's ends [lo, hi] made ramps of
 * FR_OBSTACLE_EDGE across them (to the top at the ramp's inner end): continuous in x. */
static double fr_obstacle_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  const frRoadObstacle *o = f->content;
  double lo, hi, e = 0.5 * FR_OBSTACLE_EDGE;
  if (!fr_obstacle_span(o, y, &lo, &hi) || hi - lo <= 2.0 * e) return 0.0;
  if (x <= lo - e || x >= hi + e) return 0.0;
  if (x < lo + e) return fr_obstacle_top(o, lo + e, y) * (x - (lo - e)) / (2.0 * e);
  if (x > hi - e) return fr_obstacle_top(o, hi - e, y) * ((hi + e) - x) / (2.0 * e);
  return fr_obstacle_top(o, x, y);
}

static size_t fr_obstacle_breaks_need(const frRoadObstacle *o) {
  if (o->shape == FR_OBSTACLE_BOX) return 4;
  if (o->shape == FR_OBSTACLE_CYLINDER) return FR_ROAD_CHORDS + 3;
  return o->np * (o->np + 1) / 2 + 4;
}

/* A hull's pair crossings of the line y inside (lo, hi) into out: the count. */
static size_t fr_hull_crossings(const frRoadObstacle *o, double y, double lo, double hi,
                                double *out) {
  size_t n = 0;
  for (size_t i = 0; i < o->np; i++)
    for (size_t j = i + 1; j < o->np; j++) {
      const double *p = o->p[i], *q = o->p[j];
      if ((p[1] - y) * (q[1] - y) > 0.0 || p[1] == q[1]) continue;
      double x = p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]);
      if (x > lo && x < hi) out[n++] = x;
    }
  for (size_t i = 0; i < o->np; i++)
    if (o->p[i][1] == y && o->p[i][0] > lo && o->p[i][0] < hi) out[n++] = o->p[i][0];
  return n;
}

/* A cylinder's chords on the line y over [a, b]: equal steps of the angle about the axis of
 * the section's circle (d = r sin theta across the axis, linear in x), so the steep sides of
 * a resting log are resolved as finely as its crown. */
static void fr_cylinder_chords(const frRoadObstacle *o, double y, double a, double b, double *out) {
  double m = -o->x * o->c + (y - o->y) * o->s; /* d = c x + m */
  double da = o->c * a + m, db = o->c * b + m, r = o->radius;
  double ta = asin(fmax(-1.0, fmin(1.0, da / r))), tb = asin(fmax(-1.0, fmin(1.0, db / r)));
  for (size_t i = 0; i <= FR_ROAD_CHORDS; i++) {
    double t = ta + (tb - ta) * (double)i / FR_ROAD_CHORDS;
    out[i] = (r * sin(t) - m) / o->c;
  }
  out[0] = a, out[FR_ROAD_CHORDS] = b;
}

static size_t fr_obstacle_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                                 double *out, size_t cap) {
  (void)x0, (void)x1;
  const frRoadObstacle *o = f->content;
  size_t need = fr_obstacle_breaks_need(o), n = 0;
  double lo, hi, e = 0.5 * FR_OBSTACLE_EDGE;
  if (!out) return need;
  if (cap < need || !fr_obstacle_span(o, y, &lo, &hi) || hi - lo <= 2.0 * e) return 0;
  out[n++] = lo - e, out[n++] = hi + e; /* the walls: from the road outside to the top inside */
  if (o->shape == FR_OBSTACLE_CYLINDER && fabs(o->c) > 1e-9) {
    fr_cylinder_chords(o, y, lo + e, hi - e, out + n);
    return n + FR_ROAD_CHORDS + 1;
  }
  out[n++] = lo + e, out[n++] = hi - e;
  if (o->shape == FR_OBSTACLE_HULL) n += fr_hull_crossings(o, y, lo + e, hi - e, out + n);
  return n;
}

static int fr_obstacle_position(const frRoadFeatureSpec *f, double *x) {
  const frRoadObstacle *o = f->content;
  *x = o->shape == FR_OBSTACLE_HULL ? o->centre[0] : o->x;
  return 1;
}

static void fr_obstacle_free(void *content) {
  frRoadObstacle *o = content;
  if (o) free(o->plane);
  free(o);
}

/* The keys of a box or a cylinder (after x, y, yaw_deg). */
static frStatus fr_obstacle_solid_read(frCfg c, frRoadObstacle *o, frError *err) {
  frStatus st;
  frBound len = FR_BOUND_RANGE(1e-3, 100.0);
  if ((st = fr_cfg_real(c, "length", FR_REQUIRED, len, &o->length, err))) return st;
  if (o->shape == FR_OBSTACLE_BOX) {
    if ((st = fr_cfg_real(c, "width", FR_REQUIRED, len, &o->width, err)) ||
        (st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(0.0, 2.0), &o->height, err)))
      return st;
    o->centre[0] = o->x, o->centre[1] = o->y, o->centre[2] = 0.5 * o->height;
    o->zmin = 0.0, o->zmax = o->height;
    return FR_OK;
  }
  if ((st = fr_cfg_real(c, "radius", FR_REQUIRED, FR_BOUND_RANGE(1e-3, 5.0), &o->radius, err)))
    return st;
  o->z = o->radius; /* resting on the road */
  if ((st = fr_cfg_real(c, "z", FR_OPTIONAL, FR_BOUND_RANGE(-5.0, 5.0), &o->z, err))) return st;
  if (o->z <= -o->radius)
    return fr_cfg_error(c, "z", err,
                        "expected a value > -radius = %g m (the top above the "
                        "road), found %g",
                        -o->radius, o->z);
  o->centre[0] = o->x, o->centre[1] = o->y, o->centre[2] = o->z;
  o->zmin = o->z - o->radius, o->zmax = o->z + o->radius;
  return FR_OK;
}

static frStatus fr_obstacle_hull_read(frCfg c, frRoadObstacle *o, frError *err) {
  double pts[FR_HULL_POINTS_MAX * 3];
  size_t n = 0;
  frStatus st = fr_cfg_table(c, "points", FR_REQUIRED, 3, FR_HULL_POINTS_MAX, pts, &n, err);
  if (st != FR_OK) return st;
  if (n < 4)
    return fr_cfg_error(c, "points", err, "expected at least 4 points [x, y, z], found %zu", n);
  o->np = n;
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++)
      o->p[i][k] = pts[3 * i + (size_t)k];
  int ok = fr_obstacle_hull_prepare(o);
  if (ok == 0) return fr_error_set(err, FR_ERR_NOMEM, "road obstacle: out of memory");
  if (ok < 0)
    return fr_cfg_error(c, "points", err,
                        "expected points spanning a volume, found %zu on "
                        "one plane",
                        n);
  if (o->zmax <= 0.0)
    return fr_cfg_error(c, "points", err,
                        "expected a point above the road (z > 0), found "
                        "the highest at z = %g m",
                        o->zmax);
  return FR_OK;
}

static frStatus fr_obstacle_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const shapes[] = {"box", "cylinder", "hull", NULL};
  static const char *const methods[] = {"exact", "ccd", NULL};
  frRoadObstacle *o = fr_road_content_new(f, sizeof *o, err);
  if (!o) return FR_ERR_NOMEM;
  frStatus st;
  double yaw_deg = 0.0;
  if ((st = fr_cfg_choice(c, "shape", FR_REQUIRED, shapes, &o->shape, err))) return st;
  o->method = o->shape == FR_OBSTACLE_HULL ? FR_OBSTACLE_CCD : FR_OBSTACLE_EXACT;
  if ((st = fr_cfg_choice(c, "method", FR_OPTIONAL, methods, &o->method, err))) return st;
  if (o->shape == FR_OBSTACLE_HULL) return fr_obstacle_hull_read(c, o, err);
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &o->x, err)) ||
      (st = fr_cfg_real(c, "y", FR_OPTIONAL, FR_BOUND_ANY, &o->y, err)) ||
      (st = fr_cfg_real(c, "yaw_deg", FR_OPTIONAL, FR_BOUND_RANGE(-90.0, 90.0), &yaw_deg, err)))
    return st;
  o->yaw = yaw_deg * FB_DEG, o->c = cos(o->yaw), o->s = sin(o->yaw);
  return fr_obstacle_solid_read(c, o, err);
}

const frRoadFeatureOps fr_road_obstacle_ops = {.name = "obstacle",
                                               .read = fr_obstacle_read,
                                               .height = fr_obstacle_height,
                                               .breaks = fr_obstacle_breaks,
                                               .position = fr_obstacle_position,
                                               .free = fr_obstacle_free};
