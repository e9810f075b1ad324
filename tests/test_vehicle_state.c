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

/* The bump-bar case (its scenario, vehicle and road), loaded once. */
typedef struct frStateCase {
  frCase *c;
  frScenario s; /* the case's scenario (a copy of its settings) */
  frVehicleModel *m;
} frStateCase;

static void fr_state_case_load(frStateCase *c) {
  frError err;
  memset(c, 0, sizeof *c);
  assert_int_equal(fr_case_load(SCN, NULL, &c->c, &err), FR_OK);
  c->s = c->c->s, c->m = c->c->model;
}

static void fr_state_case_free(frStateCase *c) { fr_case_free(c->c); }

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

static void fr_fresh_free(frVehicle *v, dWorldID w) {
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
}

static void fr_rotations(const frVehicle *v, double R[FR_BODY_COUNT][12]) {
  for (int k = 0; k < FR_BODY_COUNT; k++)
    memcpy(R[k], dBodyGetRotation(v->body[k]), sizeof R[k]);
}

/* Bodies whose quaternion changes when set again as it is (ODE normalises it). */
static int fr_count_renormalised(const frVehicle *v) {
  int n = 0;
  dWorldID w = dWorldCreate();
  dBodyID b = dBodyCreate(w);
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const dReal *q = dBodyGetQuaternion(v->body[k]);
    dBodySetQuaternion(b, q);
    n += memcmp(dBodyGetQuaternion(b), q, 4 * sizeof *q) != 0;
  }
  dWorldDestroy(w);
  return n;
}

/* A fresh run of the case in the restoring modes: its vehicle restored from the vehicle state
 * saved, the run's own state (step, monitors, record so far) from the run state; the bodies
 * hold the saved quaternions and rotation matrices exactly. */
static frRun *fr_state_restored(const frStateCase *c, const double *run_state, size_t n,
                                frStateRun *out) {
  frError err;
  frRun *r = NULL;
  assert_int_equal(fr_run_make(c->c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_state_restore(r, run_state, n, &err), FR_OK);
  frVehicle *v = fr_run_vehicle(r);
  double R[FR_BODY_COUNT][12];
  fr_rotations(v, R);
  for (int b = 0; b < FR_BODY_COUNT; b++)
    assert_memory_equal(dBodyGetQuaternion(v->body[b]), v->d.body[b].quat,
                        sizeof v->d.body[b].quat);
  assert_memory_equal(R, out->R_saved, sizeof R);
  return r;
}

/* The scripted run through the run API (settle, to speed under the driver, run-in and the
 * record); in the restoring modes the run is saved after the step that ends at t = 1.0 s and
 * goes on in a fresh run of the case (a new world and vehicle). */
static void fr_state_run(const frStateCase *c, int mode, frStateRun *out) {
  frError err;
  fr_error_clear(&err);
  memset(out, 0, sizeof *out);
  frRun *r = NULL;
  assert_int_equal(fr_run_make(c->c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  long k_save = lround(1.0 / c->s.dt);
  out->nstate = fr_vehicle_state_size(fr_run_vehicle(r));
  out->state = malloc(out->nstate * sizeof(double));
  out->saved = malloc(out->nstate * sizeof(double));
  while (!fr_run_done(r)) {
    assert_int_equal(fr_run_step(r, &err), FR_OK);
    if (lround(fr_run_time(r) / c->s.dt) != k_save) continue;
    frVehicle *v = fr_run_vehicle(r);
    fr_vehicle_state_save(v, out->saved);
    fr_rotations(v, out->R_saved);
    out->renormalised = fr_count_renormalised(v);
    if (mode == FR_RUN_WHOLE) continue;
    size_t n = fr_run_state_size(r);
    double *rs = malloc(n * sizeof *rs);
    fr_run_state_save(r, rs);
    fr_run_free(r);
    r = fr_state_restored(c, rs, n, out);
    free(rs);
    if (mode == FR_RUN_NO_TIRE_STATE)
      for (int q = 0; q < FR_CORNER_COUNT; q++)
        fr_run_vehicle(r)->d.c[q].tire.ux = fr_run_vehicle(r)->d.c[q].tire.uy = 0.0;
  }
  fr_vehicle_state_save(fr_run_vehicle(r), out->state);
  fr_rotations(fr_run_vehicle(r), out->R);
  frRunResults *res = NULL;
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  out->nrow = res->nrow, out->ncol = res->ncol;
  out->rows = malloc(res->nrow * res->ncol * sizeof(double));
  memcpy(out->rows, res->data, res->nrow * res->ncol * sizeof(double));
  fr_run_results_free(res);
  fr_run_free(r);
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
  dAllocateODEDataForThread(dAllocateMaskAll);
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
  /* bodies; per corner the hold (on, target), spin, drive torque, tire state and the last
     step's road height; the chassis hold's pose (3 + 4 + 12); the settings and the driver */
  assert_int_equal(n, FR_BODY_COUNT * 13 + FR_CORNER_COUNT * (1 + 3 + 2 + 1) + 19 + 9 + 9);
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
  fr_fresh_free(v2, w2);
  fr_fresh_free(v, w);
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
  fr_fresh_free(v, w);
  fr_state_case_free(&c);
  dCloseODE();
}

/* n steps of v from step k0 on the case's road, each as the run makes them. */
static void fr_steps(const frStateCase *c, frVehicle *v, long k0, long n) {
  frError err;
  for (long i = k0; i < k0 + n; i++)
    assert_int_equal(fr_vehicle_step(v, c->c->road, (double)i * c->s.dt, c->s.dt, &err), FR_OK);
}

/* The corner holds are part of the state: a vehicle with the FL and RR wheel centres held
 * (the chassis fixed to the world) saved mid-way and restored into a fresh vehicle without
 * holds gets their joints (the servos and the chassis fixed where it was fixed) and runs on
 * bit for bit; a state without holds restored into the held vehicle releases them. */
static void test_holds_restored(void **state) {
  (void)state;
  dInitODE2(0);
  frStateCase c;
  fr_state_case_load(&c);
  frError err;
  dWorldID w, w2;
  frVehicle *v = fr_fresh(&c, &w), *v2 = fr_fresh(&c, &w2);
  size_t n = fr_vehicle_state_size(v);
  double *free_state = malloc(n * sizeof(double)), *mid = malloc(n * sizeof(double));
  double *a = malloc(n * sizeof(double)), *b = malloc(n * sizeof(double));
  fr_vehicle_state_save(v2, free_state);
  fr_steps(&c, v, 0, 50); /* the chassis moves before it is held */
  assert_int_equal(fr_vehicle_corner_hold(v, 0, 1, 0.02, &err), FR_OK);
  assert_int_equal(fr_vehicle_corner_hold(v, 3, 1, -0.01, &err), FR_OK);
  fr_steps(&c, v, 50, 200);
  fr_vehicle_state_save(v, mid);
  fr_steps(&c, v, 250, 200);
  fr_vehicle_state_save(v, a);
  assert_int_equal(fr_vehicle_state_restore(v2, mid, &err), FR_OK);
  int joints = v2->j[0].hold && v2->j[3].hold && !v2->j[1].hold && !v2->j[2].hold && v2->j_fix;
  fr_steps(&c, v2, 250, 200);
  fr_vehicle_state_save(v2, b);
  size_t d = fr_ndiff(a, b, n);
  printf("  held corners restored: %zu of %zu states differ after 200 steps\n", d, n);
  assert_true(joints);
  assert_int_equal(d, 0);
  assert_int_equal(fr_vehicle_state_restore(v, free_state, &err), FR_OK);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    assert_null(v->j[i].hold);
  assert_null(v->j_fix);
  free(free_state), free(mid), free(a), free(b);
  fr_fresh_free(v2, w2);
  fr_fresh_free(v, w);
  fr_state_case_free(&c);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_state_size),
      cmocka_unit_test(test_restore_refuses_bad_state),
      cmocka_unit_test(test_holds_restored),
      cmocka_unit_test(test_save_restore_bit_for_bit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
