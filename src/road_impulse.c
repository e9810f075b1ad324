/* Road feature "impulse": the paper's impulse input, a (1 - cos) pulse of given width and
 * height across both tracks, sampled as 32 chords. */
#include <math.h>

#include "vehicle_internal.h"

#define FR_IMPULSE_CHORDS 32
#define FR_PI 3.14159265358979323846

/* p: 0 x of the start [m], 1 height [m], 2 width [m] */
static size_t fr_impulse_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                                double *out, size_t cap) {
  (void)y, (void)x0, (void)x1;
  if (!out) return FR_IMPULSE_CHORDS + 1;
  if (cap < FR_IMPULSE_CHORDS + 1) return 0;
  for (size_t i = 0; i <= FR_IMPULSE_CHORDS; i++)
    out[i] = f->p[0] + f->p[2] * (double)i / FR_IMPULSE_CHORDS;
  return FR_IMPULSE_CHORDS + 1;
}

static double fr_impulse_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y, (void)track;
  double s = (x - f->p[0]) / f->p[2];
  if (s <= 0.0 || s >= 1.0) return 0.0;
  return 0.5 * f->p[1] * (1.0 - cos(2.0 * FR_PI * s));
}

static frStatus fr_impulse_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frStatus st;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &f->p[0], err))) return st;
  if ((st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-1.0, 1.0), &f->p[1], err)))
    return st;
  return fr_cfg_real(c, "width", FR_REQUIRED, FR_BOUND_RANGE(0.001, 10.0), &f->p[2], err);
}

const frRoadFeatureOps fr_road_impulse_ops = {"impulse", fr_impulse_breaks, fr_impulse_height,
                                              fr_impulse_load};
