/* Tests of src/sim/sim_tire.c: the tire stage's bookkeeping on the built sedan standing on a flat
 * road at its design position: the knuckle's buffer force is the tire force, its torque about
 * the knuckle's centre of mass the force's moment at the wheel centre plus the tire's moment
 * without its spin part; a drive torque T turns the wheel by h T / I_spin more over the step
 * (the look-ahead the integrate stage commits) and puts -T about the spin axis on the
 * chassis; at any h the stage leaves spin and relaxation as they are. */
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

/* The sedan on a flat road, no gravity, rolling: spin and slip states move. */
static void fr_tire_fix(frSedanFix *f) {
  fr_sedan_fix(f, "{type: flat}", -20, 20, 0.0, 0.0);
  fr_vehicle_set_speed(f->v, 5.0);
}

/* Clear the buffer, then road contact and tires over h. */
static void fr_tire_stages(frSedanFix *f, double h) {
  frStepArgs a = {f->road, 0.0, h};
  assert_int_equal(fr_stages_run(f->v, FR_STAGE_CLEAR, FR_STAGE_CONTROL, &a, NULL), FR_OK);
  assert_int_equal(fr_stage_contact(f->v, &a, NULL), FR_OK);
  assert_int_equal(fr_stage_tire(f->v, &a, NULL), FR_OK);
}

static void test_tire_wrench(void **state) {
  (void)state;
  frSedanFix f;
  fr_tire_fix(&f);
  frVehicle *v = f.v;
  fr_tire_stages(&f, 0.0);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerData *d = &v->d.c[i];
    const frWrench *w = &v->d.force[fr_body_index(i, FR_ROLE_KNUCKLE)];
    assert_true(d->out.tire_fz > 1000.0);
    double s[3], r[3], m[3];
    fr_wheel_axis_left(v, i, s);
    const dReal *xk = dBodyGetPosition(fr_corner_body(v, i, FR_ROLE_KNUCKLE));
    fb_sub3(d->w_tire.p, xk, r);
    fb_cross3(r, d->w_tire.f, m);
    for (int k = 0; k < 3; k++) {
      fr_assert_near(w->f[k], d->out.tire_force[k], 0);
      fr_assert_near(w->t[k], m[k] + d->w_tire.t[k], 1e-9 * fb_norm3(m));
    }
    /* the spin part went to the wheel, not the knuckle */
    fr_assert_near(fb_dot3(d->w_tire.t, s), 0.0, 1e-9 * (1.0 + fb_norm3(d->w_tire.t)));
  }
  fr_sedan_free(&f);
}

static void test_drive_torque(void **state) {
  (void)state;
  frSedanFix f;
  fr_tire_fix(&f);
  frVehicle *v = f.v;
  const double h = 1e-3, T = 300.0;
  double saved[FR_CORNER_COUNT][3];
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    saved[i][0] = v->d.c[i].spin_rate, saved[i][1] = v->d.c[i].tire.ux,
    saved[i][2] = v->d.c[i].tire.uy;
  /* no h moves the states: the spin and relaxation over h are the look-ahead */
  for (int n = 0; n < 2; n++) {
    fr_tire_stages(&f, n ? h : 0.0);
    for (int i = 0; i < FR_CORNER_COUNT; i++) {
      fr_assert_near(v->d.c[i].spin_rate, saved[i][0], 0);
      fr_assert_near(v->d.c[i].tire.ux, saved[i][1], 0);
      fr_assert_near(v->d.c[i].tire.uy, saved[i][2], 0);
    }
  }
  assert_true(v->d.c[2].next.tire.ux != saved[2][1]); /* over h the relaxation moves */
  double free_spin = v->d.c[2].next.spin_rate;
  assert_int_equal(fr_vehicle_set_drive_torque(v, 2, T), FR_OK);
  assert_int_equal(fr_vehicle_set_drive_torque(v, 4, T), FR_ERR_USAGE);
  assert_int_equal(fr_vehicle_set_drive_torque(v, -1, T), FR_ERR_USAGE);
  assert_null(fr_vehicle_corner_out(v, 4));
  fr_tire_stages(&f, h);
  double I = f.m->corner[2].wheel.inertia[1];
  printf("  spin change by the drive torque %.6g rad/s, h T / I = %.6g rad/s\n",
         v->d.c[2].next.spin_rate - free_spin, h * T / I);
  fr_assert_near(v->d.c[2].next.spin_rate - free_spin, h * T / I, 1e-9 * h * T / I);
  double s[3];
  fr_wheel_axis_left(v, 2, s);
  for (int k = 0; k < 3; k++)
    fr_assert_near(v->d.force[FR_BODY_CHASSIS].t[k], -T * s[k], 1e-12 * T);
  fr_sedan_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tire_wrench),
      cmocka_unit_test(test_drive_torque),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
