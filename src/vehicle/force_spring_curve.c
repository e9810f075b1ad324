/* Coil spring on a force-deflection curve ("curve", the default where the mapping has a
 * curve): F = preload + curve(free_length - L), interpolated linearly, linear beyond its ends;
 * the force must rise with deflection. */
#include "vehicle_internal.h"

typedef struct frSpringCurve {
  size_t n;                       /* curve points */
  double curve[FR_CURVE_MAX * 2]; /* [deflection from free length m, force N] rows */
} frSpringCurve;

static frStatus fr_spring_curve_read(frCfg m, void *elem, void *p, frError *err) {
  frSpringCurve *s = p;
  frStatus st;
  (void)elem; /* not linear: the common rate stays 0 */
  if ((st = fr_cfg_table(m, "curve", FR_REQUIRED, 2, FR_CURVE_MAX, s->curve, &s->n, err)))
    return st;
  if (s->n < 2) return fr_cfg_error(m, "curve", err, "expected at least 2 rows, found %zu", s->n);
  if ((st = fr_curve_check(m, "curve", s->curve, s->n, err))) return st;
  for (size_t i = 1; i < s->n; i++)
    if (!(s->curve[2 * i + 1] > s->curve[2 * i - 1]))
      return fr_cfg_error(m, "curve", err,
                          "expected the force rising with deflection (row %zu), found %g N "
                          "after %g N",
                          i + 1, s->curve[2 * i + 1], s->curve[2 * i - 1]);
  return FR_OK;
}

static void fr_spring_curve_force(const void *p, const double *x, const double *v, double *f) {
  const frSpringCurve *s = p;
  (void)v;
  *f = fr_curve_eval(s->curve, s->n, *x);
}

const frForceOps fr_spring_curve_ops = {.name = "curve",
                                        .kind = FR_FORCE_SPRING,
                                        .dim = 1,
                                        .size = sizeof(frSpringCurve),
                                        .read = fr_spring_curve_read,
                                        .force = fr_spring_curve_force};
