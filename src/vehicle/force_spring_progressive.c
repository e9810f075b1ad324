/* Coil spring of rising rate in closed form ("progressive"): the rate grows linearly with the
 * deflection's magnitude, k(x) = k0 + (k1 - k0) |x| / x1, so F = preload + k0 x
 * + (k1 - k0) x |x| / (2 x1) at x = free_length - L (odd in x, monotonic). */
#include <math.h>

#include "vehicle_internal.h"

typedef struct frSpringProgressive {
  double k0; /* rate at the free length [N/m] */
  double k1; /* rate at deflection x1 [N/m] */
  double x1; /* deflection where the rate is k1 [m] */
} frSpringProgressive;

static frStatus fr_spring_progressive_read(frCfg m, void *elem, void *p, frError *err) {
  frSpringProgressive *s = p;
  frStatus st;
  (void)elem; /* not linear: the common rate stays 0 */
  if ((st = fr_cfg_real(m, "rate", FR_REQUIRED, FR_BOUND_POS, &s->k0, err)) ||
      (st = fr_cfg_real(m, "rate_end", FR_REQUIRED, FR_BOUND_POS, &s->k1, err)) ||
      (st = fr_cfg_real(m, "deflection_end", FR_REQUIRED, FR_BOUND_POS, &s->x1, err)))
    return st;
  return FR_OK;
}

static frStatus fr_spring_progressive_check(frCfg m, const void *p, frError *err) {
  const frSpringProgressive *s = p;
  if (!(s->k1 >= s->k0))
    return fr_cfg_error(m, "rate_end", err, "expected >= rate = %g N/m (a rising rate), found %g",
                        s->k0, s->k1);
  return FR_OK;
}

static void fr_spring_progressive_force(const void *p, const double *x, const double *v,
                                        double *f) {
  const frSpringProgressive *s = p;
  (void)v;
  *f = s->k0 * *x + (s->k1 - s->k0) * *x * fabs(*x) / (2.0 * s->x1);
}

static void fr_spring_progressive_deriv(const void *p, const double *x, const double *v,
                                        double *dfdx, double *dfdv) {
  const frSpringProgressive *s = p;
  (void)v;
  *dfdx = s->k0 + (s->k1 - s->k0) * fabs(*x) / s->x1, *dfdv = 0.0;
}

const frForceOps fr_spring_progressive_ops = {.name = "progressive",
                                              .kind = FR_FORCE_SPRING,
                                              .dim = 1,
                                              .size = sizeof(frSpringProgressive),
                                              .read = fr_spring_progressive_read,
                                              .force = fr_spring_progressive_force,
                                              .deriv = fr_spring_progressive_deriv,
                                              .check = fr_spring_progressive_check};
