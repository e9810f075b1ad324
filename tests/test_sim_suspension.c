/* Tests of src/sim/sim_suspension.c, the bushing kinematics against the analytic small-motion
 * load: with the chassis turned and placed anywhere, a body point moved from the chassis
 * point by a pure translation d gives the load -(K R d_c) in the bushing frame (d_c: d in the
 * chassis frame), a small rotation by angle a about axis n gives the torque -(K_r R sin(a) n_c),
 * a relative velocity the damping -(C R v_c); the chassis gets the opposite load at its point,
 * and the force buffer holds both bodies' wrenches about their centres of mass. The lower-arm
 * bushings' implicit share: nothing at rest in equilibrium, and the arm's rocking stable at
 * 1 ms with it, diverging without it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "corner_strut.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

typedef struct frBushFix {
  dWorldID w;
  frVehicle *v; /* only the chassis and one body (corner 0's rod) exist */
  int k;        /* the body's index */
  double Rc[3][3], R[3][3];
  frBushingModel bm;
} frBushFix;

/* Rotation about unit axis n by angle a (rows). */
static void fr_axis_angle(const double n[3], double a, double R[3][3]) {
  double c = cos(a), s = sin(a), C = 1 - c;
  R[0][0] = c + n[0] * n[0] * C, R[0][1] = n[0] * n[1] * C - n[2] * s;
  R[0][2] = n[0] * n[2] * C + n[1] * s, R[1][0] = n[1] * n[0] * C + n[2] * s;
  R[1][1] = c + n[1] * n[1] * C, R[1][2] = n[1] * n[2] * C - n[0] * s;
  R[2][0] = n[2] * n[0] * C - n[1] * s, R[2][1] = n[2] * n[1] * C + n[0] * s;
  R[2][2] = c + n[2] * n[2] * C;
}

static void fr_set_rot(dBodyID b, double R[3][3]) {
  dMatrix3 m = {R[0][0], R[0][1], R[0][2], 0,       R[1][0], R[1][1],
                R[1][2], 0,       R[2][0], R[2][1], R[2][2], 0};
  dBodySetRotation(b, m);
}

static void fr_bush_fix(frBushFix *f) {
  dInitODE2(0);
  memset(f, 0, sizeof *f);
  f->w = dWorldCreate();
  f->v = calloc(1, sizeof *f->v);
  f->k = fr_body_index(0, FR_ROLE_ROD);
  f->v->body[FR_BODY_CHASSIS] = dBodyCreate(f->w);
  f->v->body[f->k] = dBodyCreate(f->w);
  int ks[2] = {FR_BODY_CHASSIS, f->k};
  for (int j = 0; j < 2; j++) /* what the build takes from ODE */
    fr_vehicle_bind_body(f->v, ks[j]);
  double n[3] = {0.36, -0.48, 0.8}, m[3] = {0.6, 0.8, 0.0};
  fr_axis_angle(n, 0.7, f->Rc);
  fr_axis_angle(m, -0.4, f->R);
  fr_set_rot(f->v->body[FR_BODY_CHASSIS], f->Rc);
  dBodySetPosition(f->v->body[FR_BODY_CHASSIS], 3.0, -1.0, 0.5);
  for (int q = 0; q < 6; q++)
    f->bm.k[q] = 1e4 * (q + 1), f->bm.c[q] = 10.0 * (q + 2);
  frError err;
  assert_int_equal(fr_bushing_linear_set(&f->bm, &err), FR_OK);
}

static void fr_bush_free(frBushFix *f) {
  dBodyDestroy(f->v->body[f->k]);
  dBodyDestroy(f->v->body[FR_BODY_CHASSIS]);
  free(f->v);
  fr_force_elem_free(&f->bm.e);
  dWorldDestroy(f->w);
  dCloseODE();
}

/* y = A x and y = A^T x for rows A. */
static void fr_mul(double A[3][3], const double x[3], double y[3]) {
  for (int i = 0; i < 3; i++)
    y[i] = fb_dot3(A[i], x);
}
static void fr_mul_t(double A[3][3], const double x[3], double y[3]) {
  for (int i = 0; i < 3; i++)
    y[i] = A[0][i] * x[0] + A[1][i] * x[1] + A[2][i] * x[2];
}

/* The body placed with its point r at pb + d, turned by angle a about world axis n relative
 * to the chassis; the bushing evaluated; the expected chassis-side load (world) from the
 * bushing-frame stiffness. */
static void fr_bush_case(frBushFix *f, const double d[3], const double n[3], double a,
                         const double vrel[3], double F_exp[3], double T_exp[3],
                         frAttachWrench *w) {
  double Rr[3][3], Rb[3][3], r[3] = {0.05, -0.02, 0.3}, pb[3] = {3.2, -0.7, 1.1}, vb[3] = {0};
  fr_axis_angle(n, a, Rr);
  for (int i = 0; i < 3; i++) /* Rb = Rr Rc */
    for (int j = 0; j < 3; j++)
      Rb[i][j] = Rr[i][0] * f->Rc[0][j] + Rr[i][1] * f->Rc[1][j] + Rr[i][2] * f->Rc[2][j];
  dBodyID b = f->v->body[f->k];
  fr_set_rot(b, Rb);
  double rw[3];
  fr_mul(Rb, r, rw);
  dBodySetPosition(b, pb[0] + d[0] - rw[0], pb[1] + d[1] - rw[1], pb[2] + d[2] - rw[2]);
  dBodySetLinearVel(b, vrel[0], vrel[1], vrel[2]);
  fr_vehicle_mirror(f->v); /* the force elements read the data's mirror of the bodies */
  memset(f->v->d.force, 0, sizeof f->v->d.force);
  fr_bushing_apply(f->v, pb, vb, f->k, r, (const double(*)[3])f->R, &f->bm, NULL, w);
  /* displacement, rotation (sin a n) and velocity in the chassis frame, then the bushing's */
  double dc[3], nc[3], vc[3], db[3], nb[3], vbb[3], fb[3], tb[3], fc[3], tc[3];
  double sn[3] = {sin(a) * n[0], sin(a) * n[1], sin(a) * n[2]};
  fr_mul_t(f->Rc, d, dc);
  fr_mul_t(f->Rc, sn, nc);
  fr_mul_t(f->Rc, vrel, vc);
  fr_mul(f->R, dc, db);
  fr_mul(f->R, nc, nb);
  fr_mul(f->R, vc, vbb);
  for (int q = 0; q < 3; q++)
    fb[q] = -(f->bm.k[q] * db[q] + f->bm.c[q] * vbb[q]), tb[q] = -f->bm.k[3 + q] * nb[q];
  /* the load on the body in world; the chassis gets the opposite */
  fr_mul_t(f->R, fb, fc);
  fr_mul_t(f->R, tb, tc);
  fr_mul(f->Rc, fc, F_exp);
  fr_mul(f->Rc, tc, T_exp);
  for (int q = 0; q < 3; q++)
    F_exp[q] = -F_exp[q], T_exp[q] = -T_exp[q];
}

static void test_translation(void **state) {
  (void)state;
  frBushFix f;
  fr_bush_fix(&f);
  double d[3] = {1.2e-3, -0.7e-3, 2.1e-3}, n[3] = {1, 0, 0}, v0[3] = {0, 0, 0}, F[3], T[3];
  frAttachWrench w;
  fr_bush_case(&f, d, n, 0.0, v0, F, T, &w);
  for (int q = 0; q < 3; q++) {
    fr_assert_near(w.f[q], F[q], 1e-9 * 1e4);
    fr_assert_near(w.t[q], 0.0, 1e-9);
  }
  /* the buffer: the body gets -F at its point, the chassis F at pb; forces cancel */
  for (int q = 0; q < 3; q++) {
    fr_assert_near(f.v->d.force[f.k].f[q], -w.f[q], 1e-12);
    fr_assert_near(f.v->d.force[FR_BODY_CHASSIS].f[q], w.f[q], 1e-12);
  }
  /* the chassis torque about its centre of mass: (pb - x_c) x F */
  const dReal *xc = dBodyGetPosition(f.v->body[FR_BODY_CHASSIS]);
  double rc[3] = {w.p[0] - xc[0], w.p[1] - xc[1], w.p[2] - xc[2]}, tc[3];
  fb_cross3(rc, w.f, tc);
  for (int q = 0; q < 3; q++)
    fr_assert_near(f.v->d.force[FR_BODY_CHASSIS].t[q], tc[q], 1e-9);
  fr_bush_free(&f);
}

static void test_small_rotation(void **state) {
  (void)state;
  frBushFix f;
  fr_bush_fix(&f);
  double d[3] = {0, 0, 0}, n[3] = {0.48, 0.6, 0.64}, v0[3] = {0, 0, 0}, F[3], T[3];
  frAttachWrench w;
  fr_bush_case(&f, d, n, 0.01, v0, F, T, &w);
  for (int q = 0; q < 3; q++) {
    fr_assert_near(w.t[q], T[q], 1e-9 * fb_norm3(T));
    fr_assert_near(w.f[q], 0.0, 1e-6);
  }
  assert_true(fb_norm3(T) > 100.0);
  fr_bush_free(&f);
}

static void test_damping(void **state) {
  (void)state;
  frBushFix f;
  fr_bush_fix(&f);
  double d[3] = {0, 0, 0}, n[3] = {1, 0, 0}, vr[3] = {0.3, -0.1, 0.2}, F[3], T[3];
  frAttachWrench w;
  fr_bush_case(&f, d, n, 0.0, vr, F, T, &w);
  for (int q = 0; q < 3; q++)
    fr_assert_near(w.f[q], F[q], 1e-9 * fb_norm3(F));
  assert_true(fb_norm3(F) > 1.0);
  fr_bush_free(&f);
}

/* The FL lower arm's rate about the chassis [rad/s]. */
static double fr_arm_rate(const frVehicle *v) {
  const dReal *wa = v->ode[fr_body_index(0, FR_ROLE_LCA)].avel, *wc = v->ode[0].avel;
  double d[3] = {wa[0] - wc[0], wa[1] - wc[1], wa[2] - wc[2]};
  return fb_norm3(d);
}

/* The sedan in its static equilibrium on a flat road, the FL lower arm given a rate of
 * 2 rad/s about the vertical through its ball joint (its rocking on the pivot bushings), then
 * 60 steps of 1 ms with the whole stage list (implicit: 1) or without the arm bushings'
 * implicit share; the largest and the last arm rate [rad/s] (0 at the start of the steps:
 * the stage adds nothing at rest, the buffer's change is returned in *at_rest [N]). */
static void fr_rocking(int implicit, double *peak, double *last, double *at_rest) {
  frSedanFix f;
  fr_sedan_fix(&f, "{type: flat}", -20, 20, 9.81, 0.0);
  frError err;
  frStaticInfo info;
  assert_int_equal(fr_vehicle_settle_static(f.v, f.road, &info, &err), FR_OK);
  const double h = 1e-3;
  frStepArgs a = {f.road, 0.0, h};
  assert_int_equal(fr_stages_run(f.v, FR_STAGE_CLEAR, FR_STAGE_SUSPENSION, &a, &err), FR_OK);
  frWrench before[FR_BODY_COUNT];
  memcpy(before, f.v->d.force, sizeof before);
  assert_int_equal(fr_stages[FR_STAGE_IMPLICIT].fn(f.v, &a, &err), FR_OK);
  *at_rest = 0.0;
  for (int k = 0; k < FR_BODY_COUNT; k++)
    for (int q = 0; q < 3; q++)
      *at_rest = fmax(*at_rest, fabs(f.v->d.force[k].f[q] - before[k].f[q]));
  /* the kick: w about z through the ball, the ball point at rest */
  int k = fr_body_index(0, FR_ROLE_LCA);
  dBodyID arm = f.v->body[k];
  double pb[3], w[3] = {0, 0, 2.0}, s[3], vel[3];
  fr_vehicle_point(f.v, k, f.v->geo.c[0].r_ball_lca, pb, NULL);
  fb_sub3(f.v->ode[k].pos, pb, s);
  fb_cross3(w, s, vel);
  dBodySetAngularVel(arm, w[0], w[1], w[2]);
  dBodySetLinearVel(arm, vel[0], vel[1], vel[2]);
  fr_vehicle_mirror(f.v);
  *peak = 0.0;
  for (int n = 0; n < 60; n++) {
    a.t = n * h;
    frStatus st = implicit ? fr_stages_run(f.v, FR_STAGE_CLEAR, FR_STAGE_BODY, &a, &err)
                           : fr_stages_run(f.v, FR_STAGE_CLEAR, FR_STAGE_SUSPENSION, &a, &err);
    if (st == FR_OK && !implicit) st = fr_stages_run(f.v, FR_STAGE_APPLY, FR_STAGE_BODY, &a, &err);
    double r = st == FR_OK ? fr_arm_rate(f.v) : INFINITY;
    *peak = fmax(*peak, r);
    *last = r;
    if (st != FR_OK) break;
  }
  fr_sedan_free(&f);
}

/* The arm bushings' implicit share (sim_suspension.c): at rest in equilibrium it adds nothing
 * (within the static solve's tolerance); the arm's rocking, kicked at 2 rad/s, dies out at
 * 1 ms with it and grows without bound without it (the explicit step's limit is near
 * 0.3 ms). */
static void test_arm_implicit(void **state) {
  (void)state;
  double peak_i, last_i, rest_i, peak_e, last_e, rest_e;
  fr_rocking(1, &peak_i, &last_i, &rest_i);
  fr_rocking(0, &peak_e, &last_e, &rest_e);
  printf("  arm rate after 60 steps of 1 ms: %.3g rad/s with the implicit share (peak %.3g), "
         "%.3g without (peak %.3g); its load at rest %.2g N\n",
         last_i, peak_i, last_e, peak_e, rest_i);
  assert_true(rest_i < 1e-6);
  assert_true(last_i < 0.05 * 2.0 && peak_i < 2.5);
  assert_true(!(last_e < 100.0 * 2.0));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_translation),
      cmocka_unit_test(test_small_rotation),
      cmocka_unit_test(test_damping),
      cmocka_unit_test(test_arm_implicit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
