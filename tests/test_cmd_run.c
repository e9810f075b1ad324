/* End-to-end tests of tools/cli/cmd_run.c through the flexride binary: a run writes its files
 * and prints the metrics table (nothing with --quiet); bad input (scenario keys, a negative
 * mass, a missing hard point, a corner that does not assemble) exits 2 with its
 * file:line:col message and writes nothing; usage errors exit 2; a step far beyond stability
 * exits 1 naming the element and the time; 1/3400 s still runs, 1/3000 s, 0.4 ms and 0.5 ms
 * fail in the settle naming the body; a settle cut short or too loose fails on its velocity
 * or force residual; a failed run writes the channels and a summary with status "failed";
 * wheel lift-off, static stop gaps, stop contact and obstacles outside the record warn once
 * each in stderr and summary.json. */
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

#include "cli_test.h"

#define BIN FR_BINARY_DIR "/tools/flexride"
#define SCN FR_SOURCE_DIR "/scenarios/impulse_40kph.yaml"
#define OUT FR_BINARY_DIR "/tests/cmd_run_"

static void fr_file_has(const char *dir, const char *name, const char *const *needles);

static int fr_exists(const char *path) {
  struct stat s;
  return stat(path, &s) == 0;
}

static void test_run_ok(void **state) {
  (void)state;
  static char out[65536];
  system("rm -rf " OUT "ok " OUT "quiet");
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "ok --set duration=0.5", out, sizeof out),
                   0);
  assert_non_null(strstr(out, "driver_seat"));
  assert_non_null(strstr(out, "rmsi_peak"));
  const char *files[] = {"channels.csv", "spectra.csv", "summary.json"};
  for (int i = 0; i < 3; i++) {
    char p[1024];
    snprintf(p, sizeof p, "%sok/%s", OUT, files[i]);
    assert_true(fr_exists(p));
  }
  assert_int_equal(fr_sh(BIN " run " SCN " --quiet --out " OUT
                             "quiet --set duration=0.5 --set output.plots=false",
                         out, sizeof out),
                   0);
  assert_string_equal(out, "");
}

static void test_bad_input(void **state) {
  (void)state;
  static char out[65536];
  system("rm -rf " OUT "bad");
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "bad --set speed=-5", out, sizeof out), 2);
  assert_non_null(strstr(out, "--set:1:"));
  assert_non_null(strstr(out, "speed: expected"));
  assert_int_equal(
      fr_sh(BIN " run " SCN " --out " OUT "bad --set road.1.widht=0.01", out, sizeof out), 2);
  assert_non_null(strstr(out, "did you mean 'width'"));
  assert_int_equal(fr_sh(BIN " run " SCN " --out " OUT "bad --set vehicle=../vehicles/none.yaml",
                         out, sizeof out),
                   2);
  assert_false(fr_exists(OUT "bad"));
  /* without --out the outputs go to out/<scenario name>/ under the working folder */
  assert_int_equal(fr_sh("rm -rf " OUT "dflt && mkdir -p " OUT "dflt && cd " OUT "dflt && " BIN
                         " run " SCN " --quiet --set duration=0.1",
                         out, sizeof out),
                   0);
  assert_true(fr_exists(OUT "dflt/out/impulse_40kph/summary.json"));
  assert_int_equal(fr_sh(BIN " run --bogus " SCN " --out x", out, sizeof out), 2);
}

/* Without gnuplot the run still succeeds; each skipped plot is a warning in stderr (with
 * --quiet too) and in summary.json, naming the final path (not the staging folder). */
static void test_plot_warning(void **state) {
  (void)state;
  static char out[65536];
  assert_int_equal(fr_sh("rm -rf " OUT "noplot && PATH=/nonexistent " BIN " run " SCN
                         " -q --out " OUT "noplot --set duration=0.5",
                         out, sizeof out),
                   0);
  assert_non_null(strstr(out, "warning: " OUT "noplot/seat_accelerations.png: plot skipped"));
  assert_non_null(strstr(out, "warning: " OUT "noplot/knuckle_spectra.png: plot skipped"));
  const char *sum[] = {OUT "noplot/knuckle_spectra.png: plot skipped", NULL};
  fr_file_has(OUT "noplot", "summary.json", sum);
}

/* solver.run_in and solver.settle_max have stated upper bounds (60 s, 600 s), refused at the
 * value's file:line:col before any work, nothing written (a run_in of 1e6 s, 4e9 steps, was
 * accepted). */
static void test_solver_bounds(void **state) {
  (void)state;
  static char out[65536];
  const char *yaml = OUT "bounds.yaml";
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "sed -e 's|\\.\\./vehicles|%s/vehicles|' -e 's|^  dt: 0.00025 .*|  dt: 0.00025\\n"
           "  run_in: 60.5\\n  settle_max: 601|' %s > %s",
           FR_SOURCE_DIR, SCN, yaml);
  assert_int_equal(system(cmd), 0);
  system("rm -rf " OUT "bounds");
  assert_int_equal(fr_sh(BIN " run " OUT "bounds.yaml --out " OUT "bounds", out, sizeof out), 2);
  assert_non_null(strstr(out, "bounds.yaml:12:15: solver.settle_max: expected a number in (0, "
                              "600], found 601"));
  assert_false(fr_exists(OUT "bounds"));
  assert_int_equal(fr_sh(BIN " run " OUT "bounds.yaml --out " OUT
                             "bounds --set solver.settle_max=600",
                         out, sizeof out),
                   2);
  assert_non_null(strstr(out, "bounds.yaml:11:11: solver.run_in: expected a number in [0, 60], "
                              "found 60.5"));
  assert_false(fr_exists(OUT "bounds"));
  assert_int_equal(
      fr_sh(BIN " run " SCN " --out " OUT "bounds --set solver.run_in=1e6", out, sizeof out), 2);
  assert_non_null(strstr(out, "--set:1:15: solver.run_in: expected a number in [0, 60], found"));
  assert_false(fr_exists(OUT "bounds"));
}

/* A copy of the sedan and the bump-bar scenario under OUT "badveh", its vehicle and front
 * corner files edited by the sed expressions. */
static void fr_vehicle_copy(const char *sed_vehicle, const char *sed_front) {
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
}

/* A scenario on an edited copy of the sedan: the run exits 2 with the file:line:col message
 * and writes nothing. */
static void fr_bad_vehicle(const char *sed_vehicle, const char *sed_front, const char *a,
                           const char *b) {
  static char out[65536];
  char cmd[4096];
  const char *d = OUT "badveh";
  fr_vehicle_copy(sed_vehicle, sed_front);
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

/* The file under the output folder contains every needle. */
static void fr_file_has(const char *dir, const char *name, const char *const *needles) {
  char p[1024];
  static char buf[1 << 20];
  snprintf(p, sizeof p, "%s/%s", dir, name);
  FILE *f = fopen(p, "rb");
  assert_non_null(f);
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  buf[n] = 0;
  fclose(f);
  for (size_t i = 0; needles[i]; i++) {
    if (!strstr(buf, needles[i])) printf("  %s: no '%s'\n", name, needles[i]);
    assert_non_null(strstr(buf, needles[i]));
  }
}

/* Occurrences of needle in s. */
static int fr_count(const char *s, const char *needle) {
  int n = 0;
  for (const char *p = strstr(s, needle); p; p = strstr(p + 1, needle))
    n++;
  return n;
}

/* A failed run exits 1 with the message, and writes channels.csv (the rows so far) and a
 * summary.json with status "failed" and the error. */
static void fr_run_fails(const char *name, const char *args, const char *a, const char *b) {
  static char out[65536];
  char cmd[4096], dir[1024];
  snprintf(dir, sizeof dir, OUT "%s", name);
  snprintf(cmd, sizeof cmd,
           "rm -rf %s && " BIN " run " FR_SOURCE_DIR
           "/scenarios/bump_bar_40kph.yaml -q --set output.plots=false --out %s %s",
           dir, dir, args);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 1);
  printf("  %s", out);
  assert_non_null(strstr(out, a));
  assert_non_null(strstr(out, b));
  const char *sum[] = {"\"status\": \"failed\"", "\"error\": \"", a, b, "\"static\"", NULL};
  fr_file_has(dir, "summary.json", sum);
  const char *ch[] = {"time[s],", NULL};
  fr_file_has(dir, "channels.csv", ch);
}

static void test_divergence(void **state) {
  (void)state;
  /* 1/700 s runs (the lower arms' rocking on their pivot bushings is taken implicitly,
     src/sim/sim_suspension.c; the strut rod near its explicit bound is warned); from 1/650 s
     the strut rod (3 kg) on its damper and top mount, explicit, rings at the step's Nyquist
     rate: at 1/550 s the run-in's quiet test fails naming it and a step that works; at 1/500
     s from the static equilibrium the run-in fails on the monitors' bound, the dynamic settle
     diverges, each naming a rear rod (left or right: the car is symmetric, rounding picks);
     a step beyond 1/500 s leaves no output.rate of at least 500 Hz that divides it */
  static char out[65536];
  assert_int_equal(fr_sh(BIN " run " SCN " -q --out " OUT
                             "wide --set solver.dt=0.0014285714285714286 --set output.rate=700 "
                             "--set duration=0.5 --set output.plots=false",
                         out, sizeof out),
                   0);
  assert_non_null(strstr(out, "near the explicit step's stability bound of the FL strut rod"));
  fr_run_fails("dt550", "--set solver.dt=0.0018181818181818182 --set output.rate=550",
               "solver.dt = 0.00181818 s is too large: in the run-in on the flat road",
               "FL strut rod on its top mount, spring and damper (along the strut) (123 % of it): "
               "use a step of at most 0.000909091 s");
  /* each names the element and the time, then the likely cause and a step that works */
  fr_run_fails("dt500", "--set solver.dt=0.002 --set output.rate=500", "RL strut rod moves at ",
               "relative to the chassis at t = -0.962000 s, beyond the 20 m/s bound; the step "
               "solver.dt = 0.002 s may be too large for the stiffest element: try solver.dt = "
               "0.00025 (the default is 0.00025 s)");
  fr_run_fails("dt500d",
               "--set solver.dt=0.002 --set output.rate=500 --set solver.settle_max=3 --set "
               "solver.settle=dynamic",
               "settling at rest: ",
               " strut rod diverged at t = 0.034000 s; the step solver.dt = 0.002 s may be too "
               "large");
  assert_int_equal(fr_sh(BIN " run " SCN " -q --out " OUT
                             "dt100 --set solver.dt=0.01 --set output.rate=100",
                         out, sizeof out),
                   2);
  assert_non_null(strstr(out, "output.rate: expected a rate of at least 500 Hz"));
}

/* The dynamic settle's velocity criterion and its force balance. */
static void test_settle_residual(void **state) {
  (void)state;
  fr_run_fails("short", "--set solver.settle_max=0.2 --set solver.settle=dynamic",
               "not settled within 0.2 s: ", "(solver.settle_tol 0.0001 for 0.1 s)");
  fr_run_fails("loose", "--set solver.settle_tol=1 --set solver.settle=dynamic",
               "no static equilibrium after 0.5002 s: the wheel loads sum to 15871.2 N against the "
               "weight 15944 N",
               "(-0.457 %, tolerance 0.1 %)");
}

/* A rough road under the wheels at rest (class H from x = 0, the settle's ground not level):
 * the settle fails, exit 1, the message names the feature and a start that works, and the
 * failed run still writes channels.csv and summary.json with the error ("no static
 * equilibrium after 0 s" before, with no cause). */
static void test_settle_on_rough_road(void **state) {
  (void)state;
  static char out[65536];
  const char *d = OUT "rough";
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "rm -rf %s && " BIN " run " SCN " -q --set output.plots=false --set duration=0.2 "
           "--set 'road.1={type: iso8608, class: H}' --out %s",
           d, d);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 1);
  printf("  %s", out);
  assert_non_null(strstr(out, "settling at rest: no static equilibrium from the static solve: "));
  assert_non_null(strstr(out, "; the FL wheel stands on road.1 (iso8608) at x = "));
  assert_non_null(strstr(out, "start the feature ahead of the front wheels (road.1.x > 1 m"));
  const char *sum[] = {"\"status\": \"failed\"", "\"error\": \"settling at rest: ", NULL};
  fr_file_has(d, "summary.json", sum);
  const char *ch[] = {"time[s],", NULL};
  fr_file_has(d, "channels.csv", ch);
  /* the start it names works */
  snprintf(cmd, sizeof cmd,
           "rm -rf %s && " BIN " run " SCN " -q --set output.plots=false --set duration=0.2 "
           "--set 'road.1={type: iso8608, class: H, x: 1.01}' --out %s",
           d, d);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 0);
}

/* Values far off refused before the static solve (exit 2, nothing written) at their key with
 * a value that works, where the solve named a joint that does not close (or the run rested
 * on its bump stops): a chassis of 1e30 kg (as of 1e6 kg: every corner alike, so the mass), of 1
 * kg, a front spring of 1 N/m, a preload of 1 MN, a tire of 1 N/m; each value named works. */
static void test_implausible_vehicle(void **state) {
  (void)state;
  fr_bad_vehicle("s/mass: 1442.1 /mass: 1e30 /", "", "sedan.yaml:7:9: vehicle.chassis.mass: ",
                 "expected a chassis mass the springs hold above their bump stops, at most about "
                 "2175 kg, found 1e+30 kg");
  fr_bad_vehicle("s/mass: 1442.1 /mass: 1 /", "",
                 "sedan.yaml:7:9: vehicle.chassis.mass: ", "at least about 568.4 kg, found 1 kg");
  fr_bad_vehicle("", "s/rate: 29770 /rate: 1 /",
                 "macpherson_front.yaml:31:9: vehicle.front.spring.rate: corner FL: the spring "
                 "pushes 0.1808 N at its bump stop",
                 "expected a rate of at least 1.967e+04 N/m, found 1");
  fr_bad_vehicle("", "s/preload: 0.0 /preload: 1e6 /",
                 "macpherson_front.yaml:33:12: vehicle.front.spring.preload: corner FL: ",
                 "expected a preload of at most 2342 N, found 1e+06");
  fr_bad_vehicle("", "s/vertical_stiffness: 310500 /vertical_stiffness: 1 /",
                 "vehicle.front.tire.vertical_stiffness: corner FL: a static load of about 4043 N",
                 "expected a stiffness of at least 8.461e+04 N/m, found 1");
  static char out[65536];
  static const char *const works[] = {
      "vehicle.chassis.mass=2170", "vehicle.chassis.mass=570", "vehicle.front.spring.rate=19700",
      "vehicle.front.spring.preload=2340", "vehicle.front.tire.vertical_stiffness=84700"};
  for (size_t i = 0; i < sizeof works / sizeof works[0]; i++) {
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "rm -rf " OUT "works && " BIN " run " SCN " -q --set output.plots=false --set "
             "duration=0.1 --set output.rate=500 --set %s --out " OUT "works",
             works[i]);
    int rc = fr_sh(cmd, out, sizeof out);
    if (rc != 0) fail_msg("%s: exit %d: %s", works[i], rc, out);
  }
}

/* Wheel lift-off over a 20 mm bar: one warning per corner (not per step) in stderr, with
 * --quiet too, and summary.json. */
static void test_monitor_liftoff(void **state) {
  (void)state;
  static char out[65536];
  assert_int_equal(fr_sh("rm -rf " OUT "lift && " BIN " run " FR_SOURCE_DIR
                         "/scenarios/bump_bar_40kph.yaml --quiet --out " OUT
                         "lift --set road.1.height=0.02 --set duration=1 --set output.rate=500 "
                         "--set output.plots=false",
                         out, sizeof out),
                   0);
  assert_int_equal(fr_count(out, "warning: FL wheel lift-off (tire Fz = 0) from t = 0.36"), 1);
  assert_int_equal(fr_count(out, "warning: RR wheel lift-off (tire Fz = 0) from t = 0.60"), 1);
  assert_int_equal(fr_count(out, "wheel lift-off"), 4);
  const char *sum[] = {"\"status\": \"ok\"", "FL wheel lift-off (tire Fz = 0) from t = 0.36",
                       "RL wheel lift-off", NULL};
  fr_file_has(OUT "lift", "summary.json", sum);
}

/* Scenario sanity: the bar not reached at 10 km/h, passed during the run-in from x 14 m. */
static void test_scenario_events(void **state) {
  (void)state;
  static char out[65536];
  assert_int_equal(
      fr_sh(BIN
            " run " FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml --out " OUT
            "slow --set speed=10 --set duration=0.5 --set output.rate=500 --set output.plots=false",
            out, sizeof out),
      0);
  assert_non_null(strstr(out, "warning: road.1 (bar) at x = 15 m is not reached within the record: "
                              "the front axle is at x = 4.16667 m when recording ends"));
  const char *sum[] = {"road.1 (bar) at x = 15 m is not reached within the record", NULL};
  fr_file_has(OUT "slow", "summary.json", sum);
  assert_int_equal(
      fr_sh(
          BIN
          " run " FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml --out " OUT
          "late --set x_start=14 --set duration=0.2 --set output.rate=500 --set output.plots=false",
          out, sizeof out),
      0);
  assert_non_null(strstr(out, "warning: road.1 (bar) at x = 15 m is passed during the run-in"));
}

/* A softer rear spring: the rear struts rest 1.2 mm from their bump stops (a static
 * warning) and ride on them over the bar (one warning per corner). */
static void test_monitor_stops(void **state) {
  (void)state;
  static char out[65536];
  const char *d = OUT "soft";
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "rm -rf %s && mkdir -p %s/vehicles/corners %s/scenarios && "
           "cp " FR_SOURCE_DIR "/vehicles/sedan.yaml %s/vehicles/ && "
           "cp " FR_SOURCE_DIR "/vehicles/corners/macpherson_front.yaml %s/vehicles/corners/ && "
           "sed 's/^  rate: 28000 /  rate: 19000 /' " FR_SOURCE_DIR
           "/vehicles/corners/strut_rear.yaml > "
           "%s/vehicles/corners/strut_rear.yaml && "
           "cp " FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml %s/scenarios/ && " BIN
           " run %s/scenarios/bump_bar_40kph.yaml --out %s/out --set duration=1 "
           "--set output.rate=500 --set output.plots=false",
           d, d, d, d, d, d, d, d, d);
  assert_int_equal(fr_sh(cmd, out, sizeof out), 0);
  /* free-rolling wheels at rest (the static equilibrium): 60.2 mm of compression; the dynamic
     settle, whose damped wheel spin holds the contacts like brakes, stops at 58.8 mm */
  assert_non_null(strstr(out, "warning: RL strut at static 0.2 mm into its bump stop"));
  assert_non_null(strstr(out, "warning: RR strut at static 0.2 mm into its bump stop"));
  assert_int_equal(fr_count(out, "RL on its bump stop"), 1);
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/out", d);
  const char *sum[] = {"RL strut at static 0.2 mm into its bump stop", "RR on its bump stop", NULL};
  fr_file_has(dir, "summary.json", sum);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_run_ok),
      cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_solver_bounds),
      cmocka_unit_test(test_plot_warning),
      cmocka_unit_test(test_bad_vehicle),
      cmocka_unit_test(test_divergence),
      cmocka_unit_test(test_settle_residual),
      cmocka_unit_test(test_settle_on_rough_road),
      cmocka_unit_test(test_implausible_vehicle),
      cmocka_unit_test(test_monitor_liftoff),
      cmocka_unit_test(test_scenario_events),
      cmocka_unit_test(test_monitor_stops),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
