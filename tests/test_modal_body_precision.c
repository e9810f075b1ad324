/* Tests of body.step_precision (src/vehicle/vehicle_body.c; fbModalBodyOptions.single_step,
 * flexbody/dyn/modal_body_single.c) on scenarios/shell_rigid_vs_flex_40kph.yaml (the coarse
 * shell body), the step's per-step matrices in binary32 (single, the default) against double:
 * - the coupled body of the built vehicle, driven at the front-left mount in z (a sine, 2 to
 *   100 Hz): the four mounts' vertical forces and the vertical velocity at that mount and at
 *   the measurement points within 1e-5 of the double body's (each matrix entry within 2^-24
 *   relative; measured up to 2.2e-7);
 * - the bump-bar run (1 s): a_w and VDV at the driver and rear seats, every direction,
 *   within 1e-6 relative of the double run's (measured up to 1e-8);
 * - single is the default; a value other than double or single is refused at its key
 *   (exit 2). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/modal_body.h"
#include "flexride/app.h"
#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#include "modal_drive_test.h"

#define SHELL FR_SOURCE_DIR "/scenarios/shell_rigid_vs_flex_40kph.yaml"

/* The shell scenario's case with body.step_precision set to prec. */
static frCase *load_case(const char *const *ov, int prec) {
  frCase *c = NULL;
  frError err;
  fr_error_clear(&err);
  if (fr_app_case_load(SHELL, ov, &c, &err) != FR_OK) fail_msg("%s", err.msg);
  ((frVehicleModel *)fr_case_model(c))->body.step_precision = prec;
  return c;
}

static void test_precision_transfer(void **state) {
  (void)state;
  static const double freq[] = {2.0, 25.0, 100.0};
  frCase *cd = load_case(NULL, FR_STEP_PREC_DOUBLE), *cs = load_case(NULL, FR_STEP_PREC_SINGLE);
  mdtRig gd, gs;
  fbModalBody *dbl = mdt_rig_body(cd, &gd), *sgl = mdt_rig_body(cs, &gs);
  size_t np = fr_case_model(cs)->npoint, p0 = fb_modal_body_nattach(sgl);
  assert_int_equal(fb_modal_body_eigen_size(dbl), fb_modal_body_eigen_size(sgl));
  for (size_t i = 0; i < sizeof freq / sizeof *freq; i++) {
    double wd[8], ws[8], vd[2 * (1 + FR_POINT_MAX)], vs[2 * (1 + FR_POINT_MAX)];
    mdt_drive(dbl, p0, np, freq[i], wd, vd, NULL);
    mdt_drive(sgl, p0, np, freq[i], ws, vs, NULL);
    double ew = mdt_cdiff(ws, wd, 4), ev = mdt_cdiff(vs, vd, 1 + np);
    print_message("%5.0f Hz: single against double: mount forces %.2e, velocities %.2e\n", freq[i],
                  ew, ev);
    assert_true(ew < 1e-5 && ev < 1e-5);
    assert_true(ew > 0.0 || ev > 0.0); /* the single body is stepped in single */
  }
  mdt_rig_free(&gd), mdt_rig_free(&gs);
  fr_case_free(cd), fr_case_free(cs);
}

static frRunResults *run_case(int prec) {
  static const char *const ov[] = {"duration=1.0", NULL};
  return mdt_run(load_case(ov, prec));
}

static void test_precision_comfort(void **state) {
  (void)state;
  frRunResults *d = run_case(FR_STEP_PREC_DOUBLE), *s = run_case(FR_STEP_PREC_SINGLE);
  assert_int_equal(d->npoint, s->npoint);
  int seats = 0;
  for (size_t p = 0; p < d->npoint; p++) {
    if (strcmp(d->point[p].name, "driver_seat") && strcmp(d->point[p].name, "rear_seat")) continue;
    seats++;
    for (int k = 0; k < 3; k++) {
      const frChannelMetrics *x = &s->point[p].axis[k], *y = &d->point[p].axis[k];
      double ea = x->a_w / y->a_w - 1, ev = x->vdv / y->vdv - 1;
      print_message("%-12s %c a_w %.5f (%+.2e) VDV %.5f (%+.2e)\n", d->point[p].name, "xyz"[k],
                    y -> a_w, ea, y -> vdv, ev);
      assert_true(fabs(ea) < 1e-6 && fabs(ev) < 1e-6);
    }
  }
  assert_int_equal(seats, 2);
  fr_run_results_free(d), fr_run_results_free(s);
}

/* The default, the two values, and a bad one refused at its key (exit 2, nothing loaded). */
static void test_precision_key(void **state) {
  (void)state;
  static const char *const vals[] = {NULL, "double", "single", "half"};
  static const int want[] = {FR_STEP_PREC_SINGLE, FR_STEP_PREC_DOUBLE, FR_STEP_PREC_SINGLE};
  for (int i = 0; i < 4; i++) {
    char ov[64];
    snprintf(ov, sizeof ov, "vehicle.body.step_precision=%s", vals[i] ? vals[i] : "");
    const char *const ovs[] = {ov, NULL};
    frCase *c = NULL;
    frError err;
    fr_error_clear(&err);
    frStatus st = fr_app_case_load(SHELL, vals[i] ? ovs : NULL, &c, &err);
    if (i < 3) {
      if (st != FR_OK) fail_msg("%s", err.msg);
      assert_int_equal(fr_case_model(c)->body.step_precision, want[i]);
      fr_case_free(c);
      continue;
    }
    print_message("%s\n", err.msg);
    assert_int_equal(fr_status_exit_code(st), 2);
    assert_null(c);
    assert_non_null(
        strstr(err.msg, "body.step_precision: expected one of 'double', 'single', found 'half'"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_precision_key),
      cmocka_unit_test(test_precision_transfer),
      cmocka_unit_test(test_precision_comfort),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
