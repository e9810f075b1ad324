/* The K&C rig: the vehicle built on ODE as for a run, the chassis held, the corners of an
 * axle free; each test a sequence of increments (wheel-centre heights, rack travel, loads on
 * the wheels), each solved to static equilibrium (vehicle_static.c) from the last one, and
 * marched outwards from the design position. Per increment and wheel the geometry
 * (kc_geom.c) and, from the equilibrium's tangent along the travel, motion ratio, wheel rate
 * and roll centre; per axle the rig report's gradients at design (kc_report.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kc_internal.h"

static const char *const fr_kc_names[FR_KC_TEST_COUNT] = {
    "parallel", "opposite", "steer", "lateral", "braking", "traction", "aligning"};

const char *fr_kc_test_name(int test) {
  return test >= 0 && test < FR_KC_TEST_COUNT ? fr_kc_names[test] : NULL;
}

int fr_kc_test_find(const char *name) {
  for (int t = 0; t < FR_KC_TEST_COUNT; t++)
    if (!strcmp(name, fr_kc_names[t])) return t;
  return -1;
}

void fr_kc_options_default(frKcOptions *o) {
  memset(o, 0, sizeof *o);
  o->travel[0] = -0.08, o->travel[1] = 0.08, o->travel[2] = 0.001;
  o->rack[0] = -0.03, o->rack[1] = 0.03, o->rack[2] = 0.001;
  o->force = 2000.0, o->torque = 200.0, o->load_steps = 10;
  o->brake_front = 0.7;
}

/* ---- the rig of one axle ---- */
frStatus fr_kc_rig_make(frKcRig *k, const frVehicleModel *m, int axle, frError *err) {
  memset(k, 0, sizeof *k);
  k->m = m, k->axle = axle;
  k->world = dWorldCreate();
  if (!k->world) return fr_error_set(err, FR_ERR_ODE, "kc: cannot create the ODE world");
  dWorldSetGravity(k->world, 0, 0, -FR_GRAVITY);
  frStatus st = fr_vehicle_build(m, k->world, NULL, &k->v, err);
  if (st != FR_OK) return st;
  frStaticSpec *sp = &k->spec;
  memset(sp, 0, sizeof *sp);
  for (int s = 0; s < 2; s++) {
    int i = 2 * axle + s;
    for (int r = 0; r < m->corner[i].ops->nrole; r++)
      sp->free_mask |= 1u << fr_body_index(i, r);
    sp->hold[i] = 1;
    fr_wheel_centre(k->v, i, k->wc0[s], NULL);
    sp->hold_z[i] = k->wc0[s][2];
    sp->r_contact[i] = m->corner[i].tire.r0;
    double c[3];
    fr_wheel_contact_point(k->v, i, sp->r_contact[i], c);
    for (int j = 0; j < 3; j++) /* every body is built with the vehicle frame's axes */
      k->r_c0[s][j] = c[j] - k->v->ode[fr_body_index(i, FR_ROLE_KNUCKLE)].pos[j];
  }
  st = fr_static_make(k->v, sp, &k->st, err);
  /* the hard points themselves at a lock: refused before any solve */
  for (int s = 0; s < 2 && st == FR_OK; s++)
    if ((st = fr_kc_check_linkage(k, sp, 2 * axle + s, FR_ERR_INPUT, err)) != FR_OK) {
      char msg[sizeof err->msg];
      snprintf(msg, sizeof msg, "%.200s: the design pose of its hard points: %.700s", m->path,
               err->msg);
      memcpy(err->msg, msg, sizeof msg);
    }
  return st;
}

void fr_kc_rig_free(frKcRig *k) {
  fr_static_free(k->st);
  fr_vehicle_destroy(k->v);
  if (k->world) dWorldDestroy(k->world);
  memset(k, 0, sizeof *k);
}

/* The spec at test value p (travel [m], rack [m], force [N] or torque [N m]), and its rate
 * d spec / d p into rate (NULL: not wanted). */
void fr_kc_spec(const frKcRig *k, int test, double p, frStaticSpec *sp, frStaticSpec *rate) {
  *sp = k->spec;
  if (rate) {
    memset(rate, 0, sizeof *rate);
    rate->free_mask = sp->free_mask;
  }
  for (int s = 0; s < 2; s++) {
    int i = 2 * k->axle + s;
    double side = s == 0 ? 1.0 : -1.0, dz = 0.0, *f = NULL, dir[3] = {0, 0, 0};
    switch (test) {
    case FR_KC_PARALLEL:
      dz = 1.0;
      break;
    case FR_KC_OPPOSITE:
      dz = side;
      break;
    case FR_KC_STEER:
      sp->rack[k->axle] = p;
      if (rate) rate->rack[k->axle] = 1.0;
      break;
    case FR_KC_LATERAL:
      f = sp->f_contact[i], dir[1] = side;
      break;
    case FR_KC_BRAKING:
      f = sp->f_contact[i], dir[0] = 1.0;
      break;
    case FR_KC_TRACTION:
      f = sp->f_centre[i], dir[0] = 1.0;
      break;
    default: /* FR_KC_ALIGNING */
      sp->m_z[i] = side * p;
      if (rate) rate->m_z[i] = side;
      break;
    }
    sp->hold_z[i] += dz * p;
    if (rate) rate->hold_z[i] = dz;
    if (f) {
      double *fr = test == FR_KC_TRACTION ? (rate ? rate->f_centre[i] : NULL)
                                          : (rate ? rate->f_contact[i] : NULL);
      for (int q = 0; q < 3; q++) {
        f[q] = dir[q] * p;
        if (fr) fr[q] = dir[q];
      }
    }
  }
}

/* The travel tangent of the present equilibrium: along the test's own travel for the two
 * travel tests, along parallel travel for the others. */
static frStatus fr_kc_tangent(frKcRig *k, int test, double p, double *dx, double dh[4],
                              double dzdt[2], frError *err) {
  frStaticSpec sp, rate;
  fr_kc_spec(k, test, p, &sp, NULL);
  int tt = test == FR_KC_OPPOSITE ? FR_KC_OPPOSITE : FR_KC_PARALLEL;
  frStaticSpec dummy;
  fr_kc_spec(k, tt, 0.0, &dummy, &rate);
  for (int s = 0; s < 2; s++)
    dzdt[s] = rate.hold_z[2 * k->axle + s];
  return fr_static_tangent(k->st, &sp, &rate, dx, dh, err);
}

/* The two wheels' rows (left, right) at the solved increment. */
static frStatus fr_kc_rows(frKcRig *k, int test, double p, const frStaticInfo *info, frKcRow row[2],
                           frError *err) {
  size_t nd = fr_static_dof(k->st);
  double *dx = malloc(nd * sizeof *dx), dh[4], dzdt[2];
  if (!dx) return fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  frStatus st = fr_kc_tangent(k, test, p, dx, dh, dzdt, err);
  double q[2][FR_KQ_COUNT], dq[2][FR_KQ_COUNT];
  if (st == FR_OK) fr_kc_geom_rates(k, dx, q, dq);
  free(dx);
  if (st != FR_OK) return st;
  for (int s = 0; s < 2; s++) {
    int i = 2 * k->axle + s;
    frKcRow *r = &row[s];
    fr_kc_row_fill(k, s, q[s], dq[s], dzdt[s], r);
    r->test = test, r->corner = i;
    r->rack_mm = test == FR_KC_STEER ? 1e3 * p : 0.0;
    r->force = test >= FR_KC_LATERAL ? p : 0.0;
    r->wheel_load_N = info->hold_force[i];
    r->wheel_rate_N_per_mm = 1e-3 * dh[i] / dzdt[s];
  }
  return FR_OK;
}

/* Test values in ascending order: a travel or rack range, or a force ladder. */
static size_t fr_kc_values(const frKcOptions *o, int test, double **out) {
  double from, to, step;
  if (test == FR_KC_PARALLEL || test == FR_KC_OPPOSITE)
    from = o->travel[0], to = o->travel[1], step = o->travel[2];
  else if (test == FR_KC_STEER)
    from = o->rack[0], to = o->rack[1], step = o->rack[2];
  else {
    double f = test == FR_KC_ALIGNING ? o->torque : o->force;
    from = -f, to = f, step = f / o->load_steps;
  }
  size_t n = (size_t)floor((to - from) / step + 1e-9) + 1;
  double *v = malloc(n * sizeof *v);
  if (!v) return 0;
  for (size_t j = 0; j < n; j++)
    v[j] = from + (double)j * step;
  *out = v;
  return n;
}

/* Failure at an increment: the corner and joint named by the solver, with the test and its
 * value. */
static frStatus fr_kc_fail(int test, double p, frStatus status, frError *err) {
  char msg[sizeof err->msg];
  const char *what = test == FR_KC_PARALLEL || test == FR_KC_OPPOSITE
                         ? "travel"
                         : (test == FR_KC_STEER ? "rack travel" : "load");
  double shown = test <= FR_KC_STEER ? 1e3 * p : p;
  const char *unit = test <= FR_KC_STEER ? "mm" : (test == FR_KC_ALIGNING ? "N m" : "N");
  snprintf(msg, sizeof msg, "kc %s test at %s %g %s: %.900s", fr_kc_names[test], what, shown, unit,
           err->msg);
  memcpy(err->msg, msg, sizeof msg);
  err->status = status;
  return status;
}

/* Solve at p and check the struts' seat distances against their range. */
static frStatus fr_kc_solve_at(frKcRig *k, frKcResult *res, int test, double p, frStaticInfo *info,
                               frError *err) {
  frStaticSpec sp;
  fr_kc_spec(k, test, p, &sp, NULL);
  frStatus st = fr_static_solve(k->st, &sp, info, err);
  res->iterations += info->iterations;
  if (st != FR_OK) return fr_kc_fail(test, p, FR_ERR_INPUT, err);
  res->f_res = fmax(res->f_res, info->f_res), res->m_res = fmax(res->m_res, info->m_res);
  res->g_res = fmax(res->g_res, info->g_res);
  for (int s = 0; s < 2; s++) {
    int i = 2 * k->axle + s;
    const frCornerModel *c = &k->m->corner[i];
    double L = fr_kc_strut_length(k, i);
    if (L < c->strut_min || L > c->strut_max) {
      const char *u = c->ops->unit_key;
      fr_error_set(err, FR_ERR_INPUT,
                   "corner %s, joint %s: seat distance %.4f m outside its range [%g, %g] m "
                   "(%s.min_length, %s.max_length)",
                   fr_corner_name(i), u, L, c->strut_min, c->strut_max, u, u);
      return fr_kc_fail(test, p, FR_ERR_INPUT, err);
    }
  }
  /* a row to trust: the linkage away from a lock, the bushings and loads within range */
  if ((st = fr_kc_check_row(k, test, p, &sp, info, err)))
    return fr_kc_fail(test, p, FR_ERR_NUMERIC, err);
  return FR_OK;
}

/* One test on the rig: from design (p = 0) out to each end of the values, the rows put back
 * in ascending order; the design tangent kept for the report. */
static frStatus fr_kc_test(frKcRig *k, frKcResult *res, int test, frError *err) {
  double *val = NULL;
  size_t n = fr_kc_values(&res->opt, test, &val);
  if (n == 0) return fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  size_t nstate = fr_vehicle_state_size(k->v);
  double *design = malloc(nstate * sizeof *design);
  frKcRow *tmp = calloc(2 * n, sizeof *tmp);
  unsigned char *done = calloc(n, 1);
  frStatus st =
      design && tmp && done ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  frStaticInfo info;
  /* design: the tangent there for the report */
  if (st == FR_OK) st = fr_kc_solve_at(k, res, test, 0.0, &info, err);
  for (int s = 0; s < 2 && st == FR_OK; s++)
    k->fz0[s] = info.hold_force[2 * k->axle + s];
  if (st == FR_OK) st = fr_kc_design(k, test, err);
  int saved = st == FR_OK; /* design holds a state only once saved */
  if (saved) fr_vehicle_state_save(k->v, design);
  size_t j0 = 0; /* the value nearest design */
  for (size_t j = 1; j < n; j++)
    if (fabs(val[j]) < fabs(val[j0])) j0 = j;
  for (int dir = 0; dir < 2 && st == FR_OK; dir++) {
    st = fr_vehicle_state_restore(k->v, design, err);
    double last = 0.0;
    for (size_t c = 0; st == FR_OK; c++) {
      long j = dir == 0 ? (long)j0 + (long)c : (long)j0 - 1 - (long)c;
      if (j < 0 || j >= (long)n) break;
      /* increments of at most one step from the last solved value */
      double step = fabs(val[1 < n ? 1 : 0] - val[0]);
      if (step <= 0.0) step = fabs(val[j]) + 1.0;
      int sub = (int)ceil(fabs(val[j] - last) / step - 1e-9);
      for (int q = 1; q < sub && st == FR_OK; q++)
        st = fr_kc_solve_at(k, res, test, last + (val[j] - last) * q / sub, &info, err);
      if (st == FR_OK) st = fr_kc_solve_at(k, res, test, val[j], &info, err);
      if (st == FR_OK) st = fr_kc_rows(k, test, val[j], &info, &tmp[2 * j], err);
      if (st == FR_OK) done[j] = 1;
      last = val[j];
    }
  }
  /* the rows solved, ascending (a failure keeps those before it) */
  size_t ndone = 0;
  for (size_t j = 0; j < n && done; j++)
    ndone += done[j];
  frKcRow *r = ndone ? realloc(res->row, (res->nrow + 2 * ndone) * sizeof *r) : res->row;
  if (ndone && !r) st = fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  for (size_t j = 0; r && j < n && done; j++)
    if (done[j]) memcpy(&r[res->nrow], &tmp[2 * j], 2 * sizeof *tmp), res->nrow += 2;
  if (r) res->row = r;
  if (saved) { /* the next test starts from design (a failure's own message kept) */
    frError rerr;
    frStatus rs = fr_vehicle_state_restore(k->v, design, &rerr);
    if (st == FR_OK && rs != FR_OK) st = rs, *err = rerr;
  }
  free(val), free(design), free(tmp), free(done);
  return st;
}

/* Options against their ranges: FR_ERR_USAGE naming the option. */
static frStatus fr_kc_check(const frVehicleModel *m, frKcOptions *o, frError *err) {
  if (o->axles == 0) o->axles = (unsigned)(m->axle_on[0] | (m->axle_on[1] << 1));
  for (int a = 0; a < 2; a++)
    if ((o->axles >> a & 1u) && !m->axle_on[a])
      return fr_error_set(err, FR_ERR_USAGE, "--axle %s: the vehicle %s has no %s axle",
                          a ? "rear" : "front", m->path, a ? "rear" : "front");
  const double *r[2] = {o->travel, o->rack};
  static const char *const opt[2] = {"--travel", "--rack"};
  for (int x = 0; x < 2; x++) {
    if (!(r[x][2] > 0.0) || !(r[x][1] >= r[x][0]) || !isfinite(r[x][0]) || !isfinite(r[x][1]))
      return fr_error_set(err, FR_ERR_USAGE,
                          "%s FROM:TO:STEP: expected FROM <= TO and a step > 0, found %g:%g:%g mm",
                          opt[x], 1e3 * r[x][0], 1e3 * r[x][1], 1e3 * r[x][2]);
    if ((r[x][1] - r[x][0]) / r[x][2] > 1e5)
      return fr_error_set(err, FR_ERR_USAGE,
                          "%s FROM:TO:STEP: expected at most 100000 increments, found %g", opt[x],
                          (r[x][1] - r[x][0]) / r[x][2]);
  }
  if (!(o->force > 0.0) || !isfinite(o->force) || !(o->torque > 0.0) || !isfinite(o->torque))
    return fr_error_set(err, FR_ERR_USAGE,
                        "--load F: expected a force > 0 N (and a torque > 0 N m), found %g N, "
                        "%g N m",
                        o->force, o->torque);
  if (o->load_steps < 1 || o->load_steps > 10000)
    return fr_error_set(err, FR_ERR_USAGE, "--load-steps: expected 1 to 10000, found %d",
                        o->load_steps);
  if (!(o->brake_front >= 0.0 && o->brake_front <= 1.0))
    return fr_error_set(err, FR_ERR_USAGE, "--brake-front: expected 0 to 1, found %g",
                        o->brake_front);
  if (o->tests == 0) o->tests = (1u << FR_KC_TEST_COUNT) - 1u;
  return FR_OK;
}

/* The tests that apply to an axle: steer only where the axle has a rack. */
static int fr_kc_applies(const frVehicleModel *m, int axle, int test) {
  return test != FR_KC_STEER || m->corner[2 * axle].steerable;
}

frStatus fr_kc_run(const frVehicleModel *m, const frKcOptions *opt, frKcResult **out,
                   frError *err) {
  *out = NULL;
  frKcResult *res = calloc(1, sizeof *res);
  if (!res) return fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  res->opt = *opt;
  snprintf(res->vehicle, sizeof res->vehicle, "%s", m->path);
  frStatus st = fr_kc_check(m, &res->opt, err);
  if (st != FR_OK) {
    free(res);
    return st;
  }
  int steer_ok = 0;
  for (int a = 0; a < 2; a++)
    steer_ok |= (res->opt.axles >> a & 1u) && fr_kc_applies(m, a, FR_KC_STEER);
  if (opt->tests != 0 && (opt->tests >> FR_KC_STEER & 1u) && !steer_ok) {
    const char *which = res->opt.axles == 2u ? "rear" : "selected";
    free(res);
    return fr_error_set(err, FR_ERR_USAGE,
                        "--test steer: the %s axle of %s has no steering rack (its corner "
                        "template has a toe link)",
                        which, m->path);
  }
  frVehicleModel *var = NULL;
  st = fr_vehicle_model_variant(m, res->opt.rigid_joints, 0, &var, err);
  double t0 = fr_clock_seconds();
  *out = res;
  for (int a = 0; a < 2 && st == FR_OK; a++) {
    if (!(res->opt.axles >> a & 1u)) continue;
    frKcRig k;
    fr_kc_report_start(&res->axle[a]);
    st = fr_kc_rig_make(&k, var, a, err);
    for (int t = 0; t < FR_KC_TEST_COUNT && st == FR_OK; t++)
      if ((res->opt.tests >> t & 1u) && fr_kc_applies(m, a, t)) st = fr_kc_test(&k, res, t, err);
    if (st == FR_OK) fr_kc_report(&k, res, &res->axle[a]);
    fr_kc_rig_free(&k);
    if (st == FR_OK && (res->opt.tests >> FR_KC_OPPOSITE & 1u))
      st = fr_kc_roll_no_arb(var, a, res, err);
  }
  res->wall_s = fr_clock_seconds() - t0;
  if (st != FR_OK) res->failed = 1, res->failure = *err;
  fr_vehicle_model_free(var);
  return st;
}

void fr_kc_result_free(frKcResult *r) {
  if (!r) return;
  free(r->row);
  free(r);
}
