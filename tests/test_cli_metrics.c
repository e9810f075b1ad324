/* End-to-end tests of `flexride metrics`: sine records generated here, the command run as a
 * process, summary.json read back. A 1 m/s^2 sine through weighting W must give
 * a_w = |W(f)|/sqrt 2 (0.1 %); bad input must exit 2 with the right message and create no
 * output folder. */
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
#include <unistd.h>

#include "flexride/metrics.h"
#include "flexride/output.h"

#define PI 3.14159265358979323846
#define TMP FR_BINARY_DIR "/cli_metrics_tmp"
#define CLI FR_BINARY_DIR "/tools/flexride"

static const double freqs[] = {0.5, 1, 2, 4, 8, 16, 31.5, 63, 80};
#define NF (sizeof freqs / sizeof freqs[0])

/* Run the CLI with args; exit code, stderr into TMP/stderr.txt. */
static int run_cli(const char *args) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' %s >stdout.txt 2>stderr.txt", TMP, CLI, args);
  int ws = system(cmd);
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

static void read_text(const char *path, char *buf, size_t size) {
  FILE *fp = fopen(path, "r");
  buf[0] = '\0';
  if (!fp) return;
  size_t n = fread(buf, 1, size - 1, fp);
  buf[n] = '\0';
  fclose(fp);
}

static int exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

/* sines.csv: time + one unit sine per frequency, column s<i>[m/s^2], fs = 500 Hz, 60 s. */
static int setup(void **state) {
  (void)state;
  if (system("rm -rf '" TMP "' && mkdir -p '" TMP "'") != 0) return -1;
  FILE *fp = fopen(TMP "/sines.csv", "w");
  if (!fp) return -1;
  double fs = 500;
  size_t n = (size_t)(60 * fs);
  fprintf(fp, "time[s]");
  for (size_t k = 0; k < NF; k++)
    fprintf(fp, ",s%zu[m/s^2]", k);
  fputc('\n', fp);
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs;
    fprintf(fp, "%.17g", t);
    for (size_t k = 0; k < NF; k++)
      fprintf(fp, ",%.17g", sin(2 * PI * freqs[k] * t));
    fputc('\n', fp);
  }
  if (fclose(fp) != 0) return -1;
  /* sine4.csv: the 4 Hz sine alone, fs = 1000 Hz, 120 s */
  fp = fopen(TMP "/sine4.csv", "w");
  if (!fp) return -1;
  fprintf(fp, "time[s],az[m/s^2]\n");
  for (size_t i = 0; i < 120000; i++)
    fprintf(fp, "%.17g,%.17g\n", (double)i / 1000, sin(2 * PI * 4 * (double)i / 1000));
  return fclose(fp) == 0 ? 0 : -1;
}

static json_t *load_summary(const char *dir) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s/summary.json", TMP, dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  if (!j) fail_msg("%s: %s", path, je.text);
  return j;
}

static double channel_value(json_t *sum, const char *ch, const char *key) {
  json_t *v = json_object_get(json_object_get(json_object_get(sum, "channels"), ch), key);
  if (!v) fail_msg("summary.json: channels.%s.%s missing", ch, key);
  return json_number_value(v);
}

/* The 4 Hz sine through Wk, over the whole record (the filter's start transient included),
 * against the analog |Wk(4 Hz)| and the ISO table value 0.967. */
static void test_wk_4hz(void **state) {
  (void)state;
  assert_int_equal(run_cli("metrics sine4.csv --weighting Wk --out wk4 --no-plots --weighted"), 0);
  json_t *s = load_summary("wk4");
  double aw = channel_value(s, "az", "a_w");
  double exact = fr_weighting_analog(FR_W_K, 4.0) / sqrt(2.0);
  printf("Wk 4 Hz: a_w = %.6f, |Wk(4)|/sqrt2 = %.6f (%.4f %%), 0.967/sqrt2 = %.6f (%.4f %%)\n", aw,
         exact, 100 * (aw / exact - 1), 0.967 / sqrt(2.0), 100 * (aw / (0.967 / sqrt(2.0)) - 1));
  assert_true(fabs(aw / exact - 1) < 1e-3);
  assert_true(fabs(aw / (0.967 / sqrt(2.0)) - 1) < 2e-3);
  assert_true(fabs(exact * sqrt(2.0) - 0.9672) < 5e-4);
  assert_string_equal(json_string_value(json_object_get(
                          json_object_get(json_object_get(s, "channels"), "az"), "weighting")),
                      "Wk");
  assert_non_null(json_object_get(s, "libraries"));
  assert_true(json_is_array(json_object_get(s, "warnings")));
  /* every option as used, defaults included: the Welch segment, the k-factors, the plots */
  assert_true(json_real_value(json_object_get(s, "psd_segment_s")) > 0);
  assert_int_equal(json_array_size(json_object_get(s, "k_factors")), 3);
  assert_true(json_is_false(json_object_get(s, "plots")));
  assert_true(json_is_true(json_object_get(s, "weighted_csv")));
  json_decref(s);
  assert_true(exists(TMP "/wk4/weighted.csv"));
  assert_true(exists(TMP "/wk4/spectrum.csv"));
  assert_true(exists(TMP "/wk4/psd.csv"));
}

/* Every weighting on sines across 0.5-80 Hz, evaluated from 20 s on so that the filters'
 * response to the start of the record has died away. Wf is checked where its weight is
 * > 1e-3: above that its start transient still outweighs the steady sine. */
static void test_all_weightings(void **state) {
  (void)state;
  static const char *ws[] = {"Wk", "Wd", "Wc", "We", "Wj", "Wf", "Wb"};
  double worst = 0;
  for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
    char args[256], dir[16];
    snprintf(dir, sizeof dir, "w%zu", i);
    snprintf(args, sizeof args,
             "metrics sines.csv --weighting %s --start 20 --out %s --no-plots --quiet", ws[i], dir);
    assert_int_equal(run_cli(args), 0);
    json_t *s = load_summary(dir);
    frWeighting w;
    assert_int_equal(fr_weighting_parse(ws[i], &w), FR_OK);
    if (w == FR_W_F) /* MSDV = a_w T^(1/2) over the 40 s evaluated */
      assert_true(fabs(channel_value(s, "s0", "msdv") -
                       channel_value(s, "s0", "a_w") * sqrt(40.0)) < 1e-12);
    for (size_t k = 0; k < NF; k++) {
      double exact = fr_weighting_analog(w, freqs[k]) / sqrt(2.0);
      if (w == FR_W_F && exact * sqrt(2.0) < 1e-3) continue;
      char ch[8];
      snprintf(ch, sizeof ch, "s%zu", k);
      double aw = channel_value(s, ch, "a_w"), e = aw / exact - 1;
      worst = fmax(worst, fabs(e));
      if (fabs(e) > 1e-3)
        fail_msg("%s at %g Hz: a_w = %.6g, expected %.6g (%.3f %%)", ws[i], freqs[k], aw, exact,
                 100 * e);
    }
    json_decref(s);
  }
  printf("all weightings, sines 0.5-80 Hz, 20-60 s of a 500 Hz record: worst a_w error %.4f %%\n",
         100 * worst);
}

/* Total value from P_ax, P_ay, P_az, default weightings by axis, the table and the PNGs. */
static void test_total_value(void **state) {
  (void)state;
  FILE *fp = fopen(TMP "/seat.csv", "w");
  assert_non_null(fp);
  fprintf(fp, "t[s],seat_ax[m/s^2],seat_ay[m/s^2],seat_az[m/s^2]\n");
  for (int i = 0; i < 20000; i++) {
    double t = i / 1000.0;
    fprintf(fp, "%.17g,%.17g,%.17g,%.17g\n", t, 0.5 * sin(2 * PI * 1 * t),
            0.3 * sin(2 * PI * 2 * t), sin(2 * PI * 5 * t));
  }
  fclose(fp);
  assert_int_equal(run_cli("metrics seat.csv --start 5"), 0);
  json_t *s = load_summary("out/seat");
  double ax = channel_value(s, "seat_ax", "a_w"), ay = channel_value(s, "seat_ay", "a_w"),
         az = channel_value(s, "seat_az", "a_w");
  json_t *tot = json_object_get(json_object_get(s, "total"), "seat");
  assert_non_null(tot);
  double av = json_real_value(json_object_get(tot, "a_v"));
  assert_true(fabs(av - sqrt(ax * ax + ay * ay + az * az)) < 1e-12 * av);
  /* default weightings: Wd on x and y, Wk on z */
  assert_true(fabs(ax / (0.5 * fr_weighting_analog(FR_W_D, 1) / sqrt(2.0)) - 1) < 3e-3);
  assert_true(fabs(az / (fr_weighting_analog(FR_W_K, 5) / sqrt(2.0)) - 1) < 3e-3);
  char out[4096];
  read_text(TMP "/stdout.txt", out, sizeof out);
  assert_non_null(strstr(out, "total value seat"));
  json_decref(s);
  /* health k-factors 1.4, 1.4, 1 */
  assert_int_equal(run_cli("metrics seat.csv --start 5 --k-factors 1.4,1.4,1 --out kh --no-plots"),
                   0);
  s = load_summary("kh");
  tot = json_object_get(json_object_get(s, "total"), "seat");
  av = json_real_value(json_object_get(tot, "a_v"));
  assert_true(fabs(av - sqrt(1.96 * ax * ax + 1.96 * ay * ay + az * az)) < 1e-12 * av);
  json_decref(s);
  if (system("gnuplot --version >/dev/null 2>&1") == 0) {
    assert_true(exists(TMP "/out/seat/weighted.png"));
    assert_true(exists(TMP "/out/seat/psd.png"));
  }
}

/* A 1 g offset on a 4 Hz sine: the mean is reported and warned about; --remove-mean gives the
 * a_w of the sine alone (the same record without the offset). */
static void test_remove_mean(void **state) {
  (void)state;
  FILE *fp = fopen(TMP "/grav.csv", "w");
  assert_non_null(fp);
  fprintf(fp, "time[s],az[m/s^2]\n");
  for (int i = 0; i < 60000; i++)
    fprintf(fp, "%.17g,%.17g\n", i / 1000.0, 9.81 + sin(2 * PI * 4 * i / 1000.0));
  fclose(fp);
  assert_int_equal(run_cli("metrics grav.csv --out g0 --no-plots"), 0);
  char err[4096];
  read_text(TMP "/stderr.txt", err, sizeof err);
  assert_non_null(strstr(err, "az: mean 9.81 exceeds the standard deviation"));
  assert_int_equal(run_cli("metrics grav.csv --remove-mean --out g1 --no-plots"), 0);
  json_t *s0 = load_summary("g0"), *s1 = load_summary("g1");
  double m = channel_value(s1, "az", "mean"), aw = channel_value(s1, "az", "a_w");
  assert_true(fabs(m - 9.81) < 1e-9);
  assert_true(fabs(aw / (fr_weighting_analog(FR_W_K, 4) / sqrt(2.0)) - 1) < 1e-3);
  assert_true(channel_value(s0, "az", "a_w") > aw); /* the offset's transient adds to a_w */
  /* weighted.csv only on request (--weighted) */
  assert_true(json_is_false(json_object_get(s0, "weighted_csv")));
  assert_false(exists(TMP "/g0/weighted.csv"));
  assert_true(exists(TMP "/g0/spectrum.csv"));
  assert_true(json_is_true(json_object_get(s1, "mean_removed")));
  json_decref(s0);
  json_decref(s1);
}

/* Same input, same output, bit for bit. */
static void test_deterministic(void **state) {
  (void)state;
  assert_int_equal(run_cli("metrics seat.csv --out d1 --quiet --weighted"), 0);
  assert_int_equal(run_cli("metrics seat.csv --out d2 --quiet --weighted"), 0);
  static const char *files[] = {"summary.json", "weighted.csv", "spectrum.csv", "psd.csv"};
  for (size_t i = 0; i < 4; i++) {
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cmp -s '%s/d1/%s' '%s/d2/%s'", TMP, files[i], TMP, files[i]);
    if (system(cmd) != 0) fail_msg("%s differs between two runs", files[i]);
  }
}

/* weighted.csv and spectrum.csv (written in row batches on several threads) are exactly the
   printf("%.17g") text of their own values, rows in order: each file read back and written
   again here with snprintf, byte for byte; the time column is the input's. */
static void test_csv_text(void **state) {
  (void)state;
  assert_int_equal(run_cli("metrics sines.csv --out txt --quiet --no-plots --weighted"), 0);
  static const char *files[] = {"weighted.csv", "spectrum.csv"};
  for (size_t f = 0; f < 2; f++) {
    char path[512];
    snprintf(path, sizeof path, "%s/txt/%s", TMP, files[f]);
    frTable t;
    frError err;
    assert_int_equal(fr_csv_load(path, &t, &err), FR_OK);
    assert_true(t.nrow > 10000);
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    char line[1 << 14], want[1 << 14];
    assert_non_null(fgets(line, sizeof line, fp)); /* the header */
    for (size_t i = 0; i < t.nrow; i++) {
      size_t k = 0;
      for (size_t c = 0; c < t.ncol; c++)
        k += (size_t)snprintf(want + k, sizeof want - k, "%s%.17g", c ? "," : "",
                              t.data[i * t.ncol + c]);
      snprintf(want + k, sizeof want - k, "\n");
      if (!fgets(line, sizeof line, fp) || strcmp(line, want))
        fail_msg("%s: row %zu: '%s', expected '%s'", files[f], i + 1, line, want);
      if (f == 0 && t.data[i * t.ncol] != (double)i / 500)
        fail_msg("weighted.csv: row %zu: time %.17g", i + 1, t.data[i * t.ncol]);
    }
    assert_null(fgets(line, sizeof line, fp));
    fclose(fp);
    fr_table_free(&t);
  }
}

/* A bad input: exit 2, the message fragment on stderr, no output folder. */
static void expect_bad(const char *csv_text, const char *args, const char *fragment) {
  if (csv_text) {
    FILE *fp = fopen(TMP "/bad.csv", "w");
    assert_non_null(fp);
    fputs(csv_text, fp);
    fclose(fp);
  }
  assert_int_equal(system("rm -rf '" TMP "/badout'"), 0);
  char full[512];
  snprintf(full, sizeof full, "metrics %s --out badout", args);
  assert_int_equal(run_cli(full), 2);
  char err[2048];
  read_text(TMP "/stderr.txt", err, sizeof err);
  if (!strstr(err, fragment)) fail_msg("stderr '%s' lacks '%s'", err, fragment);
  assert_false(exists(TMP "/badout"));
}

/* A 100 Hz record of `dur` s, with an odd cell at bad_row or a step scaled before it. */
static char *make_csv(double dur, int bad_row, const char *bad_cell, double step_scale) {
  size_t cap = 1 << 20, k = 0;
  char *s = malloc(cap);
  k += (size_t)snprintf(s + k, cap - k, "time[s],az[m/s^2]\n");
  int n = (int)(dur * 100);
  double t = 0;
  for (int i = 0; i < n; i++) {
    if (i == bad_row && bad_cell)
      k += (size_t)snprintf(s + k, cap - k, "%.17g,%s\n", t, bad_cell);
    else
      k += (size_t)snprintf(s + k, cap - k, "%.17g,%.17g\n", t, sin(t));
    t += (i + 1 == bad_row && step_scale > 0 ? step_scale : 1.0) * 0.01;
  }
  return s;
}

static void test_bad_input(void **state) {
  (void)state;
  char *c = make_csv(3, 50, NULL, 1.5);
  expect_bad(c, "bad.csv", "bad.csv:52:1: time[s]: expected uniform increasing time steps");
  free(c);
  expect_bad(NULL, "bad.csv", "relative tolerance 0.01");
  c = make_csv(0.5, -1, NULL, 0);
  expect_bad(c, "bad.csv",
             "bad.csv: record of 0.5 s (50 samples) is shorter than the 1 s running RMS window");
  free(c);
  expect_bad("time[s],az\n0,1\n", "bad.csv", "bad.csv: expected at least 2 samples, found 1");
  c = make_csv(3, 7, "nan", 0);
  expect_bad(c, "bad.csv", "bad.csv:9:");
  expect_bad(NULL, "bad.csv", "az[m/s^2]: expected a finite number, found 'nan'");
  free(c);
  c = make_csv(3, 7, "-1e300", 0); /* its square overflows: a_w inf, RMSI 0 before */
  expect_bad(c, "bad.csv", "bad.csv:9:22: az[m/s^2]: expected |value| < 1e+60");
  free(c);
  c = make_csv(3, 7, "1.5.3", 0);
  expect_bad(c, "bad.csv", "bad.csv:9:");
  expect_bad(NULL, "bad.csv", "expected a number, found '1.5.3'");
  free(c);
  c = make_csv(3, -1, NULL, 0);
  expect_bad(
      c, "bad.csv --channel bz",
      "bad.csv:1: --channel: expected a column of the header (time[s], az[m/s^2]), found 'bz'");
  free(c);
  expect_bad(NULL, "bad.csv --channel az --channel az[m/s^2]",
             "bad.csv:1: --channel: expected each column once, found 'az[m/s^2]' twice");
  expect_bad(NULL, "bad.csv --k-factors 1,2",
             "--k-factors: expected KX,KY,KZ (numbers >= 0), found '1,2'");
  expect_bad(NULL, "bad.csv --weighting Wq",
             "--weighting: expected one of Wk, Wd, Wc, We, Wj, Wf, Wb, none, found 'Wq'");
  expect_bad(NULL, "bad.csv --rmsi-window -1",
             "--rmsi-window: expected a time > 0 in seconds, found '-1'");
  expect_bad(NULL, "missing.csv", "missing.csv: cannot open");
  expect_bad(NULL, "bad.csv --psd-segment 100",
             "--psd-segment: expected at most the record length 3 s (300 samples), found 100 s");
  expect_bad(NULL, "bad.csv --bogus", "unknown option '--bogus'");
  expect_bad(NULL, "", "expected a CSV file");
  expect_bad(NULL, "bad.csv --start 2.5",
             "bad.csv: evaluated interval of 0.5 s (50 samples) is shorter than the 1 s");
  expect_bad(NULL, "bad.csv --start 5",
             "bad.csv: --start/--end: expected 0 <= start < end <= 2.99 s (the record), found 5 .. "
             "2.99 s");
  expect_bad("", "bad.csv", "bad.csv:1:1: header: expected a header row");
  expect_bad("time,az\n0\n", "bad.csv",
             "bad.csv:2:1: row: expected 2 cells as in the header, found 1");
  expect_bad("time\n0\n1\n", "bad.csv", "bad.csv:1: expected at least one channel besides time");
  expect_bad("time[s],az[m/s^2],az\n0,1,2\n", "bad.csv",
             "bad.csv:1:19: az: expected each column name once, found it again (first at column "
             "9, 'az[m/s^2]')");
  expect_bad("time;az\n0;1\n", "bad.csv",
             "bad.csv:2:1: time;az: expected a number, found '0;1' (cells are separated by ',')");
}

/* File and folder problems are bad input (exit 2), found before the work; the outputs appear
 * all or nothing; a rerun removes the command's own outputs that it does not write again. */
static void test_outputs(void **state) {
  (void)state;
  char *c = make_csv(3, -1, NULL, 0);
  expect_bad(c, ".", ".: cannot read: a folder, not a file");
  free(c);
  char err[2048];
  assert_int_equal(run_cli("metrics bad.csv --out bad.csv/x"), 2);
  read_text(TMP "/stderr.txt", err, sizeof err);
  assert_non_null(strstr(err, "bad.csv/x: output folder: bad.csv: cannot create folder"));
  /* plots off on a rerun: the PNGs of the first run are removed, other files stay */
  assert_int_equal(system("rm -rf '" TMP "/o' && mkdir '" TMP "/o' && touch '" TMP "/o/mine.txt'"
                          " '" TMP "/o/weighted.png' '" TMP "/o/psd.png'"),
                   0);
  assert_int_equal(run_cli("metrics bad.csv --out o --no-plots -q"), 0);
  assert_true(exists(TMP "/o/summary.json") && exists(TMP "/o/mine.txt"));
  assert_false(exists(TMP "/o/weighted.png") || exists(TMP "/o/psd.png"));
  /* a file that cannot be renamed into place: none of the new files stay */
  assert_int_equal(system("rm -rf '" TMP "/o' && mkdir -p '" TMP "/o/summary.json'"), 0);
  assert_int_equal(run_cli("metrics bad.csv --out o --no-plots -q"), 1);
  read_text(TMP "/stderr.txt", err, sizeof err);
  assert_non_null(strstr(err, "o/summary.json: cannot rename into place"));
  assert_false(exists(TMP "/o/weighted.csv") || exists(TMP "/o/spectrum.csv") ||
               exists(TMP "/o/psd.csv"));
  assert_int_equal(system("test $(ls -A '" TMP "/o' | wc -l) -eq 1"), 0); /* no staging left */
  /* without gnuplot the warning names the PNG where it would be, not in the staging folder */
  assert_int_equal(system("rm -rf '" TMP "/o' && cd '" TMP "' && PATH=/nonexistent '" CLI
                          "' metrics bad.csv --out o -q 2>stderr.txt"),
                   0);
  read_text(TMP "/stderr.txt", err, sizeof err);
  assert_non_null(strstr(err, "warning: o/weighted.png: plot skipped: gnuplot could not be run"));
  assert_null(strstr(err, ".flexride.tmp"));
  char sum[65536];
  read_text(TMP "/o/summary.json", sum, sizeof sum);
  assert_non_null(strstr(sum, "\"o/psd.png: plot skipped: gnuplot could not be run"));
  assert_null(strstr(sum, ".flexride.tmp"));
}

/* RMSI peak of a steady unit 50 Hz sine from t = 0 is its RMS (full windows only), over the
 * whole record and over a part of it. */
static void test_rmsi_steady(void **state) {
  (void)state;
  FILE *fp = fopen(TMP "/sine50.csv", "w");
  assert_non_null(fp);
  fprintf(fp, "time[s],s[m/s^2]\n");
  for (int i = 0; i < 6000; i++)
    fprintf(fp, "%.17g,%.17g\n", i / 2000.0, sin(2 * PI * 50 * i / 2000.0));
  fclose(fp);
  const char *args[2] = {"", "--start 0 --end 2"};
  for (int k = 0; k < 2; k++) {
    char cmd[256];
    snprintf(cmd, sizeof cmd, "metrics sine50.csv --weighting none --no-plots -q --out s50 %s",
             args[k]);
    assert_int_equal(run_cli(cmd), 0);
    json_t *j = json_load_file(TMP "/s50/summary.json", 0, NULL);
    assert_non_null(j);
    json_t *c = json_object_get(json_object_get(j, "channels"), "s");
    double pk = json_real_value(json_object_get(c, "rmsi_peak"));
    if (fabs(pk / sqrt(0.5) - 1) > 1e-3) fail_msg("rmsi_peak %.6g, expected 0.70711", pk);
    json_decref(j);
  }
}

/* The default channels are the accelerations, all of them (70 here, past the former silent
 * cap of 64); --all-channels adds the others; --channel names any number. */
static void test_channel_choice(void **state) {
  (void)state;
  FILE *fp = fopen(TMP "/wide.csv", "w");
  assert_non_null(fp);
  fprintf(fp, "time[s],pos[m]");
  for (int c = 0; c < 70; c++)
    fprintf(fp, ",a%d[m/s^2]", c);
  fputc('\n', fp);
  for (int i = 0; i < 300; i++) {
    fprintf(fp, "%g,%g", i / 100.0, 0.01 * i);
    for (int c = 0; c < 70; c++)
      fprintf(fp, ",%.9g", sin(0.1 * (c + 1) * i));
    fputc('\n', fp);
  }
  fclose(fp);
  const char *args[3] = {"", "--all-channels", "--channel pos --channel a69"};
  const size_t expect[3] = {70, 71, 2};
  for (int k = 0; k < 3; k++) {
    char cmd[256];
    snprintf(cmd, sizeof cmd, "metrics wide.csv --no-plots -q --out wide %s", args[k]);
    assert_int_equal(run_cli(cmd), 0);
    json_t *j = load_summary("wide");
    json_t *ch = json_object_get(j, "channels");
    assert_int_equal(json_object_size(ch), expect[k]);
    assert_true((json_object_get(ch, "pos") != NULL) == (k > 0));
    assert_non_null(json_object_get(ch, k == 2 ? "a69" : "a0"));
    json_decref(j);
  }
  expect_bad(NULL, "wide.csv --all-channels --channel a1",
             "--all-channels: expected no --channel with it");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_wk_4hz),         cmocka_unit_test(test_all_weightings),
      cmocka_unit_test(test_total_value),    cmocka_unit_test(test_remove_mean),
      cmocka_unit_test(test_deterministic),  cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_outputs),        cmocka_unit_test(test_rmsi_steady),
      cmocka_unit_test(test_channel_choice), cmocka_unit_test(test_csv_text),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
