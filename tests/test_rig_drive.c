/* Tests of src/sim/sim_rig_drive.c, the four-poster rig's post drive: a log sweep's phase
 * against its closed form (and its instantaneous frequency from the zero crossings), a linear
 * sweep's, the Hermite reading between samples within 1e-6 of the amplitude, the rate the
 * derivative of the displacement, the phasings' signs, a dwell's ramp, band-limited white
 * noise's rms, an ISO 8608 drive's variance against the integral of its PSD, the posts at
 * rest before the input and held after it. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim_rig.h"

#define PI 3.14159265358979323846

static frRigSpec *fr_spec(frRigInput in, double duration) {
  frRigSpec *r = calloc(1, sizeof *r);
  r->input = in, r->duration = duration, r->amplitude = 1e-3, r->iso_class = -1, r->seed = 1;
  return r;
}

static void test_sweep_log(void **state) {
  (void)state;
  frRigSpec *r = fr_spec(FR_RIG_SWEEP, 10.0);
  r->f0 = 1.0, r->f1 = 16.0, r->log = 1;
  assert_int_equal(fr_rig_drive_make(r, 1000.0, NULL), FR_OK);
  assert_int_equal(r->drive.n, 10001);
  double k = log(16.0) / 10.0, worst = 0, worst_v = 0;
  for (double t = 0.0003; t < 10.0; t += 0.0137) {
    double z, v, zp, vp, zm, vm;
    fr_rig_post(&r->drive, 0, t, &z, &v);
    double ph = 2 * PI * (exp(k * t) - 1) / k;
    worst = fmax(worst, fabs(z - 1e-3 * sin(ph)));
    /* the rate: the displacement's derivative */
    fr_rig_post(&r->drive, 0, t + 1e-6, &zp, &vp);
    fr_rig_post(&r->drive, 0, t - 1e-6, &zm, &vm);
    worst_v = fmax(worst_v, fabs((zp - zm) / 2e-6 - v) / (1e-3 * 2 * PI * 16));
  }
  if (worst > 1e-9 || worst_v > 1e-4) fail_msg("log sweep: |dz| %g m, rate %g", worst, worst_v);
  /* instantaneous frequency from the zero crossings in the 8th second: f0 e^{kt} */
  double last = -1, prev_z = 0;
  int n = 0;
  double t0 = 0, t1 = 0;
  for (double t = 7.0; t < 8.0; t += 1e-5) {
    double z, v;
    fr_rig_post(&r->drive, 0, t, &z, &v);
    if (last >= 0 && prev_z < 0 && z >= 0) {
      if (!n) t0 = t;
      t1 = t, n++;
    }
    last = t, prev_z = z;
  }
  double f_meas = (n - 1) / (t1 - t0), f_mid = exp(k * 0.5 * (t0 + t1));
  assert_true(fabs(f_meas / f_mid - 1) < 0.01);
  fr_rig_free(r);
}

static void test_sweep_linear_phasing(void **state) {
  (void)state;
  static const double sign[4][4] = {{1, 1, 1, 1}, {1, -1, 1, -1}, {1, 1, -1, -1}, {1, -1, -1, 1}};
  for (int p = FR_RIG_HEAVE; p <= FR_RIG_WARP; p++) {
    frRigSpec *r = fr_spec(FR_RIG_SWEEP, 4.0);
    r->f0 = 2.0, r->f1 = 10.0, r->log = 0, r->phasing = p;
    assert_int_equal(fr_rig_drive_make(r, 500.0, NULL), FR_OK);
    for (double t = 0.01; t < 4.0; t += 0.173) {
      double ph = 2 * PI * (2.0 * t + 0.5 * 8.0 * t * t / 4.0), z0 = 1e-3 * sin(ph);
      for (int c = 0; c < 4; c++) {
        double z, v;
        fr_rig_post(&r->drive, c, t, &z, &v);
        assert_true(fabs(z - sign[p][c] * z0) < 2e-8);
      }
    }
    fr_rig_free(r);
  }
}

static void test_dwell_ramp_rest_hold(void **state) {
  (void)state;
  frRigSpec *r = fr_spec(FR_RIG_DWELL, 3.0);
  r->freq = 2.0, r->ramp = 2.0, r->lead = 0.5;
  assert_int_equal(fr_rig_drive_make(r, 1000.0, NULL), FR_OK);
  double z, v, peak = 0;
  fr_rig_post(&r->drive, 0, -0.1, &z, &v);
  assert_true(z == 0.0 && v == 0.0);
  fr_rig_post(&r->drive, 0, 0.3, &z, &v); /* within the lead: at rest */
  assert_true(z == 0.0 && v == 0.0);
  fr_rig_post(&r->drive, 0, 0.5 + 0.125, &z, &v); /* the ramp's first quarter cycle */
  assert_true(z > 0 && z < 0.05e-3);
  for (double t = 1.6; t < 3.5; t += 1e-4) {
    fr_rig_post(&r->drive, 0, t, &z, &v);
    peak = fmax(peak, fabs(z));
  }
  assert_true(fabs(peak - 1e-3) < 1e-8);
  fr_rig_post(&r->drive, 0, 3.5, &z, &v);
  double z_end = z;
  fr_rig_post(&r->drive, 0, 9.0, &z, &v); /* after the end: held, at rest */
  assert_true(fabs(z - z_end) < 1e-12 && v == 0.0);
  fr_rig_free(r);
}

static double rig_rms(const frRigDrive *d, int c) {
  double s = 0;
  for (size_t k = 0; k < d->n; k++)
    s += d->z[c][k] * d->z[c][k];
  return sqrt(s / (double)d->n);
}

static void test_random_white_iso(void **state) {
  (void)state;
  frRigSpec *r = fr_spec(FR_RIG_RANDOM, 20.0);
  r->f0 = 0.5, r->f1 = 30.0, r->rms = 2e-3, r->phasing = FR_RIG_ROLL;
  assert_int_equal(fr_rig_drive_make(r, 200.0, NULL), FR_OK);
  assert_true(fabs(rig_rms(&r->drive, 0) / 2e-3 - 1) < 0.03);
  assert_true(fabs(r->drive.z[1][777] + r->drive.z[0][777]) < 1e-15);
  fr_rig_free(r);
  /* ISO 8608 class C at 60 km/h: G(f) = G_d(n0) n0^2 V / f^2, its integral over the band */
  r = fr_spec(FR_RIG_RANDOM, 20.0);
  r->f0 = 0.5, r->f1 = 30.0, r->iso_class = 2, r->iso_speed = 60 / 3.6;
  assert_int_equal(fr_rig_drive_make(r, 200.0, NULL), FR_OK);
  double var = 256e-6 * 0.01 * r->iso_speed * (1 / 0.5 - 1 / 30.0);
  double rel = rig_rms(&r->drive, 0) / sqrt(var) - 1;
  if (fabs(rel) > 0.05)
    fail_msg("ISO class C: rms %g against %g", rig_rms(&r->drive, 0), sqrt(var));
  fr_rig_free(r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sweep_log),
      cmocka_unit_test(test_sweep_linear_phasing),
      cmocka_unit_test(test_dwell_ramp_rest_hold),
      cmocka_unit_test(test_random_white_iso),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
