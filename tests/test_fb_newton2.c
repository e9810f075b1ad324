/* Tests of flexbody/fb_newton2.c: CVODE's Newton systems of a second-order system solved
 * through its structure, both LUs: the residual of (I - gamma J) x = b, formed directly with
 * the 2n x 2n Jacobian, and a BDF integration of a coupled, proportionally damped oscillator
 * against its closed-form modal solution. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <string.h>

#include "fb_newton2.h"

#define N 2

/* x'' = -A x - B x' (row-major N x N). */
typedef struct tSys {
  double A[N * N], B[N * N];
} tSys;

static void t_fill(void *user, double g, double *S) {
  const tSys *s = user;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++)
      S[i * N + j] = (i == j) + g * s->B[i * N + j] + g * g * s->A[i * N + j];
}

static void t_rhs(void *user, double g, const double *b, double *w) {
  const tSys *s = user;
  for (int i = 0; i < N; i++) {
    w[i] = b[N + i];
    for (int j = 0; j < N; j++)
      w[i] -= g * s->A[i * N + j] * b[j];
  }
}

static int t_f(sunrealtype t, N_Vector y, N_Vector yd, void *user) {
  (void)t;
  const tSys *s = user;
  const double *x = N_VGetArrayPointer(y);
  double *d = N_VGetArrayPointer(yd);
  for (int i = 0; i < N; i++) {
    d[i] = x[N + i];
    d[N + i] = 0;
    for (int j = 0; j < N; j++)
      d[N + i] -= s->A[i * N + j] * x[j] + s->B[i * N + j] * x[N + j];
  }
  return 0;
}

/* Integrate to t = 1 s from y0 with the solver (lapack: its LU), then check one solve's
 * residual against the Jacobian J = [0 I; -A -B]; the state at 1 s into y1. */
static void t_run(tSys *s, int lapack, const double y0[2 * N], double y1[2 * N]) {
  SUNContext ctx;
  assert_int_equal(SUNContext_Create(NULL, &ctx), 0);
  N_Vector y = N_VNew_Serial(2 * N, ctx), x = N_VNew_Serial(2 * N, ctx),
           b = N_VNew_Serial(2 * N, ctx);
  memcpy(N_VGetArrayPointer(y), y0, sizeof(double) * 2 * N);
  void *mem = CVodeCreate(CV_BDF, ctx);
  assert_non_null(mem);
  const fbNewton2Sys sys = {N, s, t_fill, t_rhs, lapack};
  SUNLinearSolver LS = fb_newton2_new(ctx, mem, &sys);
  assert_non_null(LS);
  assert_int_equal(CVodeInit(mem, t_f, 0.0, y), 0);
  assert_int_equal(CVodeSStolerances(mem, 1e-10, 1e-12), 0);
  assert_int_equal(CVodeSetUserData(mem, s), 0);
  assert_int_equal(CVodeSetLinearSolver(mem, LS, NULL), 0);
  double t = 0;
  assert_true(CVode(mem, 1.0, y, &t, CV_NORMAL) >= 0);
  memcpy(y1, N_VGetArrayPointer(y), sizeof(double) * 2 * N);
  double g = 0, *bb = N_VGetArrayPointer(b), *xx = N_VGetArrayPointer(x);
  assert_int_equal(CVodeGetCurrentGamma(mem, &g), 0);
  assert_true(g > 0);
  for (int i = 0; i < 2 * N; i++)
    bb[i] = 1.0 + 0.37 * i - 0.11 * i * i;
  assert_int_equal(SUNLinSolSetup(LS, NULL), 0);
  assert_int_equal(SUNLinSolSolve(LS, NULL, x, b, 0.0), 0);
  for (int i = 0; i < N; i++) { /* (I - g J) x - b, row by row */
    double r1 = xx[i] - g * xx[N + i] - bb[i], r2 = xx[N + i] - bb[N + i];
    for (int j = 0; j < N; j++)
      r2 += g * (s->A[i * N + j] * xx[j] + s->B[i * N + j] * xx[N + j]);
    assert_true(fabs(r1) < 1e-12 && fabs(r2) < 1e-12 * (1 + g * g * 100));
  }
  CVodeFree(&mem);
  SUNLinSolFree(LS);
  N_VDestroy(y), N_VDestroy(x), N_VDestroy(b);
  SUNContext_Free(&ctx);
}

/* A = R diag(w^2) R', B = R diag(2 zeta w) R' (R a rotation by 0.6 rad): each modal
 * coordinate z = R' x a damped oscillator with its closed form; both LUs, and a system with
 * other (non-symmetric) A and B through the plain LU. */
static void test_newton2_oscillator(void **state) {
  (void)state;
  const double w[N] = {3.0, 11.0}, zeta[N] = {0.05, 0.2}, th = 0.6;
  const double R[N * N] = {cos(th), -sin(th), sin(th), cos(th)};
  tSys s;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      s.A[i * N + j] = s.B[i * N + j] = 0;
      for (int k = 0; k < N; k++) {
        s.A[i * N + j] += R[i * N + k] * w[k] * w[k] * R[j * N + k];
        s.B[i * N + j] += R[i * N + k] * 2 * zeta[k] * w[k] * R[j * N + k];
      }
    }
  const double y0[2 * N] = {0.01, -0.02, 0.0, 0.3};
  double want[N] = {0, 0};
  for (int k = 0; k < N; k++) { /* z0 = R' x0, v0 = R' v0 */
    double z0 = R[k] * y0[0] + R[N + k] * y0[1], v0 = R[k] * y0[2] + R[N + k] * y0[3];
    double wd = w[k] * sqrt(1 - zeta[k] * zeta[k]), a = zeta[k] * w[k];
    double z = exp(-a) * (z0 * cos(wd) + (v0 + a * z0) / wd * sin(wd));
    for (int i = 0; i < N; i++)
      want[i] += R[i * N + k] * z;
  }
  for (int lapack = 0; lapack < 2; lapack++) {
    double y1[2 * N];
    t_run(&s, lapack, y0, y1);
    for (int i = 0; i < N; i++)
      assert_true(fabs(y1[i] - want[i]) < 1e-7);
  }
  s.A[1] += 0.7, s.B[2] -= 0.3; /* non-symmetric: the residual check alone */
  double y1[2 * N];
  t_run(&s, 0, y0, y1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_newton2_oscillator)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
