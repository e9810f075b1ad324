/* Tests of flexbody/beam/beam_fe.c: the Hermite FE model converges at h^4 in frequency (error
 * ratio ~16 on mesh halving) and agrees with the exact method within 0.05 % on the first 8
 * modes at the default mesh for several models, shapes included (MAC). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "beam_test.h"
#include "flexbody/beam.h"

static fbBeamModel paper_model(void) { return fr_test_paper_model(0); }

/* Free-free uniform beam, 4th bending mode: errors on 8, 16, 32 elements fall ~16x. */
static void test_fe_rate(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.npoint = 0; /* no extra nodes: the meshes are uniform */
  fbError err;
  double w[6];
  assert_int_equal(fb_beam_exact_modes(&m, FB_BEAM_FREE, 6, w, &err), FB_OK);
  double e[3];
  size_t ne[3] = {8, 16, 32};
  for (int i = 0; i < 3; i++) {
    fbBeamFE fe;
    assert_int_equal(fb_beam_fe_solve(&m, FB_BEAM_FREE, ne[i], &fe, &err), FB_OK);
    e[i] = fe.omega[5] / w[5] - 1.0;
    assert_true(e[i] > 0.0); /* consistent mass: an upper bound */
    fb_beam_fe_free(&fe);
  }
  double r1 = e[0] / e[1], r2 = e[1] / e[2];
  print_message("FE error ratios on halving: %.2f, %.2f\n", r1, r2);
  assert_true(r1 > 12.0 && r1 < 17.0);
  assert_true(r2 > 15.0 && r2 < 17.0);
}

/* Exact vs FE at the default mesh: first 8 frequencies within 0.05 %, MAC > 0.9999. */
static void check_agree(const fbBeamModel *m, fbBeamSystem sys) {
  fbError err;
  double w[8];
  fbBeamFE fe;
  assert_int_equal(fb_beam_exact_modes(m, sys, 8, w, &err), FB_OK);
  assert_int_equal(fb_beam_fe_solve(m, sys, 0, &fe, &err), FB_OK);
  double worst = 0.0;
  for (int k = 0; k < 8; k++) {
    if (w[k] == 0.0) {
      assert_true(fe.omega[k] < 1e-3 * w[2]);
      continue;
    }
    double d = fabs(fe.omega[k] / w[k] - 1.0);
    worst = fmax(worst, d);
    assert_true(d < 5e-4);
    double y[64], yf[64], a = 0, b = 0, c = 0;
    size_t n = fe.nnode < 64 ? fe.nnode : 64;
    assert_int_equal(fb_beam_exact_shape(m, sys, w[k], fe.x, n, y, NULL, &err), FB_OK);
    for (size_t i = 0; i < n; i++) {
      yf[i] = fe.phi[2 * i * fe.ndof + k];
      a += y[i] * yf[i], b += y[i] * y[i], c += yf[i] * yf[i];
    }
    assert_true(a * a / (b * c) > 0.9999);
  }
  print_message("worst exact-FE difference %.2e %%\n", 100 * worst);
  fb_beam_fe_free(&fe);
}

static void test_agree_paper(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  check_agree(&m, FB_BEAM_COUPLED);
  check_agree(&m, FB_BEAM_FREE);
}

static void test_agree_stepped(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.nregion = 2;
  m.region[0] = (fbBeamRegion){0.0, 0.6, 4.0e6, 120.0};
  m.region[1] = (fbBeamRegion){3.3, 4.0, 2.0e6, 60.0};
  check_agree(&m, FB_BEAM_COUPLED);
  check_agree(&m, FB_BEAM_FREE);
}

static void test_agree_inboard_supports(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.L = 4.6;
  m.support[0].x = 0.45;
  m.support[1].x = 3.95;
  m.nregion = 1;
  m.region[0] = (fbBeamRegion){1.5, 2.1, -1.0e6, -50.0}; /* a softer, lighter region */
  check_agree(&m, FB_BEAM_COUPLED);
  check_agree(&m, FB_BEAM_FREE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fe_rate),
      cmocka_unit_test(test_agree_paper),
      cmocka_unit_test(test_agree_stepped),
      cmocka_unit_test(test_agree_inboard_supports),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
