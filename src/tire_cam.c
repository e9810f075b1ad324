/* Tire contact model "cam": the tandem elliptical cam effective road (Schmeitz; MF-Swift).
 * Two cams of the super-ellipse (x/a_e)^c_e + (z/b_e)^c_e = 1, l_s apart, each resting on the
 * road profile; effective height = mean of the two cam heights, effective slope = their
 * difference / l_s. Mapping of the MF-Swift factors used here: a_e = ELLIPS_LENGTH r0,
 * b_e = ELLIPS_HEIGHT r0, c_e = ELLIPS_ORDER, l_s = ELLIPS_SHIFT a, with a the contact
 * half-length at the nominal load. Exact on the piecewise-linear road: on each segment the
 * cam lift is maximised in closed form. */
#include <math.h>

#include "vehicle_internal.h"

/* Lift of the cam's lower contour above its lowest point at offset u [m]. */
static double fr_cam_lift(const frTireParams *p, double u) {
  double v = fabs(u) / p->a_e;
  if (v >= 1.0) return p->b_e;
  return p->b_e * (1.0 - pow(1.0 - pow(v, p->c_e), 1.0 / p->c_e));
}

/* Offset where the contour slope equals g: z'(u) = (b/a) (q/(1-q))^((c-1)/c), q = |u/a|^c. */
static double fr_cam_slope_point(const frTireParams *p, double g) {
  if (g == 0.0) return 0.0;
  double r = pow(fabs(g) * p->a_e / p->b_e, p->c_e / (p->c_e - 1.0));
  double q = r / (1.0 + r);
  double u = p->a_e * pow(q, 1.0 / p->c_e);
  return g > 0.0 ? u : -u;
}

/* Height of the lowest point of a cam centred at xc resting on the track. */
double fr_cam_height(const frTireParams *p, const frRoadTrack *t, double xc) {
  double lo = xc - p->a_e, hi = xc + p->a_e, best = -1e300;
  size_t i = fr_road_segment(t, lo);
  for (; i + 1 < t->n; i++) {
    double x0 = t->x[i], x1 = t->x[i + 1];
    if (x0 >= hi) break;
    double s0 = x0 > lo ? x0 : lo, s1 = x1 < hi ? x1 : hi;
    if (s1 < s0) continue;
    double g = (t->z[i + 1] - t->z[i]) / (x1 - x0);
    double u = fr_cam_slope_point(p, g);
    if (u < s0 - xc) u = s0 - xc;
    if (u > s1 - xc) u = s1 - xc;
    double w = t->z[i] + g * (xc + u - x0) - fr_cam_lift(p, u);
    if (w > best) best = w;
  }
  if (best == -1e300) best = fr_track_height(t, xc);
  return best;
}

static void fr_cam_effective(const frTireParams *p, const frRoadTrack *t, double x,
                             double *height, double *slope) {
  double wf = fr_cam_height(p, t, x + 0.5 * p->l_s), wr = fr_cam_height(p, t, x - 0.5 * p->l_s);
  *height = 0.5 * (wf + wr);
  *slope = (wf - wr) / p->l_s;
}

const frTireOps fr_tire_cam_ops = {"cam", fr_cam_effective};
