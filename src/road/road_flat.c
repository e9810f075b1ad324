/* Road feature "flat": a level road at a constant height (default 0 m). */
#include "road_internal.h"

typedef struct frRoadFlat {
  double height; /* [m] */
} frRoadFlat;

/* level everywhere: no bends */
static size_t fr_flat_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)f, (void)y, (void)x0, (void)x1, (void)out, (void)cap;
  return 0;
}

static double fr_flat_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)x, (void)y, (void)track;
  const frRoadFlat *p = f->content;
  return p->height;
}

static frStatus fr_flat_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frRoadFlat *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  p->height = 0.0;
  return fr_cfg_real(c, "height", FR_OPTIONAL, FR_BOUND_RANGE(-10.0, 10.0), &p->height, err);
}

const frRoadFeatureOps fr_road_flat_ops = {
    .name = "flat", .read = fr_flat_read, .height = fr_flat_height, .breaks = fr_flat_breaks};
