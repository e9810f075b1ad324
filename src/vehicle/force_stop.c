/* Bump and rebound stops ("poly", the default): no force within the clearance (the stop's
 * common part), then F = k1 d + k3 d^3 + c d' for a penetration d beyond it (nonlinear,
 * progressive), never pulling. */
#include "vehicle_internal.h"

typedef struct frStopPoly {
  double k1; /* linear rate [N/m] */
  double k3; /* cubic rate [N/m^3] */
  double c;  /* damping when engaged [N s/m] */
} frStopPoly;

static frStatus fr_stop_poly_read(frCfg m, void *elem, void *p, frError *err) {
  frStopPoly *s = p;
  frStatus st;
  (void)elem;
  s->k3 = 0.0, s->c = 0.0;
  if ((st = fr_cfg_real(m, "k1", FR_REQUIRED, FR_BOUND_NONNEG, &s->k1, err))) return st;
  if ((st = fr_cfg_real(m, "k3", FR_OPTIONAL, FR_BOUND_NONNEG, &s->k3, err))) return st;
  return fr_cfg_real(m, "damping", FR_OPTIONAL, FR_BOUND_NONNEG, &s->c, err);
}

static void fr_stop_poly_force(const void *p, const double *x, const double *v, double *f) {
  const frStopPoly *s = p;
  double d = *x;
  if (d <= 0.0) {
    *f = 0.0;
    return;
  }
  double g = s->k1 * d + s->k3 * d * d * d + s->c * *v;
  *f = g > 0.0 ? g : 0.0;
}

static void fr_stop_poly_deriv(const void *p, const double *x, const double *v, double *dfdx,
                               double *dfdv) {
  const frStopPoly *s = p;
  double d = *x, f;
  fr_stop_poly_force(p, x, v, &f);
  int on = d > 0.0 && f > 0.0;
  *dfdx = on ? s->k1 + 3.0 * s->k3 * d * d : 0.0;
  *dfdv = on ? s->c : 0.0;
}

const frForceOps fr_stop_poly_ops = {.name = "poly",
                                     .kind = FR_FORCE_STOP,
                                     .dim = 1,
                                     .size = sizeof(frStopPoly),
                                     .read = fr_stop_poly_read,
                                     .force = fr_stop_poly_force,
                                     .deriv = fr_stop_poly_deriv};
