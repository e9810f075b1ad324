/* Step stage "world step": the exact dWorldStep over h, then a check that every body stayed
 * finite and bounded; a failure names the body and the time. */
#include <math.h>

#include "vehicle_internal.h"

#define FR_MAX_SPEED 1e3   /* [m/s] */
#define FR_MAX_SPIN 1e4    /* [rad/s] */

/* How far a body is beyond the limits: infinity when not finite, else the largest of
 * |v| / FR_MAX_SPEED and |w| / FR_MAX_SPIN (above 1: diverged). */
static double fr_body_excess(dBodyID b) {
  const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
  double e = 0.0;
  for (int k = 0; k < 3; k++) {
    if (!isfinite(p[k]) || !isfinite(v[k]) || !isfinite(w[k])) return INFINITY;
    e = fmax(e, fmax(fabs(v[k]) / FR_MAX_SPEED, fabs(w[k]) / FR_MAX_SPIN));
  }
  return e;
}

/* After the step: the body furthest beyond the limits is named (a divergence starts at the
 * lightest, stiffest element and spreads through the joints within the step). */
frStatus fr_stage_world(frVehicle *v, double t, double h, frError *err) {
  if (!dWorldStep(v->world, h))
    return fr_error_set(err, FR_ERR_SOLVER, "ODE world step failed at t = %.6f s", t);
  static const char *const part[3] = {"lower arm", "knuckle", "strut rod"};
  double worst = fr_body_excess(v->chassis);
  int wc = -1, wk = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    double s = fabs(v->c[i].spin_rate) / FR_MAX_SPIN;
    if (!isfinite(v->c[i].spin_rate)) s = INFINITY;
    if (s > worst || (isinf(s) && !isinf(worst))) worst = s, wc = i, wk = 3;
    dBodyID b[3] = {v->c[i].lca, v->c[i].knuckle, v->c[i].rod};
    for (int k = 0; k < 3; k++) {
      double e = fr_body_excess(b[k]);
      if (e > worst || (isinf(e) && wc < 0)) worst = e, wc = i, wk = k;
    }
  }
  if (worst <= 1.0) return FR_OK;
  if (wc < 0) return fr_error_set(err, FR_ERR_DIVERGED, "chassis diverged at t = %.6f s", t);
  return fr_error_set(err, FR_ERR_DIVERGED, "%s %s diverged at t = %.6f s", fr_corner_name(wc),
                      wk == 3 ? "wheel spin" : part[wk], t);
}
