/* The stage list of a step (clear the force buffer, control hook, corner holds, road contact,
 * tires, suspension, apply the buffer, world step) and the plugin's per-step calls over it;
 * per-corner results, speed and drive settings, the control hook. */
#include <math.h>
#include <string.h>

#include "vehicle_internal.h"

/* The bodies' mirror refreshed from ODE: the head of a force evaluation after the host (or a
 * pose set) moved them; the step's own mirror is the world stage's. */
static frStatus fr_stage_kinematics(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)a, (void)err;
  fr_vehicle_mirror(v);
  return FR_OK;
}

static frStatus fr_stage_clear(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)a, (void)err;
  memset(v->d.force, 0, sizeof v->d.force);
  return FR_OK;
}

/* The step's drive torques start as the settings; the hook (the driver) may set its own. */
static frStatus fr_stage_control(frVehicle *v, const frStepArgs *a, frError *err) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    v->d.c[i].next.drive_torque = v->d.c[i].drive_torque;
  return v->control ? v->control(v, a->t, a->h, v->control_user, err) : FR_OK;
}

/* Before a step: the held corners' servo velocities that reach their target height in one
 * step (handed to the joints by the apply stage). */
static frStatus fr_stage_hold(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!v->j[i].hold || a->h <= 0.0) continue;
    v->d.c[i].hold_vel = (v->d.c[i].hold_z - v->d.wheel[i].wc[2]) / a->h;
  }
  return FR_OK;
}

/* After the world step: the look-ahead the force stages used becomes the state (the wheel
 * spins and tire relaxation, the step's drive torques, the driver), then the bounds. */
static frStatus fr_stage_integrate(frVehicle *v, const frStepArgs *a, frError *err) {
  if (v->d.next_set & FR_NEXT_TIRE)
    for (int i = 0; i < FR_CORNER_COUNT; i++) {
      frCornerData *c = &v->d.c[i];
      c->tire = c->next.tire;
      c->spin_rate = c->next.spin_rate;
      c->drive_torque = c->next.drive_torque;
    }
  if (v->d.next_set & FR_NEXT_ROAD) fr_vehicle_commit_road(v);
  if (v->d.next_set & FR_NEXT_DRIVER) fr_driver_commit(v, a->t + a->h);
  v->d.next_set = 0;
  return fr_vehicle_check_bounds(v, a->t, err);
}

void fr_vehicle_commit_road(frVehicle *v) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    v->d.c[i].road_last = v->d.c[i].out.road_height;
}

const frStage fr_stages[FR_STAGE_COUNT] = {
    [FR_STAGE_KINEMATICS] = {"kinematics", fr_stage_kinematics, FR_TIMER_SETUP},
    [FR_STAGE_CLEAR] = {"clear", fr_stage_clear, FR_TIMER_SETUP},
    [FR_STAGE_CONTROL] = {"control", fr_stage_control, FR_TIMER_SETUP},
    [FR_STAGE_HOLD] = {"hold", fr_stage_hold, FR_TIMER_SETUP},
    [FR_STAGE_CONTACT] = {"road contact", fr_stage_contact, FR_TIMER_TIRE},
    [FR_STAGE_TIRE] = {"tire", fr_stage_tire, FR_TIMER_TIRE},
    [FR_STAGE_SUSPENSION] = {"suspension", fr_stage_suspension, FR_TIMER_FORCES},
    [FR_STAGE_IMPLICIT] = {"arm bushings, implicit", fr_stage_implicit, FR_TIMER_IMPLICIT},
    [FR_STAGE_APPLY] = {"apply", fr_stage_apply, FR_TIMER_ODE},
    [FR_STAGE_WORLD] = {"world step", fr_stage_world, FR_TIMER_ODE},
    [FR_STAGE_INTEGRATE] = {"integrate", fr_stage_integrate, FR_TIMER_ODE},
    [FR_STAGE_BODY] = {"flexible body", fr_stage_body, FR_TIMER_BODY},
};

/* The next stage of mask after s, or count. */
static int fr_stage_next(unsigned mask, int count, int s) {
  for (s++; s < count && !(mask & (1u << s)); s++)
    ;
  return s;
}

/* The runner itself, inlined into each list's entry (the vehicle's calls then go straight to
 * its table). */
static inline frStatus fr_stage_core(const frStageList *l, void *obj, unsigned mask,
                                     const frStepArgs *a, frStageClock *ck, frError *err) {
  frStatus st = FR_OK;
  int s = fr_stage_next(mask, l->count, -1);
  if (!ck) {
    for (; s < l->count && st == FR_OK; s = fr_stage_next(mask, l->count, s))
      st = l->call(obj, s, a, err);
    return st;
  }
  /* the clock read where the timer changes: a read per group, not per stage (a read costs
     about as much as a small stage) */
  double t0 = *ck->chained ? *ck->clock : fr_clock_seconds();
  *ck->chained = 0;
  for (; s < l->count; s = fr_stage_next(mask, l->count, s)) {
    st = l->call(obj, s, a, err);
    int tm = l->timer(s), n = fr_stage_next(mask, l->count, s);
    if (n < l->count && st == FR_OK && l->timer(n) == tm) continue;
    double t1 = fr_clock_seconds();
    ck->timer[tm] += t1 - t0;
    t0 = t1;
    if (st != FR_OK) break;
  }
  *ck->clock = t0;
  return st;
}

frStatus fr_stage_list_run(const frStageList *l, void *obj, unsigned mask, const frStepArgs *a,
                           frStageClock *ck, frError *err) {
  return fr_stage_core(l, obj, mask, a, ck, err);
}

static frStatus fr_vehicle_stage_call(void *obj, int s, const frStepArgs *a, frError *err) {
  return fr_stages[s].fn(obj, a, err);
}
static int fr_vehicle_stage_timer(int s) { return fr_stages[s].timer; }
static const frStageList fr_vehicle_stage_list = {FR_STAGE_COUNT, fr_vehicle_stage_call,
                                                  fr_vehicle_stage_timer};

frStatus fr_stages_mask(frVehicle *v, unsigned mask, const frStepArgs *a, frError *err) {
  frStageClock ck = {v->d.timer, &v->d.clock, &v->d.clock_chained};
  return fr_stage_core(&fr_vehicle_stage_list, v, mask, a, v->d.timing ? &ck : NULL, err);
}

/* A vehicle of one axle (a K&C vehicle) is not stepped. */
static frStatus fr_vehicle_whole(const frVehicle *v, frError *err) {
  if (v->model->axle_on[0] && v->model->axle_on[1]) return FR_OK;
  return fr_error_set(err, FR_ERR_USAGE,
                      "vehicle %s: a vehicle of one axle is for the K&C rig only, not stepped",
                      v->model->path);
}

/* The host may have moved the bodies since the last step: the mirror first. */
frStatus fr_vehicle_forces(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  if (fr_vehicle_whole(v, err)) return err->status;
  frStepArgs a = {road, t, h};
  return fr_stages_run(v, FR_STAGE_KINEMATICS, FR_STAGE_APPLY, &a, err);
}

/* After the host's world step: the mirror, the commit and the flexible body. */
frStatus fr_vehicle_advance(frVehicle *v, double t, double h, frError *err) {
  if (fr_vehicle_whole(v, err)) return err->status;
  frStepArgs a = {NULL, t, h};
  unsigned mask = FR_STAGE_BIT(FR_STAGE_KINEMATICS) | FR_STAGE_BIT(FR_STAGE_INTEGRATE);
  return fr_stages_mask(v, mask | (v->flex.mb ? FR_STAGE_BIT(FR_STAGE_BODY) : 0u), &a, err);
}

/* The mirror is current (the last world step, the build, a restore, a speed or pose set, a
 * sync left it): the forces, the world step and the commit. */
frStatus fr_vehicle_step(frVehicle *v, const frRoad *road, double t, double h, frError *err) {
  if (fr_vehicle_whole(v, err)) return err->status;
  frStepArgs a = {road, t, h};
  /* a vehicle without a flexible body has no body stage */
  unsigned mask = FR_STAGES_RANGE(FR_STAGE_CLEAR, FR_STAGE_INTEGRATE);
  return fr_stages_mask(v, mask | (v->flex.mb ? FR_STAGE_BIT(FR_STAGE_BODY) : 0u), &a, err);
}

void fr_vehicle_sync(frVehicle *v) { fr_vehicle_mirror(v); }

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
  const double *R = v->d.rot[FR_BODY_CHASSIS];
  double fx[3] = {R[0] * speed - v->d.ground_speed, R[4] * speed, R[8] * speed};
  static const double still[3] = {0, 0, 0};
  for (int k = 0; k < FR_BODY_COUNT; k++)
    if (v->body[k]) fr_body_vel_set(v, k, fx, still);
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
  v->d.c[corner].next.drive_torque = torque; /* set from a control hook: this step's too */
  return FR_OK;
}

void fr_vehicle_set_chassis_load(frVehicle *v, const double force[3], const double torque[3]) {
  for (int k = 0; k < 3; k++) {
    v->d.load_force[k] = force ? force[k] : 0.0;
    v->d.load_torque[k] = torque ? torque[k] : 0.0;
  }
}

void fr_vehicle_set_damper_scale(frVehicle *v, double scale) { v->d.damper_scale = scale; }
