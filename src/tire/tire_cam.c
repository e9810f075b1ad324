/* Tire contact model "cam": the tandem elliptical cam effective road (Schmeitz; MF-Swift).
 * Two cams of the super-ellipse (x/a_e)^c_e + (z/b_e)^c_e = 1, l_s apart, each resting on the
 * road profile; effective height = mean of the two cam heights, effective slope = their
 * difference / l_s. Mapping of the MF-Swift factors used here: a_e = ELLIPS_LENGTH r0,
 * b_e = ELLIPS_HEIGHT r0, c_e = ELLIPS_ORDER, l_s = ELLIPS_SHIFT a, with a the contact
 * half-length at the nominal load. Exact on the piecewise-linear road: on each segment the
 * cam lift is maximised in closed form. */
#include <math.h>

#include "tire_cam.h"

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

/* Margin of the segment bounds below [m]: the computed height on a segment can exceed its
 * larger end height, and the computed lift fall below its bound, by round-off only, far less
 * than this. */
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
  const frTireCam *c = p->contact;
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

/* fr_road_segment(t, x) for finite x, from the segment last found *h (the wheel moves little
 * per step): that segment or its neighbour when it holds x, else the binary search. The
 * answer is unique on strictly increasing x, so it is the search's. */
static size_t fr_cam_seek(const frRoadTrack *t, double x, size_t *h) {
  size_t i = *h, last = t->n - 2;
  if (i > last) i = last;
  if (i < last && !(x < t->x[i + 1]))
    i++;
  else if (i > 0 && x < t->x[i])
    i--;
  if (!((i == 0 || t->x[i] <= x) && (i == last || x < t->x[i + 1]))) i = fr_road_segment(t, x);
  return *h = i;
}

/* The largest of z[0 .. n-1], n >= 1 (four chains, as the values are finite). */
static double fr_cam_max(const double *z, size_t n) {
  double m0 = z[0], m1 = z[0], m2 = z[0], m3 = z[0];
  size_t i = 1;
  for (; i + 4 <= n; i += 4) {
    m0 = z[i] > m0 ? z[i] : m0;
    m1 = z[i + 1] > m1 ? z[i + 1] : m1;
    m2 = z[i + 2] > m2 ? z[i + 2] : m2;
    m3 = z[i + 3] > m3 ? z[i + 3] : m3;
  }
  for (; i < n; i++)
    m0 = z[i] > m0 ? z[i] : m0;
  m0 = m1 > m0 ? m1 : m0;
  m2 = m3 > m2 ? m3 : m2;
  return m2 > m0 ? m2 : m0;
}

/* A lower bound of the lift at |u| = au [m] (up to round-off): the larger tangent at the two
 * table nodes around v = au / a_e, as the lift is convex and increasing in v on [0, 1] and
 * b_e beyond. */
static double fr_cam_lift_bound(const frTireCam *c, double au) {
  double v = au * c->inv_a;
  if (!(v < 1.0)) v = 1.0;
  double s = v * FR_CAM_TABLE;
  int k = (int)s;
  if (k > FR_CAM_TABLE - 1) k = FR_CAM_TABLE - 1;
  double lb = c->lift[k] + c->lift_dv[k] * (v - (double)k / FR_CAM_TABLE);
  if (k + 1 < FR_CAM_TABLE) {
    double l2 = c->lift[k + 1] - c->lift_dv[k + 1] * ((double)(k + 1) / FR_CAM_TABLE - v);
    if (l2 > lb) lb = l2;
  }
  return lb;
}

/* Segment i as fr_cam_segment computes it, in two parts: the height of its line at the
 * clamped offset (*lin) less the lift there, which comes from the cache when the offset is
 * the slope point (*lift, *known = 1). 0 if the segment is outside the contour. */
typedef struct frCamPiece {
  double u, lin, lift; /* offset [m], line height [m], lift when known [m] */
  int known;
} frCamPiece;

static int fr_cam_piece(const frTireCam *c, const frRoadTrack *t, size_t i, double xc, double lo,
                        double hi, frTireCamWork *w, frCamPiece *p) {
  double x0 = t->x[i], x1 = t->x[i + 1];
  double s0 = x0 > lo ? x0 : lo, s1 = x1 < hi ? x1 : hi;
  if (s1 < s0) return 0;
  double g = (t->z[i + 1] - t->z[i]) / (x1 - x0);
  /* the slope point and its lift are functions of g alone (either zero gives u = 0) */
  frTireCamSlot *e = &w->slot[i % FR_CAM_SLOTS];
  if (e->g != g) e->g = g, e->u = fr_cam_slope_point(c, g), e->lift = fr_cam_lift(c, e->u);
  double u = e->u;
  p->known = 0;
  if (u < s0 - xc)
    u = s0 - xc;
  else if (u > s1 - xc)
    u = s1 - xc;
  else
    p->known = 1, p->lift = e->lift;
  p->u = u;
  p->lin = t->z[i] + g * (xc + u - x0);
  return 1;
}

/* The piece's height if it can beat best (else -1e300): a piece whose line height less a
 * lower bound lb of its lift lies at or below best cannot, and costs no pow. */
static double fr_cam_piece_height(const frTireCam *c, const frCamPiece *p, double lb, double best) {
  if (p->known) return p->lin - p->lift;
  if (p->lin + FR_CAM_BOUND_MARGIN - lb <= best) return -1e300;
  return p->lin - fr_cam_lift(c, p->u);
}

/* fr_cam_height bit for bit: the segment under the centre, then outwards on either side; the
 * line of a segment lies within its end heights, the lift grows with the distance from the
 * centre, so a side stops where its highest point less the lift bound at the distance reached
 * is no higher than the best so far. The maximum does not depend on the order. */
double fr_cam_height_work(const frTireParams *p, const frRoadTrack *t, double xc, size_t hint[3],
                          frTireCamWork *w) {
  const frTireCam *c = p->contact;
  if (t->n < 2 || !isfinite(xc)) return fr_cam_height(p, t, xc);
  double lo = xc - c->a_e, hi = xc + c->a_e;
  size_t i0 = fr_cam_seek(t, lo, &hint[0]), ic = fr_cam_seek(t, xc, &hint[1]);
  if (!(t->x[ic] < hi)) return fr_cam_height(p, t, xc);
  size_t i1 = fr_cam_seek(t, hi, &hint[2]); /* the last segment starting before hi */
  if (!(t->x[i1] < hi)) i1--;
  frCamPiece pc;
  double best = -1e300;
  if (fr_cam_piece(c, t, ic, xc, lo, hi, w, &pc)) best = fr_cam_piece_height(c, &pc, 0.0, best);
  /* the highest point of either side: left of the centre's segment end, right of it */
  double zl = fr_cam_max(t->z + i0, ic - i0 + 1), zr = fr_cam_max(t->z + ic + 1, i1 - ic + 1);
  for (size_t i = ic + 1; i <= i1; i++) {
    double lb = fr_cam_lift_bound(c, t->x[i] - xc);
    if (zr + FR_CAM_BOUND_MARGIN - lb <= best) break;
    if (!fr_cam_piece(c, t, i, xc, lo, hi, w, &pc)) continue;
    double h = fr_cam_piece_height(c, &pc, lb, best);
    best = h > best ? h : best;
  }
  for (size_t i = ic; i-- > i0;) {
    double lb = fr_cam_lift_bound(c, xc - t->x[i + 1]);
    if (zl + FR_CAM_BOUND_MARGIN - lb <= best) break;
    if (!fr_cam_piece(c, t, i, xc, lo, hi, w, &pc)) continue;
    double h = fr_cam_piece_height(c, &pc, lb, best);
    best = h > best ? h : best;
  }
  if (best == -1e300) best = fr_track_height(t, xc);
  return best;
}

static void fr_cam_effective(const frTireParams *p, const frRoadTrack *t, double x, double *height,
                             double *slope) {
  const frTireCam *c = p->contact;
  double wf = fr_cam_height(p, t, x + 0.5 * c->l_s), wr = fr_cam_height(p, t, x - 0.5 * c->l_s);
  *height = 0.5 * (wf + wr);
  *slope = (wf - wr) / c->l_s;
}

static void fr_cam_effective_work(const frTireParams *p, const frRoadTrack *t, double x, void *work,
                                  double *height, double *slope) {
  const frTireCam *c = p->contact;
  frTireCamWork *w = work;
  double wf = fr_cam_height_work(p, t, x + 0.5 * c->l_s, w->hint[0], w);
  double wr = fr_cam_height_work(p, t, x - 0.5 * c->l_s, w->hint[1], w);
  *height = 0.5 * (wf + wr);
  *slope = (wf - wr) / c->l_s;
}

/* The lift table: the lift and its derivative in v, b v^(c-1) (1 - v^c)^(1/c - 1), at the
 * nodes (v < 1, where the derivative is finite). */
static void fr_cam_table(frTireCam *c) {
  c->inv_a = 1.0 / c->a_e;
  for (int k = 0; k < FR_CAM_TABLE; k++) {
    double v = (double)k / FR_CAM_TABLE, vc = pow(v, c->c_e);
    c->lift[k] = c->b_e * (1.0 - pow(1.0 - vc, 1.0 / c->c_e));
    c->lift_dv[k] = c->b_e * pow(v, c->c_e - 1.0) * pow(1.0 - vc, 1.0 / c->c_e - 1.0);
  }
}

/* The cam geometry from the ELLIPS_* factors and the contact length at the nominal load. */
static frStatus fr_cam_read(frCfg m, frTireParams *p, frError *err) {
  frTireCam *c = p->contact;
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
  fr_cam_table(c);
  return FR_OK;
}

const frTireOps fr_tire_cam_ops = {.name = "cam",
                                   .size = sizeof(frTireCam),
                                   .work_size = sizeof(frTireCamWork),
                                   .read = fr_cam_read,
                                   .effective_road = fr_cam_effective,
                                   .effective_road_work = fr_cam_effective_work};
