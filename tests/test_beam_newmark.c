/* Tests of flexbody/beam/beam_newmark.c: with damping off the average-acceleration rule keeps
 * the energy of the free motion after the impulse; and the direct FE integration agrees
 * with the modal superposition (fb_beam_forced, exact modes) within 1 % in RMSI peak and
 * mean at both seats and in the RMS of the acceleration difference. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "beam_test.h"
#include "flexbody/beam.h"

static fbBeamModel paper_model(void) { return fr_test_paper_model(1); }

static void test_energy_conserved(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.support[0].c_s = m.support[1].c_s = 0.0;
  m.zeta[0] = m.zeta[1] = m.zeta[2] = 0.0;
  m.fe_elements = 12;
  fbBeamRun run = {1.0, 2000.0, 0.0, 0.0, 0.0};
  fbBeamResponse r;
  fbError err;
  assert_int_equal(fb_beam_newmark(&m, &fr_test_road, &run, &r, &err), FB_OK);
  size_t k0 = (size_t)(0.6 * r.fs);
  double e0 = r.energy[k0], worst = 0.0;
  assert_true(e0 > 0.0);
  for (size_t k = k0; k < r.n; k++)
    worst = fmax(worst, fabs(r.energy[k] / e0 - 1.0));
  print_message("Newmark energy drift %.2e\n", worst);
  assert_true(worst < 1e-9);
  fb_beam_response_free(&r);
}

/* A stepped model: modal (24 exact modes) against direct FE over the 2 s record. */
static void test_agrees_with_modal(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.nregion = 2;
  m.region[0] = (fbBeamRegion){0.0, 0.5, 3.0e6, 60.0};
  m.region[1] = (fbBeamRegion){3.5, 4.0, 3.0e6, 60.0};
  fbBeamRun run = {2.0, 2000.0, 0.0, 0.0, 0.0};
  fbBeamBasis b;
  fbBeamResponse rm, rn;
  fbError err;
  assert_int_equal(fb_beam_basis_exact(&m, 24, &b, &err), FB_OK);
  assert_int_equal(fb_beam_forced(&m, &b, &fr_test_road, &run, &rm, &err), FB_OK);
  assert_int_equal(fb_beam_newmark(&m, &fr_test_road, &run, &rn, &err), FB_OK);
  assert_int_equal(rm.n, rn.n);
  for (int p = 0; p < 2; p++) {
    double pm, mm, pn, mn, d2 = 0.0, a2 = 0.0;
    fb_beam_rmsi(rm.acc + p, rm.n, 2, rm.fs, 0.04, NULL, &pm, &mm);
    fb_beam_rmsi(rn.acc + p, rn.n, 2, rn.fs, 0.04, NULL, &pn, &mn);
    for (size_t k = 0; k < rm.n; k++) {
      double d = rm.acc[2 * k + p] - rn.acc[2 * k + p];
      d2 += d * d;
      a2 += rn.acc[2 * k + p] * rn.acc[2 * k + p];
    }
    print_message("point %d: RMSI peak %.3e %%, mean %.3e %%, history RMS diff %.3e %%\n", p,
                  100 * (pm / pn - 1), 100 * (mm / mn - 1), 100 * sqrt(d2 / a2));
    assert_true(fabs(pm / pn - 1.0) < 0.01);
    assert_true(fabs(mm / mn - 1.0) < 0.01);
    assert_true(sqrt(d2 / a2) < 0.01);
  }
  fb_beam_response_free(&rm);
  fb_beam_response_free(&rn);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_energy_conserved),
      cmocka_unit_test(test_agrees_with_modal),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
