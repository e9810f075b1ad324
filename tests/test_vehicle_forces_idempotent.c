/* Tests of fr_vehicle_forces (src/vehicle/vehicle_step.c): a force evaluation moves no state.
 * The sedan of the bump-bar scenario, settled, at speed under the driver and stepped until
 * its front tires are on the bar (relaxation, spin and the driver all moving): two
 * evaluations at that state give the same force buffer and corner results bit for bit and
 * leave the saved state as it was; the step then goes on to the same state as a vehicle that
 * never evaluated, and a host's own loop (fr_vehicle_forces, dWorldStep, fr_vehicle_advance)
 * steps as fr_vehicle_step does. Also the tire element alone: fr_tire_eval leaves its state as
 * it is. */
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

typedef struct frIdemCase {
  frScenario s;
  frVehicleModel *m;
  frRoad *road;
  dWorldID w;
  frVehicle *v;
  double t; /* the time the last step ended [s] */
} frIdemCase;

/* The run's sequence (as test_vehicle_state.c has it) up to the bar: settle, to speed, the
 * driver, then steps until a front tire's effective road has risen by half the bar and n_on
 * steps more. */
static void fr_idem_make(frIdemCase *c, int n_on) {
  frError err;
  memset(c, 0, sizeof *c);
  assert_int_equal(fr_scenario_load(SCN, NULL, &c->s, &err), FR_OK);
  assert_int_equal(fr_vehicle_model_load(c->s.vehicle_path, NULL, &c->m, &err), FR_OK);
  const frScenario *s = &c->s;
  double x0 = s->x_start - c->m->wheelbase - 5.0, x1 = s->x_start + 40.0;
  assert_int_equal(fr_road_build(s->feat, s->nfeat, 0.75, x0, x1, &c->road, &err), FR_OK);
  c->w = dWorldCreate();
  dWorldSetGravity(c->w, 0, 0, -9.81);
  double off[3] = {s->x_start, 0.0, 0.0};
  assert_int_equal(fr_vehicle_build(c->m, c->w, off, &c->v, &err), FR_OK);
  frVehicle *v = c->v;
  assert_int_equal(fr_vehicle_settle(v, c->road, s->dt, s->settle_max, s->settle_tol, NULL, &err),
                   FR_OK);
  fr_vehicle_set_ground(v, s->speed, 0.0);
  fr_vehicle_set_speed(v, s->speed);
  fr_driver_start(v, s->speed, s->run_in, s->kp, s->ki);
  double t = -s->run_in;
  int on = -1;
  for (long i = 0; i < 20000 && on < n_on; i++) {
    assert_int_equal(fr_vehicle_step(v, c->road, t, s->dt, &err), FR_OK);
    t += s->dt;
    if (on >= 0 || v->d.c[0].out.road_height > 0.005) on++;
  }
  assert_int_equal(on, n_on);
  c->t = t;
}

static void fr_idem_free(frIdemCase *c) {
  fr_vehicle_destroy(c->v);
  dWorldDestroy(c->w);
  fr_road_free(c->road);
  fr_vehicle_model_free(c->m);
  fr_scenario_free(&c->s);
}

/* What one evaluation gives: the force buffer and the corner results. */
typedef struct frIdemForces {
  frWrench force[FR_BODY_COUNT];
  frCornerOut out[FR_CORNER_COUNT];
} frIdemForces;

static void fr_idem_eval(frIdemCase *c, frIdemForces *f) {
  frError err;
  assert_int_equal(fr_vehicle_forces(c->v, c->road, c->t, c->s.dt, &err), FR_OK);
  memcpy(f->force, c->v->d.force, sizeof f->force);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    f->out[i] = *fr_vehicle_corner_out(c->v, i);
}

static size_t fr_ndiff(const double *a, const double *b, size_t n) {
  size_t d = 0;
  for (size_t i = 0; i < n; i++)
    d += memcmp(&a[i], &b[i], sizeof *a) != 0;
  return d;
}

static void test_forces_twice(void **state) {
  (void)state;
  dInitODE2(0);
  frIdemCase c;
  fr_idem_make(&c, 40);
  frVehicle *v = c.v;
  /* on the bar, everything the force stages used to advance moves */
  const frCornerData *fl = &v->d.c[0];
  printf("  on the bar: FL ux %.3g m, spin %.6g rad/s, drive torque %.4g N m, tire fx %.4g N\n",
         fl->tire.ux, fl->spin_rate, v->d.drive.torque, fl->out.tire_force[0]);
  assert_true(fabs(fl->tire.ux) > 1e-6 && fabs(fl->out.tire_force[0]) > 10.0);
  size_t n = fr_vehicle_state_size(v);
  double *s0 = malloc(n * sizeof *s0), *s1 = malloc(n * sizeof *s1), *s2 = malloc(n * sizeof *s2);
  fr_vehicle_state_save(v, s0);
  frIdemForces a, b;
  fr_idem_eval(&c, &a);
  fr_vehicle_state_save(v, s1);
  fr_idem_eval(&c, &b);
  fr_vehicle_state_save(v, s2);
  const size_t nf = FR_BODY_COUNT * 6, no = sizeof(frIdemForces) / sizeof(double) - nf;
  size_t d_force = fr_ndiff(&a.force[0].f[0], &b.force[0].f[0], nf);
  size_t d_out = fr_ndiff(&a.out[0].tire_force[0], &b.out[0].tire_force[0], no);
  size_t d_s1 = fr_ndiff(s0, s1, n), d_s2 = fr_ndiff(s0, s2, n);
  printf("  %zu states; twice: %zu of %zu buffer and %zu of %zu result values differ; states "
         "changed: %zu, %zu\n",
         n, d_force, nf, d_out, no, d_s1, d_s2);
  assert_int_equal(d_force, 0);
  assert_int_equal(d_out, 0);
  assert_int_equal(d_s1, 0);
  assert_int_equal(d_s2, 0);
  /* the evaluation did the work: the tires loaded, the chassis driven */
  assert_true(a.out[0].tire_fz > 1000.0 && fabs(a.force[FR_BODY_CHASSIS].t[1]) > 1.0);
  free(s0), free(s1), free(s2);
  fr_idem_free(&c);
  dCloseODE();
}

/* c and d in the same state, bit for bit; both freed and ODE closed. */
static void fr_idem_same_end(frIdemCase *c, frIdemCase *d) {
  size_t n = fr_vehicle_state_size(c->v);
  double *sc = malloc(n * sizeof *sc), *sd = malloc(n * sizeof *sd);
  fr_vehicle_state_save(c->v, sc);
  fr_vehicle_state_save(d->v, sd);
  assert_int_equal(fr_ndiff(sc, sd, n), 0);
  free(sc), free(sd);
  fr_idem_free(c);
  fr_idem_free(d);
  dCloseODE();
}

/* A step after evaluations (their ODE loads cleared) reaches the state of a step without. */
static void test_step_after_forces(void **state) {
  (void)state;
  dInitODE2(0);
  frIdemCase c, d;
  fr_idem_make(&c, 10);
  fr_idem_make(&d, 10);
  frIdemForces f;
  fr_idem_eval(&c, &f);
  fr_idem_eval(&c, &f);
  for (int k = 0; k < FR_BODY_COUNT; k++) { /* what the evaluations handed to ODE, taken back */
    dBodySetForce(c.v->body[k], 0, 0, 0);
    dBodySetTorque(c.v->body[k], 0, 0, 0);
  }
  frError err;
  for (int k = 0; k < 20; k++) {
    assert_int_equal(fr_vehicle_step(c.v, c.road, c.t, c.s.dt, &err), FR_OK);
    assert_int_equal(fr_vehicle_step(d.v, d.road, d.t, d.s.dt, &err), FR_OK);
    c.t += c.s.dt, d.t += d.s.dt;
  }
  fr_idem_same_end(&c, &d);
}

/* A host's own loop (fr_vehicle_forces, dWorldStep, fr_vehicle_advance) steps as
 * fr_vehicle_step does, bit for bit. */
static void test_host_loop(void **state) {
  (void)state;
  dInitODE2(0);
  frIdemCase c, d;
  fr_idem_make(&c, 10);
  fr_idem_make(&d, 10);
  frError err;
  for (int k = 0; k < 20; k++) {
    assert_int_equal(fr_vehicle_step(c.v, c.road, c.t, c.s.dt, &err), FR_OK);
    assert_int_equal(fr_vehicle_forces(d.v, d.road, d.t, d.s.dt, &err), FR_OK);
    assert_int_not_equal(dWorldStep(d.w, d.s.dt), 0);
    assert_int_equal(fr_vehicle_advance(d.v, d.t, d.s.dt, &err), FR_OK);
    c.t += c.s.dt, d.t += d.s.dt;
  }
  fr_idem_same_end(&c, &d);
}

/* The element alone: an evaluation leaves the relaxation state; its look-ahead is the step's
 * (fr_tire_force, which commits it, moves the state to it). */
static void test_tire_eval_const(void **state) {
  (void)state;
  frTireParams p;
  memset(&p, 0, sizeof p);
  p.r0 = 0.3, p.cz = 2e5, p.kz = 100.0, p.c_kappa = 1e5, p.c_alpha = 8e4, p.sigma_x = 0.15;
  p.sigma_y = 0.4, p.mu = 1.0, p.f_rr = 0.01;
  frTireIn in = {{0, 0, 0.29}, {10, 0.5, 0}, {0, 1, 0}, {0, 30, 0}, 0.0, 0.0};
  frTireState s = {0.001, -0.002}, s0 = s;
  frTireOut o1, o2;
  fr_tire_eval(&p, &in, 1e-3, &s, &o1);
  fr_tire_eval(&p, &in, 1e-3, &s, &o2);
  assert_memory_equal(&s, &s0, sizeof s);
  assert_memory_equal(&o1, &o2, sizeof o1);
  assert_true(o1.next.ux != s.ux && o1.next.uy != s.uy);
  frTireOut o3;
  fr_tire_force(&p, &in, 1e-3, &s, &o3);
  assert_memory_equal(&o3, &o1, sizeof o1);
  assert_memory_equal(&s, &o1.next, sizeof s);
  /* h = 0: the forces at the state itself */
  fr_tire_eval(&p, &in, 0.0, &s0, &o3);
  assert_memory_equal(&o3.next, &s0, sizeof s0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_forces_twice),
      cmocka_unit_test(test_step_after_forces),
      cmocka_unit_test(test_host_loop),
      cmocka_unit_test(test_tire_eval_const),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
