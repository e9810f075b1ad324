/* The plugin's per-step calls: forces of the whole vehicle (road contact, tires, suspension,
 * in this order), the step, per-corner results, speed and drive settings, and the
 * quasi-static corner hold. */
#include <math.h>

#include "vehicle_internal.h"

static void fr_hold_update(frVehicle *v, double h);

frStatus fr_vehicle_forces(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  (void)t, (void)err;
  fr_hold_update(v, h);
  fr_stage_contact(v, road);
  fr_stage_tire(v, h);
  fr_stage_suspension(v);
  return FR_OK;
}

frStatus fr_vehicle_step(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  frStatus st = fr_vehicle_forces(v, road, t, h, err);
  if (st != FR_OK) return st;
  return fr_stage_world(v, t, h, err);
}

const frCornerOut *fr_vehicle_corner_out(const frVehicle *v, int corner) {
  return &v->c[corner].out;
}

void fr_vehicle_set_ground(frVehicle *v, double ground_speed, double road_shift) {
  v->ground_speed = ground_speed;
  v->road_shift = road_shift;
}

void fr_vehicle_set_speed(frVehicle *v, double speed) {
  const dReal *R = dBodyGetRotation(v->chassis);
  double fx[3] = {R[0] * speed - v->ground_speed, R[4] * speed, R[8] * speed};
  dBodySetLinearVel(v->chassis, fx[0], fx[1], fx[2]);
  dBodySetAngularVel(v->chassis, 0, 0, 0);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    frCornerData *d = &v->c[i];
    dBodyID b[3] = {d->lca, d->knuckle, d->rod};
    for (int k = 0; k < 3; k++) {
      dBodySetLinearVel(b[k], fx[0], fx[1], fx[2]);
      dBodySetAngularVel(b[k], 0, 0, 0);
    }
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    double r = p[2] - v->c[i].out.road_height;
    if (!(r > 0.05)) r = v->model->corner[i].tire.r0;
    d->spin_rate = speed / r;
  }
}

void fr_vehicle_set_drive_torque(frVehicle *v, int corner, double torque) {
  if (corner >= 0 && corner < FR_CORNER_COUNT) v->c[corner].drive_torque = torque;
}

void fr_vehicle_set_chassis_load(frVehicle *v, const double force[3], const double torque[3]) {
  for (int k = 0; k < 3; k++) {
    v->load_force[k] = force ? force[k] : 0.0;
    v->load_torque[k] = torque ? torque[k] : 0.0;
  }
}

void fr_vehicle_set_damper_scale(frVehicle *v, double scale) { v->damper_scale = scale; }

frStatus fr_vehicle_corner_hold(frVehicle *v, int corner, int on, double dz, frError *err) {
  if (corner < 0 || corner >= FR_CORNER_COUNT)
    return fr_error_set(err, FR_ERR_USAGE, "corner_hold: no corner %d", corner);
  frCornerData *d = &v->c[corner];
  if (!on) {
    if (d->j_hold) dJointDestroy(d->j_hold);
    d->j_hold = 0;
    int any = 0;
    for (int i = 0; i < FR_CORNER_COUNT; i++) any |= v->c[i].j_hold != 0;
    if (!any && v->j_fix) dJointDestroy(v->j_fix), v->j_fix = 0;
    return FR_OK;
  }
  if (!v->j_fix) {
    v->j_fix = dJointCreateFixed(v->world, 0);
    dJointAttach(v->j_fix, v->chassis, 0);
    dJointSetFixed(v->j_fix);
  }
  if (!d->j_hold) {
    /* one constraint row: the knuckle's vertical velocity, servoed to the target height */
    d->j_hold = dJointCreateLMotor(v->world, 0);
    dJointAttach(d->j_hold, d->knuckle, 0);
    dJointSetLMotorNumAxes(d->j_hold, 1);
    dJointSetLMotorAxis(d->j_hold, 0, 0, 0, 0, 1);
    dJointSetLMotorParam(d->j_hold, dParamFMax, 1e7);
  }
  d->hold_z = v->model->corner[corner].hp[FR_HP_WHEEL_CENTRE][2] + v->offset[2] + dz;
  return FR_OK;
}

/* Before a step: the held corners' servo velocities reach their target height in one step. */
static void fr_hold_update(frVehicle *v, double h) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!v->c[i].j_hold || h <= 0.0) continue;
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    dJointSetLMotorParam(v->c[i].j_hold, dParamVel, (v->c[i].hold_z - p[2]) / h);
  }
}
