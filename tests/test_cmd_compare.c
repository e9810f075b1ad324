/* Tests of flexride compare (tools/cli/cmd_compare.c, cmd_compare_out.c): end to end through the
 * binary on the bundled comparison scenario (a short record): compare.csv's header and rows,
 * each diff_pct 100 (f - r) / r of the two runs' own summary.json metrics, the rigid run the
 * same bit for bit as flexride run with body.type=rigid (run at once with the flexible one),
 * the runs' settings and the overlay PNGs; bad input (a vehicle without body section, a bad
 * --set, usage) exits 2 and writes nothing; a failed run exits 1 with what exists written.
 * The difference of a rigid 0, or of one below the noise floor (1 % of its metric's largest
 * value), is empty in compare.csv and marked not significant (unit test of the writer). */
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
#include <sys/stat.h>
#include <sys/wait.h>

#include "cli_test.h"

#include "cmd_compare.h"

#define BIN FR_BINARY_DIR "/tools/flexride"
#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define OUT FR_BINARY_DIR "/tests/cmd_compare_"
/* a short record keeps the test lean (the body's modes are solved at load all the same) */
#define SETS " --set duration=0.5"

static int fr_exists(const char *path) {
  struct stat s;
  return stat(path, &s) == 0;
}

static json_t *fr_json(const char *path) {
  json_error_t e;
  json_t *j = json_load_file(path, 0, &e);
  if (!j) fprintf(stderr, "%s: %s\n", path, e.text);
  assert_non_null(j);
  return j;
}

/* The value of (point, dir, metric) in a run's summary.json: points, or knuckles
 * ("FL_knuckle", "z", "peak" -> knuckles.FL.peak_az). */
static double fr_metric(const json_t *sum, const char *point, const char *dir, const char *metric) {
  const json_t *v;
  const char *k = strstr(point, "_knuckle");
  if (k) {
    char corner[8], key[16];
    snprintf(corner, sizeof corner, "%.*s", (int)(k - point), point);
    snprintf(key, sizeof key, "peak_a%s", dir);
    v = json_object_get(json_object_get(json_object_get(sum, "knuckles"), corner), key);
  } else {
    v = json_object_get(
        json_object_get(json_object_get(json_object_get(sum, "points"), point), dir), metric);
  }
  if (!v) fprintf(stderr, "no %s %s %s in the run's summary\n", point, dir, metric);
  assert_non_null(v);
  return json_number_value(v);
}

static void fr_same(double a, double b, const char *what, const char *point, const char *dir,
                    const char *metric) {
  if (memcmp(&a, &b, sizeof a) != 0)
    fail_msg("%s %s %s %s: %.17g != %.17g", what, point, dir, metric, a, b);
}

/* One compare.csv row against the runs' summaries and the comparison's summary.json; floor:
 * the noise floor of its metric, 1 % of its largest value (a rigid value below it has no
 * difference: empty, significant 0, null). Returns significant. */
static int fr_check_row(char *line, json_t *const run[2], const json_t *cmp, double floor) {
  char *f[7];
  size_t n = 0;
  f[n++] = line;
  for (char *c = line; *c && n < 7; c++)
    if (*c == ',') *c = '\0', f[n++] = c + 1;
  assert_int_equal(n, 7);
  f[6][strcspn(f[6], "\n")] = '\0';
  double r = strtod(f[3], NULL), x = strtod(f[4], NULL);
  fr_same(r, fr_metric(run[0], f[0], f[1], f[2]), "rigid", f[0], f[1], f[2]);
  fr_same(x, fr_metric(run[1], f[0], f[1], f[2]), "flexible", f[0], f[1], f[2]);
  const json_t *d = json_object_get(
      json_object_get(json_object_get(json_object_get(cmp, "diff_pct"), f[0]), f[1]), f[2]);
  const json_t *fl = json_object_get(json_object_get(cmp, "diff_noise_floor"), f[2]);
  fr_same(json_number_value(fl), floor, "noise floor", f[0], f[1], f[2]);
  assert_non_null(d);
  if (r == 0.0 || fabs(r) < floor) {
    assert_string_equal(f[5], "");
    assert_string_equal(f[6], "0");
    assert_true(json_is_null(d));
    return 0;
  }
  assert_string_equal(f[6], "1");
  double want = 100 * (x - r) / r;
  fr_same(strtod(f[5], NULL), want, "diff_pct", f[0], f[1], f[2]);
  fr_same(json_number_value(d), want, "summary diff_pct", f[0], f[1], f[2]);
  const json_t *rj = json_object_get(
      json_object_get(json_object_get(json_object_get(cmp, "rigid"), f[0]), f[1]), f[2]);
  fr_same(json_number_value(rj), r, "summary rigid", f[0], f[1], f[2]);
  return 1;
}

/* The largest |rigid|, |flexible| of metric over the rows, times 0.01. */
static double fr_floor(char lines[][256], size_t n, const char *metric) {
  double top = 0;
  for (size_t i = 0; i < n; i++) {
    char p[64], d[8], m[32];
    double r, x;
    if (sscanf(lines[i], "%63[^,],%7[^,],%31[^,],%lf,%lf", p, d, m, &r, &x) == 5 &&
        !strcmp(m, metric))
      top = fmax(top, fmax(fabs(r), fabs(x)));
  }
  return 0.01 * top;
}

/* compare.csv: its header, a row per point, direction and metric (and knuckle), each equal to
 * the runs' own metrics; the points' lateral values of the symmetric run (rigid: 0.02-0.08 %
 * of the largest of their metric, a ratio of noise before: +1216 %) have no difference, their
 * vertical ones all have one (of the knuckles' lateral peaks, under 1 % in this short record,
 * some may fall below the floor too). */
static void fr_check_csv(json_t *const run[2], const json_t *cmp) {
  FILE *fp = fopen(OUT "ok/compare.csv", "r");
  assert_non_null(fp);
  static char lines[128][256];
  char line[1024];
  assert_non_null(fgets(line, sizeof line, fp));
  assert_string_equal(line, "point,dir,metric,rigid[m/s^2; vdv m/s^1.75],flexible[m/s^2; vdv "
                            "m/s^1.75],diff[%],significant[-]\n");
  size_t rows = 0;
  while (rows < 128 && fgets(lines[rows], sizeof lines[rows], fp))
    rows++;
  fclose(fp);
  size_t nsig = 0;
  for (size_t i = 0; i < rows; i++) {
    char m[32];
    assert_int_equal(sscanf(lines[i], "%*[^,],%*[^,],%31[^,]", m), 1);
    double floor = fr_floor(lines, rows, m);
    int seat = !strstr(lines[i], "_knuckle"), lateral = seat && strstr(lines[i], ",y,");
    int vertical = seat && strstr(lines[i], ",z,");
    strcpy(line, lines[i]);
    int sig = fr_check_row(line, run, cmp, floor);
    if ((lateral && sig) || (vertical && !sig)) fail_msg("significant %d: %s", sig, lines[i]);
    nsig += (size_t)sig;
  }
  size_t npoint = json_object_size(json_object_get(run[0], "points"));
  assert_int_equal(npoint, 4);
  assert_int_equal(rows, npoint * 3 * 4 + 4 * 3);
  assert_true(nsig >= rows - npoint * 4 - 4 && nsig <= rows - npoint * 4);
}

/* The runs' settings in the comparison's summary: their own status, versions, inputs. */
static void fr_check_settings(json_t *const run[2], const json_t *cmp) {
  static const char *const label[2] = {"rigid", "flexible"};
  assert_string_equal(json_string_value(json_object_get(cmp, "status")), "ok");
  for (int i = 0; i < 2; i++) {
    const json_t *s = json_object_get(json_object_get(cmp, "runs"), label[i]);
    assert_non_null(s);
    assert_true(json_equal(json_object_get(s, "inputs"), json_object_get(run[i], "inputs")));
    assert_string_equal(json_string_value(json_object_get(s, "status")), "ok");
    assert_non_null(json_object_get(s, "flexride"));
    const json_t *type = json_object_get(
        json_object_get(json_object_get(json_object_get(s, "inputs"), "scenario"), "body"), "type");
    assert_string_equal(json_string_value(type), label[i]);
  }
  assert_int_equal(json_array_size(json_object_get(cmp, "plots")), 4);
}

static int fr_is_png(const char *path) {
  unsigned char b[8] = {0};
  FILE *fp = fopen(path, "rb");
  if (!fp) return 0;
  size_t n = fread(b, 1, 8, fp);
  fclose(fp);
  return n == 8 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8);
}

static void test_compare_ok(void **state) {
  (void)state;
  static char out[65536];
  system("rm -rf " OUT "ok " OUT "plain");
  assert_int_equal(fr_sh(BIN " compare " SCN " --out " OUT "ok" SETS, out, sizeof out), 0);
  assert_non_null(strstr(out, "point            dir metric            rigid     flexible"));
  assert_non_null(strstr(out, "FL_knuckle       z   peak"));
  json_t *run[2] = {fr_json(OUT "ok/rigid/summary.json"), fr_json(OUT "ok/flexible/summary.json")};
  json_t *cmp = fr_json(OUT "ok/summary.json");
  fr_check_csv(run, cmp);
  fr_check_settings(run, cmp);
  /* the rigid run, made at once with the flexible one, as flexride run makes it alone */
  assert_int_equal(fr_sh(BIN " run " SCN " --quiet --out " OUT "plain" SETS
                             " --set body.type=rigid",
                         out, sizeof out),
                   0);
  json_t *plain = fr_json(OUT "plain/summary.json");
  static const char *const keys[3] = {"points", "knuckles", "static"};
  for (int i = 0; i < 3; i++)
    assert_true(json_equal(json_object_get(plain, keys[i]), json_object_get(run[0], keys[i])));
  assert_int_equal(system("cmp -s " OUT "plain/channels.csv " OUT "ok/rigid/channels.csv"), 0);
  static const char *const png[] = {"driver_seat_acceleration.png", "driver_seat_psd.png",
                                    "rear_seat_acceleration.png",   "rear_seat_psd.png",
                                    "rigid/seat_accelerations.png", "flexible/knuckle_spectra.png"};
  for (size_t i = 0; i < sizeof png / sizeof png[0]; i++) {
    char p[1024];
    snprintf(p, sizeof p, "%sok/%s", OUT, png[i]);
    if (!fr_is_png(p)) fail_msg("%s: no PNG", p);
  }
  assert_false(fr_exists(OUT "ok/.driver_seat_psd.csv"));
  json_decref(plain), json_decref(cmp), json_decref(run[0]), json_decref(run[1]);
}

/* Bad input in either run's inputs: exit 2, the message, nothing written. */
static void fr_bad(const char *args, const char *msg) {
  static char out[16384];
  char cmd[4096];
  system("rm -rf " OUT "bad");
  snprintf(cmd, sizeof cmd, BIN " compare --out " OUT "bad %s", args);
  int rc = fr_sh(cmd, out, sizeof out);
  if (rc != 2 || !strstr(out, msg)) fail_msg("%s: exit %d: %s", args, rc, out);
  if (fr_exists(OUT "bad")) fail_msg("%s: output written", args);
}

static void test_compare_bad_input(void **state) {
  (void)state;
  /* the vehicle of the bump-bar scenario has no body: refused once the rigid case is loaded,
     before the flexible one */
  fr_bad(FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml",
         "bump_bar_40kph.yaml: vehicle: expected a vehicle with a body section (body.model, "
         "body.mounts, body.points) to compare rigid and flexible, found " FR_SOURCE_DIR
         "/scenarios/../vehicles/sedan.yaml without one");
  fr_bad(SCN SETS " --set duration=-1", "--set:1:10: duration: expected a number in [0.01, "
                                        "3600], found -1");
  fr_bad(SCN SETS " --set output.channels=[nope]", "output.channels.0: expected a channel");
  fr_bad("", "expected a scenario file");
  fr_bad(SCN " --bogus", "unknown option '--bogus'");
  fr_bad(SCN " --set", "--set: expected a value");
}

/* A run that fails (the settle cut short): exit 1, both runs' record and summary, and the
 * comparison's summary with status failed and the errors. */
static void test_compare_failed(void **state) {
  (void)state;
  static char out[16384];
  system("rm -rf " OUT "fail");
  int rc = fr_sh(BIN " compare " SCN " --quiet --out " OUT "fail" SETS
                     " --set solver.settle_max=0.2 --set solver.settle=dynamic",
                 out, sizeof out);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, "rigid run: settling at rest: not settled within 0.2 s"));
  json_t *cmp = fr_json(OUT "fail/summary.json");
  assert_string_equal(json_string_value(json_object_get(cmp, "status")), "failed");
  assert_non_null(strstr(json_string_value(json_object_get(cmp, "error")), "flexible run: "));
  assert_int_equal(json_object_size(json_object_get(cmp, "diff_pct")), 0);
  const json_t *fx = json_object_get(json_object_get(cmp, "runs"), "flexible");
  assert_string_equal(json_string_value(json_object_get(fx, "status")), "failed");
  assert_true(fr_exists(OUT "fail/rigid/channels.csv"));
  assert_true(fr_exists(OUT "fail/flexible/summary.json"));
  assert_false(fr_exists(OUT "fail/compare.csv"));
  json_decref(cmp);
}

/* The writer: a rigid value of 0 has no difference (empty), never inf. */
static void test_compare_csv_zero(void **state) {
  (void)state;
  assert_true(isnan(fr_cmp_diff_pct(0.0, 1.0)));
  assert_true(fr_cmp_diff_pct(2.0, 3.0) == 50.0);
  /* the noise floor: 1 % of the largest value of each metric over both runs */
  frCmpRow rows[4] = {{"p", "y", "a_w", 0.0, 0.25, NAN, 0, 0},
                      {"p", "z", "vdv", 2.0, 3.0, 50.0, 0, 0},
                      {"p", "x", "vdv", 0.0299, 0.5, 0, 0, 0},
                      {"p", "y", "vdv", 0.03, 0.06, 0, 0, 0}};
  for (int i = 0; i < 4; i++)
    rows[i].diff_pct = fr_cmp_diff_pct(rows[i].rigid, rows[i].flexible);
  fr_cmp_noise_floor(rows, 4);
  assert_true(rows[0].floor == 0.0025 && rows[1].floor == 0.03);
  assert_true(rows[1].significant && rows[3].significant && rows[3].diff_pct == 100.0);
  assert_false(rows[0].significant || rows[2].significant);
  assert_true(isnan(rows[2].diff_pct));
  system("rm -rf " OUT "csv && mkdir -p " OUT "csv");
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_cmp_write_csv(OUT "csv", rows, 4, &err), FR_OK);
  FILE *fp = fopen(OUT "csv/compare.csv", "r");
  assert_non_null(fp);
  char text[512];
  size_t n = fread(text, 1, sizeof text - 1, fp);
  text[n] = 0;
  fclose(fp);
  assert_string_equal(
      text, "point,dir,metric,rigid[m/s^2; vdv m/s^1.75],flexible[m/s^2; vdv m/s^1.75],diff[%],"
            "significant[-]\n"
            "p,y,a_w,0,0.25,,0\np,z,vdv,2,3,50,1\np,x,vdv,0.029899999999999999,0.5,,0\n"
            "p,y,vdv,0.029999999999999999,0.059999999999999998,100,1\n");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_compare_csv_zero),
      cmocka_unit_test(test_compare_bad_input),
      cmocka_unit_test(test_compare_ok),
      cmocka_unit_test(test_compare_failed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
