/* End-to-end tests of `flexride beam`: the paper's Table 1 scenario run as a process (all 8
 * modes within 0.5 % of the paper, exact and FE within 0.05 %, modal and Newmark RMSI
 * within 1 %), identical outputs on a rerun, an impulse met after the record ends warns,
 * the study outputs, and bad input (region
 * outside [0, L], overlapping regions, non-positive EI or m, zero speed) exiting 2 with a
 * file:line:col message and no output folder. */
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

#define TMP FR_BINARY_DIR "/cli_beam_tmp"
#define CLI FR_BINARY_DIR "/tools/flexride"
#define SCN FR_SOURCE_DIR "/scenarios"

static int run_cli(const char *args) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "cd '%s' && '%s' beam %s >stdout.txt 2>stderr.txt", TMP, CLI, args);
  int ws = system(cmd);
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : -1;
}

static char *read_text(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return NULL;
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *buf = calloc((size_t)n + 1, 1);
  if (buf && fread(buf, 1, (size_t)n, fp) != (size_t)n) buf[0] = '\0';
  fclose(fp);
  return buf;
}

static int exists(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0;
}

static int setup(void **state) {
  (void)state;
  return system("rm -rf '" TMP "' && mkdir -p '" TMP "'") == 0 ? 0 : -1;
}

static void test_paper_table1(void **state) {
  (void)state;
  assert_int_equal(run_cli("'" SCN "/paper_table1.yaml' --out paper"), 0);
  char *out = read_text(TMP "/stdout.txt");
  assert_non_null(out);
  assert_non_null(strstr(out, "theory"));
  assert_non_null(strstr(out, "paper_diff"));
  assert_non_null(strstr(out, "[Hz]"));
  free(out);
  const char *files[] = {"modes.csv",    "mode_shapes.csv",       "modes.png",
                         "channels.csv", "seat_acceleration.png", "summary.json"};
  for (size_t i = 0; i < 6; i++) {
    char p[512];
    snprintf(p, sizeof p, TMP "/paper/%s", files[i]);
    assert_true(exists(p));
  }
  json_error_t je;
  json_t *s = json_load_file(TMP "/paper/summary.json", 0, &je);
  assert_non_null(s);
  json_t *modes = json_object_get(s, "modes");
  assert_int_equal(json_array_size(modes), 8);
  for (size_t k = 0; k < 8; k++) {
    json_t *m = json_array_get(modes, k);
    assert_true(fabs(json_real_value(json_object_get(m, "paper_diff_pct"))) < 0.5);
    assert_true(fabs(json_real_value(json_object_get(m, "diff_pct"))) < 0.05);
  }
  json_t *pts = json_object_get(json_object_get(s, "forced"), "points");
  const char *names[2] = {"driver", "rear_passenger"};
  for (int p = 0; p < 2; p++) {
    json_t *q = json_object_get(pts, names[p]), *n = json_object_get(q, "newmark");
    assert_non_null(n);
    const char *keys[2] = {"rmsi_peak", "rmsi_mean"};
    for (int j = 0; j < 2; j++) {
      double a = json_real_value(json_object_get(q, keys[j]));
      double b = json_real_value(json_object_get(n, keys[j]));
      assert_true(a > 0 && fabs(a / b - 1.0) < 0.01);
    }
    assert_true(json_real_value(json_object_get(q, "newmark_rms_diff")) < 0.01);
  }
  assert_non_null(json_object_get(s, "resolved"));
  json_decref(s);
}

/* Same input, same output, bit for bit. */
static void test_deterministic(void **state) {
  (void)state;
  const char *args = "'" SCN "/paper_table1.yaml' --set forced.newmark=false "
                     "--set forced.duration=0.6 --set 'forced.convergence=[4]' --out ";
  char a[1024];
  snprintf(a, sizeof a, "%srun1", args);
  assert_int_equal(run_cli(a), 0);
  snprintf(a, sizeof a, "%srun2", args);
  assert_int_equal(run_cli(a), 0);
  const char *files[] = {"channels.csv", "summary.json", "modes.csv", "mode_shapes.csv"};
  for (int i = 0; i < 4; i++) {
    char p1[512], p2[512];
    snprintf(p1, sizeof p1, TMP "/run1/%s", files[i]);
    snprintf(p2, sizeof p2, TMP "/run2/%s", files[i]);
    char *x = read_text(p1), *y = read_text(p2);
    assert_non_null(x);
    assert_non_null(y);
    assert_string_equal(x, y);
    free(x);
    free(y);
  }
}

/* An impulse the rear suspension meets only after the record ends: a warning in stderr and
 * summary.json; the front one meets it within the record and is not named. */
static void test_impulse_late(void **state) {
  (void)state;
  assert_int_equal(run_cli("'" SCN "/paper_table1.yaml' --set forced.newmark=false "
                           "--set forced.duration=0.3 --set 'forced.convergence=[4]' --out late"),
                   0);
  char *e = read_text(TMP "/stderr.txt"), *j = read_text(TMP "/late/summary.json");
  assert_non_null(e);
  assert_non_null(j);
  printf("  %s", e);
  const char *w = "forced.impulse.start: the rear suspension meets the impulse at t = ";
  assert_non_null(strstr(e, w));
  assert_non_null(strstr(e, "not before the record ends (forced.duration 0.3 s)"));
  assert_null(strstr(e, "the front suspension"));
  assert_non_null(strstr(j, w));
  free(e);
  free(j);
}

static void test_study(void **state) {
  (void)state;
  assert_int_equal(run_cli("'" SCN "/beam_study.yaml' --set 'study.positions=[0.1, 0.8]' "
                           "--set 'study.scales=[0, 2]' --set forced.newmark=false "
                           "--set 'forced.convergence=[4]' --out study"),
                   0);
  assert_true(exists(TMP "/study/study_position.csv"));
  assert_true(exists(TMP "/study/study_scale.csv"));
  assert_true(exists(TMP "/study/study.png"));
  char *out = read_text(TMP "/stdout.txt");
  assert_non_null(out);
  assert_non_null(strstr(out, "paper:"));
  assert_non_null(strstr(out, "this model:"));
  free(out);
}

/* A scenario text with one line changed; then the run must fail with code 2, stderr must
 * start with "bad.yaml:LINE:" and name the key, and no output folder may appear. */
static void check_bad(const char *yaml, const char *mark, const char *key) {
  FILE *fp = fopen(TMP "/bad.yaml", "w");
  assert_non_null(fp);
  fputs(yaml, fp);
  fclose(fp);
  assert_int_equal(system("rm -rf '" TMP "/badout'"), 0);
  assert_int_equal(run_cli("bad.yaml --out badout"), 2);
  char *e = read_text(TMP "/stderr.txt");
  assert_non_null(e);
  if (!strstr(e, mark) || !strstr(e, key)) fail_msg("unexpected message: %s", e);
  free(e);
  assert_false(exists(TMP "/badout"));
}

#define HEAD "beam:\n  length: 4.0\n"
#define SUSP                                                                                       \
  "suspensions:\n"                                                                                 \
  "  - {x: 0.0, k_s: 31686.5, c_s: 2200, m_u: 76.279, k_t: 237901.2}\n"                            \
  "  - {x: 4.0, k_s: 40160.0, c_s: 2500, m_u: 80.405, k_t: 293639.1}\n"

static void test_bad_input(void **state) {
  (void)state;
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: 306.6\n  regions:\n"
                 "    - {x_a: 3.5, x_b: 4.2, d_EI: 1e6}\n" SUSP,
            "bad.yaml:6:", "beam.regions.0.x_b: expected a position in");
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: 306.6\n  regions:\n"
                 "    - {x_a: -0.1, x_b: 0.2, d_EI: 1e6}\n" SUSP,
            "bad.yaml:6:", "beam.regions.0.x_a: expected a position in [0, L");
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: 306.6\n  regions:\n"
                 "    - {x_a: 0.0, x_b: 0.5, d_EI: 1e6}\n"
                 "    - {x_a: 0.4, x_b: 0.9, d_EI: 1e6}\n" SUSP,
            "bad.yaml:7:", "beam.regions.1.x_a: expected no overlap");
  check_bad(HEAD "  EI: 0\n  mass_per_length: 306.6\n" SUSP,
            "bad.yaml:3:", "beam.EI: expected a number > 0, found 0");
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: -306.6\n" SUSP,
            "bad.yaml:4:", "beam.mass_per_length: expected a number > 0");
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: 306.6\n  regions:\n"
                 "    - {x_a: 1.0, x_b: 2.0, d_EI: -4e6}\n" SUSP,
            "bad.yaml:6:", "beam.regions.0.d_EI: expected > -EI");
  check_bad(HEAD "  EI: 3.5764e6\n  mass_per_length: 306.6\n" SUSP "forced:\n  speed_kmh: 0\n",
            "bad.yaml:9:", "forced.speed_kmh: expected a number > 0, found 0");
  /* usage errors */
  assert_int_equal(run_cli("--out x"), 2);
  assert_false(exists(TMP "/x"));
  /* without --out the outputs go to out/<scenario name>/ under the working folder */
  assert_int_equal(run_cli("'" SCN "/paper_table1.yaml' --quiet"), 0);
  assert_true(exists(TMP "/out/paper_table1/modes.csv"));
  assert_true(exists(TMP "/out/paper_table1/summary.json"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_paper_table1), cmocka_unit_test(test_deterministic),
      cmocka_unit_test(test_impulse_late), cmocka_unit_test(test_study),
      cmocka_unit_test(test_bad_input),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
