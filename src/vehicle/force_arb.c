/* Anti-roll bar ("torsion", the default): a torsion bar with two lever arms linked to the left
 * and right lower arms. For x = dz_l - dz_r: twist = x / arm, torque T = k twist + c twist',
 * vertical link force -T / arm on the left. */
#include "vehicle_internal.h"

typedef struct frArbTorsion {
  double k;   /* torsional stiffness of the bar [N m/rad] */
  double c;   /* torsional damping [N m s/rad] */
  double arm; /* lever arm length [m] */
} frArbTorsion;

static frStatus fr_arb_torsion_read(frCfg m, void *elem, void *p, frError *err) {
  frArbTorsion *a = p;
  frStatus st;
  (void)elem;
  a->c = 0.0;
  if ((st = fr_cfg_real(m, "stiffness", FR_REQUIRED, FR_BOUND_NONNEG, &a->k, err))) return st;
  if ((st = fr_cfg_real(m, "damping", FR_OPTIONAL, FR_BOUND_NONNEG, &a->c, err))) return st;
  return fr_cfg_real(m, "arm", FR_REQUIRED, FR_BOUND_POS, &a->arm, err);
}

static void fr_arb_torsion_force(const void *p, const double *x, const double *v, double *f) {
  const frArbTorsion *a = p;
  double twist = *x / a->arm, rate = *v / a->arm;
  *f = -(a->k * twist + a->c * rate) / a->arm;
}

static void fr_arb_torsion_deriv(const void *p, const double *x, const double *v, double *dfdx,
                                 double *dfdv) {
  const frArbTorsion *a = p;
  (void)x, (void)v;
  *dfdx = -a->k / (a->arm * a->arm), *dfdv = -a->c / (a->arm * a->arm);
}

const frForceOps fr_arb_torsion_ops = {.name = "torsion",
                                       .kind = FR_FORCE_ARB,
                                       .dim = 1,
                                       .size = sizeof(frArbTorsion),
                                       .read = fr_arb_torsion_read,
                                       .force = fr_arb_torsion_force,
                                       .deriv = fr_arb_torsion_deriv};
