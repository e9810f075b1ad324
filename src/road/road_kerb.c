/* Road feature "kerb": a step of height along the road beside the lateral position y, raised
 * on one side of it (side: left, y' >= y, or right, y' <= y), from x on with a nose ramp of
 * length edge along x (and down again at x + length where a length is given). A slice line
 * on the raised side rides on the kerb; one beside it does not (the face is vertical). */
#include "road_internal.h"

typedef struct frRoadKerb {
  double x;      /* start of the nose [m] */
  double y;      /* lateral position of the face [m] */
  double height; /* [m] */
  double edge;   /* nose ramp along x [m] */
  double length; /* along x from x (1e9: to the road's end) [m] */
  int left;      /* 1: raised at y' >= y; 0: at y' <= y */
} frRoadKerb;

static int fr_kerb_covers(const frRoadKerb *k, double y) { return k->left ? y >= k->y : y <= k->y; }

static size_t fr_kerb_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)x0, (void)x1;
  const frRoadKerb *k = f->content;
  if (!out) return 4;
  if (cap < 4 || !fr_kerb_covers(k, y)) return 0;
  out[0] = k->x, out[1] = k->x + k->edge;
  out[2] = k->x + k->length - k->edge, out[3] = k->x + k->length;
  return 4;
}

static double fr_kerb_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  const frRoadKerb *k = f->content;
  if (!fr_kerb_covers(k, y)) return 0.0;
  double s = x - k->x, d = s < k->length - s ? s : k->length - s;
  if (d <= 0.0) return 0.0;
  return d >= k->edge ? k->height : k->height * d / k->edge;
}

static int fr_kerb_position(const frRoadFeatureSpec *f, double *x) {
  *x = ((const frRoadKerb *)f->content)->x;
  return 1;
}

static frStatus fr_kerb_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const sides[] = {"right", "left", NULL};
  frRoadKerb *k = fr_road_content_new(f, sizeof *k, err);
  if (!k) return FR_ERR_NOMEM;
  frStatus st;
  k->edge = 0.01, k->length = 1e9, k->left = 1;
  if ((st = fr_cfg_real(c, "x", FR_REQUIRED, FR_BOUND_ANY, &k->x, err)) ||
      (st = fr_cfg_real(c, "y", FR_REQUIRED, FR_BOUND_ANY, &k->y, err)) ||
      (st = fr_cfg_real(c, "height", FR_REQUIRED, FR_BOUND_RANGE(0.0, 1.0), &k->height, err)) ||
      (st = fr_cfg_choice(c, "side", FR_OPTIONAL, sides, &k->left, err)) ||
      (st = fr_cfg_real(c, "edge", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 10.0), &k->edge, err)) ||
      (st = fr_cfg_real(c, "length", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, 1e9), &k->length, err)))
    return st;
  if (2.0 * k->edge > k->length)
    return fr_cfg_error(c, "edge", err, "expected at most length/2 = %g m, found %g",
                        0.5 * k->length, k->edge);
  return FR_OK;
}

const frRoadFeatureOps fr_road_kerb_ops = {.name = "kerb",
                                           .read = fr_kerb_read,
                                           .height = fr_kerb_height,
                                           .breaks = fr_kerb_breaks,
                                           .position = fr_kerb_position};
