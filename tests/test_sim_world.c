/* Tests of src/sim_world.c and src/sim_scenario.c: a non-finite or runaway state stops the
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
  frStatus st0 = fr_stage_world(v, &(frStepArgs){NULL, 1.25, 2.5e-4}, &err);
  if (st0 != FR_OK) printf("  %s\n", err.msg);
  assert_int_equal(st0, FR_OK);
  dBodySetLinearVel(fr_corner_body(v, 3, FR_ROLE_ROD), 0, 0, 1e8); /* a kick on the lightest body */
  assert_int_equal(fr_stage_world(v, &(frStepArgs){NULL, 1.5, 2.5e-4}, &err), FR_ERR_DIVERGED);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "RR strut rod diverged at t = 1.500000 s"));
  fr_vehicle_destroy(v);
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  v->d.c[1].spin_rate = NAN;
  assert_int_equal(fr_stage_world(v, &(frStepArgs){NULL, 2.0, 2.5e-4}, &err), FR_ERR_DIVERGED);
  assert_non_null(strstr(err.msg, "FR wheel spin"));
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_vehicle_model_free(m);
  dCloseODE();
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
      cmocka_unit_test(test_scenario_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
