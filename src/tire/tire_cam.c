/* Tire contact model "cam": the tandem elliptical cam effective road (Schmeitz; MF-Swift).
 * Two cams of the super-ellipse (x/a_e)^c_e + (z/b_e)^c_e = 1, l_s apart, each resting on the
 * road profile; effective height = mean of the two cam heights, effective slope = their
 * difference / l_s. Mapping of the MF-Swift factors used here: a_e = ELLIPS_LENGTH r0,
 * b_e = ELLIPS_HEIGHT r0, c_e = ELLIPS_ORDER, l_s = ELLIPS_SHIFT a, with a the contact
 * half-length at the nominal load. Exact on the piecewise-linear road: on each segment the
 * cam lift is maximised in closed form. */
#include <math.h>

#include "tire_internal.h"

/* Lift of the cam's lower contour above its lowest point at offset u [m]. */
static double fr_cam_lift(const frTireCam *c, double u) {
  double v = fabs(u) / c->a_e;
  if (v >= 1.0) return c->b_e;
  return c->b_e * (1.0 - pow(1.0 - pow(v, c->c_e), 1.0 / c->c_e));
}

/* Offset where the contour slope equals g: z'(u) = (b/a) (q/(1-q))^((c-1)/c), q = |u/a|^c. */
static double fr_cam_slope_point(const frTireCam *c, double g) {
  if (g == 0.0) return 0.0;
  double r = pow(fabs(g) * c->a_e / c->b_e, c->c_e / (c->c_e - 1.0));
  double q = r / (1.0 + r);
  double u = c->a_e * pow(q, 1.0 / c->c_e);
  return g > 0.0 ? u : -u;
}

/* Margin of the segment bound below [m]: the computed height on a segment can exceed its
 * larger end height by round-off only (the lift is >= 0), far less than this. */
#define FR_CAM_BOUND_MARGIN 1e-9

/* Height the cam centred at xc reaches on segment i of the track where its contour spans
 * [lo, hi] (-1e300 if the segment is outside). */
static double fr_cam_segment(const frTireCam *c, const frRoadTrack *t, size_t i, double xc,
                             double lo, double hi) {
  double x0 = t->x[i], x1 = t->x[i + 1];
  double s0 = x0 > lo ? x0 : lo, s1 = x1 < hi ? x1 : hi;
  if (s1 < s0) return -1e300;
  double g = (t->z[i + 1] - t->z[i]) / (x1 - x0);
  double u = fr_cam_slope_point(c, g);
  if (u < s0 - xc) u = s0 - xc;
  if (u > s1 - xc) u = s1 - xc;
  return t->z[i] + g * (xc + u - x0) - fr_cam_lift(c, u);
}

/* An upper bound of fr_cam_segment without pow: the higher end of the segment less a lower
 * bound of the lift at the contour point nearest the centre, b v^2 / c for 1 <= c <= 2
 * (v^c >= v^2 for v <= 1, c <= 2, and 1 - (1 - x)^(1/c) >= x / c for c >= 1), plus the
 * round-off margin. */
static double fr_cam_segment_bound(const frTireCam *c, const frRoadTrack *t, size_t i, double xc,
                                   double lo, double hi) {
  double zmax = fmax(t->z[i], t->z[i + 1]) + FR_CAM_BOUND_MARGIN;
  if (!(c->c_e >= 1.0 && c->c_e <= 2.0)) return zmax;
  double s0 = t->x[i] > lo ? t->x[i] : lo, s1 = t->x[i + 1] < hi ? t->x[i + 1] : hi;
  double un = s0 - xc > 0.0 ? s0 - xc : (s1 - xc < 0.0 ? xc - s1 : 0.0); /* nearest |u| */
  double v = un / c->a_e;
  return zmax - 0.999 * c->b_e * v * v / c->c_e;
}

/* Height of the lowest point of a cam centred at xc resting on the track: the largest
 * segment height. The segment under the centre goes first; a segment whose higher end lies
 * below the best so far cannot win (the lift is >= 0) and is skipped, which leaves the
 * maximum exactly as the full scan gives it. */
double fr_cam_height(const frTireParams *p, const frRoadTrack *t, double xc) {
  const frTireCam *c = &p->contact.cam;
  double lo = xc - c->a_e, hi = xc + c->a_e;
  size_t i = fr_road_segment(t, lo), ic = fr_road_segment(t, xc);
  double best = t->n > 1 && t->x[ic] < hi ? fr_cam_segment(c, t, ic, xc, lo, hi) : -1e300;
  for (; i + 1 < t->n; i++) {
    if (t->x[i] >= hi) break;
    if (fr_cam_segment_bound(c, t, i, xc, lo, hi) <= best) continue;
    double w = fr_cam_segment(c, t, i, xc, lo, hi);
    if (w > best) best = w;
  }
  if (best == -1e300) best = fr_track_height(t, xc);
  return best;
}

static void fr_cam_effective(const frTireParams *p, const frRoadTrack *t, double x, double *height,
                             double *slope) {
  const frTireCam *c = &p->contact.cam;
  double wf = fr_cam_height(p, t, x + 0.5 * c->l_s), wr = fr_cam_height(p, t, x - 0.5 * c->l_s);
  *height = 0.5 * (wf + wr);
  *slope = (wf - wr) / c->l_s;
}

/* The cam geometry from the ELLIPS_* factors and the contact length at the nominal load. */
static frStatus fr_cam_read(frCfg m, frTireParams *p, frError *err) {
  frTireCam *c = &p->contact.cam;
  c->shift = 0.8328, c->length = 1.4634, c->height = 0.9551, c->order = 1.5257;
  frStatus st;
  if ((st = fr_cfg_real(m, "ellips_shift", FR_OPTIONAL, FR_BOUND_POS, &c->shift, err)) ||
      (st = fr_cfg_real(m, "ellips_length", FR_OPTIONAL, FR_BOUND_POS, &c->length, err)) ||
      (st = fr_cfg_real(m, "ellips_height", FR_OPTIONAL, FR_BOUND_POS, &c->height, err)) ||
      (st = fr_cfg_real(m, "ellips_order", FR_OPTIONAL, (frBound){1.0, 100.0, 1, 0}, &c->order,
                        err)))
    return st;
  double a_nom = fr_tire_half_length(p, p->fz_nom / p->cz);
  c->a_e = c->length * p->r0;
  c->b_e = c->height * p->r0;
  c->c_e = c->order;
  c->l_s = c->shift * a_nom;
  return FR_OK;
}

const frTireOps fr_tire_cam_ops = {
    .name = "cam", .read = fr_cam_read, .effective_road = fr_cam_effective};
