/* Tests of src/sim/sim_monitor.c on the built sedan with set states: the speed band warns and the
 * speed far off fails; lift-off, stop contact and strut bottoming are counted per corner and
 * reported once each with first and last time; the chassis acceleration and relative body speed
 * bounds fail naming the body; a strut resting near its bump stop at static warns. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <jansson.h>
#include <string.h>
#include <cmocka.h>

#include "corner_strut.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"
#define DT 2.5e-4

typedef struct frFix {
  frVehicleModel *m;
  dWorldID w;
  frVehicle *v;
} frFix;

static void fr_fix_make(frFix *f) {
  frError err;
  dInitODE2(0);
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &f->m, &err), FR_OK);
  f->w = dWorldCreate();
  double off[3] = {0, 0, 0};
  assert_int_equal(fr_vehicle_build(f->m, f->w, off, &f->v, &err), FR_OK);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    f->v->d.c[i].out.tire_fz = 4000.0, f->v->d.c[i].out.travel = 0.0;
    f->v->d.c[i].out.strut_length = f->m->corner[i].strut_design;
  }
}

static void fr_fix_free(frFix *f) {
  fr_vehicle_destroy(f->v);
  dWorldDestroy(f->w);
  fr_vehicle_model_free(f->m);
  dCloseODE();
}

static int fr_count_with(json_t *a, const char *needle) {
  int n = 0;
  for (size_t i = 0; i < json_array_size(a); i++)
    n += strstr(json_string_value(json_array_get(a, i)), needle) != NULL;
  return n;
}

static void test_events(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  frMonitor m;
  frError err;
  fr_monitor_init(&m, 10.0, DT);
  assert_int_equal(fr_monitor_step(&m, f.v, 0.0, 10.0, 1, &err), FR_OK);
  for (int k = 0; k < FR_MON_COUNT; k++)
    assert_int_equal(m.c[k][0].n, 0);
  /* speed: band 0.3 m/s (2 % of 10 m/s is less), failure beyond 2.5 m/s (25 %) */
  assert_int_equal(fr_monitor_step(&m, f.v, 0.1, 10.5, 1, &err), FR_OK);
  assert_int_equal(m.c[FR_MON_SPEED][0].n, 1);
  assert_int_equal(fr_monitor_step(&m, f.v, 0.2, 10.0, 0, &err), FR_OK); /* run-in: no band */
  /* RL lifts off over three steps, FL enters its bump stop by 3 mm */
  f.v->d.c[2].out.tire_fz = 0.0;
  f.v->d.c[0].out.travel = f.m->corner[0].bump.clearance + 0.003;
  f.v->d.c[3].out.strut_length = f.m->corner[3].strut_min - 0.002;
  for (int s = 0; s < 3; s++)
    assert_int_equal(fr_monitor_step(&m, f.v, 0.3 + 0.1 * s, 10.0, 1, &err), FR_OK);
  assert_int_equal(m.c[FR_MON_LIFTOFF][2].n, 3);
  assert_int_equal(m.c[FR_MON_LIFTOFF][0].n, 0);
  assert_int_equal(m.c[FR_MON_BUMP][0].n, 3);
  json_t *w = json_array();
  fr_monitor_report(&m, w);
  for (size_t i = 0; i < json_array_size(w); i++)
    printf("  %s\n", json_string_value(json_array_get(w, i)));
  assert_int_equal(json_array_size(w), 4); /* one line per corner and kind */
  assert_int_equal(
      fr_count_with(w, "RR strut bottomed (spring-seat distance below strut.min_length, by up to "
                       "2.0 mm) from t = 0.3000 s, 3 steps"),
      1);
  assert_int_equal(fr_count_with(w, "RL wheel lift-off (tire Fz = 0) from t = 0.3000 s, 3 steps"),
                   1);
  assert_int_equal(fr_count_with(w, "last at t = 0.5000 s"), 3);
  assert_int_equal(fr_count_with(w, "FL on its bump stop"), 1);
  assert_int_equal(fr_count_with(w, "up to 3.0 mm into it"), 1);
  assert_int_equal(fr_count_with(w, "speed outside the band of 0.3 m/s"), 1);
  json_decref(w);
  assert_int_equal(fr_monitor_step(&m, f.v, 1.0, 13.0, 1, &err), FR_ERR_DIVERGED);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "speed 13 m/s at t = 1.000000 s against the target 10 m/s"));
  fr_fix_free(&f);
}

static void test_bounds(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  frMonitor m;
  frError err;
  fr_monitor_init(&m, 10.0, DT);
  assert_int_equal(fr_monitor_step(&m, f.v, 0.0, 10.0, 1, &err), FR_OK);
  /* 0.1 m/s in one step: 400 m/s^2 (41 g) passes; 0.2 m/s (82 g) fails */
  dBodySetLinearVel(fr_vehicle_chassis(f.v), 0, 0, 0.1);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    dBodySetLinearVel(fr_corner_body(f.v, i, FR_ROLE_LCA), 0, 0, 0.1);
    dBodySetLinearVel(fr_corner_body(f.v, i, FR_ROLE_KNUCKLE), 0, 0, 0.1);
    dBodySetLinearVel(fr_corner_body(f.v, i, FR_ROLE_ROD), 0, 0, 0.1);
  }
  fr_vehicle_mirror(f.v); /* the monitors read the state as the step leaves it */
  assert_int_equal(fr_monitor_step(&m, f.v, DT, 10.0, 1, &err), FR_OK);
  dBodySetLinearVel(fr_vehicle_chassis(f.v), 0, 0, 0.3);
  fr_vehicle_mirror(f.v);
  assert_int_equal(fr_monitor_step(&m, f.v, 2 * DT, 10.0, 1, &err), FR_ERR_DIVERGED);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "chassis acceleration 800 m/s^2 (81.5 g) at t = 0.000500 s"));
  /* a knuckle 25 m/s off the chassis */
  fr_monitor_init(&m, 10.0, DT);
  dBodySetLinearVel(fr_corner_body(f.v, 3, FR_ROLE_KNUCKLE), 0, 0, 25.3);
  fr_vehicle_mirror(f.v);
  assert_int_equal(fr_monitor_step(&m, f.v, 0.0, 10.0, 1, &err), FR_ERR_DIVERGED);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "RR knuckle moves at 25 m/s relative to the chassis"));
  fr_fix_free(&f);
}

static void test_static_stop_gap(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  json_t *w = json_array();
  fr_monitor_static(f.v, w);
  assert_int_equal(json_array_size(w), 0);
  f.v->d.c[2].out.travel = f.m->corner[2].bump.clearance - 0.0004;
  f.v->d.c[1].out.travel = -f.m->corner[1].rebound.clearance + 0.002;
  fr_monitor_static(f.v, w);
  for (size_t i = 0; i < json_array_size(w); i++)
    printf("  %s\n", json_string_value(json_array_get(w, i)));
  assert_int_equal(json_array_size(w), 2);
  assert_int_equal(fr_count_with(w, "RL strut at static 0.4 mm from its bump stop"), 1);
  assert_int_equal(fr_count_with(w, "FR strut at static 2.0 mm from its rebound stop"), 1);
  json_decref(w);
  fr_fix_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_events),
      cmocka_unit_test(test_bounds),
      cmocka_unit_test(test_static_stop_gap),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
