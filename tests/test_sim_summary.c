/* Tests of src/sim/sim_summary.c on a recorder filled here (the sedan's channels, no run): the
 * seat and knuckle signals are sines of known amplitude, so the peaks, a_w of an unweighted
 * sine (weighting by axis: Wk for z) and the spectrum peak |X(f)| dt = A T / 2 are known in
 * closed form; output.channels leaves summary.json alone; a failed run is reported as such
 * and a record under 16 rows gets no metrics. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/metrics.h"
#include "flexride/output.h"
#include "sim_internal.h"
#include "vehicle_test.h"

#define TMP FR_BINARY_DIR "/test_sim_summary_tmp"
#define FS 1000.0 /* sample rate [Hz] */
#define T_S 4.0   /* record [s] */
#define F_HZ 10.0 /* sine frequency [Hz]: whole cycles in T_S, a sample at each crest */

typedef struct {
  frVehicleModel *m;
  dWorldID w;
  frVehicle *v;
} frFix;

static int setup(void **state) {
  static frFix f;
  frError err;
  dInitODE2(0);
  if (system("rm -rf '" TMP "' && mkdir -p '" TMP "'") != 0) return -1;
  if (fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &f.m, &err) != FR_OK)
    return -1;
  f.w = dWorldCreate();
  if (fr_vehicle_build(f.m, f.w, NULL, &f.v, &err) != FR_OK) return -1;
  *state = &f;
  return 0;
}

static int teardown(void **state) {
  frFix *f = *state;
  fr_vehicle_destroy(f->v);
  dWorldDestroy(f->w);
  fr_vehicle_model_free(f->m);
  dCloseODE();
  return 0;
}

/* A recorder of nrow rows: time, and amplitude A_c sin(2 pi F t) on every acceleration
 * (A_c = 1 + column / 100), zero elsewhere; selection from chans (NULL: all). */
static void fill(frFix *f, frRecorder *r, frScenario *s, size_t nrow, char (*chans)[80],
                 size_t nchan) {
  frError err;
  memset(s, 0, sizeof *s);
  snprintf(s->path, sizeof s->path, "test.yaml");
  s->rate = FS, s->rmsi_window = 0.04, s->plots = 0, s->channels = chans, s->nchan = nchan;
  assert_int_equal(fr_recorder_init(r, f->v, s, nrow, &err), FR_OK);
  for (size_t i = 0; i < nrow; i++) {
    double t = (double)i / FS, *row = r->data + i * r->ncol;
    for (size_t c = 0; c < r->ncol; c++)
      row[c] = !strcmp(r->chan[c].unit, "m/s^2") ? (1 + c / 100.0) * sin(FB_TWO_PI * F_HZ * t) : 0;
    row[0] = t;
  }
  r->nrow = nrow;
}

static json_t *write_and_load(frFix *f, frRecorder *r, frScenario *s, const frError *run_err) {
  frError err;
  frRunResults *res = calloc(1, sizeof *res);
  assert_non_null(res);
  res->status = run_err ? run_err->status : FR_OK;
  if (run_err) res->error = *run_err;
  assert_int_equal(fr_results_from_recorder(s, f->m, r, res, &err), FR_OK);
  assert_int_equal(fr_results_write(s, f->m, res, TMP, &err), FR_OK);
  fr_run_results_free(res); /* the record moved from r into res */
  json_t *j = json_load_file(TMP "/summary.json", 0, NULL);
  assert_non_null(j);
  return j;
}

static double num(json_t *j, const char *a, const char *b, const char *c) {
  json_t *v = json_object_get(json_object_get(json_object_get(j, a), b), c);
  if (!v) fail_msg("summary.json: %s.%s.%s missing", a, b, c);
  return json_number_value(v);
}

static void test_metrics_and_peaks(void **state) {
  frFix *f = *state;
  frRecorder r;
  frScenario s;
  size_t n = (size_t)(T_S * FS);
  fill(f, &r, &s, n, NULL, 0);
  json_t *j = write_and_load(f, &r, &s, NULL);
  assert_string_equal(json_string_value(json_object_get(j, "status")), "ok");
  /* knuckle peaks: the amplitude of the column */
  size_t h = r.sum.knuckle_acc[1][2];
  double amp = 1 + h / 100.0;
  fr_assert_near(num(j, "knuckles", "FR", "peak_az"), amp, 1e-6);
  /* the driver seat az: a_w of a sine of amplitude A through Wk is |Wk(f)| A / sqrt 2 */
  h = r.sum.point_acc[0][2];
  amp = 1 + h / 100.0;
  json_t *z = json_object_get(json_object_get(json_object_get(j, "points"), "driver_seat"), "z");
  assert_string_equal(json_string_value(json_object_get(z, "weighting")), "Wk");
  double gain = fr_weighting_analog(FR_W_K, F_HZ);
  double aw = json_number_value(json_object_get(z, "a_w"));
  if (fabs(aw / (gain * amp / sqrt(2.0)) - 1) > 0.02)
    fail_msg("a_w %.6g, expected %.6g", aw, gain * amp / sqrt(2.0));
  fr_assert_near(json_number_value(json_object_get(z, "peak")), amp, 1e-6);
  json_decref(j);
  /* spectra.csv: |X(F)| dt = A T / 2 at the bin of F for the knuckle of each corner */
  frTable t;
  frError err;
  assert_int_equal(fr_csv_load(TMP "/spectra.csv", &t, &err), FR_OK);
  size_t k = (size_t)(F_HZ * T_S);
  fr_assert_near(t.data[k * t.ncol], F_HZ, 1e-12);
  for (int c = 0; c < 4; c++)
    fr_assert_near(t.data[k * t.ncol + 1 + (size_t)c],
                   (1 + r.sum.knuckle_acc[c][2] / 100.0) * T_S / 2, 1e-6);
  fr_table_free(&t);
  fr_recorder_free(&r);
}

/* output.channels changes channels.csv only: the summary's metrics stay the same. */
static void test_channels_leave_summary(void **state) {
  frFix *f = *state;
  frRecorder r;
  frScenario s;
  size_t n = (size_t)(T_S * FS);
  fill(f, &r, &s, n, NULL, 0);
  json_t *a = write_and_load(f, &r, &s, NULL);
  fr_recorder_free(&r);
  char only[1][80] = {"FL_tire_fz"};
  fill(f, &r, &s, n, only, 1);
  json_t *b = write_and_load(f, &r, &s, NULL);
  assert_true(json_equal(json_object_get(a, "points"), json_object_get(b, "points")));
  assert_true(json_equal(json_object_get(a, "knuckles"), json_object_get(b, "knuckles")));
  frTable t;
  frError err;
  assert_int_equal(fr_csv_load(TMP "/channels.csv", &t, &err), FR_OK);
  assert_int_equal(t.ncol, 2);
  assert_string_equal(t.names[1], "FL_tire_fz[N]");
  fr_table_free(&t);
  json_decref(a);
  json_decref(b);
  fr_recorder_free(&r);
}

/* A failed run: status and error in summary.json, no metrics; few rows: no metrics either. */
static void test_failed_and_short(void **state) {
  frFix *f = *state;
  frRecorder r;
  frScenario s;
  fill(f, &r, &s, 100, NULL, 0);
  frError run_err;
  fr_error_set(&run_err, FR_ERR_NUMERIC, "chassis: non-finite at t = 0.1 s");
  json_t *j = write_and_load(f, &r, &s, &run_err);
  assert_string_equal(json_string_value(json_object_get(j, "status")), "failed");
  assert_string_equal(json_string_value(json_object_get(j, "error")),
                      "chassis: non-finite at t = 0.1 s");
  assert_null(json_object_get(j, "points"));
  json_decref(j);
  fr_recorder_free(&r);
  fill(f, &r, &s, 15, NULL, 0);
  j = write_and_load(f, &r, &s, NULL);
  assert_string_equal(json_string_value(json_object_get(j, "status")), "ok");
  assert_null(json_object_get(j, "points"));
  json_decref(j);
  fr_recorder_free(&r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_metrics_and_peaks),
      cmocka_unit_test(test_channels_leave_summary),
      cmocka_unit_test(test_failed_and_short),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
