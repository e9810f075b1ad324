/* Tests of body.mount_rotation (src/vehicle/vehicle_flex.c, held_dofs_only in
 * flexbody/dyn/modal_body_blocks.c) on scenarios/rigid_vs_flex_40kph.yaml (the beam-frame
 * sedan body) and scenarios/shell_rigid_vs_flex_40kph.yaml (the coarse shell body), the top
 * mounts' rotations rigid (their bushings' rotational rows between the rod and the rigid
 * chassis) against coupled (all six DOFs on the deformed node):
 * - the step's inputs halve (24 of 48: the mounts' translations alone) and the mounts'
 *   elastic rotations read 0;
 * - the coupled body of the built vehicle, driven at the front-left mount in z (a sine, 2 to
 *   100 Hz): the four mounts' vertical forces and the vertical inertance at that mount and at
 *   the measurement points within 2 % of the coupled body's;
 * - the bump-bar run (1 s): a_w and VDV at the driver and rear seats, every direction,
 *   within 0.5 % of the coupled run's;
 * - rigid is the default; a value other than coupled or rigid is refused at its key (file:line:col,
 * exit 2). */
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
#include "flexride/app.h"
#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#include "modal_drive_test.h"

#define BEAM FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define SHELL FR_SOURCE_DIR "/scenarios/shell_rigid_vs_flex_40kph.yaml"

/* The case of scenario scn with body.mount_rotation set to rot. */
static frCase *load_case(const char *scn, const char *const *ov, int rot) {
  frCase *c = NULL;
  frError err;
  fr_error_clear(&err);
  if (fr_app_case_load(scn, ov, &c, &err) != FR_OK) fail_msg("%s", err.msg);
  ((frVehicleModel *)fr_case_model(c))->body.mount_rotation = rot;
  return c;
}

/* The step's inputs (the eigen-coordinates past the stepped ones). */
static size_t inputs(const fbModalBody *b) {
  return fb_modal_body_eigen_size(b) - fb_modal_body_eigen_stepped(b);
}

static void transfer(const char *scn) {
  static const double freq[] = {2.0, 10.0, 25.0, 50.0, 100.0};
  frCase *cc = load_case(scn, NULL, FR_MOUNT_ROT_COUPLED);
  frCase *cr = load_case(scn, NULL, FR_MOUNT_ROT_RIGID);
  mdtRig gc, gr;
  fbModalBody *full = mdt_rig_body(cc, &gc), *rigid = mdt_rig_body(cr, &gr);
  size_t np = fr_case_model(cc)->npoint, p0 = fb_modal_body_nattach(rigid);
  print_message("%s: %zu inputs coupled, %zu rigid\n", scn, inputs(full), inputs(rigid));
  assert_int_equal(inputs(full), 48);
  assert_int_equal(inputs(rigid), 24);
  for (size_t i = 0; i < sizeof freq / sizeof *freq; i++) {
    double wc[8], wr[8], vc[2 * (1 + FR_POINT_MAX)], vr[2 * (1 + FR_POINT_MAX)];
    mdt_drive(full, p0, np, freq[i], wc, vc, NULL);
    mdt_drive(rigid, p0, np, freq[i], wr, vr, NULL);
    double ew = mdt_cdiff(wr, wc, 4), ev = mdt_cdiff(vr, vc, 1 + np);
    print_message("%5.0f Hz: mount forces %.2e, inertance %.2e\n", freq[i], ew, ev);
    assert_true(ew < 0.02 && ev < 0.02);
  }
  double d[24], v[24]; /* the mounts' elastic rotations not followed */
  fb_modal_body_attach_motion(rigid, d, v);
  for (int j = 0; j < 4; j++)
    for (int k = 3; k < 6; k++)
      assert_true(d[6 * j + k] == 0.0 && v[6 * j + k] == 0.0);
  mdt_rig_free(&gc), mdt_rig_free(&gr);
  fr_case_free(cc), fr_case_free(cr);
}

static void test_mount_rotation_transfer(void **state) {
  (void)state;
  transfer(BEAM);
  transfer(SHELL);
}

static frRunResults *run_case(const char *scn, int rot) {
  static const char *const ov[] = {"duration=1.0", NULL};
  return mdt_run(load_case(scn, ov, rot));
}

static void comfort(const char *scn) {
  frRunResults *f = run_case(scn, FR_MOUNT_ROT_COUPLED), *c = run_case(scn, FR_MOUNT_ROT_RIGID);
  mdt_seats_agree(f, c, 0.005);
}

static void test_mount_rotation_comfort(void **state) {
  (void)state;
  comfort(BEAM);
  comfort(SHELL);
}

/* The key read from the vehicle file, and a bad value refused at it (file:line:col). */
static void test_mount_rotation_key(void **state) {
  (void)state;
  frCase *c0 = NULL; /* the bundled vehicle, no key: the default, rigid */
  frError e0;
  fr_error_clear(&e0);
  assert_int_equal(fr_app_case_load(BEAM, NULL, &c0, &e0), FR_OK);
  assert_int_equal(fr_case_model(c0)->body.mount_rotation, FR_MOUNT_ROT_RIGID);
  fr_case_free(c0);
  char path[] = FR_BINARY_DIR "/tests/mount_rotation_vehicle.yaml", scn[1200], line[512];
  static const char *const vals[] = {"rigid", "coupled", "sideways"};
  for (int i = 0; i < 3; i++) {
    /* sedan_flex.yaml, its paths absolute, the key in its body */
    FILE *in = fopen(FR_SOURCE_DIR "/vehicles/sedan_flex.yaml", "r"), *out = fopen(path, "w");
    assert_true(in && out);
    int ln = 0, at = 0;
    while (fgets(line, sizeof line, in)) {
      ln++;
      char *p = strstr(line, "model: sedan_body.bdf");
      if (p) {
        fprintf(out, "  model: %s/vehicles/sedan_body.bdf\n  mount_rotation: %s\n", FR_SOURCE_DIR,
                vals[i]);
        at = ln + 1;
      } else if ((p = strstr(line, "corner: corners/")))
        fprintf(out, "  corner: %s/vehicles/%s", FR_SOURCE_DIR, p + 8);
      else
        fputs(line, out);
    }
    fclose(in), fclose(out);
    char ov[1200];
    snprintf(ov, sizeof ov, "vehicle=%s", path);
    const char *const ovs[] = {ov, NULL};
    frCase *c = NULL;
    frError err;
    fr_error_clear(&err);
    frStatus st = fr_app_case_load(BEAM, ovs, &c, &err);
    if (i < 2) {
      if (st != FR_OK) fail_msg("%s", err.msg);
      assert_int_equal(fr_case_model(c)->body.mount_rotation,
                       i ? FR_MOUNT_ROT_COUPLED : FR_MOUNT_ROT_RIGID);
      fr_case_free(c);
      continue;
    }
    assert_int_equal(fr_status_exit_code(st), 2);
    assert_null(c);
    snprintf(scn, sizeof scn,
             "%s:%d:19: body.mount_rotation: expected one of 'coupled', 'rigid', "
             "found 'sideways'",
             path, at);
    print_message("%s\n", err.msg);
    assert_non_null(strstr(err.msg, scn));
  }
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mount_rotation_key),
      cmocka_unit_test(test_mount_rotation_transfer),
      cmocka_unit_test(test_mount_rotation_comfort),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
