/* The scripted run: load the scenario and vehicle, build the road, make the ODE data, settle
 * to static equilibrium at rest, bring the vehicle to speed and run it in under the driver,
 * then the fixed-step loop (the vehicle's stage list with the driver as its control hook,
 * monitors, outputs) and the output files. Input errors are found before anything is written. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_internal.h"
#include "vehicle_internal.h"

#define FR_G 9.81                     /* [m/s^2] */
#define FR_RUN_VEHICLE_SET "vehicle." /* key prefix of the overrides of the vehicle file */

/* A JSON number, or null where it is not finite. */
static json_t *fr_jreal(double x) { return isfinite(x) ? json_real(x) : json_null(); }

/* Static equilibrium report: wheel loads, their sum against the weight, the front share
 * against the one the centre of mass gives, ride heights. */
static json_t *fr_static_info(const frVehicle *v, double t_settle) {
  const frVehicleModel *m = v->model;
  double W = fr_vehicle_model_mass(m) * FR_G, sum = 0.0, front = 0.0, mx = 0.0, xf = 0.0, xr = 0.0;
  json_t *loads = json_object(), *rh = json_object(), *travel = json_object();
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerOut *o = fr_vehicle_corner_out(v, i);
    sum += o->tire_fz;
    if (i < 2) front += o->tire_fz;
    double pw[3];
    fr_wheel_centre(v, i, pw, NULL);
    if (i < 2)
      xf += 0.5 * pw[0];
    else
      xr += 0.5 * pw[0];
    json_object_set_new(loads, fr_corner_name(i), fr_jreal(o->tire_fz));
    json_object_set_new(travel, fr_corner_name(i), fr_jreal(o->travel));
    /* ride height: the body point at the design wheel centre, its height above the ground
       (design: the design wheel-centre height) and its height above the wheel centre (design:
       0; negative when the wheel stands in bump) */
    dBodyID ch = fr_vehicle_chassis(v);
    const dReal *Rc = dBodyGetRotation(ch), *pc = dBodyGetPosition(ch);
    const double *d = m->corner[i].hp[FR_HP_WHEEL_CENTRE];
    double zb = pc[2] + Rc[8] * (d[0] - m->chassis.cg[0]) + Rc[9] * (d[1] - m->chassis.cg[1]) +
                Rc[10] * (d[2] - m->chassis.cg[2]);
    json_object_set_new(rh, fr_corner_name(i),
                        json_pack("{s:o,s:o,s:o}", "body_point_height_m", fr_jreal(zb),
                                  "body_above_wheel_centre_m", fr_jreal(zb - pw[2]),
                                  "wheel_centre_height_m", fr_jreal(pw[2])));
  }
  double msum = 0.0;
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    dMass dm;
    dBodyGetMass(v->body[k], &dm);
    mx += dm.mass * dBodyGetPosition(v->body[k])[0];
    msum += dm.mass;
  }
  double xcg = mx / msum, share_cg = (xcg - xr) / (xf - xr);
  return json_pack("{s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:o}", "settle_time_s", fr_jreal(t_settle),
                   "weight_N", fr_jreal(W), "wheel_load_sum_N", fr_jreal(sum),
                   "wheel_load_sum_error", fr_jreal(sum / W - 1.0), "front_share",
                   fr_jreal(front / sum), "front_share_from_cg", fr_jreal(share_cg),
                   "wheel_loads_N", loads, "ride_heights", rh, "strut_compression_m", travel);
}

/* The force balance of the settled state: the wheel loads sum to the weight within
 * FR_STATIC_LOAD_TOL, else the settle has not found the equilibrium. */
static frStatus fr_static_check(const frVehicle *v, double t_settle, frError *err) {
  double W = fr_vehicle_model_mass(v->model) * FR_G, sum = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    sum += fr_vehicle_corner_out(v, i)->tire_fz;
  if (fabs(sum / W - 1.0) <= FR_STATIC_LOAD_TOL) return FR_OK;
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "settling at rest: no static equilibrium after %.4g s: the wheel loads "
                      "sum to %.6g N against the weight %.6g N (%+.3g %%, tolerance %g %%)",
                      t_settle, sum, W, 100.0 * (sum / W - 1.0), 100.0 * FR_STATIC_LOAD_TOL);
}

typedef struct frRunCtx {
  frScenario s;
  frVehicleModel *model;
  frRoad *road;
  dWorldID world;
  dThreadingImplementationID threading; /* the world's own (ODE's default is shared) */
  frVehicle *veh;
  frRecorder rec;
  frMonitor mon;
  frRunTimings *tm; /* or NULL */
  double t_run_in0; /* wall clock when the run-in starts [s] */
} frRunCtx;

static double fr_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The overrides split by their keys: "vehicle.K=V" goes to the vehicle file (and its corner
 * files) as K=V, the others to the scenario; two new NULL-terminated lists. */
static frStatus fr_run_split_set(const char *const *ov, const char ***scn, const char ***veh,
                                 frError *err) {
  size_t n = 0, ns = 0, nv = 0;
  while (ov && ov[n])
    n++;
  *scn = malloc((n + 1) * sizeof **scn), *veh = malloc((n + 1) * sizeof **veh);
  if (!*scn || !*veh) return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
  for (size_t i = 0; i < n; i++)
    if (!strncmp(ov[i], FR_RUN_VEHICLE_SET, strlen(FR_RUN_VEHICLE_SET)))
      (*veh)[nv++] = ov[i];
    else
      (*scn)[ns++] = ov[i];
  (*scn)[ns] = (*veh)[nv] = NULL;
  return FR_OK;
}

static frStatus fr_run_prepare(frRunCtx *c, const char *path, const char *const *ov, frError *err) {
  const char **scn = NULL, **veh = NULL;
  frStatus st = fr_run_split_set(ov, &scn, &veh, err);
  if (st == FR_OK) st = fr_scenario_load(path, scn, &c->s, err);
  if (st == FR_OK)
    st = fr_vehicle_model_load_at(c->s.vehicle_path, veh, strlen(FR_RUN_VEHICLE_SET), &c->model,
                                  err);
  free(scn), free(veh);
  if (st != FR_OK) return st;
  double half_track = 0.5 * (fabs(c->model->corner[0].hp[FR_HP_WHEEL_CENTRE][1]) +
                             fabs(c->model->corner[1].hp[FR_HP_WHEEL_CENTRE][1]));
  double x0 = c->s.x_start - c->model->wheelbase - 5.0;
  double x1 = c->s.x_start + c->s.speed * (c->s.run_in + c->s.duration) + 10.0;
  return fr_road_build(c->s.feat, c->s.nfeat, half_track, x0, x1, &c->road, err);
}

/* The vehicle's time after k steps of the loop [s] (t = 0 at the end of the run-in). */
static double fr_run_time(const frRunCtx *c, long k) { return (double)k * c->s.dt; }

/* After step k: the monitors, and the sample every `every` steps (the caller times both as the
 * output). */
static frStatus fr_run_after_step(frRunCtx *c, long k, long every, frError *err) {
  frVehicle *v = c->veh;
  dBodyID ch = fr_vehicle_chassis(v);
  double vb = dBodyGetLinearVel(ch)[0] + c->s.speed;
  frStatus st = fr_monitor_step(&c->mon, v, fr_run_time(c, k), vb, k > 0, err);
  if (st != FR_OK || k % every != 0 || k < -every) return st;
  const dReal *p = dBodyGetPosition(ch), *vel = dBodyGetLinearVel(ch);
  double shift = c->s.speed * (fr_run_time(c, k) + c->s.run_in);
  fr_recorder_sample(&c->rec, v, fr_run_time(c, k), p[0] - c->model->chassis.cg[0] + shift,
                     vel[0] + c->s.speed, v->d.drive.torque);
  return FR_OK;
}

/* The stage timers of the recorded steps into the run's timings, per step [us]. */
static void fr_run_timings(frRunCtx *c, long n_run) {
  const double *tm = c->veh->d.timer, n = (double)n_run;
  c->tm->us_tire = 1e6 * (tm[FR_STAGE_CONTACT] + tm[FR_STAGE_TIRE]) / n;
  c->tm->us_forces =
      1e6 *
      (tm[FR_STAGE_CLEAR] + tm[FR_STAGE_HOLD] + tm[FR_STAGE_SUSPENSION] + tm[FR_STAGE_APPLY]) / n;
  c->tm->us_ode = 1e6 * tm[FR_STAGE_WORLD] / n;
  c->tm->us_output = 1e6 * (tm[FR_STAGE_CONTROL] + tm[FR_TIMER_OUTPUT]) / n;
}

/* The run-in and the recorded steps: each the vehicle's stage list (the driver its control
 * hook), the monitors and the outputs; the stage timers run over the recorded steps. */
static frStatus fr_run_loop(frRunCtx *c, frRunProgress progress, void *user, frError *err) {
  long n_in = lround(c->s.run_in / c->s.dt), n_run = lround(c->s.duration / c->s.dt);
  long every = lround(1.0 / (c->s.rate * c->s.dt));
  double w0 = 0.0;
  frVehicleData *d = &c->veh->d;
  frStatus st = FR_OK;
  c->t_run_in0 = fr_now();
  for (long i = -n_in; i < n_run && st == FR_OK; i++) {
    if (i == 0) {
      w0 = fr_now();
      if (c->tm) c->tm->wall_run_in = w0 - c->t_run_in0;
      d->timing = c->tm != NULL;
    }
    st = fr_vehicle_step(c->veh, c->road, fr_run_time(c, i), c->s.dt, err);
    long k = i + 1; /* the state is now at time k dt */
    double ts = d->timing ? fr_now() : 0.0;
    if (st == FR_OK) st = fr_run_after_step(c, k, every, err);
    if (d->timing) d->timer[FR_TIMER_OUTPUT] += fr_now() - ts;
    if (progress && k > 0 && k % 2000 == 0) progress((double)k / (double)n_run, user);
  }
  d->timing = 0;
  if (c->tm && n_run > 0) {
    c->tm->steps = n_run, c->tm->dt = c->s.dt, c->tm->duration = (double)n_run * c->s.dt;
    c->tm->wall_loop = fr_now() - w0;
    /* the floor: as many bare steps of the same world, no forces added (the recorded state is
       kept; the bodies only fall) */
    if (st == FR_OK) {
      double f0 = fr_now();
      for (long i = 0; i < n_run; i++)
        dWorldStep(c->world, c->s.dt);
      c->tm->us_floor = 1e6 * (fr_now() - f0) / (double)n_run;
    }
    fr_run_timings(c, n_run);
  }
  return st;
}

frStatus fr_run_scenario(const char *scenario_path, const char *const *overrides,
                         const char *out_dir, frRunProgress progress, void *user, frError *err) {
  return fr_run_scenario_timed(scenario_path, overrides, out_dir, progress, user, NULL, err);
}

/* Settle at rest and check the force balance; the static report into *info and the static
 * stop warnings. A failure is a run error (the files are still written). */
static frStatus fr_run_settle(frRunCtx *c, json_t **info, frError *err) {
  double t_settle = 0.0, ws = fr_now();
  frStatus st =
      fr_vehicle_settle(c->veh, c->road, c->s.dt, c->s.settle_max, c->s.settle_tol, &t_settle, err);
  if (c->tm) c->tm->wall_settle = fr_now() - ws;
  *info = fr_static_info(c->veh, t_settle);
  if (st == FR_OK) st = fr_static_check(c->veh, t_settle, err);
  if (st == FR_OK) fr_monitor_static(c->veh, c->s.warnings);
  return st;
}

/* At speed: driver, run-in and the recorded loop under the monitors. */
static frStatus fr_run_drive(frRunCtx *c, frRunProgress progress, void *user, frError *err) {
  fr_vehicle_set_damper_scale(c->veh, c->s.damper_scale);
  fr_vehicle_set_ground(c->veh, c->s.speed, 0.0);
  fr_vehicle_set_speed(c->veh, c->s.speed);
  fr_driver_start(c->veh, c->s.speed, c->s.run_in, c->s.kp, c->s.ki);
  fr_monitor_init(&c->mon, c->s.speed, c->s.dt);
  frStatus st = fr_run_loop(c, progress, user, err);
  fr_monitor_report(&c->mon, c->s.warnings);
  return st;
}

/* The run's world with a threading implementation of its own: ODE's built-in default is one
 * for all worlds, and two worlds stepped at once in two threads through it crash. */
static frStatus fr_run_world(frRunCtx *c, frError *err) {
  c->world = dWorldCreate();
  c->threading = dThreadingAllocateSelfThreadedImplementation();
  if (!c->world || !c->threading)
    return fr_error_set(err, FR_ERR_ODE, "cannot create the ODE world and its threading");
  dWorldSetStepThreadingImplementation(c->world, dThreadingImplementationGetFunctions(c->threading),
                                       c->threading);
  dWorldSetGravity(c->world, 0, 0, -FR_G);
  return FR_OK;
}

/* Input errors (load, road, assembly, recorder) return before anything is written; from the
 * settle on, a failure still writes the channels so far and a summary with the error. */
frStatus fr_run_scenario_timed(const char *scenario_path, const char *const *overrides,
                               const char *out_dir, frRunProgress progress, void *user,
                               frRunTimings *timings, frError *err) {
  frRunCtx c;
  memset(&c, 0, sizeof c);
  c.tm = timings;
  double wall0 = fr_now();
  if (timings) memset(timings, 0, sizeof *timings);
  frStatus st = fr_run_prepare(&c, scenario_path, overrides, err);
  json_t *info = NULL;
  if (st == FR_OK) st = fr_run_world(&c, err);
  if (st == FR_OK) {
    double off[3] = {c.s.x_start, 0.0, 0.0};
    st = fr_vehicle_build(c.model, c.world, off, &c.veh, err);
    if (timings) timings->wall_load = fr_now() - wall0;
    size_t rows = (size_t)lround(c.s.duration * c.s.rate) + 2;
    if (st == FR_OK) st = fr_recorder_init(&c.rec, c.veh, &c.s, rows, err);
  }
  if (st == FR_OK) {
    frError run_err;
    fr_error_clear(&run_err);
    frStatus rs = fr_run_settle(&c, &info, &run_err);
    if (rs == FR_OK) rs = fr_run_drive(&c, progress, user, &run_err);
    double ww = fr_now();
    st = fr_run_write(&c.s, c.model, &c.rec, info, out_dir, &run_err, err);
    if (timings) timings->wall_write = fr_now() - ww;
    info = NULL;
    if (rs != FR_OK) {
      *err = run_err;
      st = rs;
    }
  }
  if (info) json_decref(info);
  /* the whole run's wall time without the floor measurement */
  if (timings)
    timings->wall_total = fr_now() - wall0 - 1e-6 * timings->us_floor * (double)timings->steps;
  fr_recorder_free(&c.rec);
  fr_vehicle_destroy(c.veh);
  if (c.world) dWorldDestroy(c.world);
  if (c.threading) dThreadingFreeImplementation(c.threading);
  fr_road_free(c.road);
  fr_vehicle_model_free(c.model);
  fr_scenario_free(&c.s);
  return st;
}
