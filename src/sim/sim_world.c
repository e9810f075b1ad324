/* Step stages "apply" and "world step": the force buffer handed to the ODE bodies (through
 * fr_ode_add_load, the one place that adds loads to ODE bodies) and the holds' servo
 * velocities to their joints, the exact dWorldStep over h and the bodies' state mirrored into
 * the data; the check (after the commit) that every body stayed finite and bounded, a failure
 * naming the body and the time. */
#include <math.h>

#include "vehicle_internal.h"

void fr_ode_add_load(dBodyID b, const double f[3], const double p[3], const double t[3]) {
  if (p)
    dBodyAddForceAtPos(b, f[0], f[1], f[2], p[0], p[1], p[2]);
  else
    dBodyAddForce(b, f[0], f[1], f[2]);
  dBodyAddTorque(b, t[0], t[1], t[2]);
}

frStatus fr_stage_apply(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int k = 0; k < FR_BODY_COUNT; k++)
    fr_ode_add_load(v->body[k], v->d.force[k].f, NULL, v->d.force[k].t);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (v->j[i].hold && a->h > 0.0)
      dJointSetLMotorParam(v->j[i].hold, dParamVel, v->d.c[i].hold_vel);
  return FR_OK;
}

/* How far a body is beyond the limits: infinity when not finite, else the largest of
 * |v| / FR_MAX_SPEED and |w| / FR_MAX_SPIN (above 1: diverged). */
static double fr_body_excess(const frBodyState *b) {
  double e = 0.0;
  for (int k = 0; k < 3; k++) {
    if (!isfinite(b->pos[k]) || !isfinite(b->lvel[k]) || !isfinite(b->avel[k])) return INFINITY;
    e = fmax(e, fmax(fabs(b->lvel[k]) / FR_MAX_SPEED, fabs(b->avel[k]) / FR_MAX_SPIN));
  }
  return e;
}

/* Every body finite and within the limits, every wheel spin too: the check's quick answer
 * (|x| <= M is |x| / M <= 1 for the limits' exact M; a NaN fails each comparison). */
static int fr_all_within(const frVehicle *v) {
  int ok = 1;
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const frBodyState *b = &v->d.body[k];
    for (int j = 0; j < 3; j++)
      ok &= (b->pos[j] - b->pos[j] == 0.0) & (fabs(b->lvel[j]) <= FR_MAX_SPEED) &
            (fabs(b->avel[j]) <= FR_MAX_SPIN);
  }
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    ok &= fabs(v->d.c[i].spin_rate) <= FR_MAX_SPIN;
  return ok;
}

/* The bodies and spins against their bounds: the body furthest beyond them is named (a
 * divergence starts at the lightest, stiffest element and spreads through the joints within
 * the step). */
frStatus fr_vehicle_check_bounds(const frVehicle *v, double t, frError *err) {
  if (fr_all_within(v)) return FR_OK;
  double worst = fr_body_excess(&v->d.body[FR_BODY_CHASSIS]);
  int wb = FR_BODY_CHASSIS, wc = -1; /* worst body; corner of a wheel spin, or -1 */
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    double s = fabs(v->d.c[i].spin_rate) / FR_MAX_SPIN;
    if (!isfinite(v->d.c[i].spin_rate)) s = INFINITY;
    if (s > worst || (isinf(s) && !isinf(worst))) worst = s, wc = i;
    for (int r = 0; r < FR_ROLE_COUNT; r++) {
      int k = fr_body_index(i, r);
      double e = fr_body_excess(&v->d.body[k]);
      if (e > worst || (isinf(e) && wc < 0 && wb == FR_BODY_CHASSIS)) worst = e, wb = k, wc = -1;
    }
  }
  if (worst <= 1.0) return FR_OK;
  if (wc >= 0)
    return fr_error_set(err, FR_ERR_DIVERGED, "%s wheel spin diverged at t = %.6f s",
                        fr_corner_name(wc), t);
  char name[64];
  fr_body_name_of(v->model, wb, name, sizeof name);
  return fr_error_set(err, FR_ERR_DIVERGED, "%s diverged at t = %.6f s", name, t);
}

/* The step, and the bodies' state mirrored (checked by the integrate stage). */
frStatus fr_stage_world(frVehicle *v, const frStepArgs *a, frError *err) {
  if (!dWorldStep(v->world, a->h))
    return fr_error_set(err, FR_ERR_SOLVER, "ODE world step failed at t = %.6f s", a->t);
  fr_vehicle_mirror(v);
  return FR_OK;
}
