/* Step stage "world step": the exact dWorldStep over h, then a check that every body stayed
 * finite and bounded; a failure names the body and the time. */
#include <math.h>

#include "vehicle_internal.h"

#define FR_MAX_SPEED 1e3   /* [m/s] */
#define FR_MAX_SPIN 1e4    /* [rad/s] */

static int fr_body_bad(dBodyID b) {
  const dReal *p = dBodyGetPosition(b), *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
  for (int k = 0; k < 3; k++)
    if (!isfinite(p[k]) || !isfinite(v[k]) || !isfinite(w[k]) || fabs(v[k]) > FR_MAX_SPEED ||
        fabs(w[k]) > FR_MAX_SPIN)
      return 1;
  return 0;
}

frStatus fr_stage_world(frVehicle *v, double t, double h, frError *err) {
  if (!dWorldStep(v->world, h))
    return fr_error_set(err, FR_ERR_SOLVER, "ODE world step failed at t = %.6f s", t);
  if (fr_body_bad(v->chassis))
    return fr_error_set(err, FR_ERR_DIVERGED, "chassis diverged at t = %.6f s", t);
  static const char *const part[3] = {"lower arm", "knuckle", "strut rod"};
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!isfinite(v->c[i].spin_rate) || fabs(v->c[i].spin_rate) > FR_MAX_SPIN)
      return fr_error_set(err, FR_ERR_DIVERGED, "%s wheel spin diverged at t = %.6f s",
                          fr_corner_name(i), t);
    dBodyID b[3] = {v->c[i].lca, v->c[i].knuckle, v->c[i].rod};
    for (int k = 0; k < 3; k++)
      if (fr_body_bad(b[k]))
        return fr_error_set(err, FR_ERR_DIVERGED, "%s %s diverged at t = %.6f s",
                            fr_corner_name(i), part[k], t);
  }
  return FR_OK;
}
