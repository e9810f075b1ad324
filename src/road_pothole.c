/* Road feature "pothole": a trapezoidal hole of given depth, length along the track and edge
 * ramp length, over a lateral extent. */
#include "vehicle_internal.h"

/* p: 0 x of the start [m], 1 length [m], 2 depth [m], 3 edge ramp [m], 4 y_min, 5 y_max [m] */
static size_t fr_pothole_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                                double *out, size_t cap) {
  (void)x0, (void)x1;
  if (!out) return 4;
  if (cap < 4 || y < f->p[4] || y > f->p[5]) return 0;
  out[0] = f->p[0];
  out[1] = f->p[0] + f->p[3];
  out[2] = f->p[0] + f->p[1] - f->p[3];
  out[3] = f->p[0] + f->p[1];
  return 4;
}

static double fr_pothole_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  if (y < f->p[4] || y > f->p[5]) return 0.0;
  double s = x - f->p[0], len = f->p[1], e = f->p[3];
  if (s <= 0.0 || s >= len) return 0.0;
  double d = s < len - s ? s : len - s;
  return d >= e ? -f->p[2] : -f->p[2] * d / e;
}

static frStatus fr_pothole_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frStatus st;
  f->p[3] = 0.01, f->p[4] = -1e9, f->p[5] = 1e9;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &f->p[0], err))) return st;
  if ((st = fr_cfg_real(c, "length", FR_REQUIRED, FR_BOUND_RANGE(0.01, 100.0), &f->p[1], err)))
    return st;
  if ((st = fr_cfg_real(c, "depth", FR_REQUIRED, FR_BOUND_RANGE(0.0, 1.0), &f->p[2], err)))
    return st;
  if ((st = fr_cfg_real(c, "edge", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 10.0), &f->p[3], err)))
    return st;
  if (2.0 * f->p[3] > f->p[1])
    return fr_cfg_error(c, "edge", err, "expected at most length/2 = %g m, found %g",
                        0.5 * f->p[1], f->p[3]);
  if ((st = fr_cfg_real(c, "y_min", FR_OPTIONAL, FR_BOUND_ANY, &f->p[4], err)) ||
      (st = fr_cfg_real(c, "y_max", FR_OPTIONAL, FR_BOUND_ANY, &f->p[5], err)))
    return st;
  if (!(f->p[5] > f->p[4]))
    return fr_cfg_error(c, "y_max", err, "expected a value > y_min = %g, found %g", f->p[4],
                        f->p[5]);
  return FR_OK;
}

const frRoadFeatureOps fr_road_pothole_ops = {"pothole", fr_pothole_breaks, fr_pothole_height,
                                              fr_pothole_load};
