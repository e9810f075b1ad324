/* The scripted run: load the scenario and vehicle, build the road, make the ODE data, settle
 * to static equilibrium at rest, bring the vehicle to speed and run it in under the driver,
 * then the fixed-step loop (driver, road contact, tires, suspension, world step, outputs) and
 * the output files. Input errors are found before anything is written. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "sim_internal.h"
#include "vehicle_internal.h"

#define FR_G 9.81 /* [m/s^2] */

/* A JSON number, or null where it is not finite. */
static json_t *fr_jreal(double x) { return isfinite(x) ? json_real(x) : json_null(); }

/* Static equilibrium report: wheel loads, their sum against the weight, the front share
 * against the one the centre of mass gives, ride heights. */
static json_t *fr_static_info(const frVehicle *v, double t_settle) {
  const frVehicleModel *m = v->model;
  double W = fr_vehicle_model_mass(m) * FR_G, sum = 0.0, front = 0.0, mx = 0.0, xf = 0.0, xr = 0.0;
  json_t *loads = json_object(), *rh = json_object(), *travel = json_object();
  dBodyID bodies[1 + 3 * FR_CORNER_COUNT];
  bodies[0] = v->chassis;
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
    const dReal *Rc = dBodyGetRotation(v->chassis), *pc = dBodyGetPosition(v->chassis);
    const double *d = m->corner[i].hp[FR_HP_WHEEL_CENTRE];
    double zb = pc[2] + Rc[8] * (d[0] - m->chassis.cg[0]) + Rc[9] * (d[1] - m->chassis.cg[1]) +
                Rc[10] * (d[2] - m->chassis.cg[2]);
    json_object_set_new(rh, fr_corner_name(i),
                        json_pack("{s:o,s:o,s:o}", "body_point_height_m", fr_jreal(zb),
                                  "body_above_wheel_centre_m", fr_jreal(zb - pw[2]),
                                  "wheel_centre_height_m", fr_jreal(pw[2])));
    bodies[1 + 3 * i] = v->c[i].lca, bodies[2 + 3 * i] = v->c[i].knuckle;
    bodies[3 + 3 * i] = v->c[i].rod;
  }
  double msum = 0.0;
  for (int k = 0; k < 1 + 3 * FR_CORNER_COUNT; k++) {
    dMass dm;
    dBodyGetMass(bodies[k], &dm);
    mx += dm.mass * dBodyGetPosition(bodies[k])[0];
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
  frVehicle *veh;
  frRecorder rec;
  frDriver drv;
  frMonitor mon;
  frRunTimings *tm;        /* or NULL */
  double t_run_in0;        /* wall clock when the run-in starts [s] */
  double dv_prev, dv_high; /* body minus driven-wheel speed: last value, high-passed [m/s] */
} frRunCtx;

/* Corner of the high-pass that moves the speed controller's proportional part from the
 * body onto the driven wheels [Hz]: far below the wheels' fore-aft mode on the lower-arm
 * bushings (20-30 Hz); with the stiff walking-pace gains (kp 20000) the body's speed rings
 * at 4 Hz after the bar with a 2 Hz corner and diverges with 5 Hz, and settles at 1 Hz. */
#define FR_DRIVE_SPLIT_HZ 1.0

static double fr_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static frStatus fr_run_prepare(frRunCtx *c, const char *path, const char *const *ov, frError *err) {
  frStatus st = fr_scenario_load(path, ov, &c->s, err);
  if (st == FR_OK) st = fr_vehicle_model_load(c->s.vehicle_path, NULL, &c->model, err);
  if (st != FR_OK) return st;
  double half_track = 0.5 * (fabs(c->model->corner[0].hp[FR_HP_WHEEL_CENTRE][1]) +
                             fabs(c->model->corner[1].hp[FR_HP_WHEEL_CENTRE][1]));
  double x0 = c->s.x_start - c->model->wheelbase - 5.0;
  double x1 = c->s.x_start + c->s.speed * (c->s.run_in + c->s.duration) + 10.0;
  return fr_road_build(c->s.feat, c->s.nfeat, half_track, x0, x1, &c->road, err);
}

/* One step of the loop: driver, road contact and tires, suspension, world step; stage
 * times added to acc[4] (tire, forces, ode, output) when timing. */
/* The driven wheels' mean rolling speed: spin rate times the loaded radius (the wheel
 * centre's height over the effective road), what a speedometer on the transmission output
 * reads. */
static double fr_run_wheel_speed(const frRunCtx *c, int nd) {
  double s = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!c->model->corner[i].driven) continue;
    double p[3];
    fr_wheel_centre(c->veh, i, p, NULL);
    s += c->veh->c[i].spin_rate * (p[2] - c->veh->c[i].out.road_height);
  }
  return s / nd;
}

/* The high-pass starts as if the body-to-wheel speed difference had long been the steady one
 * of the feed-forward torque (each driven wheel's share less its own rolling resistance,
 * F_x = T / r_l - f_rr F_z, rolls it at V (1 + F_x / C_kappa)), so the drive slip building up
 * at the start of the run-in passes as a short pulse only. */
static void fr_run_split_init(frRunCtx *c, double t_ff) {
  int nd = 0;
  double k = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) nd += c->model->corner[i].driven;
  for (int i = 0; i < FR_CORNER_COUNT && nd > 0; i++) {
    if (!c->model->corner[i].driven) continue;
    const frTireParams *tp = &c->model->corner[i].tire;
    double p[3], fz = c->veh->c[i].out.tire_fz;
    fr_wheel_centre(c->veh, i, p, NULL);
    double rl = p[2] - c->veh->c[i].out.road_height;
    k += (t_ff / nd / rl - tp->f_rr * fz) / tp->c_kappa / nd;
  }
  c->dv_prev = -c->s.speed * k, c->dv_high = 0.0;
}

static frStatus fr_run_step(frRunCtx *c, double t, double *acc, frError *err) {
  double t0 = acc ? fr_now() : 0.0, t1 = 0.0, t2 = 0.0;
  int nd = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) nd += c->model->corner[i].driven;
  /* the world frame moves with the vehicle at the target speed; the road passes under it */
  fr_vehicle_set_ground(c->veh, c->s.speed, c->s.speed * (t + c->s.run_in));
  /* PI speed control on the body's speed, its proportional part moved onto the driven
     wheels' rolling speed above FR_DRIVE_SPLIT_HZ: there the drive torque acts where it is
     measured and only damps the wheel spin. On the body's speed alone, a stiff proportional
     part reaches the body only through the tires and the lower-arm bushings and drives the
     wheels' fore-aft mode on those bushings unstable (at any step). Below it the body's
     speed holds, so the drive slip leaves the equilibrium at speed as it is. */
  double v_body = dBodyGetLinearVel(c->veh->chassis)[0] + c->s.speed;
  double T = fr_driver_update(&c->drv, v_body, c->s.dt);
  if (nd > 0) {
    double dv = v_body - fr_run_wheel_speed(c, nd);
    double a = 1.0 / (1.0 + 6.283185307179586 * FR_DRIVE_SPLIT_HZ * c->s.dt);
    c->dv_high = a * (c->dv_high + dv - c->dv_prev);
    c->dv_prev = dv;
    c->drv.torque = T += c->drv.kp * c->dv_high;
  }
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    fr_vehicle_set_drive_torque(c->veh, i, c->model->corner[i].driven && nd ? T / nd : 0.0);
  if (acc) t1 = fr_now(), acc[3] += t1 - t0;
  fr_stage_contact(c->veh, c->road);
  fr_stage_tire(c->veh, c->s.dt);
  if (acc) t2 = fr_now(), acc[0] += t2 - t1;
  fr_stage_suspension(c->veh);
  if (acc) t1 = fr_now(), acc[1] += t1 - t2;
  frStatus st = fr_stage_world(c->veh, t, c->s.dt, err);
  if (acc) acc[2] += fr_now() - t1;
  return st;
}

static frStatus fr_run_loop(frRunCtx *c, frRunProgress progress, void *user, frError *err) {
  long n_in = lround(c->s.run_in / c->s.dt), n_run = lround(c->s.duration / c->s.dt);
  long every = lround(1.0 / (c->s.rate * c->s.dt));
  double acc[4] = {0, 0, 0, 0}, w0 = 0.0;
  frStatus st = FR_OK;
  c->t_run_in0 = fr_now();
  for (long i = -n_in; i < n_run && st == FR_OK; i++) {
    double t = (double)i * c->s.dt, *a = c->tm && i >= 0 ? acc : NULL;
    if (i == 0) {
      w0 = fr_now();
      if (c->tm) c->tm->wall_run_in = w0 - c->t_run_in0;
    }
    st = fr_run_step(c, t, a, err);
    long k = i + 1; /* the state is now at time k dt */
    if (st == FR_OK) {
      double vb = dBodyGetLinearVel(c->veh->chassis)[0] + c->s.speed;
      st = fr_monitor_step(&c->mon, c->veh, (double)k * c->s.dt, vb, k > 0, err);
    }
    double ts = a ? fr_now() : 0.0;
    if (st == FR_OK && k % every == 0 && k >= -every) {
      const dReal *p = dBodyGetPosition(c->veh->chassis), *v = dBodyGetLinearVel(c->veh->chassis);
      double shift = c->s.speed * ((double)k * c->s.dt + c->s.run_in);
      fr_recorder_sample(&c->rec, c->veh, (double)k * c->s.dt,
                         p[0] - c->model->chassis.cg[0] + shift, v[0] + c->s.speed, c->drv.torque);
    }
    if (a) acc[3] += fr_now() - ts;
    if (progress && k > 0 && k % 2000 == 0) progress((double)k / (double)n_run, user);
  }
  if (c->tm && n_run > 0) {
    c->tm->steps = n_run, c->tm->dt = c->s.dt, c->tm->duration = (double)n_run * c->s.dt;
    c->tm->wall_loop = fr_now() - w0;
    /* the floor: as many bare steps of the same world, no forces added (the recorded state is
       kept; the bodies only fall) */
    if (st == FR_OK) {
      double f0 = fr_now();
      for (long i = 0; i < n_run; i++) dWorldStep(c->world, c->s.dt);
      c->tm->us_floor = 1e6 * (fr_now() - f0) / (double)n_run;
    }
    c->tm->us_tire = 1e6 * acc[0] / (double)n_run, c->tm->us_forces = 1e6 * acc[1] / (double)n_run;
    c->tm->us_ode = 1e6 * acc[2] / (double)n_run, c->tm->us_output = 1e6 * acc[3] / (double)n_run;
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
  double ff = c->model->corner[0].tire.f_rr * fr_vehicle_model_mass(c->model) * FR_G *
              c->model->corner[0].tire.r0;
  fr_driver_init(&c->drv, c->s.speed, c->s.kp, c->s.ki, ff);
  fr_run_split_init(c, ff);
  fr_monitor_init(&c->mon, c->s.speed, c->s.dt);
  frStatus st = fr_run_loop(c, progress, user, err);
  fr_monitor_report(&c->mon, c->s.warnings);
  return st;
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
  dInitODE2(0);
  frStatus st = fr_run_prepare(&c, scenario_path, overrides, err);
  json_t *info = NULL;
  if (st == FR_OK) {
    c.world = dWorldCreate();
    dWorldSetGravity(c.world, 0, 0, -FR_G);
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
  if (timings) timings->wall_total = fr_now() - wall0 - 1e-6 * timings->us_floor * (double)timings->steps;
  fr_recorder_free(&c.rec);
  fr_vehicle_destroy(c.veh);
  if (c.world) dWorldDestroy(c.world);
  fr_road_free(c.road);
  fr_vehicle_model_free(c.model);
  fr_scenario_free(&c.s);
  dCloseODE();
  return st;
}
