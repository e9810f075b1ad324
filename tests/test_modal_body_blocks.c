/* Tests of flexbody/dyn/modal_body_blocks.c, the exact step in the coupled system's
 * eigen-coordinates: against the dense H step and the regular exact step (the same system and
 * hold, independent matrices) on the test body and on random bodies with critically damped
 * modes (near-defective pairs), with loads at the load points, inputs that jump between steps
 * and a change of step; against CVODE; the state round trip bit for bit; the attachment
 * and point motions; the fallback to H where the basis is refused; the binary32 storage of
 * the step's per-step matrices (single_step) against the double step, within its bound, and
 * a step that overflows refused with the state kept. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/modal_body.h"
#include "modal_body_test.h"

/* A random well-posed body model: nn normal modes over 5..800 Hz and nr residual ones over
 * 0.6..6 kHz at 8 nodes, a few modes exactly critically damped, some sharing a frequency. */
static fbModal *random_model(uint64_t seed, size_t nn, size_t nr) {
  fbError err;
  fbModal *m = fb_modal_alloc(6, nn + nr, 8, &err);
  m->nresidual = nr;
  for (size_t k = 0; k < 8; k++)
    m->node_id[k] = (int)k + 1;
  for (size_t j = 6; j < 6 + nn + nr; j++) {
    double r = 0.5 * (mbt_rand(&seed) + 1.0);
    double f = j < 6 + nn ? 5.0 * pow(160.0, r) : 600.0 * pow(10.0, r);
    if (j > 6 && j % 7 == 0) f = m->freq_hz[j - 1]; /* a repeated frequency */
    m->freq_hz[j] = f;
    m->zeta[j] = j % 5 == 0 ? 1.0 : (f > 1000.0 ? 1.0 : 0.02 + 0.1 * r);
    double a = j < 6 + nn ? 0.05 : 0.01;
    for (size_t k = 0; k < 8; k++)
      for (int d = 0; d < 6; d++)
        m->phi[(j * 8 + k) * 6 + (size_t)d] = a * mbt_rand(&seed) * (d < 3 ? 1.0 : 0.5);
  }
  strcpy(m->method, "free");
  return m;
}

typedef struct {
  int on_demand, dense, cvode, nlp;
  double cond_max, cutoff_hz;
  int single;
} bodyKind;

/* Four attachments at nodes 1-4 (one with a full K), outputs at nodes 5, 6; load points:
 * nlp of the outputs (points 4, 5). */
static fbModalBody *make_body(const fbModal *m, bodyKind k, fbModalAttach *a) {
  static const int outs[2] = {5, 6};
  static const size_t lp[2] = {4, 5};
  for (int i = 0; i < 4; i++)
    a[i] = mbt_attach(i + 1, 4e6 * (1 + 0.3 * i), 2e4, 2e3, 10.0);
  a[2].K[0][2] = a[2].K[2][0] = 1e6;
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.attach = a, o.nattach = 4, o.output_ids = outs, o.noutput = 2;
  o.on_demand = k.on_demand, o.dense_step = k.dense, o.step_cond_max = k.cond_max;
  o.step_cutoff_hz = k.cutoff_hz, o.single_step = k.single;
  o.load_points = lp, o.nload_points = (size_t)k.nlp;
  if (k.cvode) o.method = FB_MODAL_BODY_CVODE, o.rtol = 1e-10, o.atol = 1e-14;
  return mbt_make(m, &o);
}

/* Inputs of step i (the start at t, the end at t + h): smooth curves; jump: the start
 * differs from the last step's end; loads at points 4 and 5. */
static void inputs(int i, double h, int jump, double *u) {
  for (int e = 0; e < 2; e++) {
    double t = (i + e) * h, *r = u + 48 * e, *v = r + 24, *l = u + 96 + 36 * e;
    for (int c = 0; c < 24; c++) {
      double om = FB_TWO_PI * (3.0 + 2.0 * c), amp = c % 6 < 3 ? 1e-3 : 1e-4;
      r[c] = amp * sin(om * t + c) + (jump && !e ? 1e-5 * cos(i + c) : 0.0);
      v[c] = amp * om * cos(om * t + c);
    }
    memset(l, 0, 36 * sizeof *l);
    l[24 + 2] = 500.0 * sin(FB_TWO_PI * 40.0 * t);
    l[30 + 0] = 300.0 * cos(FB_TWO_PI * 25.0 * t);
  }
}

/* Largest difference of b's outputs from ref's (q, q', q'', both wrenches, the attachments'
 * and the points' motion), each relative to ref's largest value. */
static double differ(const fbModalBody *ref, const fbModalBody *b) {
  size_t nq = fb_modal_body_nq(ref);
  double ua[48], ra[48], rd[36], rv[36], racc[36], pb[18], pr[18], w = 0.0;
  fb_modal_body_attach_motion(b, ua, ua + 24);
  fb_modal_body_point_motion(b, 5, pb, pb + 3, pb + 6);
  fb_modal_body_point_motion(b, 2, pb + 9, pb + 12, pb + 15); /* an attachment's */
  fb_modal_body_motion(ref, rd, rv, racc);
  memcpy(ra, rd, 24 * sizeof *ra);
  memcpy(ra + 24, rv, 24 * sizeof *ra);
  for (int i = 0; i < 3; i++) {
    pr[i] = rd[30 + i], pr[3 + i] = rv[30 + i], pr[6 + i] = racc[30 + i];
    pr[9 + i] = rd[12 + i], pr[12 + i] = rv[12 + i], pr[15 + i] = racc[12 + i];
  }
  const double *x[7] = {fb_modal_body_q(ref),
                        fb_modal_body_qdot(ref),
                        fb_modal_body_qddot(ref),
                        fb_modal_body_wrench(ref),
                        fb_modal_body_wrench_mean(ref),
                        ra,
                        pr};
  const double *y[7] = {fb_modal_body_q(b),
                        fb_modal_body_qdot(b),
                        fb_modal_body_qddot(b),
                        fb_modal_body_wrench(b),
                        fb_modal_body_wrench_mean(b),
                        ua,
                        pb};
  size_t len[7] = {nq, nq, nq, 24, 24, 48, 18};
  for (int v = 0; v < 7; v++) {
    double big = 0.0, d = 0.0;
    for (size_t k = 0; k < len[v]; k++)
      big = fmax(big, fabs(x[v][k])), d = fmax(d, fabs(x[v][k] - y[v][k]));
    if (big > 0.0) w = fmax(w, d / big);
  }
  return w;
}

/* ref and b stepped together over n steps from step i0 (step h, loads or not), the worst
 * relative difference after each step (checked every step where every). */
static double run_pair(fbModalBody *ref, fbModalBody *b, int i0, int n, double h, int loads,
                       int jump, int every) {
  double u[168], worst = 0.0;
  fbError err;
  for (int i = i0; i < i0 + n; i++) {
    inputs(i, h, jump, u);
    fbModalBodyInput in = {
        u, u + 24, u + 48, u + 72, loads ? u + 96 : NULL, loads ? u + 132 : NULL};
    assert_int_equal(fb_modal_body_step(ref, i * h, h, &in, &err), FB_OK);
    assert_int_equal(fb_modal_body_step(b, i * h, h, &in, &err), FB_OK);
    if (every || i == i0 + n - 1) worst = fmax(worst, differ(ref, b));
  }
  return worst;
}

/* The block step against the dense H and the regular exact step: the test body (default
 * damping: its residual modes critically damped) and random bodies, without and with loads
 * at the load points, inputs continuous and jumping, and a change of step. */
static void test_blocks_exact(void **state) {
  (void)state;
  for (int model = 0; model < 4; model++) {
    fbModal *m = model == 0 ? mbt_model(10, 4, 6, 20, 300, 0.03, 0.09)
                            : random_model(1000 + (uint64_t)model, 12 * (size_t)model, 8);
    fbModalAttach a[3][4];
    fbModalBody *blk = make_body(m, (bodyKind){1, 0, 0, 2, 0, 0.0, 0}, a[0]);
    fbModalBody *dense = make_body(m, (bodyKind){1, 1, 0, 0, 0, 0.0, 0}, a[1]);
    fbModalBody *reg = make_body(m, (bodyKind){0, 0, 0, 0, 0, 0.0, 0}, a[2]);
    size_t nb;
    double cond, resid;
    assert_true(fb_modal_body_step_blocks(blk, &nb, &cond, &resid));
    assert_false(fb_modal_body_step_blocks(dense, NULL, NULL, NULL));
    double h = 2.5e-4, w[5];
    w[0] = run_pair(dense, blk, 0, 300, h, 0, 0, 1);
    w[1] = run_pair(dense, blk, 300, 50, h, 0, 1, 1);
    w[2] = run_pair(dense, blk, 350, 50, 1e-4, 0, 0, 1);
    /* loads: the regular step (every point read) from the same state */
    size_t n = fb_modal_body_state_size(reg);
    double *x = malloc(fb_modal_body_state_size(blk) * sizeof *x);
    fbError err;
    fb_modal_body_state_get(blk, x);
    assert_int_equal(fb_modal_body_state_set(reg, x, &err), FB_OK);
    (void)n;
    w[3] = run_pair(reg, blk, 1000, 300, h, 1, 0, 1);
    w[4] = run_pair(reg, blk, 1300, 50, h, 1, 1, 1);
    print_message("model %d: nq %zu, %zu blocks, cond(S) %.3g, residual %.2g; worst relative "
                  "difference: dense %.2g, jumps %.2g, new step %.2g; loads %.2g, jumps %.2g\n",
                  model, fb_modal_body_nq(blk), nb, cond, resid, w[0], w[1], w[2], w[3], w[4]);
    for (int i = 0; i < 5; i++)
      assert_true(w[i] < 1e-10);
    free(x);
    fb_modal_body_free(blk), fb_modal_body_free(dense), fb_modal_body_free(reg);
    fb_modal_free(m);
  }
}

/* Against CVODE (rtol 1e-10) with loads: within the tolerance of CVODE itself. */
static void test_blocks_cvode(void **state) {
  (void)state;
  fbModal *m = random_model(77, 20, 8);
  fbModalAttach a[2][4];
  fbModalBody *blk = make_body(m, (bodyKind){1, 0, 0, 2, 0, 0.0, 0}, a[0]);
  fbModalBody *cv = make_body(m, (bodyKind){0, 0, 1, 0, 0, 0.0, 0}, a[1]);
  double w = run_pair(cv, blk, 0, 400, 2.5e-4, 1, 0, 0);
  print_message("block step against CVODE (rtol 1e-10), 400 steps with loads: %.2g\n", w);
  assert_true(w < 1e-5);
  fb_modal_body_free(blk), fb_modal_body_free(cv);
  fb_modal_free(m);
}

/* The state round trip: a body restored mid-run continues bit for bit; reading the outputs
 * after every step does not change the trajectory; a state with xi unset (after a static
 * solve) also continues bit for bit. */
static void state_case(double cutoff_hz, int single) {
  fbModal *m = random_model(5, 16, 8);
  fbModalAttach a[3][4];
  fbModalBody *b[3];
  for (int j = 0; j < 3; j++)
    b[j] = make_body(m, (bodyKind){1, 0, 0, 2, 0, cutoff_hz, single}, a[j]);
  size_t n = fb_modal_body_state_size(b[0]), ns = fb_modal_body_eigen_stepped(b[0]);
  assert_true(cutoff_hz > 0.0 ? ns < 2 * fb_modal_body_nq(b[0]) : ns == 2 * fb_modal_body_nq(b[0]));
  assert_int_equal(n, 1 + 3 * fb_modal_body_nq(b[0]) + 48 + 1 + ns + 60);
  double *x = malloc(n * sizeof *x), *s0 = malloc(n * sizeof *x), *s1 = malloc(n * sizeof *x);
  double u[168], h = 2.5e-4;
  fbError err;
  for (int pass = 0; pass < 2; pass++) {
    if (pass) { /* from a static solve: xi unset in the saved state */
      for (int j = 0; j < 3; j++)
        assert_int_equal(fb_modal_body_static(b[j], u, NULL, &err), FB_OK);
    }
    int start = pass ? 0 : 120; /* b[2] from b[0]'s state there */
    for (int i = 0; i < 200; i++) {
      if (i == start) {
        fb_modal_body_state_get(b[0], x);
        assert_true((x[n - 61 - ns] != 0.0) == !pass);
        assert_int_equal(fb_modal_body_state_set(b[2], x, &err), FB_OK);
      }
      inputs(i, h, i % 3 == 0, u);
      fbModalBodyInput in = {u, u + 24, u + 48, u + 72, u + 96, u + 132};
      for (int j = 0; j < 3; j++)
        if (j < 2 || i >= start)
          assert_int_equal(fb_modal_body_step(b[j], i * h, h, &in, &err), FB_OK);
      (void)fb_modal_body_wrench_mean(b[0]); /* b[0] read every step, b[1] not */
      (void)fb_modal_body_q(b[0]);
    }
    fb_modal_body_state_get(b[0], s0);
    fb_modal_body_state_get(b[1], s1);
    assert_memory_equal(s0, s1, n * sizeof *s0);
    fb_modal_body_state_get(b[2], s1);
    assert_memory_equal(s0, s1, n * sizeof *s0);
  }
  /* a non-finite input: refused, the state as it was */
  inputs(200, h, 0, u);
  u[48 + 5] = NAN;
  fbModalBodyInput in = {u, u + 24, u + 48, u + 72, u + 96, u + 132};
  assert_int_equal(fb_modal_body_step(b[0], 200 * h, h, &in, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "non-finite input"));
  fb_modal_body_state_get(b[0], s1);
  assert_memory_equal(s0, s1, n * sizeof *s0);
  free(x), free(s0), free(s1);
  for (int j = 0; j < 3; j++)
    fb_modal_body_free(b[j]);
  fb_modal_free(m);
}

/* ... every block stepped, and the blocks above 1 kHz condensed. */
static void test_blocks_state(void **state) {
  (void)state;
  state_case(0.0, 0);
  state_case(1000.0, 0);
  state_case(1000.0, 1);
}

/* single_step: the same bodies stepped with D and the attachments' rows of Y in binary32
 * (each entry within 2^-24 relative) against the double step over many steps (loads,
 * jumping inputs), every block stepped and the blocks above 1 kHz condensed: within 1e-5 of
 * each output's largest value (measured: up to 2e-6 in the points' motion, below 5e-7 in q,
 * q' and the wrenches; the propagator F in double, the error does not grow with the steps,
 * 1800 of them); a step whose inputs overflow the state is refused (numeric,
 * a mode named) and leaves the state as it was. */
static void test_blocks_single(void **state) {
  (void)state;
  for (int model = 0; model < 4; model++)
    for (int cond = 0; cond < 2; cond++) {
      fbModal *m = model == 0 ? mbt_model(10, 4, 6, 20, 300, 0.03, 0.09)
                              : random_model(2000 + (uint64_t)model, 12 * (size_t)model, 8);
      fbModalAttach a[2][4];
      double cut = cond ? 1000.0 : 0.0;
      fbModalBody *dbl = make_body(m, (bodyKind){1, 0, 0, 2, 0, cut, 0}, a[0]);
      fbModalBody *sgl = make_body(m, (bodyKind){1, 0, 0, 2, 0, cut, 1}, a[1]);
      assert_true(fb_modal_body_step_blocks(sgl, NULL, NULL, NULL));
      double w = fmax(run_pair(dbl, sgl, 0, 1500, 2.5e-4, 1, 0, 1),
                      run_pair(dbl, sgl, 1500, 300, 2.5e-4, 1, 1, 1));
      print_message("model %d, cutoff %4.0f Hz: single against double, worst relative "
                    "difference %.2g\n",
                    model, cut, w);
      assert_true(w > 0.0 && w < 1e-5);
      size_t n = fb_modal_body_state_size(sgl);
      double *s0 = malloc(n * sizeof *s0), *s1 = malloc(n * sizeof *s1), u[168];
      fbError err;
      fb_modal_body_state_get(sgl, s0); /* a state whose step overflows: xi near DBL_MAX */
      size_t ne = fb_modal_body_eigen_size(sgl), ns = fb_modal_body_eigen_stepped(sgl);
      for (size_t i = 0; i < ns; i++)
        s0[n - ne + i] = 1.7e308;
      assert_int_equal(fb_modal_body_state_set(sgl, s0, &err), FB_OK);
      fb_modal_body_state_get(sgl, s0);
      inputs(1800, 2.5e-4, 0, u);
      fbModalBodyInput in = {u, u + 24, u + 48, u + 72, u + 96, u + 132};
      assert_int_equal(fb_modal_body_step(sgl, 0.45, 2.5e-4, &in, &err), FB_ERR_NUMERIC);
      assert_non_null(strstr(err.msg, "non-finite"));
      fb_modal_body_state_get(sgl, s1);
      assert_memory_equal(s0, s1, n * sizeof *s0);
      free(s0), free(s1);
      fb_modal_body_free(dbl), fb_modal_body_free(sgl);
      fb_modal_free(m);
    }
}

/* The fallback: a basis refused (condition number above the bound) leaves the body on the
 * dense H step, bit for bit the dense body's, steps with loads on the regular path. */
/* X itself (fb_modal_body_eigen_x) for the n states z (sample 20 skipped) and their [q; q']
 * x: its rows' products with z those of eigen_states, within the rounding of a product; the
 * rows of every other group of four gathered give eigen_q's values; and the bound a host's
 * peaks rest on, |q_k(z_i)| <= |q_k(z_a)| + sum_c |X_kc| max_i |z_ic - z_ac|, holds. */
static void eigen_x_case(const fbModalBody *b, const double *z, size_t n, const double *x) {
  size_t nq = fb_modal_body_nq(b), ne = fb_modal_body_eigen_size(b), ng = 0;
  const double *X = fb_modal_body_eigen_x(b);
  assert_non_null(X);
  double *xs = calloc(nq * ne, sizeof *xs), *q = calloc(n * nq, sizeof *q);
  double *qs = calloc(n * nq, sizeof *qs), D[512] = {0}, worst = 0.0;
  assert_true(ne <= 512);
  for (size_t i = 0; i < n; i++) /* every row of X against eigen_states' x */
    for (size_t r = 0; r < 2 * nq && i != 20; r++) {
      double v = 0.0, s = 0.0;
      for (size_t c = 0; c < ne; c++)
        v += X[r * ne + c] * z[i * ne + c], s += fabs(X[r * ne + c] * z[i * ne + c]);
      assert_true(fabs(v - x[i * 2 * nq + r]) <= 4.0 * (double)ne * DBL_EPSILON * s);
    }
  for (size_t k = 0; k < nq; k++) /* groups 0, 2, 4, ... */
    if ((k / 4) % 2 == 0) memcpy(xs + ng++ * ne, X + k * ne, ne * sizeof *xs);
  fb_modal_body_eigen_q(b, z, n, q);
  fb_modal_body_eigen_dot(b, xs, ng, z, n, qs);
  for (size_t i = 0, r = 0; i < n; i++, r = 0)
    for (size_t k = 0; k < nq; k++)
      if ((k / 4) % 2 == 0) {
        double v = q[i * nq + k], w = qs[i * ng + r++];
        worst = fmax(worst, fabs(v - w) / fmax(fabs(v), 1e-300));
        assert_true(fabs(v - w) <= 1e-13 * fmax(fabs(v), 1e-300) || v == w);
      }
  print_message("q of the gathered rows against the whole product: worst %.1e\n", worst);
  const double *za = z + 10 * ne;
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < ne && i != 20; c++)
      D[c] = fmax(D[c], fabs(z[i * ne + c] - za[c]));
  for (size_t k = 0; k < nq; k++) {
    double s = 0.0, peak = 0.0;
    for (size_t c = 0; c < ne; c++)
      s += fabs(X[k * ne + c]) * D[c];
    for (size_t i = 0; i < n; i++)
      peak = i != 20 ? fmax(peak, fabs(q[i * nq + k])) : peak;
    assert_true(peak <= (fabs(q[10 * nq + k]) + s) * (1.0 + 1e-9));
  }
  free(xs), free(q), free(qs);
}

/* The eigen-coordinates (fb_modal_body_eigen_coords/states), every block stepped and the
 * blocks above 1 kHz condensed: z after each of many steps (loads, jumping inputs), their
 * [q; q'] in one product within 1e-12 of the largest |q|, |q'| the body gives; none after a
 * static solve (q, q' hold the state) nor from a body that steps with H. */
static void eigen_case(double cutoff_hz) {
  fbModal *m = random_model(7, 16, 8);
  fbModalAttach a[4];
  fbModalBody *b = make_body(m, (bodyKind){1, 0, 0, 2, 0, cutoff_hz, 0}, a);
  size_t nq = fb_modal_body_nq(b), n2 = 2 * nq, ns = 41, ne = fb_modal_body_eigen_size(b);
  assert_int_equal(ne, fb_modal_body_eigen_stepped(b) + 60);
  double *z = calloc(ns * ne, sizeof *z), *x = calloc(ns * n2, sizeof *x);
  double *ref = calloc(ns * n2, sizeof *ref), u[168], h = 2.5e-4;
  fbError err;
  for (size_t i = 0; i < ns; i++) {
    if (i == 20) { /* the state from a static solve: q, q' hold it */
      assert_int_equal(fb_modal_body_static(b, u, NULL, &err), FB_OK);
    } else {
      inputs((int)i, h, i % 3 == 0, u);
      fbModalBodyInput in = {u, u + 24, u + 48, u + 72, u + 96, u + 132};
      assert_int_equal(fb_modal_body_step(b, (double)i * h, h, &in, &err), FB_OK);
    }
    assert_int_equal(fb_modal_body_eigen_coords(b, z + i * ne), i != 20);
    memcpy(ref + i * n2, fb_modal_body_q(b), nq * sizeof *ref);
    memcpy(ref + i * n2 + nq, fb_modal_body_qdot(b), nq * sizeof *ref);
  }
  fb_modal_body_eigen_states(b, z, ns, x);
  for (int part = 0; part < 2; part++) {
    double scale = 0.0, e = 0.0;
    for (size_t i = 0; i < ns; i++)
      for (size_t k = 0; k < nq && i != 20; k++) {
        size_t c = i * n2 + (size_t)part * nq + k;
        scale = fmax(scale, fabs(ref[c])), e = fmax(e, fabs(x[c] - ref[c]));
      }
    print_message("%s: largest %.3e, eigen-coordinates' difference %.2e\n", part ? "q'" : "q",
                  scale, e);
    assert_true(scale > 0.0 && e <= 1e-12 * scale);
  }
  eigen_x_case(b, z, ns, x);
  fb_modal_body_free(b);
  b = make_body(m, (bodyKind){1, 1, 0, 2, 0, 0.0, 0}, a);
  size_t nb;
  double cond, resid;
  assert_int_equal(fb_modal_body_step_blocks(b, &nb, &cond, &resid), 0);
  assert_int_equal(fb_modal_body_eigen_coords(b, z), 0);
  assert_null(fb_modal_body_eigen_x(b));
  fb_modal_body_free(b);
  free(z), free(x), free(ref);
  fb_modal_free(m);
}

static void test_blocks_eigen_coords(void **state) {
  (void)state;
  eigen_case(0.0);
  eigen_case(1000.0);
}

static void test_blocks_fallback(void **state) {
  (void)state;
  fbModal *m = mbt_model(10, 4, 6, 20, 300, 0.03, 0.09);
  fbModalAttach a[2][4];
  fbModalBody *fb = make_body(m, (bodyKind){1, 0, 0, 0, 1.0, 0.0, 0}, a[0]);
  fbModalBody *dense = make_body(m, (bodyKind){1, 1, 0, 0, 0, 0.0, 0}, a[1]);
  double cond = 0.0;
  assert_false(fb_modal_body_step_blocks(fb, NULL, &cond, NULL));
  assert_true(cond > 1.0);
  assert_int_equal(fb_modal_body_state_size(fb), fb_modal_body_state_size(dense));
  size_t n = fb_modal_body_state_size(fb);
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  for (int loads = 0; loads < 2; loads++) {
    assert_true(run_pair(dense, fb, 100 * loads, 100, 2.5e-4, loads, 0, 0) < 1e-14);
    fb_modal_body_state_get(fb, x);
    fb_modal_body_state_get(dense, y);
    assert_memory_equal(x, y, n * sizeof *x);
  }
  free(x), free(y);
  fb_modal_body_free(fb), fb_modal_body_free(dense);
  fb_modal_free(m);
}

/* One body driven from rest at mount 0 in z (its other end's r and v a sine at f, amplitude
 * 1 mm) for 0.3 s and then whole periods (at least 0.2 s): the DFT at f over those of the
 * z force of each mount (w, re and im of 4) and of the z acceleration at mount 0 and at the
 * output points (acc, re and im of 3). */
static void drive(fbModalBody *b, double f, double h, double *w, double *acc) {
  fbError err;
  double om = FB_TWO_PI * f, u[96] = {0}, a3[3];
  int per = (int)lround(1.0 / (f * h)), i0 = (int)lround(0.3 / h);
  int n = per * (int)ceil(0.2 * f);
  assert_int_equal(fb_modal_body_set(b, 0.0, NULL, NULL, NULL, NULL, NULL, &err), FB_OK);
  memset(w, 0, 8 * sizeof *w), memset(acc, 0, 6 * sizeof *acc);
  for (int i = 0; i < i0 + n; i++) {
    for (int e = 0; e < 2; e++) {
      double t = (i + e) * h;
      u[48 * e + 2] = 1e-3 * sin(om * t), u[48 * e + 24 + 2] = 1e-3 * om * cos(om * t);
    }
    fbModalBodyInput in = {u, u + 24, u + 48, u + 72, NULL, NULL};
    assert_int_equal(fb_modal_body_step(b, i * h, h, &in, &err), FB_OK);
    if (i + 1 < i0) continue;
    double t = (i + 1) * h, c = cos(om * t), s = -sin(om * t);
    const double *wr = fb_modal_body_wrench(b);
    for (int j = 0; j < 4; j++)
      w[2 * j] += wr[6 * j + 2] * c, w[2 * j + 1] += wr[6 * j + 2] * s;
    for (int p = 0; p < 3; p++) {
      fb_modal_body_point_motion(b, p ? (size_t)(3 + p) : 0, NULL, NULL, a3);
      acc[2 * p] += a3[2] * c, acc[2 * p + 1] += a3[2] * s;
    }
  }
}

/* The largest |x_j - y_j| over the largest |y_j| (n complex values). */
static double cdiff(const double *x, const double *y, int n) {
  double d = 0.0, big = 0.0;
  for (int j = 0; j < n; j++)
    d = fmax(d, hypot(x[2 * j] - y[2 * j], x[2 * j + 1] - y[2 * j + 1])),
    big = fmax(big, hypot(y[2 * j], y[2 * j + 1]));
  return d / big;
}

/* Static condensation (step_cutoff_hz): the coupled blocks above 1 kHz (the residual modes,
 * 0.6-6 kHz on stiff mounts, most of them critically damped) quasi-static. Driven at a mount,
 * the transfer to every mount's force and the inertance (from q'') at the mount and the output
 * points from 2 to 100 Hz within 1 % of the full body's (about 1e-6 for this body, whose
 * residual modes carry little of the mounts' static flexibility). */
static void test_blocks_condense(void **state) {
  (void)state;
  static const double freq[] = {2.0, 10.0, 25.0, 50.0, 100.0};
  fbModal *m = random_model(11, 24, 8);
  fbModalAttach a[2][4];
  fbModalBody *full = make_body(m, (bodyKind){1, 0, 0, 0, 0, 0.0, 0}, a[0]);
  fbModalBody *cond = make_body(m, (bodyKind){1, 0, 0, 0, 0, 1000.0, 0}, a[1]);
  size_t nq = fb_modal_body_nq(full), ns = fb_modal_body_eigen_stepped(cond);
  assert_int_equal(fb_modal_body_eigen_stepped(full), 2 * nq);
  assert_true(ns < 2 * nq && ns > 2 * 24 - 8);
  for (size_t i = 0; i < sizeof freq / sizeof *freq; i++) {
    double wf[8], wc[8], af[6], ac[6];
    drive(full, freq[i], 1.25e-4, wf, af);
    drive(cond, freq[i], 1.25e-4, wc, ac);
    double ew = cdiff(wc, wf, 4), ea = cdiff(ac, af, 3);
    print_message("%5.0f Hz: %zu of %zu coordinates stepped; mount forces %.2e, inertance "
                  "%.2e\n",
                  freq[i], ns, 2 * nq, ew, ea);
    assert_true(ew < 0.01 && ea < 0.01);
  }
  fb_modal_body_free(full), fb_modal_body_free(cond);
  /* a cutoff below 0 or not finite: refused, naming the option */
  fbModalBodyOptions o = fb_modal_body_options_default();
  fbModalBody *bad = NULL;
  fbError err;
  o.on_demand = 1, o.step_cutoff_hz = -1.0;
  assert_int_equal(fb_modal_body_make(m, &o, &bad, &err), FB_ERR_INPUT);
  assert_null(bad);
  assert_non_null(strstr(err.msg, "step_cutoff_hz"));
  o.step_cutoff_hz = NAN;
  assert_int_equal(fb_modal_body_make(m, &o, &bad, &err), FB_ERR_INPUT);
  fb_modal_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_blocks_exact),        cmocka_unit_test(test_blocks_cvode),
      cmocka_unit_test(test_blocks_state),        cmocka_unit_test(test_blocks_fallback),
      cmocka_unit_test(test_blocks_eigen_coords), cmocka_unit_test(test_blocks_condense),
      cmocka_unit_test(test_blocks_single),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
