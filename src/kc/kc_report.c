/* The rig report of an axle: gradients at design from the equilibrium's tangent along each
 * test's value (bump steer and camber, caster change, wheel and ride rate, roll stiffness,
 * anti-dive, anti-lift and anti-squat, compliance steer, camber and wheel-centre compliance,
 * the spring's share of the wheel rate and the roll centre's migration), the ranges from the
 * rows. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kc_internal.h"

void fr_kc_report_start(frKcAxle *a) {
  double *f[] = {&a->bump_steer_deg_per_m,
                 &a->bump_camber_deg_per_m,
                 &a->caster_change_deg_per_m,
                 &a->caster_range_deg,
                 &a->camber_range_deg,
                 &a->wheel_rate_N_per_mm,
                 &a->ride_rate_N_per_mm,
                 &a->spring_wheel_rate_N_per_mm,
                 &a->rch_mm,
                 &a->rch_migration_mm_per_mm,
                 &a->roll_stiffness_Nm_per_deg,
                 &a->roll_stiffness_no_arb_Nm_per_deg,
                 &a->anti_dive_pct,
                 &a->anti_lift_pct,
                 &a->anti_squat_pct,
                 &a->lat_toe_deg_per_kN,
                 &a->lat_camber_deg_per_kN,
                 &a->lat_wc_dy_mm_per_kN,
                 &a->brake_toe_deg_per_kN,
                 &a->brake_caster_deg_per_kN,
                 &a->brake_wc_dx_mm_per_kN,
                 &a->trac_toe_deg_per_kN,
                 &a->trac_wc_dx_mm_per_kN,
                 &a->align_toe_deg_per_100Nm,
                 &a->steer_toe_deg_per_mm};
  for (size_t i = 0; i < sizeof f / sizeof f[0]; i++)
    *f[i] = NAN;
  a->on = 1;
}

/* The left wheel's motion ratio and roll centre height at design +- FR_KC_CURV_DZ of
 * parallel travel, each from the tangent of its own equilibrium, solved from design with the
 * rig put back after (poses and the solver's multipliers: what follows runs as without
 * them). Their central difference gives d MR/dz and the roll centre's migration whatever the
 * sweep's grid (error O(dz^2): 1e-6 relative on the bundled corners); NaN where a side cannot
 * be solved (not computed). */
static void fr_kc_design_curvature(frKcRig *k) {
  size_t ns = fr_vehicle_state_size(k->v), nm = fr_static_mult_count(k->st);
  double *x = malloc(ns * sizeof *x), *lam = malloc((nm + 1) * sizeof *lam);
  double *dx = malloc(fr_static_dof(k->st) * sizeof *dx);
  for (int side = 0; side < 2; side++)
    k->mr_pm[side] = k->rch_pm[side] = NAN;
  if (x && lam && dx) {
    fr_vehicle_state_save(k->v, x);
    fr_static_mult_get(k->st, lam);
    for (int side = 0; side < 2; side++) {
      frStaticSpec sp, rate;
      frStaticInfo info;
      frError e;
      double dh[FR_CORNER_COUNT], q[2][FR_KQ_COUNT], dq[2][FR_KQ_COUNT];
      fr_kc_spec(k, FR_KC_PARALLEL, side ? -FR_KC_CURV_DZ : FR_KC_CURV_DZ, &sp, &rate);
      if (fr_static_solve(k->st, &sp, &info, &e) == FR_OK &&
          fr_static_tangent(k->st, &sp, &rate, dx, dh, &e) == FR_OK) {
        fr_kc_geom_rates(k, dx, q, dq);
        k->mr_pm[side] = -dq[0][FR_KQ_L]; /* the left wheel's dz/dt is 1 */
        k->rch_pm[side] = fr_kc_rch(q[0], dq[0]);
      }
      if (fr_vehicle_state_restore(k->v, x, &e) != FR_OK) /* a state saved here: never */
        k->mr_pm[side] = k->rch_pm[side] = NAN;
      fr_static_mult_set(k->st, lam);
    }
  }
  free(x), free(lam), free(dx);
}

frStatus fr_kc_design(frKcRig *k, int test, frError *err) {
  size_t nd = fr_static_dof(k->st);
  double *dx = malloc(nd * sizeof *dx), dh[4], q[2][FR_KQ_COUNT];
  if (!dx) return fr_error_set(err, FR_ERR_NOMEM, "kc: out of memory");
  frStaticSpec sp, rate;
  fr_kc_spec(k, test, 0.0, &sp, &rate);
  frStatus st = fr_static_tangent(k->st, &sp, &rate, dx, dh, err);
  if (st == FR_OK) {
    fr_kc_geom_rates(k, dx, q, k->dq0[test]);
    for (int s = 0; s < 2; s++) {
      k->dh0[test][s] = dh[2 * k->axle + s];
      k->fs0[s] = k->v->d.c[2 * k->axle + s].out.spring_force;
    }
    k->have0[test] = 1;
    if (test == FR_KC_PARALLEL) memcpy(k->q0, q[0], sizeof k->q0);
  }
  free(dx);
  if (st == FR_OK && test == FR_KC_PARALLEL) fr_kc_design_curvature(k);
  return st;
}

static void fr_kc_ranges(const frKcResult *res, int corner, frKcAxle *a) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t j = 0; j < res->nrow; j++) {
    const frKcRow *r = &res->row[j];
    if (r->test != FR_KC_PARALLEL || r->corner != corner) continue;
    double v[2] = {r->caster_deg, r->camber_deg};
    for (int x = 0; x < 2; x++)
      lo[x] = fmin(lo[x], v[x]), hi[x] = fmax(hi[x], v[x]);
  }
  if (hi[0] >= lo[0]) a->caster_range_deg = hi[0] - lo[0], a->camber_range_deg = hi[1] - lo[1];
}

/* Wheel rate from the spring alone, k MR^2 + F dMR/dz, the roll centre and its migration at
 * design, all from the equilibrium's tangents (fr_kc_design_curvature), none from the rows:
 * the same on any travel grid, NaN (not computed) where the sides could not be solved. */
static void fr_kc_spring_share(const frKcRig *k, int corner, frKcAxle *a) {
  const double *d = k->dq0[FR_KC_PARALLEL][0], h = 2.0 * FR_KC_CURV_DZ;
  const frSpringModel *sm = &k->m->corner[corner].spring;
  a->rch_mm = fr_kc_rch(k->q0, d);
  a->rch_migration_mm_per_mm = (k->rch_pm[0] - k->rch_pm[1]) / (1e3 * h);
  if (!(sm->rate > 0)) return; /* not a linear spring */
  double mr = -d[FR_KQ_L], dmr = (k->mr_pm[0] - k->mr_pm[1]) / h;
  a->spring_wheel_rate_N_per_mm = 1e-3 * (sm->rate * mr * mr + k->fs0[0] * dmr);
}

void fr_kc_report(const frKcRig *k, const frKcResult *res, frKcAxle *a) {
  int c = 2 * k->axle; /* the left wheel (the right mirrors it) */
  const frVehicleModel *m = k->m;
  double L = m->wheelbase, h = m->chassis.cg[2], f = res->opt.brake_front;
  if (k->have0[FR_KC_PARALLEL]) {
    const double *d = k->dq0[FR_KC_PARALLEL][0];
    a->bump_steer_deg_per_m = d[FR_KQ_TOE], a->bump_camber_deg_per_m = d[FR_KQ_CAMBER];
    a->caster_change_deg_per_m = d[FR_KQ_CASTER];
    a->wheel_rate_N_per_mm = 1e-3 * k->dh0[FR_KC_PARALLEL][0];
    double kt = 1e-3 * m->corner[c].tire.cz, kw = a->wheel_rate_N_per_mm;
    a->ride_rate_N_per_mm = kw * kt / (kw + kt);
    if (k->axle == 0) a->anti_dive_pct = 100.0 * f * (L / h) * d[FR_KQ_CX];
    if (k->axle == 1) a->anti_lift_pct = -100.0 * (1.0 - f) * (L / h) * d[FR_KQ_CX];
    if (k->axle == 1 && m->corner[c].driven)
      a->anti_squat_pct = -100.0 * (L / h) * 1e-3 * d[FR_KQ_WCX];
    fr_kc_ranges(res, c, a);
    fr_kc_spring_share(k, c, a);
  }
  if (k->have0[FR_KC_OPPOSITE]) {
    double T = fabs(k->wc0[0][1] - k->wc0[1][1]);
    const double *dh = k->dh0[FR_KC_OPPOSITE];
    a->roll_stiffness_Nm_per_deg = (dh[0] - dh[1]) * T * T / 4.0 * FB_DEG;
  }
  if (k->have0[FR_KC_LATERAL]) {
    const double *d = k->dq0[FR_KC_LATERAL][0];
    a->lat_toe_deg_per_kN = 1e3 * d[FR_KQ_TOE], a->lat_camber_deg_per_kN = 1e3 * d[FR_KQ_CAMBER];
    a->lat_wc_dy_mm_per_kN = 1e3 * d[FR_KQ_WCY];
  }
  if (k->have0[FR_KC_BRAKING]) {
    const double *d = k->dq0[FR_KC_BRAKING][0];
    a->brake_toe_deg_per_kN = 1e3 * d[FR_KQ_TOE];
    a->brake_caster_deg_per_kN = 1e3 * d[FR_KQ_CASTER];
    a->brake_wc_dx_mm_per_kN = 1e3 * d[FR_KQ_WCX];
  }
  if (k->have0[FR_KC_TRACTION]) {
    const double *d = k->dq0[FR_KC_TRACTION][0];
    a->trac_toe_deg_per_kN = 1e3 * d[FR_KQ_TOE], a->trac_wc_dx_mm_per_kN = 1e3 * d[FR_KQ_WCX];
  }
  if (k->have0[FR_KC_ALIGNING])
    a->align_toe_deg_per_100Nm = 100.0 * k->dq0[FR_KC_ALIGNING][0][FR_KQ_TOE];
  if (k->have0[FR_KC_STEER]) a->steer_toe_deg_per_mm = 1e-3 * k->dq0[FR_KC_STEER][0][FR_KQ_TOE];
}

frStatus fr_kc_roll_no_arb(const frVehicleModel *m, int axle, frKcResult *res, frError *err) {
  if (!m->arb_on[axle]) return FR_OK;
  frVehicleModel *var = NULL;
  frStatus st = fr_vehicle_model_variant(m, m->rigid_joints, 1 << axle, &var, err);
  frKcRig k;
  int made = 0;
  if (st == FR_OK) st = fr_kc_rig_make(&k, var, axle, err), made = 1;
  frStaticSpec sp;
  frStaticInfo info;
  if (st == FR_OK) {
    fr_kc_spec(&k, FR_KC_OPPOSITE, 0.0, &sp, NULL);
    st = fr_static_solve(k.st, &sp, &info, err);
  }
  if (st == FR_OK) st = fr_kc_design(&k, FR_KC_OPPOSITE, err);
  if (st == FR_OK) {
    double T = fabs(k.wc0[0][1] - k.wc0[1][1]);
    const double *dh = k.dh0[FR_KC_OPPOSITE];
    res->axle[axle].roll_stiffness_no_arb_Nm_per_deg = (dh[0] - dh[1]) * T * T / 4.0 * FB_DEG;
  }
  if (made) fr_kc_rig_free(&k);
  fr_vehicle_model_free(var);
  return st;
}
