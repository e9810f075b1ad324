/* Road feature "bar": a cleat across the road, rectangular, trapezoidal or half-round, with
 * height, base width, position, angle to the perpendicular of the track, and lateral extent
 * (a bar may lie under one side only). The profile along a track is piecewise linear: a
 * rectangular bar has 0.1 mm edge ramps, a half-round one FR_ROAD_CHORDS chords. */
#include <math.h>

#include "flexbody/fb_math.h"
#include "road_internal.h"

#define FR_BAR_EDGE 1e-4 /* edge ramp of a rectangular bar [m] */

typedef enum { FR_BAR_RECTANGULAR, FR_BAR_TRAPEZOIDAL, FR_BAR_HALF_ROUND } frBarShape;

typedef struct frRoadBar {
  double x;            /* centre at y = 0 [m] */
  double height;       /* [m] */
  double width;        /* base width, across the bar [m] */
  double angle;        /* to the perpendicular of the track [deg] */
  double y_min, y_max; /* lateral extent [m] */
  double top_width;    /* top width, across the bar [m] (trapezoidal) */
  int shape;           /* frBarShape */
} frRoadBar;

static int fr_bar_covers(const frRoadBar *b, double y) { return y >= b->y_min && y <= b->y_max; }

/* Along-track half widths at the base and the top, and the centre on the line y. */
static void fr_bar_geom(const frRoadBar *b, double y, double *xc, double *hb, double *ht) {
  double ca = cos(b->angle * FB_DEG);
  *xc = b->x + y * tan(b->angle * FB_DEG);
  *hb = 0.5 * b->width / ca;
  if (b->shape == FR_BAR_RECTANGULAR)
    *ht = *hb - FR_BAR_EDGE;
  else if (b->shape == FR_BAR_TRAPEZOIDAL)
    *ht = 0.5 * b->top_width / ca;
  else
    *ht = 0.0;
}

static size_t fr_bar_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1, double *out,
                            size_t cap) {
  (void)x0, (void)x1;
  const frRoadBar *b = f->content;
  size_t need = b->shape == FR_BAR_HALF_ROUND ? FR_ROAD_CHORDS + 1 : 4;
  if (!out) return need;
  if (!fr_bar_covers(b, y) || cap < need) return 0;
  double xc, hb, ht;
  fr_bar_geom(b, y, &xc, &hb, &ht);
  if (b->shape == FR_BAR_HALF_ROUND)
    fr_road_chords(xc - hb, 2.0 * hb, FR_ROAD_CHORDS, out);
  else
    out[0] = xc - hb, out[1] = xc - ht, out[2] = xc + ht, out[3] = xc + hb;
  return need;
}

static double fr_bar_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  const frRoadBar *b = f->content;
  if (!fr_bar_covers(b, y)) return 0.0;
  double xc, hb, ht, h = b->height;
  fr_bar_geom(b, y, &xc, &hb, &ht);
  double d = fabs(x - xc);
  if (d >= hb - 1e-12) return 0.0; /* base points, robust to rounding of x */
  if (b->shape == FR_BAR_HALF_ROUND) {
    /* circular segment through (+-hb, 0) and (0, h) */
    double r = (hb * hb + h * h) / (2.0 * h);
    return sqrt(r * r - d * d) - (r - h);
  }
  if (d <= ht + 1e-12) return h; /* top points, robust to rounding of x */
  return h * (hb - d) / (hb - ht);
}

static int fr_bar_position(const frRoadFeatureSpec *f, double *x) {
  *x = ((const frRoadBar *)f->content)->x;
  return 1;
}

/* Shape-specific checks after the common keys. */
static frStatus fr_bar_shape_check(frCfg c, frRoadBar *b, frError *err) {
  frStatus st;
  if (b->shape == FR_BAR_TRAPEZOIDAL) {
    if ((st = fr_cfg_real(c, "top_width", FR_REQUIRED, FR_BOUND_NONNEG, &b->top_width, err)))
      return st;
    if (b->top_width >= b->width)
      return fr_cfg_error(c, "top_width", err, "expected a value < width = %g m, found %g",
                          b->width, b->top_width);
  }
  if (b->shape == FR_BAR_RECTANGULAR && b->width <= 4 * FR_BAR_EDGE)
    return fr_cfg_error(c, "width", err, "expected > %g m for a rectangular bar, found %g",
                        4 * FR_BAR_EDGE, b->width);
  if (b->shape == FR_BAR_HALF_ROUND && b->height <= 0.0)
    return fr_cfg_error(c, "height", err, "expected > 0 for a half-round bar, found %g", b->height);
  return FR_OK;
}

static frStatus fr_bar_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const shapes[] = {"rectangular", "trapezoidal", "half_round", NULL};
  frRoadBar *b = fr_road_content_new(f, sizeof *b, err);
  if (!b) return FR_ERR_NOMEM;
  frStatus st;
  b->angle = 0.0, b->y_min = -1e9, b->y_max = 1e9, b->top_width = 0.0;
  b->shape = FR_BAR_RECTANGULAR;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &b->x, err))) return st;
  if ((st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(-1.0, 1.0), &b->height, err)))
    return st;
  if ((st = fr_cfg_real(c, "width", FR_REQUIRED, FR_BOUND_RANGE(0.001, 10.0), &b->width, err)))
    return st;
  if ((st = fr_cfg_choice(c, "shape", FR_OPTIONAL, shapes, &b->shape, err))) return st;
  if ((st = fr_cfg_real(c, "angle", FR_OPTIONAL, FR_BOUND_RANGE(-80.0, 80.0), &b->angle, err)))
    return st;
  if ((st = fr_cfg_real(c, "y_min", FR_OPTIONAL, FR_BOUND_ANY, &b->y_min, err))) return st;
  if ((st = fr_cfg_real(c, "y_max", FR_OPTIONAL, FR_BOUND_ANY, &b->y_max, err))) return st;
  if (b->y_max <= b->y_min)
    return fr_cfg_error(c, "y_max", err, "expected a value > y_min = %g, found %g", b->y_min,
                        b->y_max);
  return fr_bar_shape_check(c, b, err);
}

const frRoadFeatureOps fr_road_bar_ops = {.name = "bar",
                                          .read = fr_bar_read,
                                          .height = fr_bar_height,
                                          .breaks = fr_bar_breaks,
                                          .position = fr_bar_position};
