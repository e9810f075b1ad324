/* The stage list of a step (clear the force buffer, control hook, corner holds, road contact,
 * tires, suspension, apply the buffer, world step) and the plugin's per-step calls over it;
 * per-corner results, speed and drive settings, the control hook and the quasi-static corner
 * hold. */
#include <math.h>
#include <string.h>

#include "vehicle_internal.h"

static frStatus fr_stage_clear(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)a, (void)err;
  memset(v->d.force, 0, sizeof v->d.force);
  return FR_OK;
}

static frStatus fr_stage_control(frVehicle *v, const frStepArgs *a, frError *err) {
  return v->control ? v->control(v, a->t, a->h, v->control_user, err) : FR_OK;
}

/* Before a step: the held corners' servo velocities reach their target height in one step. */
static frStatus fr_stage_hold(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!v->j[i].hold || a->h <= 0.0) continue;
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    dJointSetLMotorParam(v->j[i].hold, dParamVel, (v->d.c[i].hold_z - p[2]) / a->h);
  }
  return FR_OK;
}

const frStage fr_stages[FR_STAGE_COUNT] = {
    [FR_STAGE_CLEAR] = {"clear", fr_stage_clear, FR_TIMER_SETUP},
    [FR_STAGE_CONTROL] = {"control", fr_stage_control, FR_TIMER_SETUP},
    [FR_STAGE_HOLD] = {"hold", fr_stage_hold, FR_TIMER_SETUP},
    [FR_STAGE_CONTACT] = {"road contact", fr_stage_contact, FR_TIMER_TIRE},
    [FR_STAGE_TIRE] = {"tire", fr_stage_tire, FR_TIMER_TIRE},
    [FR_STAGE_SUSPENSION] = {"suspension", fr_stage_suspension, FR_TIMER_FORCES},
    [FR_STAGE_IMPLICIT] = {"arm bushings, implicit", fr_stage_implicit, FR_TIMER_IMPLICIT},
    [FR_STAGE_APPLY] = {"apply", fr_stage_apply, FR_TIMER_ODE},
    [FR_STAGE_WORLD] = {"world step", fr_stage_world, FR_TIMER_ODE},
    [FR_STAGE_BODY] = {"flexible body", fr_stage_body, FR_TIMER_BODY},
};

frStatus fr_stages_run(frVehicle *v, int first, int last, const frStepArgs *a, frError *err) {
  frStatus st = FR_OK;
  if (!v->d.timing) {
    for (int s = first; s <= last && st == FR_OK; s++)
      st = fr_stages[s].fn(v, a, err);
    return st;
  }
  /* the clock read where the timer changes: a read per group, not per stage (a read costs
     about as much as a small stage) */
  double t0 = v->d.clock_chained ? v->d.clock : fr_clock_seconds();
  v->d.clock_chained = 0;
  for (int s = first; s <= last; s++) {
    st = fr_stages[s].fn(v, a, err);
    int tm = fr_stages[s].timer;
    if (s < last && st == FR_OK && fr_stages[s + 1].timer == tm) continue;
    double t1 = fr_clock_seconds();
    v->d.timer[tm] += t1 - t0;
    t0 = t1;
    if (st != FR_OK) break;
  }
  v->d.clock = t0;
  return st;
}

/* A vehicle of one axle (a K&C vehicle) is not stepped. */
static frStatus fr_vehicle_whole(const frVehicle *v, frError *err) {
  if (v->model->axle_on[0] && v->model->axle_on[1]) return FR_OK;
  return fr_error_set(err, FR_ERR_USAGE,
                      "vehicle %s: a vehicle of one axle is for the K&C rig only, not stepped",
                      v->model->path);
}

frStatus fr_vehicle_forces(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  if (fr_vehicle_whole(v, err)) return err->status;
  frStepArgs a = {road, t, h};
  return fr_stages_run(v, FR_STAGE_CLEAR, FR_STAGE_APPLY, &a, err);
}

frStatus fr_vehicle_step(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  if (fr_vehicle_whole(v, err)) return err->status;
  frStepArgs a = {road, t, h};
  /* a vehicle without a flexible body has no body stage */
  return fr_stages_run(v, FR_STAGE_CLEAR, v->flex.mb ? FR_STAGE_BODY : FR_STAGE_WORLD, &a, err);
}

void fr_vehicle_set_control(frVehicle *v, frControlFn fn, void *user) {
  v->control = fn;
  v->control_user = fn ? user : NULL;
}

const frCornerOut *fr_vehicle_corner_out(const frVehicle *v, int corner) {
  return corner >= 0 && corner < FR_CORNER_COUNT ? &v->d.c[corner].out : NULL;
}

void fr_vehicle_set_ground(frVehicle *v, double ground_speed, double road_shift) {
  v->d.ground_speed = ground_speed;
  v->d.road_shift = road_shift;
}

void fr_vehicle_set_speed(frVehicle *v, double speed) {
  const dReal *R = dBodyGetRotation(v->body[FR_BODY_CHASSIS]);
  double fx[3] = {R[0] * speed - v->d.ground_speed, R[4] * speed, R[8] * speed};
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    if (!v->body[k]) continue;
    dBodySetLinearVel(v->body[k], fx[0], fx[1], fx[2]);
    dBodySetAngularVel(v->body[k], 0, 0, 0);
  }
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(v->model, i)) continue;
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    double r = p[2] - v->d.c[i].out.road_height;
    if (!(r > 0.05)) r = v->model->corner[i].tire.r0;
    v->d.c[i].spin_rate = speed / r;
  }
  fr_vehicle_mirror(v);
}

frStatus fr_vehicle_set_drive_torque(frVehicle *v, int corner, double torque) {
  if (corner < 0 || corner >= FR_CORNER_COUNT) return FR_ERR_USAGE;
  v->d.c[corner].drive_torque = torque;
  return FR_OK;
}

void fr_vehicle_set_chassis_load(frVehicle *v, const double force[3], const double torque[3]) {
  for (int k = 0; k < 3; k++) {
    v->d.load_force[k] = force ? force[k] : 0.0;
    v->d.load_torque[k] = torque ? torque[k] : 0.0;
  }
}

void fr_vehicle_set_damper_scale(frVehicle *v, double scale) { v->d.damper_scale = scale; }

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
