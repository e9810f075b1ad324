/* Road feature "pothole": a trapezoidal hole of given depth, length along the track and edge
 * ramp length, over a lateral extent: y_min, y_max, or its centre y and width (its lateral
 * edges: a slice line inside the extent sees the hole, one outside does not). */
#include "road_internal.h"

typedef struct frRoadPothole {
  double x;            /* start [m] */
  double length;       /* along the track [m] */
  double depth;        /* [m] */
  double edge;         /* edge ramp length [m] */
  double y_min, y_max; /* lateral extent [m] */
} frRoadPothole;

static size_t fr_pothole_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                                double *out, size_t cap) {
  (void)x0, (void)x1;
  const frRoadPothole *p = f->content;
  if (!out) return 4;
  if (cap < 4 || y < p->y_min || y > p->y_max) return 0;
  out[0] = p->x;
  out[1] = p->x + p->edge;
  out[2] = p->x + p->length - p->edge;
  out[3] = p->x + p->length;
  return 4;
}

static double fr_pothole_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  const frRoadPothole *p = f->content;
  if (y < p->y_min || y > p->y_max) return 0.0;
  double s = x - p->x, len = p->length, e = p->edge;
  if (s <= 0.0 || s >= len) return 0.0;
  double d = s < len - s ? s : len - s;
  return d >= e ? -p->depth : -p->depth * d / e;
}

static int fr_pothole_position(const frRoadFeatureSpec *f, double *x) {
  *x = ((const frRoadPothole *)f->content)->x;
  return 1;
}

/* The lateral extent as a centre y and a width (both, and not with y_min or y_max). */
static frStatus fr_pothole_centred(frCfg c, frRoadPothole *p, frError *err) {
  double y = 0.0, w = 0.0;
  frStatus st;
  if (fr_cfg_has(c, "y_min") || fr_cfg_has(c, "y_max"))
    return fr_cfg_error(c, fr_cfg_has(c, "y_min") ? "y_min" : "y_max", err,
                        "expected either y and width or y_min and y_max, found both");
  if ((st = fr_cfg_real(c, "y", FR_REQUIRED, FR_BOUND_ANY, &y, err)) ||
      (st = fr_cfg_real(c, "width", FR_REQUIRED, FR_BOUND_RANGE(1e-3, 100.0), &w, err)))
    return st;
  p->y_min = y - 0.5 * w, p->y_max = y + 0.5 * w;
  return FR_OK;
}

static frStatus fr_pothole_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frRoadPothole *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  frStatus st;
  p->edge = 0.01, p->y_min = -1e9, p->y_max = 1e9;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &p->x, err))) return st;
  if ((st = fr_cfg_real(c, "length", FR_REQUIRED, FR_BOUND_RANGE(0.01, 100.0), &p->length, err)))
    return st;
  if ((st = fr_cfg_real(c, "depth", FR_REQUIRED, FR_BOUND_RANGE(0.0, 1.0), &p->depth, err)))
    return st;
  if ((st = fr_cfg_real(c, "edge", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 10.0), &p->edge, err)))
    return st;
  if (2.0 * p->edge > p->length)
    return fr_cfg_error(c, "edge", err, "expected at most length/2 = %g m, found %g",
                        0.5 * p->length, p->edge);
  if (fr_cfg_has(c, "y") || fr_cfg_has(c, "width")) return fr_pothole_centred(c, p, err);
  if ((st = fr_cfg_real(c, "y_min", FR_OPTIONAL, FR_BOUND_ANY, &p->y_min, err)) ||
      (st = fr_cfg_real(c, "y_max", FR_OPTIONAL, FR_BOUND_ANY, &p->y_max, err)))
    return st;
  if (!(p->y_max > p->y_min))
    return fr_cfg_error(c, "y_max", err, "expected a value > y_min = %g, found %g", p->y_min,
                        p->y_max);
  return FR_OK;
}

const frRoadFeatureOps fr_road_pothole_ops = {.name = "pothole",
                                              .read = fr_pothole_read,
                                              .height = fr_pothole_height,
                                              .breaks = fr_pothole_breaks,
                                              .position = fr_pothole_position};
