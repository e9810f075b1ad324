/* The K&C rig (src/kc) and its static solver (vehicle_static.c): with rigid joints the ODE
 * corners against the independent loop-closure reference (kc_reference.c) over -80..80 mm
 * for both bundled corners and against the E90 table; left and right mirror-identical; the
 * equilibrium confirmed by ODE itself (a step from it with ODE's own joints stays at rest);
 * compliance against a finite difference of the static solutions; the wheel rate against
 * spring rate x motion ratio^2; failures naming corner, joint and travel with the rows before
 * them; the same rows bit for bit twice. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kc_internal.h"
#include "kc_reference.h"
#include "vehicle_test.h"

static frVehicleModel *fr_load(const char *rel) {
  frVehicleModel *m = NULL;
  frError err;
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FR_SOURCE_DIR, rel);
  dInitODE2(0);
  assert_int_equal(fr_vehicle_model_load(path, NULL, &m, &err), FR_OK);
  return m;
}

static frKcResult *fr_run(const frVehicleModel *m, unsigned axles, unsigned tests, int rigid) {
  frKcOptions o;
  fr_kc_options_default(&o);
  o.axles = axles, o.tests = tests, o.rigid_joints = rigid;
  frKcResult *r = NULL;
  frError err;
  frStatus st = fr_kc_run(m, &o, &r, &err);
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  return r;
}

/* The row of test, corner at travel t [mm]. */
static const frKcRow *fr_row(const frKcResult *r, int test, int corner, double t) {
  for (size_t j = 0; j < r->nrow; j++)
    if (r->row[j].test == test && r->row[j].corner == corner &&
        fabs(r->row[j].travel_mm - t) < 1e-6)
      return &r->row[j];
  print_error("no row %d %d %g\n", test, corner, t);
  fail();
  return NULL;
}

static const frKcRow *fr_row_force(const frKcResult *r, int test, int corner, double f) {
  for (size_t j = 0; j < r->nrow; j++)
    if (r->row[j].test == test && r->row[j].corner == corner && fabs(r->row[j].force - f) < 1e-9)
      return &r->row[j];
  fail();
  return NULL;
}

/* Every tabulated quantity of the ODE corner against the reference: 0.01 deg, 0.01 mm. */
static void fr_vs_reference(const frKcResult *r, int corner, const kcrefCorner *ref) {
  double worst_deg = 0.0, worst_mm = 0.0, worst_mr = 0.0;
  for (int t = -80; t <= 80; t++) {
    kcrefResult x;
    assert_int_equal(kcref_solve(ref, corner % 2 ? KCREF_RIGHT : KCREF_LEFT, 1e-3 * t, &x),
                     KCREF_OK);
    const frKcRow *o = fr_row(r, FR_KC_PARALLEL, corner, t);
    double d[] = {o->camber_deg - x.camber_deg, o->toe_deg - x.toe_deg,
                  o->caster_deg - x.caster_deg, o->kpi_deg - x.kpi_deg};
    double l[] = {o->trail_mm - x.trail_mm,   o->scrub_mm - x.scrub_mm,
                  o->wc_d_mm[0] - x.wc_dx_mm, o->wc_d_mm[1] - x.wc_dy_mm,
                  o->wc_d_mm[2] - x.wc_dz_mm, o->strut_length_mm - x.strut_length_mm,
                  o->rch_mm - x.rch_mm};
    for (size_t k = 0; k < 4; k++)
      worst_deg = fmax(worst_deg, fabs(d[k]));
    for (size_t k = 0; k < 7; k++)
      worst_mm = fmax(worst_mm, fabs(l[k]));
    worst_mr = fmax(worst_mr, fabs(o->motion_ratio - x.motion_ratio));
  }
  print_message("corner %s: worst %.3g deg, %.3g mm, motion ratio %.3g\n", fr_corner_name(corner),
                worst_deg, worst_mm, worst_mr);
  assert_true(worst_deg <= 0.01);
  assert_true(worst_mm <= 0.01);
  assert_true(worst_mr <= 1e-4);
}

static void test_rigid_vs_reference(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcResult *r = fr_run(m, 3u, 1u << FR_KC_PARALLEL, 1);
  kcrefCorner front, rear;
  kcref_e90_front(&front);
  kcref_strut_rear(&rear);
  for (int i = 0; i < 4; i++)
    fr_vs_reference(r, i, i < 2 ? &front : &rear);
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* The E90 table of kc-definitions.md, on vehicles/e90_front_kc.yaml. */
static void test_e90_table(void **state) {
  (void)state;
  static const double tab[5][9] = {
      {-80, -0.5063, 2.0812, 11.0744, 9.8460, 19.01, -5.39, 0.9221, 248.3},
      {-40, -1.4165, 0.9330, 11.0806, 11.1041, 9.55, -0.33, 0.9524, 130.2},
      {0, -2.0000, 0.0000, 11.0409, 12.0167, 0, 0, 0.9915, 2.8},
      {40, -2.1445, -0.8638, 10.9432, 12.5044, -9.95, -4.41, 1.0423, -144.1},
      {80, -1.6422, -1.8564, 10.7657, 12.4075, -20.77, -13.91, 1.1112, -328.7}};
  frVehicleModel *m = fr_load("vehicles/e90_front_kc.yaml");
  frKcResult *r = fr_run(m, 0u, 1u << FR_KC_PARALLEL, 1);
  for (int c = 0; c < 2; c++)
    for (int j = 0; j < 5; j++) {
      const frKcRow *o = fr_row(r, FR_KC_PARALLEL, c, tab[j][0]);
      /* the printed digits: 0.00005 deg, 0.005 mm, 0.00005 (MR), 0.05 mm (RCH), and the
         RCH at +80 mm 0.0506 mm off (the table's is a difference over +-1 mm) */
      fr_assert_near(o->camber_deg, tab[j][1], 5e-5);
      fr_assert_near(o->toe_deg, tab[j][2], 5e-5);
      fr_assert_near(o->caster_deg, tab[j][3], 5e-5);
      fr_assert_near(o->kpi_deg, tab[j][4], 5e-5);
      fr_assert_near(o->wc_d_mm[0], tab[j][5], 0.005);
      fr_assert_near(o->wc_d_mm[1], tab[j][6], 0.005);
      fr_assert_near(o->motion_ratio, tab[j][7], 5e-5);
      fr_assert_near(o->rch_mm, tab[j][8], j == 4 ? 0.051 : 0.05);
    }
  const frKcRow *d = fr_row(r, FR_KC_PARALLEL, 0, 0.0);
  fr_assert_near(d->trail_mm, 69.75, 0.005);
  fr_assert_near(d->scrub_mm, 52.63, 0.005);
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* The largest difference of two rows' values (travel to roll centre), relative to 1 or the
 * value; the rates along the travel (motion ratio, wheel rate, roll centre) into *rates. */
static double fr_row_diff(const frKcRow *a, const frKcRow *b, double *rates) {
  const double *x = &a->travel_mm, *y = &b->travel_mm;
  size_t n = (size_t)(&a->rch_mm - &a->travel_mm) + 1;
  double e = 0.0;
  for (size_t k = 0; k < n; k++) {
    if (&x[k] == &a->rack_mm) continue; /* the steer test's mirror is at the opposite rack */
    double d = fabs(x[k] - y[k]) / fmax(1.0, fabs(x[k]));
    if (&x[k] == &a->motion_ratio || &x[k] == &a->wheel_rate_N_per_mm || &x[k] == &a->rch_mm)
      *rates = fmax(*rates, d);
    else
      e = fmax(e, d);
  }
  return e;
}

/* Left and right of a symmetric suspension: the same numbers, every test, bushings on (in
 * opposite travel the left wheel at +t against the right one at +t, in the steer test the
 * left at rack travel +r against the right at -r). */
static void test_mirror(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcResult *r = fr_run(m, 3u, 0u, 0);
  assert_true(r->nrow > 0 && r->nrow % 2 == 0);
  double worst = 0.0, rates = 0.0;
  size_t n = 0;
  for (size_t j = 0; j + 1 < r->nrow; j += 2) {
    const frKcRow *a = &r->row[j], *b = &r->row[j + 1];
    assert_int_equal(a->test, b->test);
    assert_int_equal(a->corner + 1, b->corner);
    if (a->test == FR_KC_OPPOSITE) b = fr_row(r, FR_KC_OPPOSITE, b->corner, a->travel_mm);
    if (a->test == FR_KC_STEER)
      for (size_t q = 0; q < r->nrow; q++)
        if (r->row[q].test == FR_KC_STEER && r->row[q].corner == b->corner &&
            fabs(r->row[q].rack_mm + a->rack_mm) < 1e-9)
          b = &r->row[q];
    double e = fr_row_diff(a, b, &rates);
    worst = fmax(worst, e), n++;
  }
  print_message("left - right over %zu row pairs: worst %.3g, of the rates along the travel "
                "%.3g (relative to 1 or the value)\n",
                n, worst, rates);
  /* the geometry and loads to 1e-9, and the rates along the travel (the equilibrium's tangent
     through the Newton matrix, whose central differences of 0.1 mm and 0.1 mrad keep the
     rounding of left and right below that) */
  assert_true(worst <= 1e-9);
  assert_true(rates <= 1e-9);
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* ODE confirms the equilibrium: from the solved pose at rest, the chassis fixed, the rig's
 * force (the hold's multiplier) at each wheel centre and the stage list's forces, one
 * dWorldStep of ODE's own joints (with rigid joints also its spherical top mounts and arm
 * revolutes) over 1 ms leaves every body at rest within 1e-6 m/s (measured 2e-8 to 5e-7 m/s,
 * the same at steps of 0.01 and 1 ms: ODE's own rounding, not a force): a force imbalance of
 * 0.1 N on the 26 kg knuckle would give 4e-6 m/s. */
static void fr_ode_confirms(const frVehicleModel *base, int rigid, int axle, double travel) {
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_variant(base, rigid, 0, &m, &err), FR_OK);
  frKcRig k;
  assert_int_equal(fr_kc_rig_make(&k, m, axle, &err), FR_OK);
  frStaticSpec sp;
  frStaticInfo info;
  fr_kc_spec(&k, FR_KC_PARALLEL, travel, &sp, NULL);
  assert_int_equal(fr_static_solve(k.st, &sp, &info, &err), FR_OK);
  const double h = 1e-3;
  frStepArgs a = {NULL, 0.0, h};
  for (int s = FR_STAGE_CLEAR; s <= FR_STAGE_SUSPENSION; s++)
    if (s != FR_STAGE_CONTACT && s != FR_STAGE_TIRE)
      assert_int_equal(fr_stages[s].fn(k.v, &a, &err), FR_OK);
  for (int s = 0; s < 2; s++) { /* the rig's vertical force at each wheel centre */
    int i = 2 * axle + s;
    double p[3], f[3] = {0, 0, info.hold_force[i]};
    fr_wheel_centre(k.v, i, p, NULL);
    fr_force_at(k.v, fr_body_index(i, FR_ROLE_KNUCKLE), f, p);
  }
  assert_int_equal(fr_stages[FR_STAGE_APPLY].fn(k.v, &a, &err), FR_OK);
  dWorldSetCFM(k.world, 0.0); /* ODE's joints hard (its default 1e-10 gives way by lambda CFM) */
  dJointID fix = dJointCreateFixed(k.world, 0); /* the body held */
  dJointAttach(fix, k.v->body[FR_BODY_CHASSIS], 0);
  dJointSetFixed(fix);
  assert_int_not_equal(dWorldStep(k.world, h), 0);
  double vmax = 0.0;
  for (int s = 0; s < 2; s++)
    for (int r = 0; r < FR_ROLE_COUNT; r++) {
      dBodyID b = fr_corner_body(k.v, 2 * axle + s, r);
      const dReal *lv = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
      for (int q = 0; q < 3; q++)
        vmax = fmax(vmax, fmax(fabs(lv[q]), 0.1 * fabs(w[q])));
    }
  print_message("axle %d rigid %d travel %g: ODE step from the equilibrium, largest speed %.3g "
                "m/s\n",
                axle, rigid, travel, vmax);
  assert_true(vmax < 1e-6);
  dJointDestroy(fix);
  fr_kc_rig_free(&k);
  fr_vehicle_model_free(m);
}

static void test_ode_confirms(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  for (int axle = 0; axle < 2; axle++)
    for (int rigid = 0; rigid < 2; rigid++) {
      fr_ode_confirms(m, rigid, axle, 0.05);
      fr_ode_confirms(m, rigid, axle, -0.07);
    }
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* Compliance and gradients of the report against central differences of the rows (the
 * static solutions at +-1 load step, +-1 mm): within 1 %. */
static void fr_fd(double report, double fd, const char *what) {
  print_message("%-28s report %.6g, difference of the rows %.6g\n", what, report, fd);
  assert_true(fabs(report - fd) <= 0.01 * fabs(fd) + 1e-12);
}

static void test_compliance_fd(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcResult *r = fr_run(m, 3u, 0u, 0);
  for (int a = 0; a < 2; a++) {
    const frKcAxle *x = &r->axle[a];
    int c = 2 * a;
    double F = 200.0, T = 20.0; /* one load step */
    const frKcRow *p = fr_row_force(r, FR_KC_LATERAL, c, F),
                  *q = fr_row_force(r, FR_KC_LATERAL, c, -F);
    fr_fd(x->lat_toe_deg_per_kN, (p->toe_deg - q->toe_deg) / (2e-3 * F), "lateral toe deg/kN");
    fr_fd(x->lat_camber_deg_per_kN, (p->camber_deg - q->camber_deg) / (2e-3 * F), "lateral camber");
    fr_fd(x->lat_wc_dy_mm_per_kN, (p->wc_d_mm[1] - q->wc_d_mm[1]) / (2e-3 * F), "lateral wc dy");
    p = fr_row_force(r, FR_KC_BRAKING, c, F), q = fr_row_force(r, FR_KC_BRAKING, c, -F);
    fr_fd(x->brake_toe_deg_per_kN, (p->toe_deg - q->toe_deg) / (2e-3 * F), "braking toe");
    fr_fd(x->brake_caster_deg_per_kN, (p->caster_deg - q->caster_deg) / (2e-3 * F),
          "braking caster");
    fr_fd(x->brake_wc_dx_mm_per_kN, (p->wc_d_mm[0] - q->wc_d_mm[0]) / (2e-3 * F), "braking wc dx");
    p = fr_row_force(r, FR_KC_TRACTION, c, F), q = fr_row_force(r, FR_KC_TRACTION, c, -F);
    fr_fd(x->trac_toe_deg_per_kN, (p->toe_deg - q->toe_deg) / (2e-3 * F), "traction toe");
    fr_fd(x->trac_wc_dx_mm_per_kN, (p->wc_d_mm[0] - q->wc_d_mm[0]) / (2e-3 * F), "traction wc dx");
    p = fr_row_force(r, FR_KC_ALIGNING, c, T), q = fr_row_force(r, FR_KC_ALIGNING, c, -T);
    fr_fd(x->align_toe_deg_per_100Nm, (p->toe_deg - q->toe_deg) / (2.0 * T) * 100.0,
          "aligning toe");
    p = fr_row(r, FR_KC_PARALLEL, c, 1.0), q = fr_row(r, FR_KC_PARALLEL, c, -1.0);
    fr_fd(x->bump_steer_deg_per_m, (p->toe_deg - q->toe_deg) / 2e-3, "bump steer deg/m");
    fr_fd(x->bump_camber_deg_per_m, (p->camber_deg - q->camber_deg) / 2e-3, "bump camber deg/m");
    fr_fd(x->wheel_rate_N_per_mm, (p->wheel_load_N - q->wheel_load_N) / 2.0, "wheel rate N/mm");
    const frKcRow *z = fr_row(r, FR_KC_PARALLEL, c, 0.0);
    fr_fd(z->motion_ratio, -(p->strut_length_mm - q->strut_length_mm) / 2.0, "motion ratio");
  }
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* Wheel rate at design, rigid joints: spring rate x MR^2 + F_spring dMR/dz within 1 %; with
 * the bushings their share is the rest (stated in the report). */
static void test_wheel_rate(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  for (int rigid = 1; rigid >= 0; rigid--) {
    frKcResult *r = fr_run(m, 3u, 1u << FR_KC_PARALLEL, rigid);
    for (int a = 0; a < 2; a++) {
      const frKcAxle *x = &r->axle[a];
      double mr = fr_row(r, FR_KC_PARALLEL, 2 * a, 0.0)->motion_ratio;
      print_message("axle %d rigid %d: wheel rate %.4f N/mm, spring k MR^2 %.4f, with F dMR/dz "
                    "%.4f, bushings' share %.4f N/mm\n",
                    a, rigid, x->wheel_rate_N_per_mm, 1e-3 * m->corner[2 * a].spring.rate * mr * mr,
                    x->spring_wheel_rate_N_per_mm,
                    x->wheel_rate_N_per_mm - x->spring_wheel_rate_N_per_mm);
      if (rigid)
        assert_true(fabs(x->wheel_rate_N_per_mm - x->spring_wheel_rate_N_per_mm) <=
                    0.01 * x->wheel_rate_N_per_mm);
      else
        assert_true(x->wheel_rate_N_per_mm > x->spring_wheel_rate_N_per_mm);
    }
    fr_kc_result_free(r);
  }
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* A travel the strut cannot reach, and a rack travel the tie rod cannot follow: the error
 * names corner, joint and travel (FR_ERR_INPUT), and the rows before it are kept. */
static void test_failures(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcOptions o;
  fr_kc_options_default(&o);
  o.axles = 1u, o.tests = 1u << FR_KC_PARALLEL, o.travel[0] = 0.0, o.travel[1] = 0.4,
  o.travel[2] = 0.01;
  frKcResult *r = NULL;
  frError err;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_INPUT);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "corner FL, joint strut"));
  assert_non_null(strstr(err.msg, "travel 140 mm"));
  assert_int_equal(r->nrow, 2 * 14);
  assert_true(r->failed);
  fr_kc_result_free(r);
  fr_kc_options_default(&o);
  o.axles = 1u, o.tests = 1u << FR_KC_STEER, o.rigid_joints = 1;
  o.rack[0] = -0.2, o.rack[1] = 0.0, o.rack[2] = 0.005;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_INPUT);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "joint tie rod"));
  assert_non_null(strstr(err.msg, "rack travel -11"));
  assert_true(r->nrow >= 2 * 20);
  fr_kc_result_free(r);
  /* options */
  fr_kc_options_default(&o);
  o.travel[2] = 0.0;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_USAGE);
  assert_null(r);
  assert_non_null(strstr(err.msg, "--travel"));
  fr_kc_options_default(&o);
  o.travel[0] = 0.01, o.travel[1] = -0.01;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_USAGE);
  fr_vehicle_model_free(m);
  m = fr_load("vehicles/e90_front_kc.yaml");
  fr_kc_options_default(&o);
  o.axles = 2u;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_USAGE);
  assert_non_null(strstr(err.msg, "--axle rear"));
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* The spring's share of the wheel rate (k MR^2 + F dMR/dz) and the roll centre's migration
 * come from the design's own tangents, not from the rows: travel grids with no row one step
 * either side of design (0:80:1, 0:0:1, -80:0:1 mm: once 29.264 instead of 33.240 N/mm, dMR/dz
 * taken as 0) and tiny steps (-1e-6:1e-6:1e-8 and -1e-7:1e-7:1e-9 mm, rows within the solver's
 * tolerance of design: once 29.264 N/mm and a migration of 0 here, 318.30 N/mm where the
 * difference cancelled less evenly) give the centred grid's figures to 1e-12 relative (the
 * same solves: in fact the same bits). The centred figures against the rows of a fine grid
 * (+-0.1 mm, a second estimate of dMR/dz and of the migration, whose own truncation errors
 * are 1e-6 and 1e-5 relative): 1e-5 and 1e-4. */
static void test_spring_share_grids(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/e90_front_kc.yaml");
  static const double grid[6][3] = {{-0.08, 0.08, 1e-3},  {0.0, 0.08, 1e-3},
                                    {0.0, 0.0, 1e-3},     {-0.08, 0.0, 1e-3},
                                    {-1e-9, 1e-9, 1e-11}, {-1e-10, 1e-10, 1e-12}};
  double ref[2] = {0, 0};
  for (int g = 0; g < 6; g++) {
    frKcOptions o;
    fr_kc_options_default(&o);
    o.axles = 1u, o.tests = 1u << FR_KC_PARALLEL, o.rigid_joints = 1;
    memcpy(o.travel, grid[g], sizeof o.travel);
    frKcResult *r = NULL;
    frError err;
    assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_OK);
    double v[2] = {r->axle[0].spring_wheel_rate_N_per_mm, r->axle[0].rch_migration_mm_per_mm};
    print_message("grid %g:%g:%g mm: spring share %.6f N/mm, migration %.6f mm/mm\n",
                  1e3 * grid[g][0], 1e3 * grid[g][1], 1e3 * grid[g][2], v[0], v[1]);
    if (g == 0) memcpy(ref, v, sizeof ref);
    for (int q = 0; q < 2; q++)
      assert_true(fabs(v[q] - ref[q]) <= 1e-12 * fabs(ref[q]));
    fr_kc_result_free(r);
  }
  frKcResult *r = NULL;
  frKcOptions o;
  fr_kc_options_default(&o);
  o.axles = 1u, o.tests = 1u << FR_KC_PARALLEL, o.rigid_joints = 1;
  o.travel[0] = -1e-4, o.travel[1] = 1e-4, o.travel[2] = 1e-4;
  frError err;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_OK);
  const frKcRow *p = fr_row(r, FR_KC_PARALLEL, 0, 0.1), *n = fr_row(r, FR_KC_PARALLEL, 0, -0.1);
  const frKcRow *z = fr_row(r, FR_KC_PARALLEL, 0, 0.0);
  double dmr = (p->motion_ratio - n->motion_ratio) / 2e-4, k = m->corner[0].spring.rate;
  double fs = fr_spring_force(&m->corner[0].spring, 1e-3 * z->strut_length_mm);
  double rows_rate = 1e-3 * (k * z->motion_ratio * z->motion_ratio + fs * dmr);
  double rows_mig = (p->rch_mm - n->rch_mm) / 0.2;
  print_message("rows +-0.1 mm: dMR/dz %.6f 1/m, spring force %.1f N: spring share %.6f N/mm, "
                "migration %.6f mm/mm\n",
                dmr, fs, rows_rate, rows_mig);
  assert_true(fabs(rows_rate - ref[0]) <= 1e-5 * fabs(ref[0]));
  assert_true(fabs(rows_mig - ref[1]) <= 1e-4 * fabs(ref[1]));
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* Past a lock the bushings carry what the linkage cannot: with bushings the sedan's rack
 * sweep to 200 mm (a toe of -62.6 deg and 3.2 x the design wheel load at 200 mm, all once
 * exit 0) stops at 118 mm, 3 mm past the rigid linkage's steering lock, naming the corner and
 * the lock (FR_ERR_NUMERIC), the rows before it kept (0 .. 117 mm, toes within 55 deg). A
 * braking force of 2.5 x the wheel load (20 kN ladder) stops where the wheel load is more
 * than half its design load off design. The lock-pose vehicle (its design pose at the
 * rebound lock of the linkage) is refused before any solve, with and without rigid joints
 * (FR_ERR_INPUT naming the file, the corner and the lock), no rows. */
static void test_past_lock(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcOptions o;
  fr_kc_options_default(&o);
  o.axles = 1u, o.tests = 1u << FR_KC_STEER;
  o.rack[0] = -0.2, o.rack[1] = 0.2, o.rack[2] = 0.001;
  frKcResult *r = NULL;
  frError err;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_NUMERIC);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "kc steer test at rack travel 118 mm: corner FR: the linkage "
                                  "is at or past a lock"));
  assert_int_equal(r->nrow, 2 * 118);
  for (size_t j = 0; j < r->nrow; j++) {
    assert_true(r->row[j].rack_mm > -1e-9 && r->row[j].rack_mm < 117.5);
    assert_true(fabs(r->row[j].toe_deg) < 55.0);
  }
  assert_true(r->failed);
  fr_kc_result_free(r);
  fr_kc_options_default(&o);
  o.axles = 1u, o.tests = 1u << FR_KC_BRAKING, o.force = 20000.0;
  assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_NUMERIC);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "kc braking test at load 10000 N: corner FL: wheel load"));
  assert_int_equal(r->nrow, 2 * 5); /* 0 .. 8000 N */
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  m = fr_load("tests/kc/lock_pose.yaml");
  for (int rigid = 0; rigid < 2; rigid++) {
    fr_kc_options_default(&o);
    o.rigid_joints = rigid;
    assert_int_equal(fr_kc_run(m, &o, &r, &err), FR_ERR_INPUT);
    print_message("lock pose, rigid %d: %s\n", rigid, err.msg);
    assert_non_null(strstr(err.msg, "lock_pose.yaml: the design pose of its hard points: "
                                    "corner FL: the linkage is at or past a lock"));
    assert_int_equal(r->nrow, 0);
    fr_kc_result_free(r);
  }
  fr_vehicle_model_free(m);
  dCloseODE();
}

static void test_bit_identical(void **state) {
  (void)state;
  frVehicleModel *m = fr_load("vehicles/sedan.yaml");
  frKcResult *a = fr_run(m, 1u, (1u << FR_KC_PARALLEL) | (1u << FR_KC_LATERAL), 0);
  frKcResult *b = fr_run(m, 1u, (1u << FR_KC_PARALLEL) | (1u << FR_KC_LATERAL), 0);
  assert_int_equal(a->nrow, b->nrow);
  assert_memory_equal(a->row, b->row, a->nrow * sizeof *a->row);
  assert_memory_equal(&a->axle[0], &b->axle[0], sizeof a->axle[0]);
  fr_kc_result_free(a);
  fr_kc_result_free(b);
  fr_vehicle_model_free(m);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rigid_vs_reference),
      cmocka_unit_test(test_e90_table),
      cmocka_unit_test(test_mirror),
      cmocka_unit_test(test_ode_confirms),
      cmocka_unit_test(test_compliance_fd),
      cmocka_unit_test(test_wheel_rate),
      cmocka_unit_test(test_failures),
      cmocka_unit_test(test_past_lock),
      cmocka_unit_test(test_spring_share_grids),
      cmocka_unit_test(test_bit_identical),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
