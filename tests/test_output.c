/* Tests of src/io/output.c and src/io/plot.c: CSV round trip bit for bit, CSV read errors with
 * file:line:col, JSON round trip, atomic files (abort leaves nothing, commit leaves no
 * temporary), folders and paths, and PNG plots (skipped when gnuplot is not installed). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <float.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "flexride/output.h"

#define TMPDIR FR_BINARY_DIR "/test_output_tmp"

static void write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

/* Number of entries in dir other than . and .. */
static int count_entries(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

/* Number of entries in dir whose name marks a temporary file. */
static int count_tmp(const char *dir) {
  DIR *d = opendir(dir);
  assert_non_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strstr(e->d_name, ".tmp.")) n++;
  closedir(d);
  return n;
}

static int setup(void **state) {
  (void)state;
  frError err;
  if (system("rm -rf '" TMPDIR "'") != 0) return -1;
  return fr_mkdir_p(TMPDIR "/a/b", &err) == FR_OK ? 0 : -1;
}

static void test_csv_round_trip(void **state) {
  (void)state;
  const char *names[3] = {"time[s]", "x[m]", "v[m/s]"};
  double data[5 * 3] = {0.0,
                        1.0 / 3,
                        -0.0,
                        1e-300,
                        DBL_MAX,
                        DBL_MIN / 8,
                        2.718281828459045,
                        -2.5e-17,
                        0.1 + 0.2,
                        123456789.123456789,
                        -1e308,
                        5e-324,
                        1.0 / 7,
                        2.0 / 3 * 1e9,
                        nextafter(1.0, 2.0)};
  frError err;
  const char *path = TMPDIR "/rt.csv";
  assert_int_equal(fr_csv_write(path, names, 3, data, 5, &err), FR_OK);
  frTable t;
  assert_int_equal(fr_csv_load(path, &t, &err), FR_OK);
  assert_int_equal(t.ncol, 3);
  assert_int_equal(t.nrow, 5);
  for (size_t i = 0; i < 15; i++)
    assert_memory_equal(&t.data[i], &data[i], sizeof(double));
  assert_string_equal(t.names[1], "x[m]");
  assert_int_equal(fr_table_column(&t, "x"), 1);
  assert_int_equal(fr_table_column(&t, "v[m/s]"), 2);
  assert_int_equal(fr_table_column(&t, "time"), 0);
  assert_int_equal(fr_table_column(&t, "y"), -1);
  fr_table_free(&t);
}

/* A bad CSV gives FR_ERR_INPUT and a message with the expected fragment. */
static void expect_csv_error(const char *text, const char *fragment) {
  const char *path = TMPDIR "/bad.csv";
  write_text(path, text);
  frTable t;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_csv_load(path, &t, &err), FR_ERR_INPUT);
  if (!strstr(err.msg, fragment)) fail_msg("message '%s' lacks '%s'", err.msg, fragment);
  assert_null(t.data);
}

/* A CSV large enough to be read in two halves (over 8 MB of rows, with comments, blank lines
 * and CRLF ends spread over it): the rows, their values and their line numbers as a file
 * read line by line gives them; an error in either half named at its own line, the first in
 * the file when both have one. */
static void test_csv_read_halves(void **state) {
  (void)state;
  const char *path = TMPDIR "/big.csv";
  enum { ROWS = 200000 };
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  fputs("# a comment\ntime[s],a[m/s^2],b[N]\n", fp);
  size_t line = 2, want_line[ROWS];
  for (int i = 0; i < ROWS; i++) {
    if (i % 9973 == 0) fputs(i % 2 ? "\n" : "# note\r\n", fp), line++;
    fprintf(fp, "%.17g,%.17g,%d%s", i * 0.0005, sin(0.001 * i) * 1e-3, i, i % 7 ? "\n" : "\r\n");
    want_line[i] = ++line;
  }
  fclose(fp);
  frTable t;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_csv_load(path, &t, &err), FR_OK);
  assert_int_equal(t.nrow, ROWS);
  for (int i = 0; i < ROWS; i++) {
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", sin(0.001 * i) * 1e-3);
    if (t.data[3 * i + 1] != strtod(buf, NULL) || t.data[3 * i + 2] != (double)i ||
        t.line[i] != want_line[i])
      fail_msg("row %d: %g %g at line %zu, expected line %zu", i, t.data[3 * i + 1],
               t.data[3 * i + 2], t.line[i], want_line[i]);
  }
  fr_table_free(&t);
  /* errors: one in the second half, then one in each */
  for (int pass = 0; pass < 2; pass++) {
    fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs("time[s],a[m/s^2],b[N]\n", fp);
    for (int i = 0; i < ROWS; i++)
      fprintf(fp, "%s,1.25,2\n",
              (i == 3 * ROWS / 4 || (pass && i == ROWS / 4)) ? "x" : "0.123456789012345678");
    fclose(fp);
    assert_int_equal(fr_csv_load(path, &t, &err), FR_ERR_INPUT);
    char want[96];
    snprintf(want, sizeof want, "big.csv:%d:1: time[s]: expected a number, found 'x'",
             pass ? ROWS / 4 + 2 : 3 * ROWS / 4 + 2);
    if (!strstr(err.msg, want)) fail_msg("message '%s' lacks '%s'", err.msg, want);
    assert_null(t.data);
  }
  remove(path);
}

static void test_csv_read_errors(void **state) {
  (void)state;
  expect_csv_error("t,a\n0,1\n0.1,abc\n", "bad.csv:3:5: a: expected a number, found 'abc'");
  expect_csv_error("t,a\n0,1\n0.1,nan\n", "bad.csv:3:5: a: expected a finite number, found 'nan'");
  expect_csv_error("t,a\n0,inf\n", "bad.csv:2:3: a: expected a finite number, found 'inf'");
  expect_csv_error("t,a\n0,1\n0.1,2,3\n",
                   "bad.csv:3:1: row: expected 2 cells as in the header, found 3");
  expect_csv_error("t,a\n0\n", "bad.csv:2:1: row: expected 2 cells as in the header, found 1");
  expect_csv_error(
      "", "bad.csv:1:1: header: expected a header row of column names, found an empty file");
  expect_csv_error(
      "0,1\n1,2\n",
      "bad.csv:1:1: header: expected a header row of column names, found the number '0'");
  expect_csv_error("t,,a\n", "bad.csv:1:3: header: expected a column name, found an empty cell");
  frTable t;
  frError err;
  FILE *fp = fopen(TMPDIR "/bad.csv", "wb");
  assert_non_null(fp);
  fwrite("t,a\n0,1\n1,\0002\n", 1, 13, fp);
  fclose(fp);
  assert_int_equal(fr_csv_load(TMPDIR "/bad.csv", &t, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "bad.csv:3:3: expected text, found a NUL byte"));
  assert_int_equal(fr_csv_load(TMPDIR "/missing.csv", &t, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "missing.csv: cannot open"));
  /* CRLF line ends, comments, blank lines and spaces are accepted */
  write_text(TMPDIR "/ok.csv", "# measured\r\ntime[s], az[m/s^2]\r\n0, 1.5\r\n\r\n0.001,-2\r\n");
  assert_int_equal(fr_csv_load(TMPDIR "/ok.csv", &t, &err), FR_OK);
  assert_int_equal(t.nrow, 2);
  assert_string_equal(t.names[1], "az[m/s^2]");
  assert_true(t.data[3] == -2.0);
  assert_int_equal(t.line[0], 3);
  assert_int_equal(t.line[1], 5);
  fr_table_free(&t);
  write_text(TMPDIR "/bom.csv", "\xEF\xBB\xBFtime[s],a\n0,1\n");
  assert_int_equal(fr_csv_load(TMPDIR "/bom.csv", &t, &err), FR_OK);
  assert_string_equal(t.names[0], "time[s]");
  fr_table_free(&t);
}

static void test_json_round_trip(void **state) {
  (void)state;
  json_t *root = json_object();
  json_object_set_new(root, "zeta", json_real(0.1 + 0.2));
  json_object_set_new(root, "alpha", json_string("Wk"));
  json_object_set_new(root, "n", json_integer(42));
  frError err;
  const char *path = TMPDIR "/s.json";
  assert_int_equal(fr_json_write(path, root, &err), FR_OK);
  json_error_t je;
  json_t *back = json_load_file(path, 0, &je);
  assert_non_null(back);
  assert_true(json_equal(root, back));
  double z = json_real_value(json_object_get(back, "zeta"));
  assert_memory_equal(&z, &(double){0.1 + 0.2}, sizeof z);
  /* sorted keys, 2-space indent */
  FILE *fp = fopen(path, "r");
  char buf[256] = "";
  size_t n = fread(buf, 1, sizeof buf - 1, fp);
  buf[n] = '\0';
  fclose(fp);
  assert_true(strstr(buf, "\"alpha\"") < strstr(buf, "\"n\""));
  assert_non_null(strstr(buf, "\n  \"alpha\""));
  json_decref(root);
  json_decref(back);
}

static void test_atomic_files(void **state) {
  (void)state;
  const char *dir = TMPDIR "/a/b";
  char path[4096];
  frError err;
  assert_int_equal(fr_path_join(path, sizeof path, dir, "f.txt", &err), FR_OK);
  assert_string_equal(path, TMPDIR "/a/b/f.txt");
  frOutFile f;
  assert_int_equal(fr_outfile_open(&f, path, &err), FR_OK);
  fputs("half a file", f.fp);
  assert_int_equal(count_entries(dir), 1); /* only the temporary */
  assert_true(access(path, F_OK) != 0);
  fr_outfile_abort(&f);
  assert_int_equal(count_entries(dir), 0);
  fr_outfile_abort(&f); /* twice is harmless */
  assert_int_equal(fr_outfile_open(&f, path, &err), FR_OK);
  fputs("whole", f.fp);
  assert_int_equal(fr_outfile_commit(&f, &err), FR_OK);
  assert_int_equal(count_entries(dir), 1);
  assert_int_equal(access(path, R_OK), 0);
  /* mkdir -p over an existing path is fine; over a file it is an error */
  assert_int_equal(fr_mkdir_p(dir, &err), FR_OK);
  assert_int_equal(fr_mkdir_p(TMPDIR "/a/b/f.txt/c", &err), FR_ERR_IO);
  assert_int_equal(fr_outfile_open(&f, TMPDIR "/nope/x.txt", &err), FR_ERR_IO);
  char small[8];
  assert_int_equal(fr_path_join(small, sizeof small, "long/dir", "name", &err), FR_ERR_IO);
}

static int have_gnuplot(void) { return system("gnuplot --version >/dev/null 2>&1") == 0; }

static void test_plot_png(void **state) {
  (void)state;
  if (!have_gnuplot()) {
    skip();
  }
  const char *names[3] = {"t[s]", "a[m/s^2]", "b[m/s^2]"};
  double data[200 * 3];
  for (int i = 0; i < 200; i++) {
    data[3 * i] = i * 0.01;
    data[3 * i + 1] = sin(i * 0.1);
    data[3 * i + 2] = 0.5 * cos(i * 0.07);
  }
  frError err;
  const char *csv = TMPDIR "/plot.csv";
  assert_int_equal(fr_csv_write(csv, names, 3, data, 200, &err), FR_OK);
  frPlot p = {0};
  p.png = TMPDIR "/plot.png";
  p.title = "Test 'plot'";
  p.xlabel = "time [s]";
  p.ylabel = "acceleration [m/s^2]";
  p.nseries = 2;
  p.series[0] = (frPlotSeries){csv, 0, 1, "a", 0, 0};
  p.series[1] = (frPlotSeries){csv, 0, 2, "b", 0, 0};
  p.npanels = 2;
  p.panel[1] = 1;
  p.every = 2; /* thinned */
  p.panel_xlabel[1] = "other x [-]";
  if (fr_plot_png(&p, &err) != FR_OK) fail_msg("%s", err.msg);
  FILE *fp = fopen(p.png, "rb");
  assert_non_null(fp);
  unsigned char sig[8];
  assert_int_equal(fread(sig, 1, 8, fp), 8);
  fclose(fp);
  assert_memory_equal(sig, "\x89PNG\r\n\x1a\n", 8);
  assert_int_equal(count_tmp(TMPDIR), 0); /* no temporary script, log or PNG left */
  /* eight short stacked panels (per-panel tick steps from gnuplot stats, legends outside),
   * one of them constant: the script must still run */
  p.npanels = 8;
  p.nseries = 8;
  p.every = 0;
  p.png = TMPDIR "/plot8.png";
  p.height_px = 1460;
  for (int k = 0; k < 8; k++) {
    p.series[k] = (frPlotSeries){csv, 0, k == 7 ? 0 : 1 + k % 2, "a rather long legend text", 0, 0};
    p.panel[k] = k;
  }
  for (int i = 0; i < 200; i++)
    data[3 * i + 2] = 0.25; /* a constant column */
  assert_int_equal(fr_csv_write(csv, names, 3, data, 200, &err), FR_OK);
  if (fr_plot_png(&p, &err) != FR_OK) fail_msg("%s", err.msg);
  assert_true(access(p.png, F_OK) == 0);
  assert_int_equal(count_tmp(TMPDIR), 0);
}

/* Without gnuplot on PATH: FR_ERR_IO that says so, and no file left behind. */
static void test_plot_without_gnuplot(void **state) {
  (void)state;
  const char *old = getenv("PATH");
  char *saved = old ? strdup(old) : NULL;
  setenv("PATH", TMPDIR "/no-such-bin", 1);
  frPlot p = {0};
  p.png = TMPDIR "/a/none.png";
  p.nseries = 0;
  frError err;
  frStatus st = fr_plot_png(&p, &err);
  if (saved) setenv("PATH", saved, 1);
  free(saved);
  assert_int_equal(st, FR_ERR_IO);
  assert_non_null(strstr(err.msg, "gnuplot"));
  assert_int_equal(count_entries(TMPDIR "/a"), 1); /* b/ only */
}

/* Files written into a staging folder are named in messages by their published path: a plot
 * without gnuplot warned about "out/.flexride.tmp.XXXXXX/x.png", a path that never exists. */
static void test_staged_names(void **state) {
  (void)state;
  char buf[256];
  assert_string_equal(fr_out_final_path("o/.flexride.tmp.a1B2c3/x.png", buf, sizeof buf),
                      "o/x.png");
  assert_string_equal(fr_out_final_path("/d/e/.flexride.tmp.a1B2c3/f/g", buf, sizeof buf),
                      "/d/e/f/g");
  assert_string_equal(fr_out_final_path(".flexride.tmp.a1B2c3/x.png", buf, sizeof buf), "x.png");
  /* not a staging folder: a leaf, another name, a temporary file of a file named flexride */
  const char *same[] = {"o/.flexride.tmp.a1B2c3", "o/.flexride.tmp.a1B2/x",
                        "o/x.flexride.tmp.a1B2c3/y", "o/.x.png.tmp.a1B2c3",
                        "o/.flexride.tmp.a1/3c/x"};
  for (size_t i = 0; i < sizeof same / sizeof same[0]; i++)
    assert_ptr_equal(fr_out_final_path(same[i], buf, sizeof buf), same[i]);
  char tiny[4];
  const char *st = "o/.flexride.tmp.a1B2c3/x.png";
  assert_ptr_equal(fr_out_final_path(st, tiny, sizeof tiny), st); /* does not fit: as is */

  frOutStage s;
  frError err;
  assert_int_equal(fr_out_stage_begin(&s, TMPDIR "/staged", &err), FR_OK);
  char png[4400];
  snprintf(png, sizeof png, "%s/x.png", s.stage);
  const char *old = getenv("PATH");
  char *saved = old ? strdup(old) : NULL;
  setenv("PATH", TMPDIR "/no-such-bin", 1);
  frPlot p = {0};
  p.png = png;
  frStatus rc = fr_plot_png(&p, &err);
  if (saved) setenv("PATH", saved, 1);
  free(saved);
  fr_out_stage_abort(&s);
  assert_int_equal(rc, FR_ERR_IO);
  assert_non_null(strstr(err.msg, TMPDIR "/staged/x.png: plot skipped: gnuplot"));
  assert_null(strstr(err.msg, ".flexride.tmp"));
  assert_int_equal(access(TMPDIR "/staged", F_OK), -1); /* abort removed the folder it made */
}

/* A staging folder names its owner (.owner: pid and host); the next begin in the folder
 * removes those of a dead process of this host (a run killed by SIGKILL) and keeps those of a
 * live process, of another host and without an owner file (one being made). */
static void test_stale_stages(void **state) {
  (void)state;
  const char *dir = TMPDIR "/stale";
  frError err;
  assert_int_equal(fr_mkdir_p(dir, &err), FR_OK);
  pid_t dead = fork(); /* a pid that is gone: a child reaped */
  assert_true(dead >= 0);
  if (dead == 0) _exit(0);
  int ws;
  assert_int_equal(waitpid(dead, &ws, 0), dead);
  char host[256] = "", text[512];
  assert_int_equal(gethostname(host, sizeof host - 1), 0);
  const struct {
    const char *name;
    long pid;
    const char *host; /* NULL: no owner file */
    int stays;
  } c[] = {{".flexride.tmp.DEAD01", (long)dead, host, 0},
           {".flexride.tmp.LIVE01", (long)getpid(), host, 1},
           {".flexride.tmp.HOST01", (long)dead, "another-host", 1},
           {".flexride.tmp.NONE01", 0, NULL, 1}};
  char p[4400];
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", dir, c[i].name);
    assert_int_equal(mkdir(p, 0755), 0);
    snprintf(p, sizeof p, "%s/%s/channels.csv", dir, c[i].name);
    write_text(p, "time[s]\n0\n");
    if (!c[i].host) continue;
    snprintf(p, sizeof p, "%s/%s/.owner", dir, c[i].name);
    snprintf(text, sizeof text, "%ld %s\n", c[i].pid, c[i].host);
    write_text(p, text);
  }
  frOutStage s;
  assert_int_equal(fr_out_stage_begin(&s, dir, &err), FR_OK);
  snprintf(p, sizeof p, "%s/.owner", s.stage); /* its own owner: this process, this host */
  FILE *fp = fopen(p, "r");
  assert_non_null(fp);
  long pid = 0;
  char h[300] = "";
  assert_int_equal(fscanf(fp, "%ld %299s", &pid, h), 2);
  fclose(fp);
  assert_int_equal(pid, (long)getpid());
  assert_string_equal(h, host);
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    snprintf(p, sizeof p, "%s/%s", dir, c[i].name);
    assert_int_equal(access(p, F_OK) == 0, c[i].stays);
  }
  assert_int_equal(fr_out_stage_publish(&s, NULL, &err), FR_OK); /* nothing staged */
  assert_int_equal(access(s.stage, F_OK), -1);
}

/* Reads are bounded: a file over FR_CSV_MAX_BYTES is refused unread (a sparse file, no
 * disk used), a header over FR_CSV_MAX_COLS columns before its names are stored, and a wide
 * table allocates rows as its text holds them (one row of 60000 columns took 491 MB). */
static void test_csv_read_limits(void **state) {
  (void)state;
  frTable t;
  frError err;
  write_text(TMPDIR "/big.csv", "");
  assert_int_equal(truncate(TMPDIR "/big.csv", (off_t)FR_CSV_MAX_BYTES + (1 << 20)), 0);
  assert_int_equal(fr_csv_load(TMPDIR "/big.csv", &t, &err), FR_ERR_INPUT);
  assert_non_null(
      strstr(err.msg, "big.csv: expected a CSV file of at most 256 MiB, found 257.0 MiB"));
  remove(TMPDIR "/big.csv");
  size_t n = 70000;
  char *text = malloc(8 * n + 8);
  assert_non_null(text);
  size_t k = 0;
  for (size_t c = 0; c < n; c++)
    k += (size_t)sprintf(text + k, "%sa", c ? "," : "");
  text[k] = '\0';
  write_text(TMPDIR "/wide.csv", text);
  assert_int_equal(fr_csv_load(TMPDIR "/wide.csv", &t, &err), FR_ERR_INPUT);
  assert_non_null(
      strstr(err.msg, "wide.csv:1:1: header: expected at most 65536 columns, found 70000"));
  n = 60000, k = 0; /* distinct names: a name given twice is an error */
  for (size_t c = 0; c < n; c++)
    k += (size_t)sprintf(text + k, "%sa%zu", c ? "," : "", c);
  k += (size_t)sprintf(text + k, "\n");
  for (size_t c = 0; c < n; c++)
    k += (size_t)sprintf(text + k, "%s1", c ? "," : "");
  text[k] = '\0';
  write_text(TMPDIR "/wide.csv", text);
  assert_int_equal(fr_csv_load(TMPDIR "/wide.csv", &t, &err), FR_OK);
  assert_int_equal(t.ncol, n);
  assert_int_equal(t.nrow, 1);
  fr_table_free(&t);
  remove(TMPDIR "/wide.csv");
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_csv_round_trip),       cmocka_unit_test(test_csv_read_errors),
      cmocka_unit_test(test_csv_read_halves),      cmocka_unit_test(test_json_round_trip),
      cmocka_unit_test(test_atomic_files),         cmocka_unit_test(test_plot_png),
      cmocka_unit_test(test_plot_without_gnuplot), cmocka_unit_test(test_csv_read_limits),
      cmocka_unit_test(test_staged_names),         cmocka_unit_test(test_stale_stages),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
