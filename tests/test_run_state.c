/* Tests of src/sim/sim_run_state.c: the run's whole state (flexride/run.h). The bump-bar run
 * saved in its record at t1 and run on to the end, then restored (into itself, and into a
 * fresh run of the case that never settled) and run to the end again: the whole state at the
 * end (record, monitors, warnings, vehicle) and the results equal bit for bit. States that
 * are not the run's are refused and leave it as it was; a streaming run is not restored; a
 * timed run ends where an untimed one does (no floor steps in the library). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/app.h"
#include "flexride/run.h"

#define SCN FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml"

static frCase *fr_test_case(void) {
  const char *ov[] = {"duration=0.6", "output.plots=false", NULL};
  frCase *c = NULL;
  frError err;
  assert_int_equal(fr_case_load(SCN, ov, &c, &err), FR_OK);
  return c;
}

/* A run of c (timings into tm, may be NULL). */
static frRun *fr_test_run(const frCase *c, frRunTimings *tm) {
  frRun *r = NULL;
  frError err;
  assert_int_equal(fr_run_make(c, tm, &r, &err), FR_OK);
  return r;
}

/* The run's state (malloc'd, its length in *n). */
static double *fr_test_save(const frRun *r, size_t *n) {
  *n = fr_run_state_size(r);
  double *s = malloc(*n * sizeof *s);
  assert_non_null(s);
  fr_run_state_save(r, s);
  return s;
}

static void fr_test_to_end(frRun *r) {
  frError err;
  while (!fr_run_done(r))
    assert_int_equal(fr_run_step(r, &err), FR_OK);
}

static size_t fr_test_ndiff(const double *a, const double *b, size_t n) {
  size_t d = 0;
  for (size_t i = 0; i < n; i++)
    d += memcmp(&a[i], &b[i], sizeof *a) != 0;
  return d;
}

/* The state at t1 = 0.2 s restored into the run after its end, and into a fresh run: the
 * end states and the results equal the uninterrupted run's. */
static void test_restore_continues_bit_for_bit(void **state) {
  (void)state;
  frCase *c = fr_test_case();
  frError err;
  frRun *r = fr_test_run(c, NULL), *f = NULL;
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  while (fr_run_time(r) < 0.2 - 1e-9)
    assert_int_equal(fr_run_step(r, &err), FR_OK);
  size_t n1, ne, ne2, ne3;
  double *s1 = fr_test_save(r, &n1);
  fr_test_to_end(r);
  double *end = fr_test_save(r, &ne);
  assert_true(ne > n1); /* the record grew */
  /* into itself, after the end: back to t1, and on to the end again */
  assert_int_equal(fr_run_state_restore(r, s1, n1, &err), FR_OK);
  assert_false(fr_run_done(r));
  assert_true(fabs(fr_run_time(r) - 0.2) < 1e-9);
  fr_test_to_end(r);
  double *end2 = fr_test_save(r, &ne2);
  /* into a fresh run of the case, never settled */
  f = fr_test_run(c, NULL);
  assert_int_equal(fr_run_state_restore(f, s1, n1, &err), FR_OK);
  fr_test_to_end(f);
  double *end3 = fr_test_save(f, &ne3);
  assert_int_equal(ne2, ne);
  assert_int_equal(ne3, ne);
  size_t d2 = fr_test_ndiff(end, end2, ne), d3 = fr_test_ndiff(end, end3, ne);
  printf("  %zu doubles at t1, %zu at the end; restored into itself %zu differ, into a fresh "
         "run %zu\n",
         n1, ne, d2, d3);
  assert_int_equal(d2, 0);
  assert_int_equal(d3, 0);
  /* the results too: the record and the metrics */
  frRunResults *a = NULL, *b = NULL;
  assert_int_equal(fr_run_results(r, &a, &err), FR_OK);
  assert_int_equal(fr_run_results(f, &b, &err), FR_OK);
  assert_true(a->has_metrics && b->has_metrics && a->nrow > 100);
  assert_int_equal(a->nrow, b->nrow);
  assert_memory_equal(a->data, b->data, a->nrow * a->ncol * sizeof *a->data);
  assert_memory_equal(&a->point[0].axis[2], &b->point[0].axis[2], sizeof a->point[0].axis[2]);
  assert_int_equal(a->nwarn, b->nwarn);
  fr_run_results_free(a), fr_run_results_free(b);
  free(s1), free(end), free(end2), free(end3);
  fr_run_free(r), fr_run_free(f);
  fr_case_free(c);
}

/* A flexible body (the modal state, its participation sums and samples) restored into a
 * fresh run of the case at t1 = 0.1 s: the end state and the modal participation equal the
 * uninterrupted run's. */
static void test_flexible_restore(void **state) {
  (void)state;
  const char *ov[] = {"duration=0.3", "output.plots=false", NULL};
  frCase *c = NULL;
  frError err;
  assert_int_equal(fr_case_load(FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml", ov, &c, &err),
                   FR_OK);
  frRun *r = fr_test_run(c, NULL), *f = fr_test_run(c, NULL);
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  while (fr_run_time(r) < 0.1 - 1e-9)
    assert_int_equal(fr_run_step(r, &err), FR_OK);
  size_t n1, ne, nf;
  double *s1 = fr_test_save(r, &n1);
  fr_test_to_end(r);
  double *end = fr_test_save(r, &ne);
  assert_int_equal(fr_run_state_restore(f, s1, n1, &err), FR_OK);
  fr_test_to_end(f);
  double *endf = fr_test_save(f, &nf);
  assert_int_equal(nf, ne);
  size_t d = fr_test_ndiff(end, endf, ne);
  printf("  flexible body: %zu of %zu doubles of the end state differ\n", d, ne);
  assert_int_equal(d, 0);
  frRunResults *a = NULL, *b = NULL;
  assert_int_equal(fr_run_results(r, &a, &err), FR_OK);
  assert_int_equal(fr_run_results(f, &b, &err), FR_OK);
  assert_true(a->flexible && a->nmode > 0 && a->nmode == b->nmode);
  assert_memory_equal(a->mode, b->mode, a->nmode * sizeof *a->mode);
  fr_run_results_free(a), fr_run_results_free(b);
  free(s1), free(end), free(endf);
  fr_run_free(r), fr_run_free(f);
  fr_case_free(c);
}

/* Arrays that are not the run's state are refused (FR_ERR_INPUT) and the run stays as it
 * was: a wrong length, a foreign array, a head whose size is not the array's, a step out of
 * range, a vehicle state with a value that is not finite. */
static void test_restore_refuses(void **state) {
  (void)state;
  frCase *c = fr_test_case();
  frError err;
  frRun *r = fr_test_run(c, NULL);
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  for (int i = 0; i < 10; i++)
    assert_int_equal(fr_run_step(r, &err), FR_OK);
  size_t n, m;
  double *s = fr_test_save(r, &n), *bad = malloc(n * sizeof *bad);
  for (int kind = 0; kind < 5; kind++) {
    memcpy(bad, s, n * sizeof *s);
    size_t len = n;
    if (kind == 0) len = n - 1;
    if (kind == 1) bad[0] = 1.0;
    if (kind == 2) bad[1] = (double)(n + 1); /* the size in its head */
    if (kind == 3) bad[4] = 1e9;             /* the step */
    if (kind == 4) bad[n - 1] = NAN;         /* the vehicle's last value */
    assert_int_equal(fr_run_state_restore(r, bad, len, &err), FR_ERR_INPUT);
    assert_non_null(strstr(err.msg, kind == 4 ? "finite" : "run state"));
    double *now = fr_test_save(r, &m);
    assert_int_equal(m, n);
    assert_memory_equal(now, s, n * sizeof *s);
    free(now);
  }
  free(s), free(bad);
  fr_run_free(r);
  fr_case_free(c);
}

/* A run that streams channels.csv is not restored: the file has its rows. */
static void test_restore_streaming_refused(void **state) {
  (void)state;
  const char *ov[] = {"duration=0.6", "output.plots=false", NULL};
  frCase *c = NULL;
  frError err;
  /* the stream's thread is the host's: the command line's */
  assert_int_equal(fr_app_case_load(SCN, ov, &c, &err), FR_OK);
  frRun *r = fr_test_run(c, NULL);
  assert_int_equal(fr_run_stream_channels(r, FR_BINARY_DIR "/tests/out_run_state_stream", &err),
                   FR_OK);
  size_t n;
  double *s = fr_test_save(r, &n);
  assert_int_equal(fr_run_state_restore(r, s, n, &err), FR_ERR_USAGE);
  assert_non_null(strstr(err.msg, "streams"));
  free(s);
  fr_run_free(r);
  fr_case_free(c);
}

/* fr_run_go with timings ends in the state the untimed run ends in: the library steps only
 * the run (the bare-step floor is the benchmark's). */
static void test_timed_run_ends_as_untimed(void **state) {
  (void)state;
  frCase *c = fr_test_case();
  frError err;
  frRunTimings tm;
  frRun *a = fr_test_run(c, NULL), *b = fr_test_run(c, &tm);
  assert_int_equal(fr_run_go(a, NULL, NULL, &err), FR_OK);
  assert_int_equal(fr_run_go(b, NULL, NULL, &err), FR_OK);
  assert_true(tm.steps > 0 && tm.wall_loop > 0.0);
  size_t na, nb;
  double *sa = fr_test_save(a, &na), *sb = fr_test_save(b, &nb);
  assert_int_equal(na, nb);
  size_t d = fr_test_ndiff(sa, sb, na);
  /* and in ODE: the chassis and the mounts where the untimed run left them */
  const dReal *pa = dBodyGetPosition(fr_vehicle_chassis(fr_run_vehicle(a)));
  const dReal *pb = dBodyGetPosition(fr_vehicle_chassis(fr_run_vehicle(b)));
  double dz = fabs(pb[2] - pa[2]);
  for (int m = 0; m < 4; m++) {
    double qa[3], qb[3], va[3], vb[3];
    assert_int_equal(fr_vehicle_body_point(fr_run_vehicle(a), m, qa, va), FR_OK);
    assert_int_equal(fr_vehicle_body_point(fr_run_vehicle(b), m, qb, vb), FR_OK);
    for (int k = 0; k < 3; k++)
      d += memcmp(&qa[k], &qb[k], sizeof *qa) != 0 || memcmp(&va[k], &vb[k], sizeof *va) != 0;
  }
  printf("  timed against untimed run: %zu differ (end state, mount points), chassis height "
         "%.3g m apart\n",
         d, dz);
  assert_int_equal(d, 0);
  assert_true(dz == 0.0);
  free(sa), free(sb);
  fr_run_free(a), fr_run_free(b);
  fr_case_free(c);
}

static int fr_setup(void **state) {
  (void)state;
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  return 0;
}

static int fr_teardown(void **state) {
  (void)state;
  dCloseODE();
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_restore_continues_bit_for_bit),
      cmocka_unit_test(test_flexible_restore),
      cmocka_unit_test(test_restore_refuses),
      cmocka_unit_test(test_restore_streaming_refused),
      cmocka_unit_test(test_timed_run_ends_as_untimed),
  };
  return cmocka_run_group_tests(tests, fr_setup, fr_teardown);
}
