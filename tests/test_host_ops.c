/* Tests of the host operations (flexride/host.h frHostOps, fr_case_load_with): without them a
 * run's files are complete but for the plots (each a warning naming the missing renderer) and
 * channels.csv cannot stream; with a counting host the library asks it for every thread and
 * every plot, and the streamed channels.csv is the file written afterwards, byte for byte. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <ode/ode.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/run.h"

#define SCN FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml"
#define TMP FR_BINARY_DIR "/test_host_ops_tmp"

typedef struct hostCount {
  int threads, joins, plots;
} hostCount;

static int count_start(void **th, void *(*fn)(void *), void *arg, void *user) {
  hostCount *c = user;
  pthread_t *t = malloc(sizeof *t);
  if (!t || pthread_create(t, NULL, fn, arg) != 0) {
    free(t);
    return 1;
  }
  __atomic_add_fetch(&c->threads, 1, __ATOMIC_SEQ_CST);
  *th = t;
  return 0;
}

static void count_join(void *th, void *user) {
  hostCount *c = user;
  pthread_join(*(pthread_t *)th, NULL);
  free(th);
  __atomic_add_fetch(&c->joins, 1, __ATOMIC_SEQ_CST);
}

/* A renderer that renders nothing: counts, and says so. */
static frStatus count_plot(const struct frPlot *p, void *user, frError *err) {
  (void)p;
  hostCount *c = user;
  __atomic_add_fetch(&c->plots, 1, __ATOMIC_SEQ_CST);
  return fr_error_set(err, FR_ERR_IO, "counted plot");
}

static const char *const fr_ov[] = {"duration=0.3", "output.plots=true", NULL};

/* Load, run and write into TMP/name with host (may be NULL); stream: channels.csv as it steps. */
static void run_into(const char *name, const frHostOps *host, int stream, char *summary,
                     size_t size) {
  char dir[1024], path[1100];
  snprintf(dir, sizeof dir, "%s/%s", TMP, name);
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_case_load_with(SCN, fr_ov, host, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  if (stream) assert_int_equal(fr_run_stream_channels(r, dir, &err), FR_OK);
  assert_int_equal(fr_run_go(r, NULL, NULL, &err), FR_OK);
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_int_equal(fr_run_results_write(c, res, dir, &err), FR_OK);
  fr_run_results_free(res);
  fr_run_free(r);
  fr_case_free(c);
  snprintf(path, sizeof path, "%s/summary.json", dir);
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  size_t n = fread(summary, 1, size - 1, fp);
  summary[n] = '\0';
  fclose(fp);
}

static int same_file(const char *a, const char *b) {
  char cmd[2300];
  snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", a, b);
  return system(cmd) == 0;
}

static void test_no_host(void **state) {
  (void)state;
  static char sum[1 << 20];
  frCase *c = NULL;
  frRun *r = NULL;
  frError err;
  assert_int_equal(fr_case_load_with(SCN, fr_ov, NULL, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  /* no thread of the host's: no stream, and the message says why */
  assert_int_equal(fr_run_stream_channels(r, TMP "/none", &err), FR_ERR_USAGE);
  assert_non_null(strstr(err.msg, "thread_start"));
  fr_run_free(r);
  fr_case_free(c);
  run_into("none", NULL, 0, sum, sizeof sum);
  assert_non_null(strstr(sum, "seat_accelerations.png: plot skipped: no plot renderer"));
  assert_non_null(strstr(sum, "knuckle_spectra.png: plot skipped: no plot renderer"));
  assert_int_equal(access(TMP "/none/channels.csv", R_OK), 0);
  assert_int_equal(access(TMP "/none/spectra.csv", R_OK), 0);
  assert_int_not_equal(access(TMP "/none/seat_accelerations.png", F_OK), 0);
}

static void test_counting_host(void **state) {
  (void)state;
  static char sum[1 << 20];
  hostCount n = {0, 0, 0};
  frHostOps host = {
      .thread_start = count_start, .thread_join = count_join, .plot = count_plot, .user = &n};
  run_into("counted", &host, 1, sum, sizeof sum);
  /* the road's second track, the channels.csv writer, the knuckle plot: each a host thread */
  assert_int_equal(n.threads, 3);
  assert_int_equal(n.joins, 3);
  assert_int_equal(n.plots, 2); /* the seat and the knuckle plots, each by the host */
  assert_non_null(strstr(sum, "\"counted plot\"")); /* its message, a warning */
  assert_null(strstr(sum, "no plot renderer"));
  /* the streamed file is the one written afterwards without a host */
  run_into("plain", NULL, 0, sum, sizeof sum);
  assert_true(same_file(TMP "/counted/channels.csv", TMP "/plain/channels.csv"));
}

static int setup(void **state) {
  (void)state;
  dInitODE2(0);
  return system("rm -rf '" TMP "' && mkdir -p '" TMP "'") == 0 ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  dCloseODE();
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_no_host),
      cmocka_unit_test(test_counting_host),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
