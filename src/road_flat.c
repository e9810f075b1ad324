/* Road feature "flat": a level road at a constant height (default 0 m). */
#include "vehicle_internal.h"

/* p[0]: height [m] */
static size_t fr_flat_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)f, (void)y, (void)x0, (void)x1, (void)out, (void)cap;
  return 0;
}

static double fr_flat_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)x, (void)y, (void)track;
  return f->p[0];
}

static frStatus fr_flat_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  f->p[0] = 0.0;
  return fr_cfg_real(c, "height", FR_OPTIONAL, FR_BOUND_RANGE(-10.0, 10.0), &f->p[0], err);
}

const frRoadFeatureOps fr_road_flat_ops = {"flat", fr_flat_breaks, fr_flat_height, fr_flat_load};
