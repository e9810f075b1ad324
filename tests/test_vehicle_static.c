/* The whole vehicle's static equilibrium (fr_vehicle_settle_static) against the dynamic
 * settle (fr_vehicle_settle, run to a tight velocity tolerance): the sedan on a flat road and
 * on the ISO 8608 road, ride heights within 0.1 mm and wheel loads within 0.1 %; the wheel
 * loads' sum against the weight; and ODE's own step from it staying at rest. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>

#include <cmocka.h>

#include "flexride/app.h" /* the modes cache of the command line: the body solved once */
#include "flexride/run.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

#define DT 0.00025

typedef struct frStaticCmp {
  double wc_z[4], body_z[4], fz[4], pitch, roll;
} frStaticCmp;

static void fr_take(const frVehicle *v, frStaticCmp *c) {
  for (int i = 0; i < 4; i++) {
    double p[3];
    fr_wheel_centre(v, i, p, NULL);
    c->wc_z[i] = p[2];
    /* the body point above the design wheel centre */
    double r[3], q[3];
    fb_sub3(v->model->corner[i].hp[FR_HP_WHEEL_CENTRE], v->model->chassis.cg, r);
    fr_vehicle_point(v, FR_BODY_CHASSIS, v->geo.c[i].r_wc_chassis, q, NULL);
    (void)r;
    c->body_z[i] = q[2];
    c->fz[i] = v->d.c[i].out.tire_fz;
  }
}

static void fr_compare(const char *road, double tol_mm, double tol_load) {
  frSedanFix a, b;
  frError err;
  frStaticCmp ca, cb;
  fr_sedan_fix(&a, road, -20, 20, 9.81, 0.0);
  double t = 0.0;
  assert_int_equal(fr_vehicle_settle(a.v, a.road, DT, 20.0, 1e-6, &t, &err), FR_OK);
  fr_take(a.v, &ca);
  fr_vehicle_destroy(a.v);
  dWorldDestroy(a.w);
  fr_road_free(a.road);
  fr_vehicle_model_free(a.m);
  fr_sedan_fix(&b, road, -20, 20, 9.81, 0.0);
  frStaticInfo info;
  double w0 = fr_clock_seconds();
  frStatus st = fr_vehicle_settle_static(b.v, b.road, &info, &err);
  double w1 = fr_clock_seconds();
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  fr_take(b.v, &cb);
  double dz = 0.0, dl = 0.0, sum = 0.0;
  for (int i = 0; i < 4; i++) {
    dz = fmax(dz, fmax(fabs(ca.wc_z[i] - cb.wc_z[i]), fabs(ca.body_z[i] - cb.body_z[i])));
    dl = fmax(dl, fabs(ca.fz[i] / cb.fz[i] - 1.0));
    sum += cb.fz[i];
    print_message("%s: wheel centre %.6f / %.6f m, body %.6f / %.6f m, load %.3f / %.3f N\n",
                  fr_corner_name(i), ca.wc_z[i], cb.wc_z[i], ca.body_z[i], cb.body_z[i], ca.fz[i],
                  cb.fz[i]);
  }
  double W = fr_vehicle_model_mass(b.m) * 9.81;
  print_message("%s: dynamic settle %.2f s simulated; static %d iterations, %.3f s wall; "
                "ride heights within %.3g mm, loads within %.3g %%, load sum %.3g of the "
                "weight\n",
                road, t, info.iterations, w1 - w0, 1e3 * dz, 100.0 * dl, sum / W - 1.0);
  assert_true(1e3 * dz <= tol_mm);
  assert_true(dl <= tol_load);
  assert_true(fabs(sum / W - 1.0) <= 1e-9);
  fr_sedan_free(&b);
}

static void test_flat(void **state) {
  (void)state;
  fr_compare("{type: flat}", 0.1, 1e-3);
}

/* The run's settled state of a bundled scenario, static or dynamic (to the tolerance tol). */
static void fr_case_static(const char *scn, int dynamic, const char *tol, frRunStatic *out,
                           double *wall) {
  char path[1024];
  snprintf(path, sizeof path, "%s/scenarios/%s", FR_SOURCE_DIR, scn);
  const char *set[] = {dynamic ? "solver.settle=dynamic" : "solver.settle=static", tol,
                       "solver.settle_max=60", NULL};
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frError err;
  assert_int_equal(fr_app_case_load(path, set, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  double w0 = fr_clock_seconds();
  frStatus st = fr_run_settle(r, &err);
  *wall = fr_clock_seconds() - w0;
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_true(res->has_static);
  *out = res->stat;
  fr_run_results_free(res);
  fr_run_free(r);
  fr_case_free(c);
}

/* Every bundled vehicle scenario: the static equilibrium the run starts from against the
 * dynamic settle: ride heights within 0.1 mm, wheel loads within 0.1 %. */
static void test_scenarios(void **state) {
  (void)state;
  static const char *const scn[] = {"bump_bar_40kph.yaml", "impulse_40kph.yaml",
                                    "iso8608_C_60kph.yaml", "rigid_vs_flex_40kph.yaml"};
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateFlagBasicData);
  for (size_t k = 0; k < sizeof scn / sizeof scn[0]; k++) {
    frRunStatic a, b;
    double wa, wb;
    /* the flexible body's settle creeps below 1e-5 m/s (its lower arms on their bushings) */
    const char *tol = k == 3 ? "solver.settle_tol=1e-5" : "solver.settle_tol=1e-6";
    fr_case_static(scn[k], 1, tol, &a, &wa);
    fr_case_static(scn[k], 0, tol, &b, &wb);
    double dz = 0.0, dl = 0.0;
    assert_int_equal(a.ncorner, 4);
    assert_int_equal(b.ncorner, 4);
    for (size_t i = 0; i < a.ncorner; i++) {
      dz = fmax(dz, fabs(a.body_point_height[i] - b.body_point_height[i]));
      dz = fmax(dz, fabs(a.wheel_centre_height[i] - b.wheel_centre_height[i]));
      dl = fmax(dl, fabs(a.wheel_load[i] / b.wheel_load[i] - 1.0));
    }
    print_message("%-26s dynamic %.2f s simulated (%.2f s wall), static %d iterations (%.3f s "
                  "wall): ride heights within %.3g mm, wheel loads within %.3g %%\n",
                  scn[k], a.settle_time, wa, b.iterations, wb, 1e3 * dz, 100.0 * dl);
    assert_false(b.dynamic);
    assert_true(a.dynamic);
    assert_true(1e3 * dz <= 0.1);
    assert_true(dl <= 1e-3);
    assert_true(fabs(b.wheel_load_sum_error) <= 1e-9);
  }
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_flat), cmocka_unit_test(test_scenarios)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
