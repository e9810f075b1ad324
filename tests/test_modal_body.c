/* Tests of flexbody/dyn (modal_body.c, modal_body_state.c, modal_body_exact.c, dyn_expm.c): the
 * matrix exponential against closed forms; a one-mode body on an attachment against the
 * closed-form damped oscillator (free decay, ramp force and ramp other-end motion: state,
 * wrench at the step end and its mean over the step, point acceleration), both integrators;
 * the checks of ids, mode counts and matrices; the state round trip bit for bit; the static
 * solve against a direct solve of the coupled stiffness and against a long ring-down; the
 * stiffness scale's rigid limit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/modal_body.h"
#include "modal_body_test.h"

static void test_expm(void **state) {
  (void)state;
  fbError err;
  double w = 2.0, z = 0.1, t = 0.7, A[4] = {0, t, -w * w * t, -2 * z * w * t}, E[4];
  double work[64];
  assert_true(fb_expm_work_size(2) <= 64);
  assert_int_equal(fb_expm(2, A, E, work, &err), FB_OK);
  /* damped oscillator: columns are the responses to q0 = 1 and v0 = 1 */
  double v, q = mbt_oscillator(w * w, 2 * z * w, 0, 0, 1, 0, t, &v);
  assert_true(fabs(E[0] - q) < 1e-14 && fabs(E[2] - v) < 1e-14);
  q = mbt_oscillator(w * w, 2 * z * w, 0, 0, 0, 1, t, &v);
  assert_true(fabs(E[1] - q) < 1e-14 && fabs(E[3] - v) < 1e-14);
  /* a large norm (many squarings) and a stiff decay: diag(-300, 2) */
  double B[4] = {-300, 0, 0, 2};
  assert_int_equal(fb_expm(2, B, E, work, &err), FB_OK);
  assert_true(fabs(E[0]) < 1e-120 && fabs(E[3] / exp(2.0) - 1) < 1e-13 && E[1] == 0 && E[2] == 0);
  B[1] = NAN;
  assert_int_equal(fb_expm(2, B, E, work, &err), FB_ERR_NUMERIC);
}

/* One elastic mode (no rigid ones) at nodes 1 (attachment) and 2 (output), T3 only. */
#define F1 12.0
#define Z1 0.03
#define PA 0.08
#define PO -0.05
static fbModal *one_mode(void) {
  fbError err;
  fbModal *m = fb_modal_alloc(0, 1, 2, &err);
  m->freq_hz[0] = F1;
  m->zeta[0] = Z1;
  m->node_id[0] = 1;
  m->node_id[1] = 2;
  m->phi[2] = PA;
  m->phi[6 + 2] = PO;
  return m;
}

static fbModalBody *one_body(const fbModal *m, fbModalBodyMethod method, double k, double c) {
  static fbModalAttach a;
  a = mbt_attach(1, k, 10.0, c, 1.0);
  static const int out = 2;
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.attach = &a;
  o.nattach = 1;
  o.output_ids = &out;
  o.noutput = 1;
  o.method = method;
  o.rtol = 1e-10;
  o.atol = 1e-14;
  return mbt_make(m, &o);
}

/* Run 1000 steps of 1 ms with other end r = R t (v = R) and a load F0 + F1d t at node 2, and
 * check against the closed form: q, q' (rel), end wrench, mean wrench, acceleration at node 2. */
static void one_mode_run(fbModalBodyMethod method, double R, double F0, double F1d, double q0,
                         double v0, double tol) {
  const double k = 2e5, c = 300.0, h = 1e-3, w = FB_TWO_PI * F1;
  const double ke = w * w + PA * PA * k, ce = 2 * Z1 * w + PA * PA * c;
  const double alpha = PA * c * R + PO * F0, beta = PA * k * R + PO * F1d;
  fbModal *m = one_mode();
  fbModalBody *b = one_body(m, method, k, c);
  fbError err;
  assert_int_equal(fb_modal_body_nq(b), 1);
  assert_int_equal(fb_modal_body_set(b, 0.0, &q0, &v0, NULL, NULL, NULL, &err), FB_OK);
  double emax = 0, wmax = 0, mmax = 0, amax = 0, scale = fabs(q0) + fabs(v0) / w + 1e-30;
  for (int i = 0; i < 1000; i++) {
    double t = i * h, r0[6] = {0, 0, R * t}, r1[6] = {0, 0, R * (t + h)}, vv[6] = {0, 0, R};
    double l0[12] = {0}, l1[12] = {0};
    l0[6 + 2] = F0 + F1d * t;
    l1[6 + 2] = F0 + F1d * (t + h);
    fbModalBodyInput in = {r0, vv, r1, vv, l0, l1};
    assert_int_equal(fb_modal_body_step(b, t, h, &in, &err), FB_OK);
    double qd, q = mbt_oscillator(ke, ce, alpha, beta, q0, v0, t + h, &qd);
    double qp = fb_modal_body_q(b)[0], qdp = fb_modal_body_qdot(b)[0];
    scale = fmax(scale, fabs(q));
    emax = fmax(emax, fmax(fabs(qp - q), fabs(qdp - qd) / w));
    double wz = k * (r1[2] - PA * q) + c * (R - PA * qd);
    wmax = fmax(wmax, fabs(fb_modal_body_wrench(b)[2] - wz));
    /* mean over the step by Simpson's rule on the closed form */
    double sum = 0;
    for (int j = 0; j <= 200; j++) {
      double tj = t + h * j / 200.0, vj, qj = mbt_oscillator(ke, ce, alpha, beta, q0, v0, tj, &vj);
      double fj = k * (R * tj - PA * qj) + c * (R - PA * vj);
      sum += fj * (j == 0 || j == 200 ? 1 : (j % 2 ? 4 : 2));
    }
    mmax = fmax(mmax, fabs(fb_modal_body_wrench_mean(b)[2] - sum / 600.0));
    double acc[12];
    fb_modal_body_motion(b, NULL, NULL, acc);
    double qdd = alpha + beta * (t + h) - ke * q - ce * qd;
    amax = fmax(amax, fabs(acc[6 + 2] - PO * qdd) / (w * w * scale));
  }
  double fscale = k * PA * scale + fabs(R) * (k * h * 1000 + c);
  print_message("method %d: q err %.3g (of %.3g), wrench %.3g, mean %.3g (of %.3g), acc %.3g\n",
                (int)method, emax, scale, wmax, mmax, fscale, amax);
  assert_true(emax <= tol * scale);
  assert_true(wmax <= tol * fscale && mmax <= fmax(tol, 1e-9) * fscale);
  assert_true(amax <= tol);
  fb_modal_body_free(b);
  fb_modal_free(m);
}

static void test_one_mode_free_decay(void **state) {
  (void)state;
  one_mode_run(FB_MODAL_BODY_EXACT, 0, 0, 0, 1e-3, 0.05, 1e-11);
  one_mode_run(FB_MODAL_BODY_CVODE, 0, 0, 0, 1e-3, 0.05, 1e-6);
}

static void test_one_mode_ramp(void **state) {
  (void)state;
  one_mode_run(FB_MODAL_BODY_EXACT, 0, 50.0, 2000.0, 0, 0, 1e-11);
  one_mode_run(FB_MODAL_BODY_EXACT, 0.01, 0, 0, 0, 0, 1e-11);
  one_mode_run(FB_MODAL_BODY_EXACT, 0.01, -30.0, 500.0, 2e-4, 0, 1e-11);
  one_mode_run(FB_MODAL_BODY_CVODE, 0.01, -30.0, 500.0, 2e-4, 0, 1e-6);
}

static fbStatus make_err(const fbModal *m, fbModalBodyOptions *o, fbError *err) {
  fbModalBody *b = NULL;
  fbStatus s = fb_modal_body_make(m, o, &b, err);
  if (!s) fb_modal_body_free(b);
  if (s) print_message("%s\n", err->msg);
  return s;
}

static void test_checks(void **state) {
  (void)state;
  fbModal *m = mbt_model(5, 2, 4, 20, 200, 0.03, 0.09);
  fbError err;
  fbModalAttach a[2] = {mbt_attach(1, 1e6, 1e3, 1e3, 1), mbt_attach(77, 1e6, 1e3, 1e3, 1)};
  int outs[2] = {3, 99};
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.attach = a;
  o.nattach = 2;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "attachment 2: expected a node with mode shapes in the modal "
                                  "model, found node 77"));
  o.nattach = 1;
  o.output_ids = outs;
  o.noutput = 2;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "output 2: expected a node with mode shapes in the modal "
                                  "model, found node 99"));
  o.noutput = 1;
  o.nmodes = 6;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "modes: expected at most 5"));
  assert_non_null(strstr(err.msg, "found 6"));
  o.nmodes = 5;
  assert_int_equal(make_err(m, &o, &err), FB_OK);
  o.nmodes = 0;
  o.residual = 0;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "at least one modal coordinate"));
  o.nmodes = 3;
  a[0].K[0][1] = 5.0;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "attachment 1 (node 1): K: expected a symmetric matrix"));
  a[0].K[0][1] = 0.0;
  a[0].C[2][2] = NAN;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "C: expected finite values"));
  a[0].C[2][2] = 1.0;
  o.stiffness_scale = 0.0;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "stiffness_scale"));
  o.stiffness_scale = 1.0;
  m->freq_hz[7] = -1.0;
  assert_int_equal(make_err(m, &o, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "mode 8: expected a frequency > 0 Hz"));
  m->freq_hz[7] = 30.0;
  o.residual = 1;
  /* coordinates: the first nmodes normal ones, then the residual ones */
  fbModalBody *b;
  assert_int_equal(fb_modal_body_make(m, &o, &b, &err), FB_OK);
  assert_int_equal(fb_modal_body_nq(b), 5);
  assert_int_equal(fb_modal_body_mode(b, 2), 8);
  assert_int_equal(fb_modal_body_mode(b, 3), 11);
  assert_int_equal(fb_modal_body_npoint(b), 2);
  fbModalBodyInput in = {0};
  assert_int_equal(fb_modal_body_step(b, 0.0, 0.0, &in, &err), FB_ERR_INPUT);
  double bad[6] = {NAN};
  in.r1 = bad;
  assert_int_equal(fb_modal_body_step(b, 0.0, 1e-3, &in, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "non-finite modal force"));
  fb_modal_body_free(b);
  /* rigid modes free: no static solution */
  o.rigid = 1;
  o.nattach = 0;
  assert_int_equal(fb_modal_body_make(m, &o, &b, &err), FB_OK);
  assert_int_equal(fb_modal_body_nq(b), 11);
  assert_int_equal(fb_modal_body_static(b, NULL, NULL, &err), FB_ERR_NUMERIC);
  fb_modal_body_free(b);
  fb_modal_free(m);
}

static fbModalBody *multi_body(const fbModal *m, fbModalAttach *a, fbModalBodyMethod method) {
  static const int outs[2] = {5, 6};
  for (int i = 0; i < 4; i++)
    a[i] = mbt_attach(i + 1, 4e6, 2e4, 2e3, 10.0);
  a[2].K[0][2] = a[2].K[2][0] = 1e6; /* a full matrix on one of them */
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.damping = FB_MODAL_BODY_ZETA_DEFAULT;
  o.attach = a;
  o.nattach = 4;
  o.output_ids = outs;
  o.noutput = 2;
  o.method = method;
  fbModalBody *b;
  fbError err;
  assert_int_equal(fb_modal_body_make(m, &o, &b, &err), FB_OK);
  return b;
}

/* Inputs of step i: other ends moving on smooth curves, a load at output 1. */
static void multi_input(int i, double h, double *r0, double *v0, double *r1, double *v1, double *l0,
                        double *l1) {
  for (int e = 0; e < 2; e++) {
    double t = (i + e) * h, *r = e ? r1 : r0, *v = e ? v1 : v0, *l = e ? l1 : l0;
    for (int c = 0; c < 24; c++) {
      double om = FB_TWO_PI * (3.0 + 2.0 * c), amp = c % 6 < 3 ? 1e-3 : 1e-4;
      r[c] = amp * sin(om * t + c);
      v[c] = amp * om * cos(om * t + c);
    }
    memset(l, 0, 36 * sizeof *l);
    l[24 + 2] = 500.0 * sin(FB_TWO_PI * 40.0 * t);
  }
}

static void test_state_roundtrip(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[4];
  fbError err;
  for (int method = 0; method < 2; method++) {
    fbModalBody *b = multi_body(m, a, (fbModalBodyMethod)method);
    double r0[24], v0[24], r1[24], v1[24], l0[36], l1[36], h = 2.5e-4;
    for (int i = 0; i < 50; i++) {
      multi_input(i, h, r0, v0, r1, v1, l0, l1);
      fbModalBodyInput in = {r0, v0, r1, v1, l0, l1};
      assert_int_equal(fb_modal_body_step(b, i * h, h, &in, &err), FB_OK);
    }
    size_t n = fb_modal_body_state_size(b);
    double *x = malloc(n * sizeof *x), *y1 = malloc(n * sizeof *y1), *y2 = malloc(n * sizeof *y2);
    fb_modal_body_state_get(b, x);
    assert_true(x[0] == fb_modal_body_time(b));
    for (int pass = 0; pass < 2; pass++) {
      assert_int_equal(fb_modal_body_state_set(b, x, &err), FB_OK);
      for (int i = 50; i < 80; i++) {
        multi_input(i, h, r0, v0, r1, v1, l0, l1);
        fbModalBodyInput in = {r0, v0, r1, v1, l0, l1};
        assert_int_equal(fb_modal_body_step(b, i * h, h, &in, &err), FB_OK);
      }
      fb_modal_body_state_get(b, pass ? y2 : y1);
    }
    assert_memory_equal(y1, y2, n * sizeof *y1);
    assert_true(memcmp(x, y1, n * sizeof *x) != 0);
    x[3] = INFINITY;
    assert_int_equal(fb_modal_body_state_set(b, x, &err), FB_ERR_INPUT);
    free(x), free(y1), free(y2);
    fb_modal_body_free(b);
  }
  fb_modal_free(m);
}

/* Load points (opt.load_points): a body told that only output 0 (point 4) takes loads steps
 * bit for bit as one that reads every point's loads with the others zero, whatever the other
 * entries hold; an index past the points, or one named twice, is refused. */
static void test_load_points(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[4];
  fbError err;
  fbModalBody *all = multi_body(m, a, FB_MODAL_BODY_EXACT), *one;
  static const int outs[2] = {5, 6};
  size_t lp[2] = {4, 4};
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.damping = FB_MODAL_BODY_ZETA_DEFAULT;
  o.attach = a, o.nattach = 4, o.output_ids = outs, o.noutput = 2;
  o.load_points = lp, o.nload_points = 2;
  assert_int_equal(fb_modal_body_make(m, &o, &one, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "named twice"));
  lp[1] = 6, o.nload_points = 2;
  assert_int_equal(fb_modal_body_make(m, &o, &one, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "below 6"));
  o.nload_points = 1;
  assert_int_equal(fb_modal_body_make(m, &o, &one, &err), FB_OK);
  double r0[24], v0[24], r1[24], v1[24], l0[36], l1[36], j0[36], j1[36], h = 2.5e-4;
  for (int i = 0; i < 40; i++) {
    multi_input(i, h, r0, v0, r1, v1, l0, l1);
    for (int c = 0; c < 36; c++) { /* junk at the points that take no loads */
      int load = c / 6 == 4;
      j0[c] = load ? l0[c] : 1e3 * (c + 1), j1[c] = load ? l1[c] : -7e2 * (c + 1);
    }
    fbModalBodyInput in = {r0, v0, r1, v1, l0, l1}, jn = {r0, v0, r1, v1, j0, j1};
    assert_int_equal(fb_modal_body_step(all, i * h, h, &in, &err), FB_OK);
    assert_int_equal(fb_modal_body_step(one, i * h, h, &jn, &err), FB_OK);
  }
  size_t nq = fb_modal_body_nq(all);
  assert_memory_equal(fb_modal_body_q(all), fb_modal_body_q(one), nq * sizeof(double));
  assert_memory_equal(fb_modal_body_qddot(all), fb_modal_body_qddot(one), nq * sizeof(double));
  double amax = 0.0;
  for (size_t k = 0; k < nq; k++)
    amax = fmax(amax, fabs(fb_modal_body_q(all)[k]));
  assert_true(amax > 0.0);
  fb_modal_body_free(all);
  fb_modal_body_free(one);
  fb_modal_free(m);
}

/* On demand (opt.on_demand): each step x1 = F x0 + H0 [r0 v0] + H1 [r1 v1] and the outputs
 * when read, against the regular exact method on the same inputs (no point loads): q, q',
 * q'', both wrenches after every step within 1e-10 of their largest value; reading them does
 * not change the trajectory (a body read after every step and one read only at the end give
 * the same state bit for bit); a state saved and restored continues bit for bit; with point
 * loads the step takes the regular path. */
static void test_on_demand(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[4];
  fbError err;
  fbModalBody *reg = multi_body(m, a, FB_MODAL_BODY_EXACT), *od[2];
  for (int j = 0; j < 2; j++) {
    static const int outs[2] = {5, 6};
    fbModalBodyOptions o = fb_modal_body_options_default();
    o.damping = FB_MODAL_BODY_ZETA_DEFAULT;
    o.attach = a, o.nattach = 4, o.output_ids = outs, o.noutput = 2, o.on_demand = 1;
    o.dense_step = 1; /* the dense H (the block step: test_modal_body_blocks.c) */
    assert_int_equal(fb_modal_body_make(m, &o, &od[j], &err), FB_OK);
  }
  size_t nq = fb_modal_body_nq(reg), n = fb_modal_body_state_size(reg);
  double r0[24], v0[24], r1[24], v1[24], l0[36], l1[36], h = 2.5e-4, worst = 0.0;
  double *s1 = malloc(n * sizeof *s1), *s2 = malloc(n * sizeof *s2), *x = malloc(n * sizeof *x);
  for (int i = 0; i < 200; i++) {
    multi_input(i, h, r0, v0, r1, v1, l0, l1);
    fbModalBodyInput in = {r0, v0, r1, v1, NULL, NULL};
    assert_int_equal(fb_modal_body_step(reg, i * h, h, &in, &err), FB_OK);
    for (int j = 0; j < 2; j++)
      assert_int_equal(fb_modal_body_step(od[j], i * h, h, &in, &err), FB_OK);
    if (i == 120) fb_modal_body_state_get(od[0], x); /* saved mid-run */
    const double *p[5] = {fb_modal_body_q(reg), fb_modal_body_qdot(reg), fb_modal_body_qddot(reg),
                          fb_modal_body_wrench(reg), fb_modal_body_wrench_mean(reg)};
    const double *o5[5] = {fb_modal_body_q(od[0]), fb_modal_body_qdot(od[0]),
                           fb_modal_body_qddot(od[0]), fb_modal_body_wrench(od[0]),
                           fb_modal_body_wrench_mean(od[0])};
    for (int v = 0; v < 5; v++) {
      size_t len = v < 3 ? nq : 24;
      double big = 0.0, d = 0.0;
      for (size_t k = 0; k < len; k++)
        big = fmax(big, fabs(p[v][k])), d = fmax(d, fabs(p[v][k] - o5[v][k]));
      if (big > 0.0) worst = fmax(worst, d / big);
    }
  }
  print_message("on demand against the regular exact step: worst %.3g of the largest value\n",
                worst);
  assert_true(worst < 1e-10);
  fb_modal_body_state_get(od[0], s1);
  fb_modal_body_state_get(od[1], s2);
  assert_memory_equal(s1, s2, n * sizeof *s1);
  /* restored at step 120 into the second body: the same end */
  assert_int_equal(fb_modal_body_state_set(od[1], x, &err), FB_OK);
  for (int i = 121; i < 200; i++) {
    multi_input(i, h, r0, v0, r1, v1, l0, l1);
    fbModalBodyInput in = {r0, v0, r1, v1, NULL, NULL};
    assert_int_equal(fb_modal_body_step(od[1], i * h, h, &in, &err), FB_OK);
  }
  fb_modal_body_state_get(od[1], s2);
  assert_memory_equal(s1, s2, n * sizeof *s1);
  /* point loads: the regular path, equal to the regular body bit for bit */
  multi_input(200, h, r0, v0, r1, v1, l0, l1);
  fbModalBodyInput in = {r0, v0, r1, v1, l0, l1};
  assert_int_equal(fb_modal_body_state_set(od[0], s1, &err), FB_OK);
  fb_modal_body_state_get(reg, x);
  assert_int_equal(fb_modal_body_state_set(reg, s1, &err), FB_OK);
  assert_int_equal(fb_modal_body_step(reg, 200 * h, h, &in, &err), FB_OK);
  assert_int_equal(fb_modal_body_step(od[0], 200 * h, h, &in, &err), FB_OK);
  fb_modal_body_state_get(reg, s1);
  fb_modal_body_state_get(od[0], s2);
  assert_memory_equal(s1, s2, n * sizeof *s1);
  free(s1), free(s2), free(x);
  fb_modal_body_free(reg), fb_modal_body_free(od[0]), fb_modal_body_free(od[1]);
  fb_modal_free(m);
}

/* The static solve against Kt q = g solved here from the model's own numbers, and against
 * the end of a long run with the same constant inputs. */
static void test_static(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[4];
  fbError err;
  fbModalBody *b = multi_body(m, a, FB_MODAL_BODY_EXACT);
  size_t nq = fb_modal_body_nq(b);
  double r[24], load[36] = {0};
  for (int c = 0; c < 24; c++)
    r[c] = 1e-3 * cos(c);
  load[2] = -3000.0, load[8] = -3100.0, load[24 + 2] = -800.0, load[30 + 4] = 50.0;
  assert_int_equal(fb_modal_body_static(b, r, load, &err), FB_OK);
  /* direct: Kt = Omega^2 + sum Phi^T K Phi, g = sum Phi^T (K r + F) + Phi_o^T F_o */
  double *K = calloc(nq * nq, sizeof *K), g[32] = {0};
  lapack_int piv[32];
  for (size_t i = 0; i < nq; i++) {
    size_t mi = fb_modal_body_mode(b, i);
    double w = FB_TWO_PI * m->freq_hz[mi];
    K[i * nq + i] = w * w;
    for (size_t p = 0; p < 6; p++)
      for (int d = 0; d < 6; d++) {
        double ph = fb_modal_phi(m, mi, p, d);
        g[i] += ph * load[p * 6 + (size_t)d];
        if (p >= 4) continue;
        for (int e = 0; e < 6; e++) {
          g[i] += ph * a[p].K[d][e] * r[p * 6 + (size_t)e];
          for (size_t j = 0; j < nq; j++)
            K[i * nq + j] += ph * a[p].K[d][e] * fb_modal_phi(m, fb_modal_body_mode(b, j), p, e);
        }
      }
  }
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)nq, 1, K, (lapack_int)nq, piv, g, 1),
                   0);
  double e = 0, s = 0;
  for (size_t i = 0; i < nq; i++) {
    e = fmax(e, fabs(fb_modal_body_q(b)[i] - g[i]));
    s = fmax(s, fabs(g[i]));
    assert_true(fb_modal_body_qdot(b)[i] == 0.0);
    assert_true(fabs(fb_modal_body_qddot(b)[i]) < 1e-6 * s * pow(FB_TWO_PI * 5000.0, 2));
  }
  print_message("static: max |q - q_direct| %.3g of %.3g\n", e, s);
  assert_true(e <= 1e-12 * s);
  /* ring-down from rest under the same constant inputs (4 s; the slowest mode is 1 % damped) */
  double *x = malloc(fb_modal_body_state_size(b) * sizeof *x);
  fb_modal_body_state_get(b, x);
  assert_int_equal(fb_modal_body_set(b, 0.0, NULL, NULL, NULL, NULL, NULL, &err), FB_OK);
  fbModalBodyInput in = {r, NULL, r, NULL, load, load};
  for (int i = 0; i < 4000; i++)
    assert_int_equal(fb_modal_body_step(b, i * 1e-3, 1e-3, &in, &err), FB_OK);
  e = 0;
  for (size_t i = 0; i < nq; i++)
    e = fmax(e, fabs(fb_modal_body_q(b)[i] - g[i]));
  print_message("ring-down after 4 s: max |q - q_static| %.3g\n", e);
  assert_true(e <= 1e-3 * s);
  free(x), free(K);
  fb_modal_body_free(b);
  fb_modal_free(m);
}

/* The stiffness scale s: frequencies x sqrt(s); with s = 1e6 the static deflection at the
 * attachments is 1e-6 of that at s = 1 and the bushings' wrench is K r, as on a rigid body. */
static void test_rigid_limit(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[4];
  for (int i = 0; i < 4; i++)
    a[i] = mbt_attach(i + 1, 4e6, 2e4, 2e3, 10.0);
  double r[24], u1[36], u2[36], scale[2] = {1.0, 1e6};
  for (int c = 0; c < 24; c++)
    r[c] = 1e-3 * cos(c);
  double *u[2] = {u1, u2}, wmax = 0, umax[2] = {0, 0};
  fbError err;
  for (int j = 0; j < 2; j++) {
    fbModalBodyOptions o = fb_modal_body_options_default();
    o.attach = a;
    o.nattach = 4;
    o.stiffness_scale = scale[j];
    fbModalBody *b;
    assert_int_equal(fb_modal_body_make(m, &o, &b, &err), FB_OK);
    assert_true(fabs(fb_modal_body_freq_hz(b, 0) / (sqrt(scale[j]) * 20.0) - 1) < 1e-12);
    assert_int_equal(fb_modal_body_static(b, r, NULL, &err), FB_OK);
    fb_modal_body_motion(b, u[j], NULL, NULL);
    for (int c = 0; c < 24; c++)
      umax[j] = fmax(umax[j], fabs(u[j][c]));
    if (j == 1)
      for (int c = 0; c < 24; c++)
        wmax = fmax(wmax, fabs(fb_modal_body_wrench(b)[c] - a[c / 6].K[c % 6][c % 6] * r[c]) /
                              (a[c / 6].K[c % 6][c % 6] * 1e-3));
    fb_modal_body_free(b);
  }
  print_message("rigid limit: attachment deflection %.3g (s = 1), %.3g (s = 1e6); wrench - K r "
                "%.3g of K |r|\n",
                umax[0], umax[1], wmax);
  assert_true(umax[0] > 1e-5 && umax[1] < 2e-6 * umax[0] && wmax < 1e-5);
  fb_modal_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_expm),
      cmocka_unit_test(test_one_mode_free_decay),
      cmocka_unit_test(test_one_mode_ramp),
      cmocka_unit_test(test_checks),
      cmocka_unit_test(test_state_roundtrip),
      cmocka_unit_test(test_on_demand),
      cmocka_unit_test(test_load_points),
      cmocka_unit_test(test_static),
      cmocka_unit_test(test_rigid_limit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
