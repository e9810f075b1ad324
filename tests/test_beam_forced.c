/* Tests of flexbody/beam/beam_forced.c: energy conservation of the modal integration with all
 * damping off, convergence of RMSI in the number of modes, and the static deflection the
 * rear wheel's slow lift gives against the hand (rigid) solution. */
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

/* Damping off: after both tires have left the impulse the energy stays constant. */
static void test_energy_conserved(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.support[0].c_s = m.support[1].c_s = 0.0;
  m.zeta[0] = m.zeta[1] = m.zeta[2] = 0.0;
  fbBeamRun run = {1.5, 2000.0, 1e-10, 1e-14, 0.0};
  fbBeamBasis b;
  fbBeamResponse r;
  fbError err;
  assert_int_equal(fb_beam_basis_exact(&m, 10, &b, &err), FB_OK);
  assert_int_equal(fb_beam_forced(&m, &b, &fr_test_road, &run, &r, &err), FB_OK);
  size_t k0 = (size_t)(0.6 * r.fs); /* rear impulse ends at 0.1 + 0.36 + 0.0009 s */
  double e0 = r.energy[k0], worst = 0.0;
  assert_true(e0 > 0.0);
  for (size_t k = k0; k < r.n; k++)
    worst = fmax(worst, fabs(r.energy[k] / e0 - 1.0));
  print_message("modal energy drift %.2e\n", worst);
  assert_true(worst < 1e-5);
  fb_beam_response_free(&r);
}

/* RMSI peak and mean at both seats converge in N: 12 and 24 modes agree within 0.2 %. */
static void test_converges_in_n(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbBeamRun run = {2.0, 2000.0, 0.0, 0.0, 0.0};
  double v[2][4];
  size_t nn[2] = {12, 24};
  for (int i = 0; i < 2; i++) {
    fbBeamBasis b;
    fbBeamResponse r;
    fbError err;
    assert_int_equal(fb_beam_basis_exact(&m, nn[i], &b, &err), FB_OK);
    assert_int_equal(fb_beam_forced(&m, &b, &fr_test_road, &run, &r, &err), FB_OK);
    for (int p = 0; p < 2; p++)
      fb_beam_rmsi(r.acc + p, r.n, 2, r.fs, 0.04, NULL, &v[i][2 * p], &v[i][2 * p + 1]);
    fb_beam_response_free(&r);
  }
  for (int j = 0; j < 4; j++)
    assert_true(fabs(v[0][j] / v[1][j] - 1.0) < 2e-3);
}

/* A long, low impulse (10 m at 1 m/s) lifts the tires quasi-statically: at its crest the
 * driver point rises by the rigid-beam value (lever rule between the two supports). */
static void test_quasi_static(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbBeamRoad slow = {0.5, 40.0, 0.01, 0.0};
  fbBeamRun run = {40.0, 50.0, 1e-8, 1e-12, 0.0};
  fbBeamBasis b;
  fbBeamResponse r;
  fbError err;
  assert_int_equal(fb_beam_basis_exact(&m, 8, &b, &err), FB_OK);
  assert_int_equal(fb_beam_forced(&m, &b, &slow, &run, &r, &err), FB_OK);
  /* At t = 40 s the front tire is at the crest (s = 20 m), the rear (4 m behind) at
   * s = 16 m: z = h/2 (1 - cos(2 pi s / 40)). Static: each support follows its road. */
  size_t k = r.n - 1;
  double zf = 0.005 * (1 - cos(2 * 3.14159265358979 * 20.0 / 40.0));
  double zr = 0.005 * (1 - cos(2 * 3.14159265358979 * 16.0 / 40.0));
  double want = zf + (zr - zf) * 2.2 / 4.0;
  print_message("quasi-static driver %.6e, rigid lever %.6e\n", r.disp[k * 2], want);
  assert_true(fabs(r.disp[k * 2] - want) < 2e-3 * want);
  fb_beam_response_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_energy_conserved),
      cmocka_unit_test(test_converges_in_n),
      cmocka_unit_test(test_quasi_static),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
