/* Step stages "apply" and "world step": the force buffer handed to the ODE bodies (through
 * fr_ode_add_load, the one place that adds loads to ODE bodies) and the holds' servo
 * velocities to their joints, the exact dWorldStep over h and the bodies' state mirrored into
 * the data; the check (after the commit) that every body stayed finite and bounded, a failure
 * naming the body and the time. The world's side besides: a run's world made and freed, its
 * damping for the settle, the holds' joints (a corner's height servo, the chassis fixed to
 * the world), the links' reaction feedback. */
#include <math.h>
#include <string.h>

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

/* ---- the world's side ---- */

frStatus fr_world_make(dWorldID *world, dThreadingImplementationID *threading, frError *err) {
  *world = dWorldCreate();
  *threading = dThreadingAllocateSelfThreadedImplementation();
  if (!*world || !*threading)
    return fr_error_set(err, FR_ERR_ODE, "cannot create the ODE world and its threading");
  dWorldSetStepThreadingImplementation(*world, dThreadingImplementationGetFunctions(*threading),
                                       *threading);
  dWorldSetGravity(*world, 0, 0, -FR_GRAVITY);
  return FR_OK;
}

void fr_world_free(dWorldID world, dThreadingImplementationID threading) {
  if (world) dWorldDestroy(world);
  if (threading) dThreadingFreeImplementation(threading);
}

void fr_vehicle_world_damping(frVehicle *v, const double set[2], double old[2]) {
  if (old) old[0] = dWorldGetLinearDamping(v->world), old[1] = dWorldGetAngularDamping(v->world);
  dWorldSetLinearDamping(v->world, set[0]);
  dWorldSetAngularDamping(v->world, set[1]);
}

void fr_vehicle_link_feedback(frVehicle *v, int i, dJointFeedback *fb) {
  dJointSetFeedback(v->j[i].link, fb);
}

void fr_vehicle_fix_chassis(frVehicle *v) {
  const int k = FR_BODY_CHASSIS;
  memcpy(v->d.fix_pos, v->ode[k].pos, sizeof v->d.fix_pos);
  memcpy(v->d.fix_quat, v->ode[k].quat, sizeof v->d.fix_quat);
  memcpy(v->d.fix_rot, v->ode[k].rot, sizeof v->d.fix_rot);
  if (!v->j_fix) {
    v->j_fix = dJointCreateFixed(v->world, 0);
    dJointAttach(v->j_fix, v->body[k], 0);
  }
  dJointSetFixed(v->j_fix);
}

void fr_vehicle_fix_set(frVehicle *v) { dJointSetFixed(v->j_fix); }

/* The quasi-static corner hold: one servo row on the knuckle's height. */
frStatus fr_vehicle_corner_hold(frVehicle *v, int corner, int on, double dz, frError *err) {
  if (corner < 0 || corner >= FR_CORNER_COUNT || !fr_corner_on(v->model, corner))
    return fr_error_set(err, FR_ERR_USAGE, "corner_hold: no corner %d", corner);
  dJointID *hold = &v->j[corner].hold;
  if (!on) {
    if (*hold) dJointDestroy(*hold);
    *hold = 0;
    int any = 0;
    for (int i = 0; i < FR_CORNER_COUNT; i++)
      any |= v->j[i].hold != 0;
    if (!any && v->j_fix) dJointDestroy(v->j_fix), v->j_fix = 0;
    return FR_OK;
  }
  if (!v->j_fix) fr_vehicle_fix_chassis(v);
  if (!*hold) {
    /* one constraint row: the knuckle's vertical velocity, servoed to the target height */
    *hold = dJointCreateLMotor(v->world, 0);
    dJointAttach(*hold, fr_corner_body(v, corner, FR_ROLE_KNUCKLE), 0);
    dJointSetLMotorNumAxes(*hold, 1);
    dJointSetLMotorAxis(*hold, 0, 0, 0, 0, 1);
    dJointSetLMotorParam(*hold, dParamFMax, 1e7);
  }
  v->d.c[corner].hold_z =
      v->model->corner[corner].hp[FR_HP_WHEEL_CENTRE][2] + v->geo.offset[2] + dz;
  return FR_OK;
}
