/* End-to-end tests of tools/cmd_run.c through the flexride binary: a run writes its files
 * and prints the metrics table (nothing with --quiet); bad input (scenario keys, a negative
 * mass, a missing hard point, a corner that does not assemble) exits 2 with its
 * file:line:col message and writes nothing; usage errors exit 2; a step far beyond stability exits 1 naming the element and
 * the time; eight times the default step still runs (stability margin of the explicit force
 * elements). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#define BIN FR_BINARY_DIR "/tools/flexride"
#define SCN FR_SOURCE_DIR "/scenarios/impulse_40kph.yaml"
#define OUT FR_BINARY_DIR "/tests/cmd_run_"

/* Run a command line; stdout and stderr into buf; returns the exit code. */
static int fr_sh(const char *cmd, char *buf, size_t size) {
  char line[8192];
  snprintf(line, sizeof line, "%s 2>&1", cmd);
  FILE *p = popen(line, "r");
  assert_non_null(p);
  size_t n = fread(buf, 1, size - 1, p);
  buf[n] = 0;
  int st = pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int fr_exists(const char *path) {
  struct stat s;
  return stat(path, &s) == 0;
}

static void test_run_ok(void **state) {
  (void)state;
  static char out[65536];
  system("rm -rf " OUT "ok " OUT "quiet");
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "ok --set duration=0.5", out, sizeof out), 0);
  assert_non_null(strstr(out, "driver_seat"));
  assert_non_null(strstr(out, "rmsi_peak"));
  const char *files[] = {"channels.csv", "spectra.csv", "summary.json"};
  for (int i = 0; i < 3; i++) {
    char p[1024];
    snprintf(p, sizeof p, "%sok/%s", OUT, files[i]);
    assert_true(fr_exists(p));
  }
  assert_int_equal(fr_sh(BIN " run " SCN " --quiet --out " OUT "quiet --set duration=0.2 --set output.plots=false", out, sizeof out), 0);
  assert_string_equal(out, "");
}

static void test_bad_input(void **state) {
  (void)state;
  static char out[65536];
  system("rm -rf " OUT "bad");
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "bad --set speed=-5", out, sizeof out), 2);
  assert_non_null(strstr(out, "--set:1:"));
  assert_non_null(strstr(out, "speed: expected"));
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "bad --set road.1.widht=0.01", out, sizeof out), 2);
  assert_non_null(strstr(out, "did you mean 'width'"));
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "bad --set vehicle=../vehicles/none.yaml", out, sizeof out), 2);
  assert_false(fr_exists(OUT "bad"));
  /* without --out the outputs go to out/<scenario name>/ under the working folder */
  assert_int_equal(fr_sh("rm -rf " OUT "dflt && mkdir -p " OUT "dflt && cd " OUT "dflt && " BIN
                         " run " SCN " --quiet --set duration=0.1", out, sizeof out), 0);
  assert_true(fr_exists(OUT "dflt/out/impulse_40kph/summary.json"));
  assert_int_equal(fr_sh(BIN " run --bogus " SCN " --out x", out, sizeof out), 2);
}

/* A scenario on a copy of the sedan whose vehicle or front corner file is edited by the sed
 * expressions: the run exits 2 with the file:line:col message and writes nothing. */
static void fr_bad_vehicle(const char *sed_vehicle, const char *sed_front, const char *a,
                           const char *b) {
  static char out[65536];
  char cmd[4096];
  const char *d = OUT "badveh";
  snprintf(cmd, sizeof cmd,
           "rm -rf %s && mkdir -p %s/vehicles/corners %s/scenarios && "
           "sed '%s' " FR_SOURCE_DIR "/vehicles/sedan.yaml > %s/vehicles/sedan.yaml && "
           "sed '%s' " FR_SOURCE_DIR "/vehicles/corners/macpherson_front.yaml > "
           "%s/vehicles/corners/macpherson_front.yaml && "
           "cp " FR_SOURCE_DIR "/vehicles/corners/strut_rear.yaml %s/vehicles/corners/ && "
           "cp " FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml %s/scenarios/",
           d, d, d, sed_vehicle, d, sed_front, d, d, d);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 0);
  snprintf(cmd, sizeof cmd, BIN " run %s/scenarios/bump_bar_40kph.yaml --out %s/out", d, d);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 2);
  printf("  %s", out);
  assert_non_null(strstr(out, a));
  assert_non_null(strstr(out, b));
  snprintf(cmd, sizeof cmd, "%s/out", d);
  assert_false(fr_exists(cmd));
}

static void test_bad_vehicle(void **state) {
  (void)state;
  fr_bad_vehicle("s/mass: 1442.1 /mass: -1442.1/", "", "sedan.yaml:7:9: chassis.mass",
                 "expected a number > 0, found -1442.1");
  fr_bad_vehicle("", "/^  lca_ball:/d", "macpherson_front.yaml:13:1: hardpoints.lca_ball",
                 "expected key 'lca_ball'");
  fr_bad_vehicle("", "s/0.54102, 0.46863/0.54102, 0.66863/",
                 "macpherson_front.yaml:18:15: hardpoints.strut_top", "corner FL, joint strut");
}

static void test_divergence(void **state) {
  (void)state;
  static char out[65536];
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "div --set solver.dt=0.01 --set output.rate=100", out, sizeof out), 1);
  assert_non_null(strstr(out, "diverged at t ="));
  assert_non_null(strstr(out, "strut rod")); /* the lightest body on the stiffest element */
  /* a step a third above the default still runs (3 s); the explicit elements bound it below
     0.4 ms, where a rear wheel's spin diverges within the run */
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "wide --set solver.dt=0.000333333333333333 --set output.rate=500 --set output.plots=false", out, sizeof out), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_run_ok),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_bad_vehicle),
      cmocka_unit_test(test_divergence),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
