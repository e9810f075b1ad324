/* Coil spring: a linear rate or a force-deflection curve, free length and preload. Force is
 * compression positive: F = preload + k (free_length - L), or preload + curve(free_length - L). */
#include "vehicle_internal.h"

/* Piecewise-linear interpolation of rows [x, y] (x ascending), linear beyond the ends. */
double fr_curve_eval(const double *curve, size_t n, double x) {
  if (n == 1) return curve[1];
  size_t i = 0;
  while (i + 2 < n && x > curve[2 * (i + 1)])
    i++;
  double x0 = curve[2 * i], y0 = curve[2 * i + 1], x1 = curve[2 * i + 2], y1 = curve[2 * i + 3];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

double fr_spring_force(const frSpringModel *s, double length) {
  double defl = s->free_length - length;
  if (s->ncurve > 0) return s->preload + fr_curve_eval(s->curve, s->ncurve, defl);
  return s->preload + s->rate * defl;
}

/* Check that the first column of a curve increases strictly. */
frStatus fr_curve_check(frCfg m, const char *key, const double *curve, size_t n, frError *err) {
  for (size_t i = 1; i < n; i++)
    if (!(curve[2 * i] > curve[2 * i - 2]))
      return fr_cfg_error(m, key, err, "expected the first column ascending, found %g after %g",
                          curve[2 * i], curve[2 * i - 2]);
  return FR_OK;
}

frStatus fr_spring_read(frCfg m, frSpringModel *s, frError *err) {
  frStatus st;
  s->preload = 0.0;
  s->ncurve = 0;
  s->rate = 0.0;
  if ((st = fr_cfg_real(m, "free_length", FR_REQUIRED, FR_BOUND_POS, &s->free_length, err)))
    return st;
  if ((st = fr_cfg_real(m, "preload", FR_OPTIONAL, FR_BOUND_ANY, &s->preload, err))) return st;
  if (fr_cfg_has(m, "curve")) {
    if ((st = fr_cfg_table(m, "curve", FR_REQUIRED, 2, FR_CURVE_MAX, s->curve, &s->ncurve, err)))
      return st;
    if (s->ncurve < 2)
      return fr_cfg_error(m, "curve", err, "expected at least 2 rows, found %zu", s->ncurve);
    if ((st = fr_curve_check(m, "curve", s->curve, s->ncurve, err))) return st;
    for (size_t i = 1; i < s->ncurve; i++)
      if (!(s->curve[2 * i + 1] > s->curve[2 * i - 1]))
        return fr_cfg_error(m, "curve", err,
                            "expected the force rising with deflection (row %zu), found %g N "
                            "after %g N",
                            i + 1, s->curve[2 * i + 1], s->curve[2 * i - 1]);
    return FR_OK;
  }
  return fr_cfg_real(m, "rate", FR_REQUIRED, FR_BOUND_POS, &s->rate, err);
}
