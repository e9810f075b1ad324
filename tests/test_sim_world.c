/* Tests of src/sim/sim_world.c and src/sim/sim_scenario.c: a non-finite or runaway state stops the
 * step with FR_ERR_DIVERGED naming the corner, the body and the time; scenario input errors
 * (a sample rate that does not divide the step rate, a missing road) name file:line:col. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "corner_strut.h"
#include "sim_internal.h"
#include "vehicle_test.h"

static void test_divergence_named(void **state) {
  (void)state;
  frError err;
  dInitODE2(0);
  frVehicleModel *m = NULL;
  assert_int_equal(fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &m, &err),
                   FR_OK);
  dWorldID w = dWorldCreate();
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  frStatus st0 =
      fr_stages_run(v, FR_STAGE_WORLD, FR_STAGE_INTEGRATE, &(frStepArgs){NULL, 1.25, 2.5e-4}, &err);
  if (st0 != FR_OK) printf("  %s\n", err.msg);
  assert_int_equal(st0, FR_OK);
  dBodySetLinearVel(fr_corner_body(v, 3, FR_ROLE_ROD), 0, 0, 1e8); /* a kick on the lightest body */
  assert_int_equal(
      fr_stages_run(v, FR_STAGE_WORLD, FR_STAGE_INTEGRATE, &(frStepArgs){NULL, 1.5, 2.5e-4}, &err),
      FR_ERR_DIVERGED);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "RR strut rod diverged at t = 1.500000 s"));
  fr_vehicle_destroy(v);
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  v->d.c[1].spin_rate = NAN;
  assert_int_equal(
      fr_stages_run(v, FR_STAGE_WORLD, FR_STAGE_INTEGRATE, &(frStepArgs){NULL, 2.0, 2.5e-4}, &err),
      FR_ERR_DIVERGED);
  assert_non_null(strstr(err.msg, "FR wheel spin"));
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* The bounds' quick answer against the full one: each state quantity of each body set at,
 * just inside and just beyond its bound, NaN and infinite; the check passes exactly where every
 * quantity is finite and within its bound (computed here), and a failure names the body. */
static void test_bounds_edges(void **state) {
  (void)state;
  frError err;
  frSedanFix f;
  fr_sedan_fix(&f, "{type: flat}", -10.0, 10.0, 0.0, 0.0);
  frVehicle *v = f.v;
  assert_int_equal(fr_vehicle_check_bounds(v, 0.0, &err), FR_OK);
  const double lim[3] = {0.0, FR_MAX_SPEED, FR_MAX_SPIN}; /* pos (finite only), lvel, avel */
  int checked = 0, failed = 0;
  for (int k = 0; k < FR_BODY_COUNT; k += 4) /* the chassis and a body of each role */
    for (int q = 0; q < 3; q++)
      for (int j = 0; j < 3; j++)
        for (int c = 0; c < 6; c++) {
          frBodyState *b = &v->d.body[k], keep = *b;
          double *x = q == 0 ? &b->pos[j] : q == 1 ? &b->lvel[j] : &b->avel[j];
          double val[6] = {q ? lim[q] : 1e300,
                           q ? -lim[q] : -1e300,
                           q ? nextafter(lim[q], 0) : 0,
                           q ? -nextafter(lim[q], 1e9) : 0,
                           NAN,
                           -INFINITY};
          *x = val[c];
          int within = isfinite(*x) && (q == 0 || fabs(*x) / lim[q] <= 1.0);
          fr_error_clear(&err);
          frStatus st = fr_vehicle_check_bounds(v, 0.5, &err);
          assert_int_equal(st, within ? FR_OK : FR_ERR_DIVERGED);
          if (!within) {
            char name[64];
            fr_body_name(k, name, sizeof name);
            assert_non_null(strstr(err.msg, name));
            assert_non_null(strstr(err.msg, "diverged at t = 0.500000 s"));
            failed++;
          }
          *b = keep, checked++;
        }
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    double keep = v->d.c[i].spin_rate;
    v->d.c[i].spin_rate = -FR_MAX_SPIN;
    assert_int_equal(fr_vehicle_check_bounds(v, 0.5, &err), FR_OK);
    v->d.c[i].spin_rate = nextafter(FR_MAX_SPIN, 1e9);
    assert_int_equal(fr_vehicle_check_bounds(v, 0.5, &err), FR_ERR_DIVERGED);
    assert_non_null(strstr(err.msg, fr_corner_name(i)));
    assert_non_null(strstr(err.msg, "wheel spin diverged"));
    v->d.c[i].spin_rate = keep;
  }
  printf("  %d states checked, %d beyond the bounds refused with the body named\n", checked,
         failed);
  /* 4 bodies x 3 axes: NaN and inf of the position; beyond, NaN and inf of each velocity */
  assert_int_equal(failed, 4 * 3 * (2 + 2 * 3));
  fr_sedan_free(&f);
}

static void fr_scn_error(const char *text, const char *a, const char *b) {
  const char *path = FR_BINARY_DIR "/tests/scn_err.yaml";
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
  frScenario s;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_scenario_load(path, NULL, &s, &err), FR_ERR_INPUT);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, a));
  assert_non_null(strstr(err.msg, b));
}

static void test_scenario_errors(void **state) {
  (void)state;
  fr_scn_error("vehicle: " FR_SOURCE_DIR "/vehicles/sedan.yaml\nspeed: 40\nduration: 1\n"
               "road: [{type: flat}]\nsolver: {dt: 0.0003}\noutput: {rate: 2000}\n",
               "scn_err.yaml:6:", "output.rate");
  fr_scn_error("vehicle: " FR_SOURCE_DIR "/vehicles/sedan.yaml\nspeed: 40\nduration: 1\n",
               "scn_err.yaml:", "road");
  fr_scn_error("vehicle: " FR_SOURCE_DIR "/vehicles/sedan.yaml\nspeed: 40\nduration: 1\n"
               "road: [{type: bar, x: 1, height: 0.01}]\n",
               "scn_err.yaml:4:", "width");
  /* defaults */
  const char *path = FR_BINARY_DIR "/tests/scn_ok.yaml";
  FILE *fp = fopen(path, "w");
  fputs("vehicle: " FR_SOURCE_DIR
        "/vehicles/sedan.yaml\nspeed: 36\nduration: 1\nroad: [{type: flat}]\n",
        fp);
  fclose(fp);
  frScenario s;
  frError err;
  assert_int_equal(fr_scenario_load(path, NULL, &s, &err), FR_OK);
  fr_assert_near(s.speed, 10.0, 1e-12);
  fr_assert_near(s.dt, 2.5e-4, 0);
  fr_assert_near(s.rate, 2000, 0);
  fr_assert_near(s.rmsi_window, 0.04, 0);
  fr_scenario_free(&s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_divergence_named),
      cmocka_unit_test(test_bounds_edges),
      cmocka_unit_test(test_scenario_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
