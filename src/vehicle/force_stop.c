/* Bump and rebound stops: no force within the clearance, then F = k1 d + k3 d^3 + c d' for a
 * penetration d beyond it (nonlinear, progressive), never pulling. */
#include "vehicle_internal.h"

double fr_stop_force(const frStopModel *s, double travel, double rate) {
  double d = travel - s->clearance;
  if (d <= 0.0) return 0.0;
  double f = s->k1 * d + s->k3 * d * d * d + s->c * rate;
  return f > 0.0 ? f : 0.0;
}

frStatus fr_stop_read(frCfg m, frStopModel *s, frError *err) {
  frStatus st;
  s->k3 = 0.0, s->c = 0.0;
  if ((st = fr_cfg_real(m, "clearance", FR_REQUIRED, FR_BOUND_NONNEG, &s->clearance, err)))
    return st;
  if ((st = fr_cfg_real(m, "k1", FR_REQUIRED, FR_BOUND_NONNEG, &s->k1, err))) return st;
  if ((st = fr_cfg_real(m, "k3", FR_OPTIONAL, FR_BOUND_NONNEG, &s->k3, err))) return st;
  return fr_cfg_real(m, "damping", FR_OPTIONAL, FR_BOUND_NONNEG, &s->c, err);
}
