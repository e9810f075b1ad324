/* Damper ("table", the default): an asymmetric force-velocity curve (extension/rebound
 * positive velocity and force), interpolated linearly and extended linearly beyond its ends;
 * or a linear coefficient (a two-row curve). */
#include <math.h>

#include "vehicle_internal.h"

typedef struct frDamperTable {
  size_t n;                       /* curve points */
  double curve[FR_CURVE_MAX * 2]; /* [velocity m/s (extension +), force N] rows, v ascending */
} frDamperTable;

/* The steepest slope of the curve [N s/m] (its small velocities on the bundled curves). */
static double fr_damper_table_slope_max(const frDamperTable *d) {
  double s = 0.0;
  for (size_t i = 1; i < d->n; i++) {
    double dv = d->curve[2 * i] - d->curve[2 * i - 2];
    if (dv > 0.0) s = fmax(s, (d->curve[2 * i + 1] - d->curve[2 * i - 1]) / dv);
  }
  return s;
}

static frStatus fr_damper_table_curve(frCfg m, frDamperTable *d, frError *err) {
  frStatus st;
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

static frStatus fr_damper_table_read(frCfg m, void *elem, void *p, frError *err) {
  frDamperTable *d = p;
  frStatus st;
  if (fr_cfg_has(m, "curve")) {
    st = fr_damper_table_curve(m, d, err);
  } else {
    double c = 0.0;
    st = fr_cfg_real(m, "coefficient", FR_REQUIRED, FR_BOUND_NONNEG, &c, err);
    d->n = 2;
    d->curve[0] = -1.0, d->curve[1] = -c, d->curve[2] = 1.0, d->curve[3] = c;
  }
  ((frDamperModel *)elem)->slope_max = fr_damper_table_slope_max(d);
  return st;
}

static void fr_damper_table_force(const void *p, const double *x, const double *v, double *f) {
  const frDamperTable *d = p;
  (void)x;
  *f = fr_curve_eval(d->curve, d->n, *v);
}

const frForceOps fr_damper_table_ops = {.name = "table",
                                        .kind = FR_FORCE_DAMPER,
                                        .dim = 1,
                                        .size = sizeof(frDamperTable),
                                        .read = fr_damper_table_read,
                                        .force = fr_damper_table_force};
