/* Tests of the static condensation of the flexible body's coupled eigen-blocks
 * (body.dynamic_cutoff_hz, flexbody/dyn/modal_body_blocks.c) in the vehicle, on
 * scenarios/rigid_vs_flex_40kph.yaml (the beam-frame sedan body, 20 normal and the mounts'
 * residual modes), its body condensed at the default cutoff against the unreduced body
 * (cutoff 0):
 * - the coupled body of the built vehicle, driven at the front-left mount in z (the strut
 *   top's motion a sine, 2 to 100 Hz): the four mounts' vertical forces and the vertical
 *   inertance at that mount and at the measurement points within 1 % of the unreduced body's
 *   (i omega times the velocity the vehicle reads, whose change its acceleration channels are;
 *   and from the body's q'');
 * - the bump-bar run (1 s, the bar reached 0.35 s in): a_w and VDV at the driver and rear
 *   seats, every direction, within 0.5 % of the unreduced run's;
 * - a cutoff below 0 is refused at its key (file:line:col). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/modal_body.h"
#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#include "modal_drive_test.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"

/* The case with the vehicle's body.dynamic_cutoff_hz set to cutoff (< 0: the default). */
static frCase *load_case(const char *const *ov, double cutoff) {
  frCase *c = NULL;
  frError err;
  fr_error_clear(&err);
  if (fr_case_load(SCN, ov, &c, &err) != FR_OK) fail_msg("%s", err.msg);
  if (cutoff >= 0.0) ((frVehicleModel *)fr_case_model(c))->body.dynamic_cutoff_hz = cutoff;
  return c;
}

static void test_condense_transfer(void **state) {
  (void)state;
  static const double freq[] = {2.0, 10.0, 25.0, 50.0, 100.0};
  frCase *cf = load_case(NULL, 0.0), *cc = load_case(NULL, -1.0);
  assert_true(fr_case_model(cc)->body.dynamic_cutoff_hz > 0.0);
  mdtRig gf, gc;
  fbModalBody *full = mdt_rig_body(cf, &gf), *cond = mdt_rig_body(cc, &gc);
  size_t nq = fb_modal_body_nq(full), ns = fb_modal_body_eigen_stepped(cond);
  size_t np = fr_case_model(cc)->npoint, p0 = fb_modal_body_nattach(cond);
  assert_int_equal(fb_modal_body_eigen_stepped(full), 2 * nq);
  assert_true(ns < 2 * nq && np >= 2);
  for (size_t i = 0; i < sizeof freq / sizeof *freq; i++) {
    double wf[8], wc[8], af[2 * (1 + FR_POINT_MAX)], ac[2 * (1 + FR_POINT_MAX)];
    double vf[2 * (1 + FR_POINT_MAX)], vc[2 * (1 + FR_POINT_MAX)];
    mdt_drive(full, p0, np, freq[i], wf, vf, af);
    mdt_drive(cond, p0, np, freq[i], wc, vc, ac);
    double ew = mdt_cdiff(wc, wf, 4), ev = mdt_cdiff(vc, vf, 1 + np),
           ea = mdt_cdiff(ac, af, 1 + np);
    print_message("%5.0f Hz: %zu of %zu coordinates stepped (cutoff %g Hz); mount forces %.2e, "
                  "inertance %.2e (from q'' %.2e)\n",
                  freq[i], ns, 2 * nq, fr_case_model(cc)->body.dynamic_cutoff_hz, ew, ev, ea);
    assert_true(ew < 0.01 && ev < 0.01 && ea < 0.01);
  }
  mdt_rig_free(&gf), mdt_rig_free(&gc);
  fr_case_free(cf), fr_case_free(cc);
}

static frRunResults *run_case(double cutoff) {
  static const char *const ov[] = {"duration=1.0", NULL};
  return mdt_run(load_case(ov, cutoff));
}

static void test_condense_comfort(void **state) {
  (void)state;
  frRunResults *f = run_case(0.0), *c = run_case(-1.0);
  mdt_seats_agree(f, c, 0.005);
}

static void test_condense_key(void **state) {
  (void)state;
  static const char *const ov[] = {"vehicle.body.dynamic_cutoff_hz=-1", NULL};
  frCase *c = NULL;
  frError err;
  fr_error_clear(&err);
  frStatus st = fr_case_load(SCN, ov, &c, &err);
  assert_int_equal(fr_status_exit_code(st), 2);
  assert_null(c);
  assert_non_null(strstr(err.msg, "dynamic_cutoff_hz: expected a number >= 0, found -1"));
  print_message("%s\n", err.msg);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_condense_key),
      cmocka_unit_test(test_condense_transfer),
      cmocka_unit_test(test_condense_comfort),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
