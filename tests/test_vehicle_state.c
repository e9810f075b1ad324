/* Tests of src/vehicle/vehicle_state.c: the bump-bar run (settle, run-in, 3 s recorded under the
 * driver) saved at t = 1.0 s and restored into a freshly built vehicle in a new world runs on
 * bit for bit: every state, every body's rotation matrix and every recorded channel equal the
 * uninterrupted run's; a restore that leaves out one state (the tire relaxation) differs, so
 * the comparison sees a missing state. Also: ODE's quaternion normalisation measured, and the
 * restored bodies hold exactly the saved quaternion. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "sim_internal.h"

#define SCN FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml"

enum { FR_RUN_WHOLE, FR_RUN_RESTORED, FR_RUN_NO_TIRE_STATE };

typedef struct frStateRun {
  double *state;               /* final state */
  double R[FR_BODY_COUNT][12]; /* final rotation matrices */
  double *rows;                /* recorded channels (nrow x ncol) */
  size_t nrow, ncol, nstate;
  double *saved;                     /* state at the save point */
  double R_saved[FR_BODY_COUNT][12]; /* rotation matrices at the save point */
  int renormalised;                  /* bodies whose saved quaternion ODE's setter changes */
} frStateRun;

typedef struct frStateCase {
  frScenario s;
  frVehicleModel *m;
  frRoad *road;
} frStateCase;

static void fr_state_case_load(frStateCase *c) {
  frError err;
  memset(c, 0, sizeof *c);
  assert_int_equal(fr_scenario_load(SCN, NULL, &c->s, &err), FR_OK);
  assert_int_equal(fr_vehicle_model_load(c->s.vehicle_path, NULL, &c->m, &err), FR_OK);
  double half_track = 0.5 * (fabs(c->m->corner[0].hp[FR_HP_WHEEL_CENTRE][1]) +
                             fabs(c->m->corner[1].hp[FR_HP_WHEEL_CENTRE][1]));
  double x0 = c->s.x_start - c->m->wheelbase - 5.0;
  double x1 = c->s.x_start + c->s.speed * (c->s.run_in + c->s.duration) + 10.0;
  assert_int_equal(fr_road_build(c->s.feat, c->s.nfeat, half_track, x0, x1, &c->road, &err), FR_OK);
}

static void fr_state_case_free(frStateCase *c) {
  fr_road_free(c->road);
  fr_vehicle_model_free(c->m);
  fr_scenario_free(&c->s);
}

/* A fresh world and vehicle, as the run makes them. */
static frVehicle *fr_fresh(const frStateCase *c, dWorldID *w) {
  frError err;
  *w = dWorldCreate();
  dWorldSetGravity(*w, 0, 0, -9.81);
  double off[3] = {c->s.x_start, 0.0, 0.0};
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(c->m, *w, off, &v, &err), FR_OK);
  return v;
}

static void fr_rotations(const frVehicle *v, double R[FR_BODY_COUNT][12]) {
  for (int k = 0; k < FR_BODY_COUNT; k++)
    memcpy(R[k], dBodyGetRotation(v->body[k]), sizeof R[k]);
}

/* Bodies whose quaternion changes when set again as it is (ODE normalises it). */
static int fr_count_renormalised(const frVehicle *v, dWorldID w) {
  int n = 0;
  dBodyID b = dBodyCreate(w);
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const dReal *q = dBodyGetQuaternion(v->body[k]);
    dBodySetQuaternion(b, q);
    n += memcmp(dBodyGetQuaternion(b), q, 4 * sizeof *q) != 0;
  }
  dBodyDestroy(b);
  return n;
}

/* The scripted run's sequence: settle, to speed under the driver, run-in and recorded steps
 * with a sample every `every` steps; in the restoring modes the vehicle is saved after the
 * step that ends at t = 1.0 s and the run goes on in a new world and vehicle. */
static void fr_state_run(const frStateCase *c, int mode, frStateRun *out) {
  frError err;
  fr_error_clear(&err);
  memset(out, 0, sizeof *out);
  const frScenario *s = &c->s;
  dWorldID w;
  frVehicle *v = fr_fresh(c, &w);
  frRecorder rec;
  assert_int_equal(fr_recorder_init(&rec, v, s, (size_t)lround(s->duration * s->rate) + 2, &err),
                   FR_OK);
  assert_int_equal(fr_vehicle_settle(v, c->road, s->dt, s->settle_max, s->settle_tol, NULL, &err),
                   FR_OK);
  fr_vehicle_set_damper_scale(v, s->damper_scale);
  fr_vehicle_set_ground(v, s->speed, 0.0);
  fr_vehicle_set_speed(v, s->speed);
  fr_driver_start(v, s->speed, s->run_in, s->kp, s->ki);
  long n_in = lround(s->run_in / s->dt), n_run = lround(s->duration / s->dt);
  long every = lround(1.0 / (s->rate * s->dt)), k_save = lround(1.0 / s->dt);
  out->nstate = fr_vehicle_state_size(v);
  out->state = malloc(out->nstate * sizeof(double));
  out->saved = malloc(out->nstate * sizeof(double));
  for (long i = -n_in; i < n_run; i++) {
    assert_int_equal(fr_vehicle_step(v, c->road, (double)i * s->dt, s->dt, &err), FR_OK);
    long k = i + 1;
    dBodyID ch = fr_vehicle_chassis(v);
    if (k % every == 0 && k >= -every) {
      const dReal *p = dBodyGetPosition(ch), *vel = dBodyGetLinearVel(ch);
      double shift = s->speed * ((double)k * s->dt + s->run_in);
      fr_recorder_sample(&rec, v, (double)k * s->dt, p[0] - c->m->chassis.cg[0] + shift,
                         vel[0] + s->speed, v->d.drive.torque);
    }
    if (k != k_save) continue;
    fr_vehicle_state_save(v, out->saved);
    fr_rotations(v, out->R_saved);

    out->renormalised = fr_count_renormalised(v, w);
    if (mode == FR_RUN_WHOLE) continue;
    fr_vehicle_destroy(v);
    dWorldDestroy(w);
    v = fr_fresh(c, &w);
    assert_int_equal(fr_vehicle_state_restore(v, out->saved, &err), FR_OK);
    fr_vehicle_set_control(v, fr_driver_control, NULL);
    /* the restored bodies hold the saved quaternions and rotation matrices exactly */
    double R[FR_BODY_COUNT][12];
    fr_rotations(v, R);
    for (int b = 0; b < FR_BODY_COUNT; b++)
      assert_memory_equal(dBodyGetQuaternion(v->body[b]), v->d.body[b].quat,
                          sizeof v->d.body[b].quat);
    assert_memory_equal(R, out->R_saved, sizeof R);
    if (mode == FR_RUN_NO_TIRE_STATE)
      for (int q = 0; q < FR_CORNER_COUNT; q++)
        v->d.c[q].tire.ux = v->d.c[q].tire.uy = 0.0;
  }
  fr_vehicle_state_save(v, out->state);
  fr_rotations(v, out->R);
  out->nrow = rec.nrow, out->ncol = rec.ncol;
  out->rows = malloc(rec.nrow * rec.ncol * sizeof(double));
  memcpy(out->rows, rec.data, rec.nrow * rec.ncol * sizeof(double));
  fr_recorder_free(&rec);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
}

static void fr_state_run_free(frStateRun *r) {
  free(r->state);
  free(r->saved);
  free(r->rows);
}

/* Doubles that differ between two arrays. */
static size_t fr_ndiff(const double *a, const double *b, size_t n) {
  size_t d = 0;
  for (size_t i = 0; i < n; i++)
    d += memcmp(&a[i], &b[i], sizeof *a) != 0;
  return d;
}

static void test_save_restore_bit_for_bit(void **state) {
  (void)state;
  dInitODE2(0);
  frStateCase c;
  fr_state_case_load(&c);
  frStateRun whole, restored, no_tire;
  fr_state_run(&c, FR_RUN_WHOLE, &whole);
  fr_state_run(&c, FR_RUN_RESTORED, &restored);
  fr_state_run(&c, FR_RUN_NO_TIRE_STATE, &no_tire);
  printf("  %zu states; at t = 1.0 s ODE's setter changes the quaternion of %d of %d bodies\n",
         whole.nstate, whole.renormalised, FR_BODY_COUNT);
  size_t ns = whole.nstate, nr = whole.nrow * whole.ncol;
  /* the save point is the same in all three */
  assert_int_equal(fr_ndiff(whole.saved, restored.saved, ns), 0);
  assert_true(whole.nrow > 5000 && restored.nrow == whole.nrow && no_tire.nrow == whole.nrow);
  size_t d_state = fr_ndiff(whole.state, restored.state, ns);
  size_t d_rows = fr_ndiff(whole.rows, restored.rows, nr);
  size_t d_rot = fr_ndiff(&whole.R[0][0], &restored.R[0][0], FR_BODY_COUNT * 12);
  size_t n_state = fr_ndiff(whole.state, no_tire.state, ns);
  size_t n_rows = fr_ndiff(whole.rows, no_tire.rows, nr);
  printf("  restored: %zu states, %zu rotation entries, %zu of %zu recorded values differ\n",
         d_state, d_rot, d_rows, nr);
  printf("  tire relaxation left out: %zu states, %zu recorded values differ\n", n_state, n_rows);
  assert_int_equal(d_state, 0);
  assert_int_equal(d_rot, 0);
  assert_int_equal(d_rows, 0);
  assert_true(n_state > 0 && n_rows > 0);
  fr_state_run_free(&whole);
  fr_state_run_free(&restored);
  fr_state_run_free(&no_tire);
  fr_state_case_free(&c);
  dCloseODE();
}

/* The size counts every saved double: bodies 13 each, and per corner and the settings. */
static void test_state_size(void **state) {
  (void)state;
  dInitODE2(0);
  frStateCase c;
  fr_state_case_load(&c);
  dWorldID w;
  frVehicle *v = fr_fresh(&c, &w);
  size_t n = fr_vehicle_state_size(v);
  assert_int_equal(n, FR_BODY_COUNT * 13 + FR_CORNER_COUNT * (3 + 2 + 1) + 9 + 9);
  /* a save of a fresh vehicle restored into another leaves it as built */
  double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b);
  fr_vehicle_state_save(v, a);
  dWorldID w2;
  frVehicle *v2 = fr_fresh(&c, &w2);
  frError err;
  assert_int_equal(fr_vehicle_state_restore(v2, a, &err), FR_OK);
  fr_vehicle_state_save(v2, b);
  assert_memory_equal(a, b, n * sizeof *a);
  free(a);
  free(b);
  fr_vehicle_destroy(v2);
  dWorldDestroy(w2);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_state_case_free(&c);
  dCloseODE();
}

/* A state ODE could not take is refused before any of it reaches ODE (whose quaternion
 * setter aborts on one it cannot normalise): a zero quaternion (an array never saved, as
 * the K&C rig once restored after a failed design solve), one not of unit length, a value
 * that is not finite; each names the body or entry, and the vehicle stays as it was. */
static void test_restore_refuses_bad_state(void **state) {
  (void)state;
  dInitODE2(0);
  frStateCase c;
  fr_state_case_load(&c);
  dWorldID w;
  frVehicle *v = fr_fresh(&c, &w);
  size_t n = fr_vehicle_state_size(v), q = offsetof(frBodyState, quat) / sizeof(double);
  size_t per = sizeof(frBodyState) / sizeof(double);
  double *a = malloc(n * sizeof *a), *b = malloc(n * sizeof *b), *bad = malloc(n * sizeof *bad);
  fr_vehicle_state_save(v, a);
  frError err;
  int knuckle = fr_body_index(0, FR_ROLE_KNUCKLE);
  for (int kind = 0; kind < 3; kind++) {
    memcpy(bad, a, n * sizeof *a);
    double *qk = bad + (size_t)knuckle * per + q;
    if (kind == 0) memset(bad, 0, n * sizeof *bad);
    if (kind == 1) qk[0] *= 1.5;
    if (kind == 2) bad[n - 1] = NAN;
    assert_int_equal(fr_vehicle_state_restore(v, bad, &err), FR_ERR_INPUT);
    assert_non_null(strstr(err.msg, kind == 2 ? "finite" : "unit quaternion"));
    if (kind == 1) assert_non_null(strstr(err.msg, "FL knuckle"));
    fr_vehicle_state_save(v, b);
    assert_memory_equal(a, b, n * sizeof *a);
  }
  free(a), free(b), free(bad);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_state_case_free(&c);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_state_size),
      cmocka_unit_test(test_restore_refuses_bad_state),
      cmocka_unit_test(test_save_restore_bit_for_bit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
