/* Road feature "bar": a cleat across the road, rectangular, trapezoidal or half-round, with
 * height, base width, position, angle to the perpendicular of the track, and lateral extent
 * (a bar may lie under one side only). The profile along a track is piecewise linear: a
 * rectangular bar has 0.1 mm edge ramps, a half-round one 32 chords. */
#include <math.h>

#include "vehicle_internal.h"

#define FR_BAR_EDGE 1e-4   /* edge ramp of a rectangular bar [m] */
#define FR_BAR_CHORDS 32   /* chords of a half-round bar */
#define FR_DEG (3.14159265358979323846 / 180.0)

/* p: 0 x of the centre at y = 0 [m], 1 height [m], 2 base width [m], 3 angle [deg],
 *    4 y_min, 5 y_max [m], 6 top width [m] (trapezoidal) */

static int fr_bar_covers(const frRoadFeatureSpec *f, double y) {
  return y >= f->p[4] && y <= f->p[5];
}

/* Along-track half widths at the base and the top, and the centre on the line y. */
static void fr_bar_geom(const frRoadFeatureSpec *f, double y, double *xc, double *hb, double *ht) {
  double ca = cos(f->p[3] * FR_DEG);
  *xc = f->p[0] + y * tan(f->p[3] * FR_DEG);
  *hb = 0.5 * f->p[2] / ca;
  if (f->shape == 0) *ht = *hb - FR_BAR_EDGE;
  else if (f->shape == 1) *ht = 0.5 * f->p[6] / ca;
  else *ht = 0.0;
}

static size_t fr_bar_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                            double *out, size_t cap) {
  (void)x0, (void)x1;
  size_t need = f->shape == 2 ? FR_BAR_CHORDS + 1 : 4;
  if (!out) return need;
  if (!fr_bar_covers(f, y) || cap < need) return 0;
  double xc, hb, ht;
  fr_bar_geom(f, y, &xc, &hb, &ht);
  if (f->shape == 2) {
    for (size_t i = 0; i <= FR_BAR_CHORDS; i++)
      out[i] = xc - hb + 2.0 * hb * (double)i / FR_BAR_CHORDS;
  } else {
    out[0] = xc - hb, out[1] = xc - ht, out[2] = xc + ht, out[3] = xc + hb;
  }
  return need;
}

static double fr_bar_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  if (!fr_bar_covers(f, y)) return 0.0;
  double xc, hb, ht, h = f->p[1];
  fr_bar_geom(f, y, &xc, &hb, &ht);
  double d = fabs(x - xc);
  if (d >= hb - 1e-12) return 0.0; /* base points, robust to rounding of x */
  if (f->shape == 2) {
    /* circular segment through (+-hb, 0) and (0, h) */
    double r = (hb * hb + h * h) / (2.0 * h);
    return sqrt(r * r - d * d) - (r - h);
  }
  if (d <= ht + 1e-12) return h; /* top points, robust to rounding of x */
  return h * (hb - d) / (hb - ht);
}

static frStatus fr_bar_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const shapes[] = {"rectangular", "trapezoidal", "half_round", NULL};
  frStatus st;
  f->p[3] = 0.0, f->p[4] = -1e9, f->p[5] = 1e9, f->p[6] = 0.0;
  f->shape = 0;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &f->p[0], err))) return st;
  if ((st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-1.0, 1.0), &f->p[1], err)))
    return st;
  if ((st = fr_cfg_real(c, "width", FR_REQUIRED, FR_BOUND_RANGE(0.001, 10.0), &f->p[2], err)))
    return st;
  if ((st = fr_cfg_choice(c, "shape", FR_OPTIONAL, shapes, &f->shape, err))) return st;
  if ((st = fr_cfg_real(c, "angle", FR_OPTIONAL, FR_BOUND_RANGE(-80.0, 80.0), &f->p[3], err)))
    return st;
  if ((st = fr_cfg_real(c, "y_min", FR_OPTIONAL, FR_BOUND_ANY, &f->p[4], err))) return st;
  if ((st = fr_cfg_real(c, "y_max", FR_OPTIONAL, FR_BOUND_ANY, &f->p[5], err))) return st;
  if (f->p[5] <= f->p[4])
    return fr_cfg_error(c, "y_max", err, "expected a value > y_min = %g, found %g", f->p[4],
                        f->p[5]);
  if (f->shape == 1) {
    if ((st = fr_cfg_real(c, "top_width", FR_REQUIRED, FR_BOUND_NONNEG, &f->p[6], err)))
      return st;
    if (f->p[6] >= f->p[2])
      return fr_cfg_error(c, "top_width", err, "expected a value < width = %g m, found %g",
                          f->p[2], f->p[6]);
  }
  if (f->shape == 0 && f->p[2] <= 4 * FR_BAR_EDGE)
    return fr_cfg_error(c, "width", err, "expected > %g m for a rectangular bar, found %g",
                        4 * FR_BAR_EDGE, f->p[2]);
  if (f->shape == 2 && f->p[1] <= 0.0)
    return fr_cfg_error(c, "height", err, "expected > 0 for a half-round bar, found %g", f->p[1]);
  return FR_OK;
}

const frRoadFeatureOps fr_road_bar_ops = {"bar", fr_bar_breaks, fr_bar_height, fr_bar_load};
