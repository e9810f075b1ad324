/* Tests of src/sim/sim_settle.c: the sedan on a flat road settles within the time bound, with the
 * wheel loads summing to the weight (1e-3), nothing pending on the bodies and the host's world
 * damping restored; a settle cut short fails with FR_ERR_NUMERIC naming what still moves, its
 * speed, the time and the tolerance. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

#define DT 2.5e-4

/* The sedan on a flat road under gravity, in a world with the host's own linear damping. */
static void fr_settle_fix(frSedanFix *f) { fr_sedan_fix(f, "{type: flat}", -20, 20, 9.81, 0.001); }

static void test_settle_converges(void **state) {
  (void)state;
  frSedanFix f;
  fr_settle_fix(&f);
  frError err;
  double t = 0.0;
  assert_int_equal(fr_vehicle_settle(f.v, f.road, DT, 20.0, 1e-5, &t, &err), FR_OK);
  double sum = 0.0, W = 9.81 * fr_vehicle_model_mass(f.m);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    sum += fr_vehicle_corner_out(f.v, i)->tire_fz;
  printf("  settled in %.3f s: wheel loads %.2f N against the weight %.2f N\n", t, sum, W);
  assert_true(t > 0.5 && t < 20.0);
  fr_assert_near(sum / W, 1.0, 1e-3);
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const dReal *F = dBodyGetForce(f.v->body[k]), *T = dBodyGetTorque(f.v->body[k]);
    for (int j = 0; j < 3; j++)
      assert_true(F[j] == 0.0 && T[j] == 0.0);
  }
  /* the last evaluation filled the buffer: the chassis carries its mounts' loads */
  assert_true(fb_norm3(f.v->d.force[FR_BODY_CHASSIS].f) > 1000.0);
  fr_assert_near(dWorldGetLinearDamping(f.w), 0.001, 0);
  fr_sedan_free(&f);
}

static void test_not_settled(void **state) {
  (void)state;
  frSedanFix f;
  fr_settle_fix(&f);
  frError err;
  fr_error_clear(&err);
  double t = 0.0;
  assert_int_equal(fr_vehicle_settle(f.v, f.road, DT, 0.05, 1e-5, &t, &err), FR_ERR_NUMERIC);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "settling at rest: not settled within 0.05 s: "));
  assert_non_null(strstr(err.msg, " moves at "));
  assert_non_null(strstr(err.msg, "(solver.settle_tol 1e-05 for 0.1 s)"));
  fr_assert_near(t, 0.05, DT);
  fr_assert_near(dWorldGetLinearDamping(f.w), 0.001, 0);
  fr_sedan_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_settle_converges),
      cmocka_unit_test(test_not_settled),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
