/* Road feature "ramp": the road rises (or falls) linearly by a height over a length and
 * stays there. */
#include "road_internal.h"

typedef struct frRoadRamp {
  double x;      /* start [m] */
  double length; /* [m] */
  double height; /* height change [m] */
} frRoadRamp;

static size_t fr_ramp_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)y, (void)x0, (void)x1;
  const frRoadRamp *p = f->content;
  if (!out) return 2;
  if (cap < 2) return 0;
  out[0] = p->x;
  out[1] = p->x + p->length;
  return 2;
}

static double fr_ramp_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y, (void)track;
  const frRoadRamp *p = f->content;
  if (x <= p->x) return 0.0;
  if (x >= p->x + p->length) return p->height;
  return p->height * (x - p->x) / p->length;
}

static int fr_ramp_position(const frRoadFeatureSpec *f, double *x) {
  *x = ((const frRoadRamp *)f->content)->x;
  return 1;
}

static frStatus fr_ramp_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frRoadRamp *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  frStatus st;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &p->x, err))) return st;
  if ((st = fr_cfg_real(c, "length", FR_REQUIRED, FR_BOUND_RANGE(0.001, 1e4), &p->length, err)))
    return st;
  return fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-10.0, 10.0), &p->height, err);
}

const frRoadFeatureOps fr_road_ramp_ops = {.name = "ramp",
                                           .read = fr_ramp_read,
                                           .height = fr_ramp_height,
                                           .breaks = fr_ramp_breaks,
                                           .position = fr_ramp_position};
