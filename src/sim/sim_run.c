/* The scripted run (flexride/run.h): the case (scenario, vehicle model, road) loaded once;
 * a run of it: its ODE world, the settle to static equilibrium at rest, the vehicle brought
 * to speed and run in under the driver, then the fixed-step record (the vehicle's stage list
 * with the driver as its control hook, the monitors, the recorder); the results. Input
 * errors are found before anything is written. */
#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/flex.h"
#include "flexride/output.h"
#include "sim_run_internal.h"

#define FR_RUN_VEHICLE_SET "vehicle." /* key prefix of the overrides of the vehicle file */

/* Static equilibrium report: wheel loads, their sum against the weight, the front share
 * against the one the centre of mass gives, ride heights; from the vehicle's data (the
 * bodies' poses as mirrored, the chassis's rotation from its quaternion as ODE's step derives
 * it) and its API. */
_Static_assert(FR_CORNER_COUNT <= FR_RUN_CORNER_MAX, "frRunStatic has a room per corner");
static void fr_static_info(const frVehicle *v, double t_settle, frRunStatic *out) {
  const frVehicleModel *m = v->model;
  out->ncorner = FR_CORNER_COUNT;
  const frBodyState *ch = &v->d.body[FR_BODY_CHASSIS];
  dMatrix3 Rc;
  dRfromQ(Rc, ch->quat);
  double W = fr_vehicle_model_mass(m) * FR_GRAVITY, sum = 0.0, front = 0.0, mx = 0.0, xf = 0.0,
         xr = 0.0;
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
    out->wheel_load[i] = o->tire_fz;
    out->strut_compression[i] = o->travel;
    /* the top mount's load on the body, into the chassis frame */
    fr_ode_rot_t(Rc, o->mount_force, out->mount_force[i]);
    fr_ode_rot_t(Rc, o->mount_torque, out->mount_torque[i]);
    /* ride height: the body point at the design wheel centre, its height above the ground
       (design: the design wheel-centre height) and its height above the wheel centre (design:
       0; negative when the wheel stands in bump) */
    const double *d = m->corner[i].hp[FR_HP_WHEEL_CENTRE];
    double zb = ch->pos[2] + Rc[8] * (d[0] - m->chassis.cg[0]) + Rc[9] * (d[1] - m->chassis.cg[1]) +
                Rc[10] * (d[2] - m->chassis.cg[2]);
    out->body_point_height[i] = zb;
    out->body_above_wheel_centre[i] = zb - pw[2];
    out->wheel_centre_height[i] = pw[2];
  }
  double msum = 0.0;
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    if (!v->body[k]) continue; /* a corner of an axle the model does not have */
    mx += v->ode[k].mass * v->d.body[k].pos[0];
    msum += v->ode[k].mass;
  }
  double xcg = mx / msum;
  out->settle_time = t_settle, out->weight = W, out->wheel_load_sum = sum;
  out->wheel_load_sum_error = sum / W - 1.0, out->front_share = front / sum;
  out->front_share_from_cg = (xcg - xr) / (xf - xr);
}

/* The likely cause of a settle that found no equilibrium: a road feature under a wheel (the
 * settle needs level ground there; a rough road from x = 0 puts the wheels on slopes) into
 * buf as "; ..." (empty where the ground under every wheel is level). */
#define FR_SETTLE_LEVEL_TOL 1e-6 /* height change under a wheel's contact, +-0.15 m [m] */
static void fr_settle_road_hint(const frVehicle *v, const frScenario *s, char *buf, size_t size) {
  buf[0] = '\0';
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    double pw[3];
    fr_wheel_centre(v, i, pw, NULL);
    int track = i % 2 ? FR_TRACK_RIGHT : FR_TRACK_LEFT;
    for (size_t k = 0; k < s->nfeat; k++) {
      const frRoadFeatureSpec *f = &s->feat[k];
      double lo = f->ops->height(f, pw[0] - 0.15, pw[1], track);
      double mid = f->ops->height(f, pw[0], pw[1], track);
      double hi = f->ops->height(f, pw[0] + 0.15, pw[1], track);
      if (fmax(fabs(hi - mid), fabs(mid - lo)) <= FR_SETTLE_LEVEL_TOL) continue;
      snprintf(buf, size,
               "; the %s wheel stands on road.%zu (%s) at x = %.3g m, where it is not level "
               "(%.3g mm over 0.3 m): the settle needs level ground under the wheels; start "
               "the feature ahead of the front wheels (road.%zu.x > %.3g m, x_start %g m)",
               fr_corner_name(i), k, f->ops->name, pw[0], 1e3 * fabs(hi - lo), k, s->x_start + 1.0,
               s->x_start);
      return;
    }
  }
}

/* The force balance of the settled state: the wheel loads sum to the weight within
 * FR_STATIC_LOAD_TOL, else the settle has not found the equilibrium. */
static frStatus fr_static_check(const frVehicle *v, const frScenario *s, double t_settle,
                                frError *err) {
  double W = fr_vehicle_model_mass(v->model) * FR_GRAVITY, sum = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    sum += fr_vehicle_corner_out(v, i)->tire_fz;
  if (fabs(sum / W - 1.0) <= FR_STATIC_LOAD_TOL) return FR_OK;
  char how[64], hint[512];
  if (s->settle_dynamic)
    snprintf(how, sizeof how, "after %.4g s", t_settle);
  else
    snprintf(how, sizeof how, "from the static solve");
  fr_settle_road_hint(v, s, hint, sizeof hint);
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "settling at rest: no static equilibrium %s: the wheel loads sum to %.6g "
                      "N against the weight %.6g N (%+.3g %%, tolerance %g %%)%s",
                      how, sum, W, 100.0 * (sum / W - 1.0), 100.0 * FR_STATIC_LOAD_TOL, hint);
}

/* ---- the case ---- */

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

/* A driven wheel for the speed driver: without one nothing holds the speed (the run coasts
 * and only the speed band warns, seconds in). */
static frStatus fr_case_driven(const frVehicleModel *m, frError *err) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (m->corner[i].driven) return FR_OK;
  int a = m->driven_set[1] || !m->driven_set[0]; /* the axle to point at: rear, or front */
  const char *name[2] = {"front", "rear"};
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s: vehicle.%s.driven: expected a driven axle for the speed driver, found "
                      "none (vehicle.%s.driven is false or absent at %s): set vehicle.%s.driven="
                      "true",
                      m->driven_at[a], name[a], name[!a], m->driven_at[!a], name[a]);
}

static frStatus fr_case_prepare(frCase *c, const char *path, const char *const *ov,
                                const frHostOps *host, frError *err) {
  const char **scn = NULL, **veh = NULL;
  frStatus st = fr_run_split_set(ov, &scn, &veh, err);
  if (st == FR_OK) st = fr_scenario_load(path, scn, &c->s, err);
  if (st == FR_OK && host) c->s.host = *host;
  if (st == FR_OK)
    st = fr_vehicle_model_load_at(c->s.vehicle_path, veh, strlen(FR_RUN_VEHICLE_SET), &c->model,
                                  err);
  free(scn), free(veh);
  if (st == FR_OK && (!c->model->axle_on[0] || !c->model->axle_on[1]))
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: expected a vehicle with a front and a rear axle for %s, found "
                      "the %s axle only (a vehicle of one axle serves flexride kc)",
                      c->s.vehicle_path,
                      c->s.rig ? "the rig (four tires, one on each post)" : "a run",
                      c->model->axle_on[0] ? "front" : "rear");
  for (int i = 0; st == FR_OK && c->s.tire_slices > 0 && i < FR_CORNER_COUNT; i++)
    c->model->corner[i].tire.nslice = (int)c->s.tire_slices;        /* the scenario's tire_slices */
  if (st == FR_OK && !c->s.rig) st = fr_case_driven(c->model, err); /* the rig has no driver */
  if (st == FR_OK) st = fr_vehicle_model_plausible(c->model, err);
  if (st == FR_OK) st = c->check_only ? fr_case_body_check(c, err) : fr_case_body(c, err);
  if (st != FR_OK || c->check_only) return st;
  double half_track = 0.5 * (fabs(c->model->corner[0].hp[FR_HP_WHEEL_CENTRE][1]) +
                             fabs(c->model->corner[1].hp[FR_HP_WHEEL_CENTRE][1]));
  double x0 = c->s.x_start - c->model->wheelbase - 5.0;
  double x1 = c->s.x_start + c->s.speed * (c->s.run_in + c->s.duration) + 10.0;
  double off[FR_CORNER_COUNT * FR_TIRE_SLICES_MAX]; /* the tires' slice lines */
  size_t noff = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    noff += fr_tire_slice_offsets(&c->model->corner[i].tire, off + noff);
  return fr_road_build_lines(c->s.feat, c->s.nfeat, half_track, off, noff, x0, x1, &c->s.host,
                             &c->road, err);
}

frStatus fr_case_check(const char *scenario_path, const char *const *overrides, frError *err) {
  frCase *c = calloc(1, sizeof *c);
  if (!c) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", scenario_path);
  c->check_only = 1;
  frStatus st = fr_case_prepare(c, scenario_path, overrides, NULL, err);
  fr_case_free(c);
  return st;
}

frStatus fr_case_load(const char *scenario_path, const char *const *overrides, frCase **out,
                      frError *err) {
  return fr_case_load_with(scenario_path, overrides, NULL, out, err);
}

frStatus fr_case_load_with(const char *scenario_path, const char *const *overrides,
                           const frHostOps *host, frCase **out, frError *err) {
  *out = NULL;
  frCase *c = calloc(1, sizeof *c);
  if (!c) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", scenario_path);
  frStatus st = fr_case_prepare(c, scenario_path, overrides, host, err);
  if (st != FR_OK) {
    fr_case_free(c);
    return st;
  }
  *out = c;
  return FR_OK;
}

void fr_case_free(frCase *c) {
  if (!c) return;
  fr_road_free(c->road);
  fb_modal_free(c->modal);
  fr_vehicle_model_free(c->model);
  fr_scenario_free(&c->s);
  free(c);
}

const frVehicleModel *fr_case_model(const frCase *c) { return c->model; }
const frRoad *fr_case_road(const frCase *c) { return c->road; }
double fr_case_duration(const frCase *c) { return c->s.duration; }
int fr_case_plots(const frCase *c) { return c->s.plots; }
double fr_case_dt(const frCase *c) { return c->s.dt; }
double fr_case_rate(const frCase *c) { return c->s.rate; }
double fr_case_speed(const frCase *c) { return c->s.speed; }
const char *fr_case_body_model(const frCase *c) {
  return c->model->body.on ? c->model->body.model : NULL;
}
const char *fr_case_vehicle_path(const frCase *c) { return c->model->path; }

/* ---- the run ---- */

/* The run's time after k steps [s] (t = 0 at the end of the run-in). */
static double fr_run_t(const frRun *r, long k) { return (double)k * r->c->s.dt; }

double fr_run_time(const frRun *r) { return fr_run_t(r, r->k); }
int fr_run_done(const frRun *r) { return r->phase == FR_RUN_DONE; }
frVehicle *fr_run_vehicle(frRun *r) { return r->veh; }
dWorldID fr_run_world(frRun *r) { return r->world; }
long fr_run_channel_find(const frRun *r, const char *name) {
  size_t h;
  return fr_recorder_find(&r->rec, name, &h, NULL) == FR_OK ? (long)h : -1;
}

/* The run's world with a threading implementation of its own: ODE's built-in default is one
 * for all worlds, and two worlds stepped at once in two threads through it crash. */
static frStatus fr_run_world_make(frRun *r, frError *err) {
  return fr_world_make(&r->world, &r->threading, err);
}

static void *fr_stream_main(void *arg) {
  frRunStream *w = arg;
  size_t written = 0;
  for (;;) {
    pthread_mutex_lock(&w->mu);
    while (w->published == written && !w->finished)
      pthread_cond_wait(&w->cv, &w->mu);
    size_t n = w->published;
    int fin = w->finished;
    pthread_mutex_unlock(&w->mu);
    if (n > written) {
      fr_csv_stream_rows(w->csv, w->data + written * w->ncol, n - written);
      written = n;
    } else if (fin) {
      return NULL;
    }
  }
}

/* Rows up to n for the writer; finished: the last of them. */
static void fr_stream_publish(frRunStream *w, size_t n, int finished) {
  pthread_mutex_lock(&w->mu);
  w->published = n;
  w->finished |= finished;
  pthread_cond_signal(&w->cv);
  pthread_mutex_unlock(&w->mu);
}

/* Every row to the writer, the thread joined, the file in place (commit) or discarded. */
static frStatus fr_stream_end(frRun *r, int commit, frError *err) {
  frRunStream *w = r->stream;
  if (!w) return FR_OK;
  fr_stream_publish(w, r->rec.nrow, 1);
  w->host->thread_join(w->thread, w->host->user);
  frStatus st = fr_csv_stream_close(w->csv, commit, err);
  pthread_mutex_destroy(&w->mu);
  pthread_cond_destroy(&w->cv);
  free(w);
  r->stream = NULL;
  return st;
}

frStatus fr_run_stream_channels(frRun *r, const char *out_dir, frError *err) {
  if (r->stream || r->phase != FR_RUN_BUILT)
    return fr_error_set(err, FR_ERR_USAGE, "run: channels.csv streams once, before the settle");
  const frHostOps *host = &r->c->s.host;
  if (!host->thread_start || !host->thread_join)
    return fr_error_set(err, FR_ERR_USAGE,
                        "run: channels.csv streams in a thread of the host's (frHostOps "
                        "thread_start and thread_join), and none was given");
  frRunStream *w = calloc(1, sizeof *w);
  if (!w) return fr_error_set(err, FR_ERR_NOMEM, "run: out of memory");
  frStatus st = fr_mkdir_p(out_dir, err);
  if (st == FR_OK) st = fr_path_join(w->path, sizeof w->path, out_dir, "channels.csv", err);
  if (st == FR_OK)
    st = fr_csv_stream_open(w->path, (const char *const *)r->rec.names, r->rec.ncol, r->rec.write,
                            &w->csv, err);
  if (st != FR_OK) {
    free(w);
    return st;
  }
  w->data = r->rec.data, w->ncol = r->rec.ncol, w->host = host;
  pthread_mutex_init(&w->mu, NULL);
  pthread_cond_init(&w->cv, NULL);
  if (host->thread_start(&w->thread, fr_stream_main, w, host->user) != 0) {
    fr_csv_stream_close(w->csv, 0, NULL);
    pthread_mutex_destroy(&w->mu);
    pthread_cond_destroy(&w->cv);
    free(w);
    return fr_error_set(err, FR_ERR_INTERNAL, "run: cannot start the channels.csv writer");
  }
  r->stream = w;
  return FR_OK;
}

frStatus fr_run_make(const frCase *c, frRunTimings *timings, frRun **out, frError *err) {
  *out = NULL;
  frRun *r = calloc(1, sizeof *r);
  if (!r) return fr_error_set(err, FR_ERR_NOMEM, "run: out of memory");
  r->c = c, r->tm = timings, r->st = FR_OK;
  r->stat.ncorner = FR_CORNER_COUNT; /* (a restored settled state has the same) */
  fr_error_clear(&r->err);
  if (timings) memset(timings, 0, sizeof *timings);
  const frScenario *s = &c->s;
  r->n_in = lround(s->run_in / s->dt), r->n_run = lround(s->duration / s->dt);
  r->every = lround(1.0 / (s->rate * s->dt));
  r->k = -r->n_in;
  r->warnings = json_array();
  frStatus st = r->warnings ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "run: out of memory");
  if (st == FR_OK && s->warnings) json_array_extend(r->warnings, s->warnings);
  if (st == FR_OK) st = fr_run_world_make(r, err);
  if (st == FR_OK) {
    double off[3] = {s->x_start, 0.0, 0.0};
    st = fr_vehicle_build(c->model, r->world, off, &r->veh, err);
  }
  if (st == FR_OK && c->modal) st = fr_vehicle_flex_attach(r->veh, c->modal, &c->body_opt, err);
  if (st == FR_OK && c->modal &&
      c->modal->rigid_coupling / sqrt(c->modal->mass.mass) > FR_RIGID_COUPLING_WARN) {
    char msg[512];
    snprintf(msg, sizeof msg,
             "flexible body: the elastic modes are coupled to the rigid motion (max |D'M phi| / "
             "sqrt(m) = %.3g, above %g): the mean axes do not hold, the body's inertia is "
             "counted twice in part",
             c->modal->rigid_coupling / sqrt(c->modal->mass.mass), FR_RIGID_COUPLING_WARN);
    fr_log(FR_LOG_WARNING, "%s", msg);
    json_array_append_new(r->warnings, json_string(msg));
  }
  if (st == FR_OK) fr_step_warn(c->model, s->dt, s->rate, r->warnings);
  size_t rows = (size_t)lround(s->duration * s->rate) + 2;
  if (st == FR_OK) st = fr_recorder_init(&r->rec, r->veh, s, rows, err);
  if (st == FR_OK && c->modal) st = fr_modes_init(&r->modes, c->modal, r->veh, err);
  if (st != FR_OK) {
    fr_run_free(r);
    return st;
  }
  *out = r;
  return FR_OK;
}

void fr_run_free(frRun *r) {
  if (!r) return;
  fr_stream_end(r, 0, NULL);
  fr_recorder_free(&r->rec);
  fr_modes_free(&r->modes);
  fr_vehicle_destroy(r->veh);
  fr_world_free(r->world, r->threading);
  if (r->warnings) json_decref(r->warnings);
  free(r);
}

/* The monitors' warnings into the run's, once, if the run got to drive. */
static void fr_run_report(frRun *r) {
  if (r->phase != FR_RUN_DRIVING || r->reported) return;
  fr_monitor_report(&r->mon, r->warnings);
  r->reported = 1;
}

/* A divergence's likely cause, added to its message (which names the element and the time):
 * the step too large for the stiffest element; a smaller one that works, the step halved
 * until at most the scenario default (so that output.rate still divides the step rate). */
#define FR_DIVERGE_DT_DEFAULT 2.5e-4 /* the scenario's default solver.dt [s] */
static void fr_run_diverged_hint(const frRun *r, frError *e) {
  double dt = r->c->s.dt, h = dt / 2;
  while (h > FR_DIVERGE_DT_DEFAULT * (1 + 1e-9))
    h /= 2;
  size_t n = strlen(e->msg);
  snprintf(e->msg + n, sizeof e->msg - n,
           "; the step solver.dt = %g s may be too large for the stiffest element: try "
           "solver.dt = %g (the default is %g s)",
           dt, h, FR_DIVERGE_DT_DEFAULT);
}

/* The run ends with status st (its message in e): the monitors' warnings once. */
static frStatus fr_run_end(frRun *r, frStatus st, frError *e) {
  fr_run_report(r);
  r->phase = FR_RUN_DONE;
  r->veh->d.timing = 0;
  if (st == FR_ERR_DIVERGED) fr_run_diverged_hint(r, e);
  if (st != FR_OK) r->st = st, r->err = *e;
  return st;
}

frStatus fr_run_settle(frRun *r, frError *err) {
  if (r->phase != FR_RUN_BUILT)
    return fr_error_set(err, FR_ERR_USAGE, "run: the settle comes once, before the first step");
  const frScenario *s = &r->c->s;
  double t_settle = 0.0, ws = fr_clock_seconds();
  frStatus st;
  frStaticInfo info = {0};
  if (s->settle_dynamic) {
    fr_vehicle_flex_settle(r->veh, 1); /* a flexible body at its static deflection throughout */
    st = fr_vehicle_settle(r->veh, r->c->road, s->dt, s->settle_max, s->settle_tol, &t_settle, err);
    fr_vehicle_flex_settle(r->veh, 0);
  } else {
    st = fr_vehicle_settle_static(r->veh, r->c->road, &info, err);
  }
  if (r->tm) r->tm->wall_settle = fr_clock_seconds() - ws;
  fr_static_info(r->veh, t_settle, &r->stat);
  r->stat.dynamic = s->settle_dynamic, r->stat.iterations = info.iterations;
  r->stat.force_residual = info.f_res, r->stat.moment_residual = info.m_res;
  r->has_static = 1;
  if (st == FR_OK) st = fr_static_check(r->veh, s, t_settle, err);
  if (st != FR_OK) return fr_run_end(r, st, err);
  fr_monitor_static(r->veh, r->warnings);
  r->phase = FR_RUN_SETTLED;
  return FR_OK;
}

/* At speed: the dampers' scale, the moving ground, the speed, the driver, the monitors. */
static void fr_run_start(frRun *r) {
  const frScenario *s = &r->c->s;
  fr_vehicle_set_damper_scale(r->veh, s->damper_scale);
  fr_vehicle_set_ground(r->veh, s->speed, 0.0);
  fr_vehicle_set_speed(r->veh, s->speed);
  fr_driver_start(r->veh, s->speed, s->run_in, s->kp, s->ki);
  fr_monitor_init(&r->mon, s->speed, s->dt);
  fr_quiet_init(&r->quiet, s->dt, s->run_in);
  r->phase = FR_RUN_DRIVING;
  r->t_run_in0 = fr_clock_seconds();
}

/* After step k: the monitors, and the sample every `every` steps (timed as the output). */
static frStatus fr_run_after_step(frRun *r, long k, frError *err) {
  frVehicle *v = r->veh;
  const frScenario *s = &r->c->s;
  const frBodyState *ch = &v->d.body[FR_BODY_CHASSIS]; /* as the step mirrored it */
  double vb = ch->lvel[0] + s->speed;
  frStatus st = fr_monitor_step(&r->mon, v, fr_run_t(r, k), vb, k > 0, err);
  if (st == FR_OK && k <= 0) fr_quiet_step(&r->quiet, v, fr_run_t(r, k));
  if (st == FR_OK && k == 0) st = fr_quiet_check(&r->quiet, v, s->rate, err);
  if (st != FR_OK || k % r->every != 0 || k < -r->every) return st;
  double shift = s->speed * (fr_run_t(r, k) + s->run_in);
  fr_recorder_sample(&r->rec, v, fr_run_t(r, k), ch->pos[0] - r->c->model->chassis.cg[0] + shift,
                     ch->lvel[0] + s->speed, v->d.drive.torque);
  if (k >= 0) fr_modes_sample(&r->modes, v, fr_run_t(r, k));
  if (r->stream && r->rec.nrow % FR_STREAM_ROWS == 0) fr_stream_publish(r->stream, r->rec.nrow, 0);
  return FR_OK;
}

/* The stage timers of the timed steps into the run's timings, per step [us]. */
static void fr_run_timings(frRun *r) {
  const double *tm = r->veh->d.timer;
  double n = (double)((r->n_run + FR_RUN_TIMED_EVERY - 1) / FR_RUN_TIMED_EVERY); /* timed */
  r->tm->steps = r->n_run, r->tm->dt = r->c->s.dt, r->tm->duration = r->n_run * r->c->s.dt;
  r->tm->us_tire = 1e6 * tm[FR_TIMER_TIRE] / n;
  r->tm->us_forces = 1e6 * (tm[FR_TIMER_FORCES] + tm[FR_TIMER_IMPLICIT]) / n;
  r->tm->us_ode = 1e6 * tm[FR_TIMER_ODE] / n;
  r->tm->us_body = 1e6 * tm[FR_TIMER_BODY] / n;
  r->tm->us_implicit = 1e6 * tm[FR_TIMER_IMPLICIT] / n;
  r->tm->us_output = 1e6 * (tm[FR_TIMER_SETUP] + tm[FR_TIMER_OUTPUT]) / n;
  r->tm->us_timed = 1e6 * r->wall_timed / n;
}

frStatus fr_run_step(frRun *r, frError *err) {
  if (r->phase == FR_RUN_BUILT)
    return fr_error_set(err, FR_ERR_USAGE, "run: settle before the first step");
  if (r->phase == FR_RUN_DONE) {
    if (r->st != FR_OK) {
      *err = r->err;
      return r->st;
    }
    return fr_error_set(err, FR_ERR_USAGE, "run: the record is complete");
  }
  if (r->phase == FR_RUN_SETTLED) fr_run_start(r);
  frVehicleData *d = &r->veh->d;
  long i = r->k;
  if (i == 0) { /* the record starts: the stage timers run from here */
    r->t_record0 = fr_clock_seconds();
    if (r->tm) r->tm->wall_run_in = r->t_record0 - r->t_run_in0;
    r->wall_timed = 0.0;
  }
  /* the record's steps 0, FR_RUN_TIMED_EVERY, ... timed (the clock read where the timer
     changes costs as much as a small stage: read on every step it would be a share of
     what it measures) */
  d->timing = r->tm != NULL && i >= 0 && i % FR_RUN_TIMED_EVERY == 0;
  d->clock_chained = d->timing; /* the stages' clock starts at the step's start */
  double t0 = d->timing ? (d->clock = fr_clock_seconds()) : 0.0;
  frStatus st = fr_vehicle_step(r->veh, r->c->road, fr_run_t(r, i), r->c->s.dt, err);
  r->k = i + 1;
  double ts = d->clock; /* where the step's timing ended */
  if (st == FR_OK) st = fr_run_after_step(r, r->k, err);
  if (d->timing) { /* the outputs, and the timed step whole */
    double t1 = fr_clock_seconds();
    d->timer[FR_TIMER_OUTPUT] += t1 - ts;
    r->wall_timed += t1 - t0;
  }
  d->timing = 0, d->clock_chained = 0;
  if (st != FR_OK) return fr_run_end(r, st, err);
  if (r->k < r->n_run) return FR_OK;
  if (r->tm && r->n_run > 0) {
    r->tm->wall_loop = fr_clock_seconds() - r->t_record0;
    fr_run_timings(r);
  }
  return fr_run_end(r, FR_OK, err);
}

frStatus fr_run_go(frRun *r, frRunProgress progress, void *user, frError *err) {
  if (r->c->s.rig) /* the posts move only under fr_rig_go */
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: rig: a scenario with a rig: section runs with flexride rig "
                        "(fr_rig_go), not flexride run",
                        r->c->s.path);
  frStatus st = r->phase == FR_RUN_BUILT ? fr_run_settle(r, err) : FR_OK;
  while (st == FR_OK && r->phase != FR_RUN_DONE) {
    st = fr_run_step(r, err);
    if (progress && r->k > 0 && r->k % 2000 == 0) progress((double)r->k / (double)r->n_run, user);
  }
  if (st != FR_OK) return st;
  if (r->st != FR_OK) {
    *err = r->err;
    return r->st;
  }
  return FR_OK;
}

/* ---- results ---- */

frStatus fr_run_results(frRun *r, frRunResults **out, frError *err) {
  *out = NULL;
  fr_run_report(r);
  frRunResults *res = calloc(1, sizeof *res);
  if (!res) return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  res->status = r->st, res->error = r->err;
  res->has_static = r->has_static, res->stat = r->stat;
  int streamed = r->stream != NULL;
  if (streamed) snprintf(res->channels_csv, sizeof res->channels_csv, "%s", r->stream->path);
  frStatus st = fr_stream_end(r, 1, err);
  if (st == FR_OK) st = fr_results_warnings(res, r->warnings, err);
  if (st == FR_OK) st = fr_results_from_recorder(&r->c->s, r->c->model, &r->rec, res, err);
  if (st == FR_OK && r->c->modal) st = fr_modes_results(&r->modes, r->c->modal, r->veh, res, err);
  if (st == FR_OK && r->c->modal && res->flexible)
    st = fr_modes_ipi(r->c->modal, r->c->model, res, err);
  if (st != FR_OK) {
    fr_run_results_free(res);
    return st;
  }
  *out = res;
  return FR_OK;
}

frStatus fr_run_results_write(const frCase *c, const frRunResults *res, const char *out_dir,
                              frError *err) {
  frStatus st = fr_results_write(&c->s, c->model, res, out_dir, err);
  char path[4096]; /* output.road_vtk: the road's lines for ParaView */
  if (st == FR_OK && c->s.road_vtk) st = fr_path_join(path, sizeof path, out_dir, "road.vtk", err);
  if (st == FR_OK && c->s.road_vtk) st = fr_road_vtk_write(c->road, path, err);
  return st;
}

/* ---- all of it ---- */

frStatus fr_run_scenario(const char *scenario_path, const char *const *overrides,
                         const char *out_dir, frRunProgress progress, void *user, frError *err) {
  return fr_run_scenario_timed(scenario_path, overrides, out_dir, progress, user, NULL, err);
}

frStatus fr_run_scenario_timed(const char *scenario_path, const char *const *overrides,
                               const char *out_dir, frRunProgress progress, void *user,
                               frRunTimings *timings, frError *err) {
  return fr_run_scenario_host(scenario_path, overrides, out_dir, NULL, progress, user, timings,
                              err);
}

frStatus fr_run_scenario_host(const char *scenario_path, const char *const *overrides,
                              const char *out_dir, const frHostOps *host, frRunProgress progress,
                              void *user, frRunTimings *timings, frError *err) {
  double wall0 = fr_clock_seconds();
  frCase *c = NULL;
  frRun *r = NULL;
  frStatus st = fr_case_load_with(scenario_path, overrides, host, &c, err);
  if (st == FR_OK) st = fr_run_make(c, timings, &r, err);
  /* channels.csv as the run steps where the host gives a thread, else written afterwards */
  if (st == FR_OK && c->s.host.thread_start) st = fr_run_stream_channels(r, out_dir, err);
  if (st == FR_OK) {
    if (timings) timings->wall_load = fr_clock_seconds() - wall0;
    frError run_err;
    fr_error_clear(&run_err);
    frStatus rs = fr_run_go(r, progress, user, &run_err);
    double ww = fr_clock_seconds();
    frRunResults *res = NULL;
    st = fr_run_results(r, &res, err);
    if (st == FR_OK && rs == FR_OK) st = fr_run_check_step(c, overrides, res, err);
    if (st == FR_OK) st = fr_run_results_write(c, res, out_dir, err);
    fr_run_results_free(res);
    if (timings) timings->wall_write = fr_clock_seconds() - ww;
    if (rs != FR_OK) { /* the run's error, and the write's where that failed too */
      size_t n = strlen(run_err.msg);
      if (st != FR_OK && n + 8 < sizeof run_err.msg)
        snprintf(run_err.msg + n, sizeof run_err.msg - n, "; also %.*s",
                 (int)(sizeof run_err.msg - n - 8), err->msg);
      *err = run_err;
      st = rs;
    }
    if (timings) timings->wall_total = fr_clock_seconds() - wall0;
  }
  fr_run_free(r);
  fr_case_free(c);
  return st;
}
