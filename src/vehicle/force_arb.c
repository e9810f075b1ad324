/* Anti-roll bar: a torsion bar with two lever arms linked to the left and right lower arms.
 * Twist = (dz_l - dz_r) / arm, torque T = k twist + c twist', vertical link force T / arm. */
#include "vehicle_internal.h"

double fr_arb_force(const frArbModel *a, double dz_l, double dz_r, double vz_l, double vz_r) {
  double twist = (dz_l - dz_r) / a->arm, rate = (vz_l - vz_r) / a->arm;
  return -(a->k * twist + a->c * rate) / a->arm;
}

frStatus fr_arb_read(frCfg m, frArbModel *a, frError *err) {
  frStatus st;
  a->c = 0.0;
  if ((st = fr_cfg_real(m, "stiffness", FR_REQUIRED, FR_BOUND_NONNEG, &a->k, err))) return st;
  if ((st = fr_cfg_real(m, "damping", FR_OPTIONAL, FR_BOUND_NONNEG, &a->c, err))) return st;
  return fr_cfg_real(m, "arm", FR_REQUIRED, FR_BOUND_POS, &a->arm, err);
}
