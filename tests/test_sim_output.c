/* Tests of src/sim/sim_output.c and src/sim/sim_channels.c: channel names carry units; in free fall
 * of the pitched skeleton every accelerometer reads gravity rotated into the chassis frame;
 * output.channels selects by group and name, an unknown entry or channel is an error when
 * the recorder is built. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_internal.h"
#include "vehicle_test.h"

static void test_free_fall(void **state) {
  (void)state;
  frError err;
  frSedanFix fx; /* the road far below: no tire load */
  fr_sedan_fix(&fx, "{type: flat, height: -10}", -10, 10, 9.81, 0.0);
  frVehicle *v = fx.v;
  dWorldID w = fx.w;
  frRecorder r;
  frScenario sc;
  memset(&sc, 0, sizeof sc);
  assert_int_equal(fr_recorder_init(&r, v, &sc, 10, &err), FR_OK);
  for (size_t c = 0; c < r.ncol; c++)
    assert_true(r.write[c]); /* no output.channels: every channel */
  assert_string_equal(r.names[0], "time[s]");
  assert_int_equal(r.ncol, 4 + 3 * 4 + 4 * 16);
  int found = 0;
  for (size_t c = 0; c < r.ncol; c++) {
    assert_non_null(strchr(r.names[c], '['));
    found += !strcmp(r.names[c], "driver_seat_az[m/s^2]") + !strcmp(r.names[c], "RR_tire_fz[N]");
  }
  assert_int_equal(found, 2);
  /* the skeleton pitched by 0.1 rad falls with no force element acting: every point
     accelerates with gravity, (0, 0, -g) rotated into the chassis frame */
  double g_c[3] = {9.81 * sin(0.1), 0.0, -9.81 * cos(0.1)}; /* nose down: g has a forward part */
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 1, 0, 0.1);
  const dBodyID *bodies = v->body;
  for (int k = 0; k < 13; k++) { /* rotate the whole skeleton about the world origin */
    const dReal *p = dBodyGetPosition(bodies[k]);
    double q[3] = {R[0] * p[0] + R[1] * p[1] + R[2] * p[2], R[4] * p[0] + R[5] * p[1] + R[6] * p[2],
                   R[8] * p[0] + R[9] * p[1] + R[10] * p[2]};
    dBodySetPosition(bodies[k], q[0], q[1], q[2]);
    dBodySetRotation(bodies[k], R);
  }
  for (int i = 0; i <= 20; i++) {
    fr_vehicle_mirror(v); /* the recorder reads the data's mirror of the bodies */
    if (i % 2 == 0) fr_recorder_sample(&r, v, i * 2.5e-4, 0, 0, 0);
    dWorldStep(w, 2.5e-4);
  }
  assert_true(r.nrow >= 5);
  int checked = 0;
  for (size_t i = 0; i < r.nrow; i++)
    for (size_t c = 0; c < r.ncol; c++) {
      const char *n = r.names[c];
      for (int k = 0; k < 3; k++) {
        char tag[8];
        snprintf(tag, sizeof tag, "_a%c[", "xyz"[k]);
        if (!strstr(n, tag)) continue;
        fr_assert_near(r.data[i * r.ncol + c], g_c[k], 1e-9);
        checked++;
      }
      if (strstr(n, "tire_f")) fr_assert_near(r.data[i * r.ncol + c], 0.0, 0.0); /* fz fx fy */
      /* the skeleton falls rigidly: the wheels stay at their design place on the body */
      if (strstr(n, "wheel_travel")) fr_assert_near(r.data[i * r.ncol + c], 0.0, 1e-12);
    }
  assert_int_equal(checked, (int)r.nrow * 3 * (4 + 8));
  fr_recorder_free(&r);
  fr_sedan_free(&fx);
}

/* Columns chosen by output.channels with the given entries, as a count; -1 on an error. */
static int selected(const frVehicle *v, char (*names)[80], size_t n, frError *err,
                    frRecorder *keep) {
  frScenario sc;
  memset(&sc, 0, sizeof sc);
  sc.channels = names, sc.nchan = n;
  snprintf(sc.channels_at, sizeof sc.channels_at, "s.yaml:9:3: output.channels");
  frRecorder r;
  int k = -1;
  if (fr_recorder_init(&r, v, &sc, 4, err) == FR_OK) {
    k = 0;
    for (size_t c = 0; c < r.ncol; c++)
      k += r.write[c];
  }
  if (keep && k >= 0)
    *keep = r;
  else
    fr_recorder_free(&r);
  return k;
}

static void test_select(void **state) {
  (void)state;
  frError err;
  frSedanFix fx;
  fr_sedan_fix(&fx, "{type: flat}", -10, 10, 0.0, 0.0);
  frVehicle *v = fx.v;
  char one[1][80] = {"seats"}, two[2][80] = {"knuckles", "FL_tire_fz"}, all[1][80] = {"all"};
  char bad[2][80] = {"tires", "FL_tyre_fz"}, grp[3][80] = {"struts", "tires", "road"};
  assert_int_equal(selected(v, one, 1, &err, NULL), 1 + 3 * 4); /* time + the points */
  assert_int_equal(selected(v, two, 2, &err, NULL), 1 + 3 * 4 + 1);
  assert_int_equal(selected(v, all, 1, &err, NULL), 4 + 3 * 4 + 4 * 16);
  assert_int_equal(selected(v, grp, 3, &err, NULL), 1 + 4 * 9);
  assert_int_equal(selected(v, bad, 2, &err, NULL), -1);
  assert_int_equal(err.status, FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "s.yaml:9:3: output.channels.1: expected a channel of the "
                                  "vehicle"));
  assert_non_null(strstr(err.msg, "found 'FL_tyre_fz'"));
  /* handles: the summary's channels are found once; a missing name is an error naming it */
  frRecorder r;
  assert_int_equal(selected(v, one, 1, &err, &r), 13);
  size_t h;
  assert_int_equal(fr_recorder_find(&r, "RR_knuckle_az", &h, &err), FR_OK);
  assert_int_equal(h, r.sum.knuckle_acc[3][2]);
  assert_string_equal(r.names[h], "RR_knuckle_az[m/s^2]");
  assert_string_equal(r.names[r.sum.point_acc[1][0]], "rear_seat_ax[m/s^2]");
  assert_string_equal(r.chan[r.sum.plot_acc[0]].name, "driver_seat_az");
  assert_string_equal(r.chan[r.sum.plot_acc[3]].name, "rear_seat_ax");
  assert_int_equal(fr_recorder_find(&r, "driver_seat_aw", &h, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "outputs: no channel 'driver_seat_aw'");
  fr_recorder_free(&r);
  fr_sedan_free(&fx);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_free_fall),
                                     cmocka_unit_test(test_select)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
