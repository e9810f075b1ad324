/* Road feature "crg": a road surface from an ASAM OpenCRG file, the vehicle's path along the
 * reference line at a lateral offset: the height at road position x on the line y is the
 * grid's bilinear interpolation at u = u_start + (x - x0), v = offset + y (u along the
 * reference line; its heading does not enter, the path follows the line). Each track must lie
 * inside the long sections and over no NaN cell of the file along the road. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "road_crg.h"
#include "road_internal.h"

typedef struct frRoadCrg {
  char path[1024]; /* the .crg file */
  char mark[1100]; /* "file:line:col: dotted.key" of the file key, for the build's messages */
  double x0;       /* road x of the reference line's start u [m] */
  double offset;   /* v of the vehicle's path (y = 0) [m], positive left */
  frCrgGrid g;
} frRoadCrg;

static double fr_rcrg_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)track;
  const frRoadCrg *p = f->content;
  return fr_crg_eval(&p->g, p->g.u0 + (x - p->x0), p->offset + y);
}

/* The cross sections' x in [x0, x1]: along a line of constant v the bilinear surface is
 * linear between them. */
static size_t fr_rcrg_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                             double *out, size_t cap) {
  (void)y;
  const frRoadCrg *p = f->content;
  double lo = ceil((x0 - p->x0) / p->g.du), hi = floor((x1 - p->x0) / p->g.du);
  lo = fmax(lo, 0.0), hi = fmin(hi, (double)(p->g.nu - 1));
  if (!(hi >= lo)) return 0;
  size_t n = (size_t)(hi - lo) + 1;
  if (!out) return n;
  if (cap < n) return 0;
  for (size_t i = 0; i < n; i++)
    out[i] = p->x0 + (lo + (double)i) * p->g.du;
  return n;
}

static int fr_rcrg_extent(const frRoadFeatureSpec *f, double y, double *x_lo, double *length) {
  (void)y;
  const frRoadCrg *p = f->content;
  *x_lo = p->x0;
  *length = (double)(p->g.nu - 1) * p->g.du;
  return 1;
}

/* Spread along the road: not located at one x. */
static int fr_rcrg_position(const frRoadFeatureSpec *f, double *x) {
  (void)f, (void)x;
  return 0;
}

/* The track on the line y over [x0, x1]: inside the long sections, on no NaN cell. */
static frStatus fr_rcrg_check(const frRoadFeatureSpec *f, double y, int track, double x0, double x1,
                              frError *err) {
  const frRoadCrg *p = f->content;
  const frCrgGrid *g = &p->g;
  const char *name = track == FR_TRACK_LEFT ? "left" : "right";
  double v = p->offset + y, w;
  if (!(v >= g->v[0] - 1e-9 && v <= g->v[g->nv - 1] + 1e-9))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: %s:1:1: data: expected long sections covering the %s "
                        "track at v = %g m (offset %g m %+g m), found v from %g to %g m",
                        p->mark, p->path, name, v, p->offset, y, g->v[0], g->v[g->nv - 1]);
  size_t j = fr_crg_column(g, v, &w);
  double a = floor((x0 - p->x0) / g->du), b = ceil((x1 - p->x0) / g->du);
  double last = (double)(g->nu - 1); /* outside the grid its edge rows are kept: checked too */
  a = fmin(fmax(a, 0.0), last), b = fmax(fmin(b, last), 0.0);
  for (double t = a; t <= b; t++) {
    size_t i = (size_t)t;
    for (size_t c = j; c <= j + 1; c++) {
      if ((c == j ? 1.0 - w : w) <= 0.0 || !g->nan[i * g->nv + c]) continue;
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s: %s%s%zu%s: data: expected finite elevations under "
                          "the %s track (v = %g m), found NaN in the long section at v = %g m at "
                          "u = %g m",
                          p->mark, p->path, g->binary ? ": byte " : ":", g->row_at[i],
                          g->binary ? "" : ":1", name, v, g->v[c], g->u0 + t * g->du);
    }
  }
  return FR_OK;
}

static void fr_rcrg_free(void *content) {
  frRoadCrg *p = content;
  fr_crg_free(&p->g);
  free(p);
}

static frStatus fr_rcrg_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frRoadCrg *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  frStatus st = fr_cfg_file(c, "file", FR_REQUIRED, p->path, sizeof p->path, err);
  if (st == FR_OK) st = fr_cfg_real(c, "x0", FR_REQUIRED, FR_BOUND_RANGE(-1e7, 1e7), &p->x0, err);
  if (st == FR_OK)
    st = fr_cfg_real(c, "offset", FR_OPTIONAL, FR_BOUND_RANGE(-1e3, 1e3), &p->offset, err);
  if (st != FR_OK) return st;
  frError where;
  fr_cfg_error(c, "file", &where, "%s", ""); /* its "file:line:col: road.N.file: " */
  size_t n = strlen(where.msg);
  if (n >= 2 && n < sizeof p->mark) memcpy(p->mark, where.msg, n - 2), p->mark[n - 2] = '\0';
  frError e2;
  fr_error_clear(&e2);
  st = fr_crg_read(p->path, &p->g, &e2);
  if (st == FR_ERR_NOMEM) return *err = e2, st;
  if (st != FR_OK) return fr_cfg_error(c, "file", err, "%s", e2.msg);
  return FR_OK;
}

const frRoadFeatureOps fr_road_crg_ops = {.name = "crg",
                                          .read = fr_rcrg_read,
                                          .height = fr_rcrg_height,
                                          .breaks = fr_rcrg_breaks,
                                          .extent = fr_rcrg_extent,
                                          .position = fr_rcrg_position,
                                          .check = fr_rcrg_check,
                                          .free = fr_rcrg_free};
