/* Tests of src/study/study.c: the names a study gives files (cases, factors) follow the
 * file-name rule and no two are alike, each refusal at its file:line:col; outputs listed
 * twice are refused; a design above the case limit is refused with its count unless the
 * limit is raised, and a 66000-case design loads at once (each factor checked at its ends,
 * not at each value); a whole-number key is still checked inside a range; the merge's
 * study.json reader applies the same rule. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "flexride/study.h"
#include "study_internal.h"

#define TMPDIR FR_BINARY_DIR "/test_study_tmp"
#define STUDY TMPDIR "/study.yaml"
#define HEAD "name: t\nscenario: " FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml\n"

static void write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

/* The study text loaded with the case limit max: FR_OK, or FR_ERR_INPUT with a message
 * holding `fragment`. */
static frStudy *load(const char *text, size_t max, const char *fragment) {
  mkdir(TMPDIR, 0755);
  write_text(STUDY, text);
  frError err;
  fr_error_clear(&err);
  frStudy *s = NULL;
  frStatus st = fr_study_load(STUDY, max, &s, &err);
  if (!fragment) {
    if (st != FR_OK) fail_msg("refused: %s", err.msg);
    return s;
  }
  assert_int_equal(st, FR_ERR_INPUT);
  assert_null(s);
  if (!strstr(err.msg, fragment)) fail_msg("'%s' not in '%s'", fragment, err.msg);
  return NULL;
}

static void test_names_refused(void **state) {
  (void)state;
  static const char *const bad[] = {"../../evil", "/tmp/evil", "..",     ".", ".hidden", "-rf",
                                    "a/b",        "a b",       "x\\\\y", "",  "tab\\t"};
  char text[1024], want[256];
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(text, sizeof text,
             HEAD "design: cases\nfactors:\n  - {name: speed, keys: [speed]}\ncases:\n"
                  "  - {name: \"%s\", values: [30]}\n",
             bad[i]);
    load(text, 0,
         "study.yaml:7:12: cases.0.name: expected a name of 1 to 63 letters, digits "
         "and _ . + - (the first neither '.' nor '-'), found '");
    snprintf(text, sizeof text, HEAD "factors:\n  - {name: \"%s\", keys: [speed], values: [30]}\n",
             bad[i]);
    snprintf(want, sizeof want, "study.yaml:4:12: factors.0.name: expected a name of 1 to 63");
    load(text, 0, want);
  }
  /* 64 characters: one too many */
  load(HEAD "factors:\n  - {name: "
            "abcdefghijabcdefghijabcdefghijabcdefghijabcdefghijabcdefghijabcd, keys: [speed], "
            "values: [30]}\n",
       0, "expected a string of at most 63 characters, found 64 characters");
  load(HEAD "factors:\n  - {name: Error, keys: [speed], values: [30]}\n", 0,
       "factors.0.name: expected a factor name other than sweep.csv's columns case, status and "
       "error, found 'Error'");
}

static void test_names_accepted(void **state) {
  (void)state;
  frStudy *s = load(HEAD "design: cases\nfactors:\n  - {name: v_1.5+x-y, keys: [speed]}\n"
                         "cases:\n  - {name: A-1, values: [30]}\n  - {name: a..b, values: [31]}\n"
                         "  - {name: 0123456789012345678901234567890123456789012345678901234567"
                         "89012, values: [32]}\n",
                    0, NULL);
  assert_int_equal(s->ncase, 3);
  assert_string_equal(s->factor[0].name, "v_1.5+x-y");
  assert_string_equal(s->cases[1].name, "a..b");
  char p[512];
  frError err;
  assert_int_equal(fr_study_case_path(s, 1, "/d", "/summary.json", p, sizeof p, &err), FR_OK);
  assert_string_equal(p, "/d/cases/a..b/summary.json");
  fr_study_free(s);
}

static void test_twins(void **state) {
  (void)state;
  load(HEAD "factors:\n  - {name: sp, keys: [speed], values: [30]}\n"
            "  - {name: SP, keys: [damper_scale], values: [1]}\n",
       0,
       "study.yaml:5:12: factors.1.name: expected a factor name of its own, found 'SP' (the "
       "factor at " STUDY ":4:12)");
  load(HEAD "design: cases\nfactors:\n  - {name: speed, keys: [speed]}\ncases:\n"
            "  - {name: A, values: [30]}\n  - {name: B, values: [31]}\n"
            "  - {name: b, values: [32]}\n  - {name: a, values: [33]}\n",
       0,
       "study.yaml:9:12: cases.2.name: expected a case name of its own, found 'b' (the case "
       "at " STUDY ":8:12;");
  load(HEAD "factors:\n  - {name: sp, keys: [speed], values: [30]}\n"
            "outputs: [points.driver_seat.z.rmsi_peak, points.driver_seat.z.rmsi_peak]\n",
       0, "outputs: expected each output once, found 'points.driver_seat.z.rmsi_peak' twice");
  /* the first repeated name in file order, and its first twin */
  char names[5][8] = {"c", "x", "C", "X", "c"};
  size_t twin = 0;
  assert_int_equal(fr_study_twin(names[0], sizeof names[0], 5, &twin), 2);
  assert_int_equal(twin, 0);
  assert_int_equal(fr_study_twin(names[0], sizeof names[0], 2, &twin), 2);
}

static double fr_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void test_case_limit(void **state) {
  (void)state;
  static const char many[] = HEAD "factors:\n  - {name: speed, keys: [speed], range: [17, 40, "
                                  "33000]}\n  - {name: d, keys: [damper_scale], values: [1, "
                                  "1.2]}\n";
  load(many, 0,
       "study.yaml:4:6: factors: expected at most 10000 cases (--max-cases N runs up "
       "to 100000), found 66000");
  load(many, 65999, "expected at most 65999 cases");
  double t0 = fr_now();
  frStudy *s = load(many, 66000, NULL);
  double t = fr_now() - t0;
  assert_int_equal(s->ncase, 66000);
  assert_string_equal(s->cases[65999].name, "65999");
  fr_study_free(s);
  if (t > 5.0) fail_msg("a 66000-case study took %.1f s to load", t); /* 48 s checking each */
  /* the limit at most FR_STUDY_MAX_CASES, whatever is asked */
  load(HEAD "factors:\n  - {name: a, keys: [speed], range: [17, 40, 100000]}\n"
            "  - {name: b, keys: [damper_scale], values: [1, 1.2]}\n",
       1000000, "expected at most 100000 cases (--max-cases N runs up to 100000), found 200000");
  load(HEAD "design: lhs\nsamples: 10001\nfactors:\n  - {name: a, keys: [speed], range: [17, "
            "40]}\n",
       0, "study.yaml:4:10: samples: expected at most 10000 cases");
  load(
      HEAD "design: cases\nfactors:\n  - {name: a, keys: [speed]}\ncases:\n"
           "  - {name: x, values: [30]}\n  - {name: y, values: [31]}\n",
      1,
      "study.yaml:7:6: cases: expected at most 1 cases (--max-cases N runs up to 100000), found 2");
}

/* A factor is checked at its ends and, inside, at its first value a whole-number key
 * refuses; a list at its extremes. */
static void test_checked_values(void **state) {
  (void)state;
  load(HEAD "factors:\n  - {name: m, keys: [body.modes], range: [10, 20, 4]}\n", 0,
       "study.yaml:4:12: factor m at 13.3333: --set:1:12: body.modes: expected an integer");
  frStudy *s =
      load(HEAD "factors:\n  - {name: m, keys: [body.modes], range: [10, 20, 3]}\n", 0, NULL);
  assert_int_equal(s->ncase, 3);
  fr_study_free(s);
  load(HEAD "factors:\n  - {name: d, keys: [damper_scale], values: [0.8, 1.2, -0.5, 1]}\n", 0,
       "study.yaml:4:12: factor d at -0.5: ");
  load(HEAD "factors:\n  - {name: d, keys: [damper_scale], range: [-1, 1, 3]}\n", 0,
       "factor d at -1: ");
}

/* study.json of a sweep folder: the same names refused. */
static void test_json_names(void **state) {
  (void)state;
  static const char *const json =
      "{\"cases\": [{\"name\": \"%s\", \"set\": [], \"values\": [0.8]}, {\"name\": \"%s\", "
      "\"set\": [], \"values\": [1.2]}], \"design\": \"factorial\", \"factors\": [{\"keys\": "
      "[\"damper_scale\"], \"name\": \"%s\", \"range\": [0, 0], \"values\": [0.8, 1.2]}], "
      "\"outputs\": [\"x\"], \"scenario\": \"s.yaml\", \"study\": \"j\"}";
  static const char *const cases[][4] = {
      {"../x", "b", "d", "case 0: expected a name of 1 to 63"},
      {"a", "/etc", "d", "case 1: expected a name of 1 to 63"},
      {"a", "b", "../d", "factor 1: expected a name of 1 to 63"},
      {"a", "A", "d", "case 1: expected a name of its own, found 'A' (case 0)"},
      {"a", "b", "d", NULL}};
  char text[1024];
  mkdir(TMPDIR, 0755);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    snprintf(text, sizeof text, json, cases[i][0], cases[i][1], cases[i][2]);
    write_text(TMPDIR "/study.json", text);
    frStudy *s = NULL;
    frError err;
    fr_error_clear(&err);
    frStatus st = fr_study_from_json(TMPDIR "/study.json", &s, &err);
    if (!cases[i][3]) {
      assert_int_equal(st, FR_OK);
      assert_int_equal(s->ncase, 2);
      fr_study_free(s);
      continue;
    }
    assert_int_equal(st, FR_ERR_INPUT);
    if (!strstr(err.msg, cases[i][3])) fail_msg("'%s' not in '%s'", cases[i][3], err.msg);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_names_refused),  cmocka_unit_test(test_names_accepted),
      cmocka_unit_test(test_twins),          cmocka_unit_test(test_case_limit),
      cmocka_unit_test(test_checked_values), cmocka_unit_test(test_json_names),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
