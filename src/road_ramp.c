/* Road feature "ramp": the road rises (or falls) linearly by a height over a length and
 * stays there. */
#include "vehicle_internal.h"

/* p: 0 x of the start [m], 1 length [m], 2 height change [m] */
static size_t fr_ramp_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)y, (void)x0, (void)x1;
  if (!out) return 2;
  if (cap < 2) return 0;
  out[0] = f->p[0];
  out[1] = f->p[0] + f->p[1];
  return 2;
}

static double fr_ramp_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y, (void)track;
  if (x <= f->p[0]) return 0.0;
  if (x >= f->p[0] + f->p[1]) return f->p[2];
  return f->p[2] * (x - f->p[0]) / f->p[1];
}

static frStatus fr_ramp_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frStatus st;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &f->p[0], err))) return st;
  if ((st = fr_cfg_real(c, "length", FR_REQUIRED, FR_BOUND_RANGE(0.001, 1e4), &f->p[1], err)))
    return st;
  return fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-10.0, 10.0), &f->p[2], err);
}

const frRoadFeatureOps fr_road_ramp_ops = {"ramp", fr_ramp_breaks, fr_ramp_height, fr_ramp_load};
