/* Damper: an asymmetric force-velocity curve (extension/rebound positive velocity and force),
 * interpolated linearly and extended linearly beyond its ends; or a linear coefficient. */
#include "vehicle_internal.h"

double fr_damper_force(const frDamperModel *d, double v) {
  return fr_curve_eval(d->curve, d->n, v);
}

frStatus fr_damper_read(frCfg m, frDamperModel *d, frError *err) {
  frStatus st;
  if (fr_cfg_has(m, "curve")) {
    if ((st = fr_cfg_table(m, "curve", FR_REQUIRED, 2, FR_CURVE_MAX, d->curve, &d->n, err)))
      return st;
    if (d->n < 2) return fr_cfg_error(m, "curve", err, "expected at least 2 rows, found %zu", d->n);
    if ((st = fr_curve_check(m, "curve", d->curve, d->n, err))) return st;
    for (size_t i = 0; i < d->n; i++)
      if (d->curve[2 * i] * d->curve[2 * i + 1] < 0.0)
        return fr_cfg_error(
            m, "curve", err,
            "expected force with the sign of velocity (row %zu), found v = %g, F = %g", i + 1,
            d->curve[2 * i], d->curve[2 * i + 1]);
    return FR_OK;
  }
  double c = 0.0;
  if ((st = fr_cfg_real(m, "coefficient", FR_REQUIRED, FR_BOUND_NONNEG, &c, err))) return st;
  d->n = 2;
  d->curve[0] = -1.0, d->curve[1] = -c, d->curve[2] = 1.0, d->curve[3] = c;
  return FR_OK;
}
