/* Road feature "impulse": the paper's impulse input, a (1 - cos) pulse of given width and
 * height across both tracks, sampled as FR_ROAD_CHORDS chords (the table's fallback breaks
 * across its extent). */
#include "flexbody/fb_math.h"
#include "road_internal.h"

typedef struct frRoadImpulse {
  double x;      /* start [m] */
  double height; /* [m] */
  double width;  /* [m] */
} frRoadImpulse;

static int fr_impulse_extent(const frRoadFeatureSpec *f, double y, double *x_lo, double *length) {
  (void)y;
  const frRoadImpulse *p = f->content;
  *x_lo = p->x;
  *length = p->width;
  return 1;
}

static double fr_impulse_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y, (void)track;
  const frRoadImpulse *p = f->content;
  double s = (x - p->x) / p->width;
  if (s <= 0.0 || s >= 1.0) return 0.0;
  return 0.5 * p->height * (1.0 - cos(2.0 * FB_PI * s));
}

static frStatus fr_impulse_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frRoadImpulse *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  frStatus st;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &p->x, err))) return st;
  if ((st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-1.0, 1.0), &p->height, err)))
    return st;
  return fr_cfg_real(c, "width", FR_REQUIRED, FR_BOUND_RANGE(0.001, 10.0), &p->width, err);
}

const frRoadFeatureOps fr_road_impulse_ops = {.name = "impulse",
                                              .read = fr_impulse_read,
                                              .height = fr_impulse_height,
                                              .extent = fr_impulse_extent};
