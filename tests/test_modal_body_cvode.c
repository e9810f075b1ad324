/* Tests of flexbody/dyn/modal_body_cvode.c and the stability of the coupling, on a multi-mode
 * body (20 normal modes 20-300 Hz, 8 residual modes 0.6-5 kHz with the default damping law,
 * local residual shapes of a mount softer than its bushing) held at four nodes by 4 MN/m
 * bushings: the exact method against CVODE under moving other ends and a node load (stated
 * tolerance); the explicit partitioned coupling (bushing wrench from the step-start state,
 * applied as a node load held over the step) diverges at h = 0.25 ms; the exact method's
 * coupled energy never grows in free decay, at 0.25 ms and at 10 ms. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/modal_body.h"
#include "modal_body_test.h"

#define NN 20
#define NR 8
#define H 2.5e-4

static fbModal *model(void) { return mbt_model(NN, NR, 6, 20, 300, 0.03, 1.0); }

static void bushings(fbModalAttach *a) {
  for (int i = 0; i < 4; i++)
    a[i] = mbt_attach(i + 1, 4e6, 2e4, 2e3, 10.0);
}

static fbModalBody *body(const fbModal *m, const fbModalAttach *a, size_t natt,
                         fbModalBodyMethod method) {
  static const int outs[6] = {1, 2, 3, 4, 5, 6};
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.damping = FB_MODAL_BODY_ZETA_DEFAULT;
  o.attach = a;
  o.nattach = natt;
  o.output_ids = natt ? outs + 4 : outs;
  o.noutput = natt ? 2 : 6;
  o.method = method;
  return mbt_make(m, &o);
}

/* Other ends of step i at its start (e = 0) and end (e = 1): strut tops moving on smooth
 * curves of a few Hz to 50 Hz; a load at output 1 (point 4). */
static void input(int i, int e, double *r, double *v, double *l) {
  double t = (i + e) * H;
  for (int c = 0; c < 24; c++) {
    double om = FB_TWO_PI * (3.0 + 2.0 * c), amp = c % 6 < 3 ? 2e-3 : 2e-4;
    r[c] = amp * sin(om * t + c);
    v[c] = amp * om * cos(om * t + c);
  }
  memset(l, 0, 36 * sizeof *l);
  l[24 + 2] = 500.0 * sin(FB_TWO_PI * 40.0 * t);
}

static void test_exact_vs_cvode(void **state) {
  (void)state;
  fbModal *m = model();
  fbModalAttach a[4];
  bushings(a);
  fbModalBody *be = body(m, a, 4, FB_MODAL_BODY_EXACT), *bc = body(m, a, 4, FB_MODAL_BODY_CVODE);
  size_t nq = fb_modal_body_nq(be);
  assert_int_equal(nq, NN + NR);
  fbError err;
  double r0[24], v0[24], l0[36], r1[24], v1[24], l1[36];
  double eq = 0, sq = 0, ew = 0, sw = 0, em = 0, ea = 0, sa = 0;
  for (int i = 0; i < 1000; i++) {
    input(i, 0, r0, v0, l0);
    input(i, 1, r1, v1, l1);
    fbModalBodyInput in = {r0, v0, r1, v1, l0, l1};
    assert_int_equal(fb_modal_body_step(be, i * H, H, &in, &err), FB_OK);
    fbStatus s = fb_modal_body_step(bc, i * H, H, &in, &err);
    if (s) print_message("%s\n", err.msg);
    assert_int_equal(s, FB_OK);
    for (size_t k = 0; k < nq; k++) {
      eq = fmax(eq, fabs(fb_modal_body_q(be)[k] - fb_modal_body_q(bc)[k]));
      sq = fmax(sq, fabs(fb_modal_body_q(be)[k]));
    }
    for (int c = 0; c < 24; c++) {
      ew = fmax(ew, fabs(fb_modal_body_wrench(be)[c] - fb_modal_body_wrench(bc)[c]));
      em = fmax(em, fabs(fb_modal_body_wrench_mean(be)[c] - fb_modal_body_wrench_mean(bc)[c]));
      sw = fmax(sw, fabs(fb_modal_body_wrench(be)[c]));
    }
    double ae[36], ac[36];
    fb_modal_body_motion(be, NULL, NULL, ae);
    fb_modal_body_motion(bc, NULL, NULL, ac);
    for (int c = 24; c < 36; c++) {
      ea = fmax(ea, fabs(ae[c] - ac[c]));
      sa = fmax(sa, fabs(ae[c]));
    }
  }
  print_message("exact vs CVODE (rtol 1e-8), 1000 steps of 0.25 ms, %ld CVODE steps: q %.3g of "
                "%.3g, wrench %.3g (mean %.3g) of %.3g N, output acc %.3g of %.3g m/s2\n",
                fb_modal_body_cvode_steps(bc), eq, sq, ew, em, sw, ea, sa);
  assert_true(eq <= 1e-5 * sq);
  assert_true(ew <= 1e-4 * sw && em <= 1e-4 * sw);
  assert_true(ea <= 1e-4 * sa);
  fb_modal_body_free(be);
  fb_modal_body_free(bc);
  fb_modal_free(m);
}

/* Energy with the other ends at rest at 0: 1/2 q'^T q' + 1/2 q^T Omega^2 q plus the bushings'
 * spring energy 1/2 u^T K u at the attachment points (diagonal K). */
static double energy(const fbModalBody *b, const fbModal *m, const fbModalAttach *a) {
  size_t nq = fb_modal_body_nq(b);
  double e = 0, u[36];
  for (size_t k = 0; k < nq; k++) {
    double w = FB_TWO_PI * m->freq_hz[fb_modal_body_mode(b, k)], q = fb_modal_body_q(b)[k];
    e += 0.5 * fb_modal_body_qdot(b)[k] * fb_modal_body_qdot(b)[k] + 0.5 * w * w * q * q;
  }
  fb_modal_body_motion(b, u, NULL, NULL);
  for (int p = 0; p < 4; p++)
    for (int i = 0; i < 6; i++)
      e += 0.5 * u[p * 6 + i] * a[p].K[i][i] * u[p * 6 + i];
  return e;
}

/* The explicit coupling: the same modes without attachments, the bushing wrench computed from
 * the state at the step start and held over the step as a node load. */
static void test_explicit_diverges(void **state) {
  (void)state;
  fbModal *m = model();
  fbModalAttach a[4];
  bushings(a);
  fbModalBody *bx = body(m, a, 0, FB_MODAL_BODY_EXACT), *be = body(m, a, 4, FB_MODAL_BODY_EXACT);
  fbError err;
  size_t nq = fb_modal_body_nq(be);
  double q0[NN + NR] = {0};
  for (size_t k = 0; k < nq; k++)
    q0[k] = 1e-4 * cos((double)k);
  assert_int_equal(fb_modal_body_set(bx, 0, q0, NULL, NULL, NULL, NULL, &err), FB_OK);
  assert_int_equal(fb_modal_body_set(be, 0, q0, NULL, NULL, NULL, NULL, &err), FB_OK);
  double e0 = energy(be, m, a), ex = e0, ee = e0;
  int i = 0, diverged = 0;
  for (; i < 400 && !diverged; i++) {
    double u[36], ud[36], l[36] = {0};
    fb_modal_body_motion(bx, u, ud, NULL);
    for (int p = 0; p < 4; p++)
      for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
          l[p * 6 + r] -= a[p].K[r][c] * u[p * 6 + c] + a[p].C[r][c] * ud[p * 6 + c];
    fbModalBodyInput in = {.load0 = l, .load1 = l};
    fbStatus s = fb_modal_body_step(bx, i * H, H, &in, &err);
    assert_int_equal(fb_modal_body_step(be, i * H, H, NULL, &err), FB_OK);
    ex = s ? INFINITY : energy(bx, m, a);
    ee = energy(be, m, a);
    diverged = !(ex < 1e6 * e0);
  }
  print_message("free decay at h = 0.25 ms: explicit coupling energy x %.3g after %d steps, "
                "implicit (exact) x %.3g\n",
                ex / e0, i, ee / e0);
  assert_true(diverged);
  assert_true(ee < e0);
  fb_modal_body_free(bx);
  fb_modal_body_free(be);
  fb_modal_free(m);
}

/* Free decay with the exact method: the energy never grows, at 0.25 ms and at 10 ms. */
static void test_exact_stable(void **state) {
  (void)state;
  fbModal *m = model();
  fbModalAttach a[4];
  bushings(a);
  fbModalBody *b = body(m, a, 4, FB_MODAL_BODY_EXACT);
  fbError err;
  size_t nq = fb_modal_body_nq(b);
  static const double hs[2] = {H, 1e-2};
  for (int j = 0; j < 2; j++) {
    double q0[NN + NR], v0[NN + NR];
    for (size_t k = 0; k < nq; k++) {
      q0[k] = 1e-4 * cos((double)k);
      v0[k] = 1e-2 * sin((double)k);
    }
    assert_int_equal(fb_modal_body_set(b, 0, q0, v0, NULL, NULL, NULL, &err), FB_OK);
    double e0 = energy(b, m, a), e = e0, grow = 0;
    for (int i = 0; i < 2000; i++) {
      assert_int_equal(fb_modal_body_step(b, i * hs[j], hs[j], NULL, &err), FB_OK);
      double en = energy(b, m, a);
      grow = fmax(grow, en / e - 1);
      e = en;
    }
    print_message("exact, h = %g s: energy x %.3g after 2000 steps, largest growth in a step "
                  "%.3g\n",
                  hs[j], e / e0, grow);
    assert_true(grow <= 1e-12 && e < 0.5 * e0);
  }
  fb_modal_body_free(b);
  fb_modal_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_exact_vs_cvode),
      cmocka_unit_test(test_explicit_diverges),
      cmocka_unit_test(test_exact_stable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
