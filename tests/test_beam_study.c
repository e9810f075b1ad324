/* Tests of flexbody/beam/beam_study.c: a region with no increments gives the same RMSI at every
 * position and equals a direct run of the plain beam; a stiffer region changes it; the
 * front/rear scaling cases apply to the right region. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "beam_test.h"
#include "flexbody/beam.h"

static fbBeamModel paper_model(void) {
  fbBeamModel m = fr_test_paper_model(1);
  m.nregion = 2;
  m.region[0] = (fbBeamRegion){0.0, 0.4, 2.0e6, 40.0};
  m.region[1] = (fbBeamRegion){3.6, 4.0, 2.0e6, 40.0};
  return m;
}

static void test_null_region(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbBeamStudy s = {.npos = 3,
                   .pos = {0.1, 0.5, 0.8},
                   .length = 0.4,
                   .d_EI = 0.0,
                   .d_m = 0.0,
                   .nscale = 1,
                   .scale = {0.0},
                   .nmode = 10,
                   .window_s = 0.04};
  fbBeamRun run = {1.0, 2000.0, 0.0, 0.0, 0.0};
  fbBeamStudyCase c[5];
  fbError err;
  assert_int_equal(fb_beam_study(&m, &s, &fr_test_road, &run, c, &err), FB_OK);
  /* plain beam, direct */
  fbBeamModel p = m;
  p.nregion = 0;
  fbBeamBasis b;
  fbBeamResponse r;
  assert_int_equal(fb_beam_basis_exact(&p, 10, &b, &err), FB_OK);
  assert_int_equal(fb_beam_forced(&p, &b, &fr_test_road, &run, &r, &err), FB_OK);
  double pk, mn;
  fb_beam_rmsi(r.acc, r.n, 2, r.fs, 0.04, NULL, &pk, &mn);
  fb_beam_response_free(&r);
  for (int i = 0; i < 3; i++) {
    assert_int_equal(c[i].kind, 0);
    /* Same model cut into different members: equal to the integration tolerance. */
    assert_true(fabs(c[i].rmsi_peak[0] / pk - 1.0) < 5e-5);
    assert_true(fabs(c[i].rmsi_mean[0] / mn - 1.0) < 5e-5);
  }
  /* scale 0 on the front region of m = m without it; same for the rear. */
  assert_int_equal(c[3].kind, 1);
  assert_int_equal(c[4].kind, 2);
  fbBeamModel f = m;
  f.nregion = 1;
  f.region[0] = m.region[1]; /* front removed */
  assert_int_equal(fb_beam_basis_exact(&f, 10, &b, &err), FB_OK);
  assert_int_equal(fb_beam_forced(&f, &b, &fr_test_road, &run, &r, &err), FB_OK);
  fb_beam_rmsi(r.acc, r.n, 2, r.fs, 0.04, NULL, &pk, &mn);
  fb_beam_response_free(&r);
  assert_true(fabs(c[3].rmsi_mean[0] / mn - 1.0) < 5e-5);
}

static void test_stiff_region_matters(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbBeamStudy s = {.npos = 2,
                   .pos = {0.1, 0.55},
                   .length = 0.4,
                   .d_EI = 2.0e7,
                   .d_m = 0.0,
                   .nscale = 0,
                   .nmode = 10,
                   .window_s = 0.04};
  fbBeamRun run = {1.0, 2000.0, 0.0, 0.0, 0.0};
  fbBeamStudyCase c[2];
  fbError err;
  assert_int_equal(fb_beam_study(&m, &s, &fr_test_road, &run, c, &err), FB_OK);
  assert_true(fabs(c[0].rmsi_mean[1] / c[1].rmsi_mean[1] - 1.0) > 1e-3);
  s.length = -1.0;
  assert_int_equal(fb_beam_study(&m, &s, &fr_test_road, &run, c, &err), FB_ERR_INPUT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_null_region),
      cmocka_unit_test(test_stiff_region_matters),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
