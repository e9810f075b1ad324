/* Tests of src/config*.c: a small vehicle-like schema read with the accessors, the malformed
 * inputs of tests/malformed/ against their exact messages (tests/malformed/EXPECTED.tsv),
 * defaults, relative paths, --set overrides and the resolved-values JSON. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <jansson.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "config_internal.h"
#include "flexride/config.h"

/* ---- the schema: a vehicle-like reader written with the accessors ---- */

typedef struct tVehicle {
  char name[32];       /* vehicle name */
  double mass;         /* chassis mass [kg] */
  double inertia[3];   /* principal inertias [kg m^2] */
  double cg[3];        /* centre of mass [m] */
  int kind;            /* 0 rigid, 1 flexible */
  long modes;          /* number of elastic modes [-] */
  char deck[256];      /* FE deck path, "" if none */
  double dt;           /* step [s] */
  int settle;          /* settle before the event */
  double duration;     /* event duration [s] */
  double curve[16][2]; /* damper curve [m/s, N] */
  size_t ncurve;       /* rows of curve */
  double bar_h[4];     /* bar heights [m] */
  double bar_w[4];     /* bar widths [m] */
  size_t nbars;        /* number of bars */
  double speeds[8];    /* speeds [km/h] */
  size_t nspeeds;      /* count of speeds */
} tVehicle;

static const char *const kinds[] = {"rigid", "flexible", NULL};

static frStatus read_body(frCfg root, tVehicle *v, frError *err) {
  frCfg body, solver;
  frStatus s;
  if ((s = fr_cfg_map(root, "body", FR_OPTIONAL, &body, err))) return s;
  if ((s = fr_cfg_choice(body, "kind", FR_OPTIONAL, kinds, &v->kind, err))) return s;
  if ((s = fr_cfg_int(body, "modes", FR_OPTIONAL, 1, 200, &v->modes, err))) return s;
  if ((s = fr_cfg_file(body, "deck", FR_OPTIONAL, v->deck, sizeof v->deck, err))) return s;
  if ((s = fr_cfg_map(root, "solver", FR_OPTIONAL, &solver, err))) return s;
  if ((s = fr_cfg_real(solver, "dt", FR_OPTIONAL, FR_BOUND_POS, &v->dt, err))) return s;
  if ((s = fr_cfg_bool(solver, "settle", FR_OPTIONAL, &v->settle, err))) return s;
  return fr_cfg_real(solver, "duration", FR_OPTIONAL, FR_BOUND_RANGE(0.1, 60), &v->duration, err);
}

static frStatus read_road(frCfg root, tVehicle *v, frError *err) {
  frCfg damper, road, bars;
  frStatus s;
  if ((s = fr_cfg_map(root, "damper", FR_OPTIONAL, &damper, err))) return s;
  if ((s = fr_cfg_table(damper, "curve", FR_OPTIONAL, 2, 16, &v->curve[0][0], &v->ncurve, err)))
    return s;
  if ((s = fr_cfg_map(root, "road", FR_OPTIONAL, &road, err))) return s;
  if ((s = fr_cfg_seq(road, "bars", FR_OPTIONAL, &bars, &v->nbars, err))) return s;
  if (v->nbars > 4)
    return fr_cfg_error(road, "bars", err, "expected at most 4 bars, found %zu", v->nbars);
  for (size_t i = 0; i < v->nbars; i++) {
    frCfg bar = fr_cfg_item(bars, i);
    if ((s = fr_cfg_real(bar, "height", FR_REQUIRED, FR_BOUND_POS, &v->bar_h[i], err))) return s;
    if ((s = fr_cfg_real(bar, "width", FR_REQUIRED, FR_BOUND_POS, &v->bar_w[i], err))) return s;
  }
  return fr_cfg_real_list(road, "speeds", FR_OPTIONAL, 8, FR_BOUND_POS, v->speeds, &v->nspeeds,
                          err);
}

/* Read a whole document with defaults, then the unknown-key check. */
static frStatus read_vehicle(frDoc *doc, tVehicle *v, frError *err) {
  memset(v, 0, sizeof *v);
  snprintf(v->name, sizeof v->name, "unnamed");
  v->modes = 12;
  v->dt = 0.001;
  v->settle = 1;
  v->duration = 2.0;
  frCfg root = fr_doc_root(doc), chassis;
  frStatus s;
  if ((s = fr_cfg_string(root, "name", FR_OPTIONAL, v->name, sizeof v->name, err))) return s;
  if ((s = fr_cfg_map(root, "chassis", FR_REQUIRED, &chassis, err))) return s;
  if ((s = fr_cfg_real(chassis, "mass", FR_REQUIRED, FR_BOUND_POS, &v->mass, err))) return s;
  if ((s = fr_cfg_reals(chassis, "inertia", FR_REQUIRED, 3, FR_BOUND_POS, v->inertia, err)))
    return s;
  if ((s = fr_cfg_reals(chassis, "cg", FR_REQUIRED, 3, FR_BOUND_ANY, v->cg, err))) return s;
  if ((s = read_body(root, v, err))) return s;
  if ((s = read_road(root, v, err))) return s;
  return fr_doc_check_unknown(doc, err);
}

/* Load text (named name, folder dir), apply the --set overrides, read it. */
static frStatus load_read(const char *name, const char *dir, const char *text,
                          const char *const *sets, tVehicle *v, frDoc **out, frError *err) {
  frDoc *doc = NULL;
  frStatus s = fr_doc_read_string(name, dir, text, strlen(text), &doc, err);
  for (size_t i = 0; s == FR_OK && sets && sets[i]; i++)
    s = fr_doc_set(doc, sets[i], err);
  if (s == FR_OK) s = read_vehicle(doc, v, err);
  if (out && s == FR_OK)
    *out = doc;
  else
    fr_doc_free(doc);
  return s;
}

static const char good_text[] = "# a vehicle\n"
                                "name: sedan\n"
                                "chassis:\n"
                                "  mass: 1450.5     # kg\n"
                                "  inertia: [450, 1900, 2100]\n"
                                "  cg: [1.2, -0.0, 0.55]\n"
                                "body: {kind: flexible, modes: 24}\n"
                                "solver:\n"
                                "  dt: 2.5e-4\n"
                                "  settle: false\n"
                                "damper:\n"
                                "  curve:\n"
                                "    - [-1.0, -2000]\n"
                                "    - [0, 0]\n"
                                "    - [1.0, 3000]\n"
                                "road:\n"
                                "  bars:\n"
                                "    - {height: 0.01, width: 0.1}\n"
                                "    - height: 0.02\n"
                                "      width: 0.2\n"
                                "  speeds: [20, 40, .5]\n";

/* ---- positive tests ---- */

static void test_good_values(void **state) {
  (void)state;
  tVehicle v;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(load_read("good", NULL, good_text, NULL, &v, NULL, &err), FR_OK);
  assert_string_equal(v.name, "sedan");
  assert_true(v.mass == 1450.5);
  assert_true(v.inertia[0] == 450 && v.inertia[1] == 1900 && v.inertia[2] == 2100);
  assert_true(v.cg[0] == 1.2 && v.cg[1] == 0.0 && v.cg[2] == 0.55);
  assert_int_equal(v.kind, 1);
  assert_int_equal(v.modes, 24);
  assert_true(v.dt == 2.5e-4);
  assert_int_equal(v.settle, 0);
  assert_true(v.duration == 2.0); /* default */
  assert_int_equal(v.ncurve, 3);
  assert_true(v.curve[0][0] == -1.0 && v.curve[0][1] == -2000 && v.curve[2][1] == 3000);
  assert_int_equal(v.nbars, 2);
  assert_true(v.bar_h[1] == 0.02 && v.bar_w[1] == 0.2);
  assert_int_equal(v.nspeeds, 3);
  assert_true(v.speeds[2] == 0.5);
}

static void test_defaults_and_resolved(void **state) {
  (void)state;
  tVehicle v;
  frError err;
  frDoc *doc = NULL;
  const char *text = "chassis: {mass: 1000, inertia: [1, 2, 3], cg: [0, 0, 0.5]}\n";
  assert_int_equal(load_read("min", NULL, text, NULL, &v, &doc, &err), FR_OK);
  assert_string_equal(v.name, "unnamed");
  assert_int_equal(v.kind, 0);
  assert_int_equal(v.modes, 12);
  assert_true(v.dt == 0.001 && v.settle == 1 && v.duration == 2.0);
  assert_int_equal(v.nbars, 0);
  assert_int_equal(v.nspeeds, 0);
  json_t *j = fr_doc_resolved_json(doc);
  char *dump = json_dumps(j, JSON_SORT_KEYS | JSON_COMPACT);
  assert_string_equal(
      dump, "{\"body\":{\"deck\":\"\",\"kind\":\"rigid\",\"modes\":12},"
            "\"chassis\":{\"cg\":[0.0,0.0,0.5],\"inertia\":[1.0,2.0,3.0],\"mass\":1000.0},"
            "\"damper\":{\"curve\":[]},\"name\":\"unnamed\","
            "\"road\":{\"bars\":[],\"speeds\":[]},"
            "\"solver\":{\"dt\":0.001,\"duration\":2.0,\"settle\":true}}");
  free(dump);
  json_decref(j);
  fr_doc_free(doc);
}

/* A section whose keys are all commented out reads as absent: defaults apply. */
static void test_empty_section(void **state) {
  (void)state;
  tVehicle v;
  frError err;
  const char *text = "chassis: {mass: 1000, inertia: [1, 2, 3], cg: [0, 0, 0.5]}\n"
                     "body:\n"
                     "  # kind: flexible\n"
                     "road:\n"
                     "  bars:\n";
  assert_int_equal(load_read("e", NULL, text, NULL, &v, NULL, &err), FR_OK);
  assert_int_equal(v.kind, 0);
  assert_int_equal(v.modes, 12);
  assert_int_equal(v.nbars, 0);
  assert_int_equal(load_read("e", NULL, "chassis:\n", NULL, &v, NULL, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "e:1:1: chassis.mass: expected key 'mass' in 'chassis'");
}

static void test_resolved_sequences(void **state) {
  (void)state;
  tVehicle v;
  frError err;
  frDoc *doc = NULL;
  assert_int_equal(load_read("good", NULL, good_text, NULL, &v, &doc, &err), FR_OK);
  json_t *j = fr_doc_resolved_json(doc);
  json_t *bars = json_object_get(json_object_get(j, "road"), "bars");
  assert_true(json_is_array(bars));
  assert_int_equal(json_array_size(bars), 2);
  assert_true(json_real_value(json_object_get(json_array_get(bars, 1), "width")) == 0.2);
  json_t *curve = json_object_get(json_object_get(j, "damper"), "curve");
  assert_true(json_real_value(json_array_get(json_array_get(curve, 2), 1)) == 3000.0);
  assert_string_equal(json_string_value(json_object_get(json_object_get(j, "body"), "kind")),
                      "flexible");
  assert_true(json_real_value(json_object_get(json_object_get(j, "solver"), "dt")) == 2.5e-4);
  assert_true(json_is_false(json_object_get(json_object_get(j, "solver"), "settle")));
  /* the same input gives the same resolved output, byte for byte */
  frDoc *doc2 = NULL;
  assert_int_equal(load_read("good", NULL, good_text, NULL, &v, &doc2, &err), FR_OK);
  json_t *j2 = fr_doc_resolved_json(doc2);
  char *a = json_dumps(j, JSON_SORT_KEYS), *b = json_dumps(j2, JSON_SORT_KEYS);
  assert_string_equal(a, b);
  free(a);
  free(b);
  json_decref(j);
  json_decref(j2);
  fr_doc_free(doc);
  fr_doc_free(doc2);
}

static void test_relative_paths(void **state) {
  (void)state;
  frError err;
  frDoc *doc = NULL;
  const char *text = "a: body.bdf\nb: /abs/x.bdf\nc: ../decks/y.bdf\nd: sub/z.bdf\n";
  assert_int_equal(fr_doc_read_string("v.yaml", "/data/cars", text, strlen(text), &doc, &err),
                   FR_OK);
  assert_int_equal(fr_doc_set(doc, "d=rel/w.bdf", &err), FR_OK);
  frCfg r = fr_doc_root(doc);
  char p[256];
  assert_int_equal(fr_cfg_path(r, "a", FR_REQUIRED, p, sizeof p, &err), FR_OK);
  assert_string_equal(p, "/data/cars/body.bdf");
  assert_int_equal(fr_cfg_path(r, "b", FR_REQUIRED, p, sizeof p, &err), FR_OK);
  assert_string_equal(p, "/abs/x.bdf");
  assert_int_equal(fr_cfg_path(r, "c", FR_REQUIRED, p, sizeof p, &err), FR_OK);
  assert_string_equal(p, "/data/cars/../decks/y.bdf");
  /* a value given on the command line is relative to the current folder */
  assert_int_equal(fr_cfg_path(r, "d", FR_REQUIRED, p, sizeof p, &err), FR_OK);
  assert_string_equal(p, "rel/w.bdf");
  assert_int_equal(fr_cfg_path(r, "a", FR_REQUIRED, p, 10, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "v.yaml:1:4: a: expected a file path of at most 9 characters, "
                               "found 19 characters");
  assert_int_equal(fr_doc_check_unknown(doc, &err), FR_OK);
  fr_doc_free(doc);
  /* fr_doc_load takes the folder of the file; an existing file passes fr_cfg_file */
  assert_int_equal(fr_doc_load(FR_SOURCE_DIR "/tests/malformed/deck_folder.yaml", &doc, &err),
                   FR_OK);
  assert_string_equal(fr_doc_dir(doc), FR_SOURCE_DIR "/tests/malformed");
  fr_doc_free(doc);
  text = "deck: ../test_config.c\n";
  assert_int_equal(
      fr_doc_read_string("t", FR_SOURCE_DIR "/tests/malformed", text, strlen(text), &doc, &err),
      FR_OK);
  assert_int_equal(fr_cfg_file(fr_doc_root(doc), "deck", FR_REQUIRED, p, sizeof p, &err), FR_OK);
  assert_string_equal(p, FR_SOURCE_DIR "/tests/malformed/../test_config.c");
  fr_doc_free(doc);
}

static void test_set_overrides(void **state) {
  (void)state;
  tVehicle v;
  frError err;
  frDoc *doc = NULL;
  const char *const sets[] = {"solver.dt=0.00025",                      /* existing nested key */
                              "chassis.cg.2=0.6",                       /* sequence item */
                              "road.bars.1.height=0.03",                /* key in a sequence item */
                              "road.bars.2={height: 0.04, width: 0.4}", /* append an item */
                              "road.bars.3.height=0.05", /* append by a key of the new item */
                              "road.bars.3.width=0.5",
                              "chassis.inertia=[4, 5, 6]", /* flow sequence */
                              "body.kind=rigid",           /* inline mapping key */
                              "damper.curve=[[0, 0], [2, 10]]",
                              "name='a b'",
                              "solver.duration=5", /* key added to a mapping */
                              NULL};
  assert_int_equal(load_read("good", NULL, good_text, sets, &v, &doc, &err), FR_OK);
  assert_true(v.dt == 0.00025);
  assert_true(v.cg[2] == 0.6 && v.cg[0] == 1.2);
  assert_true(v.bar_h[1] == 0.03 && v.bar_w[1] == 0.2);
  assert_int_equal(v.nbars, 4);
  assert_true(v.bar_h[2] == 0.04 && v.bar_w[2] == 0.4);
  assert_true(v.bar_h[3] == 0.05 && v.bar_w[3] == 0.5);
  assert_true(v.inertia[0] == 4 && v.inertia[2] == 6);
  assert_int_equal(v.kind, 0);
  assert_int_equal(v.ncurve, 2);
  assert_true(v.curve[1][1] == 10);
  assert_string_equal(v.name, "a b");
  assert_true(v.duration == 5);
  json_t *j = fr_doc_resolved_json(doc);
  assert_true(json_real_value(json_object_get(json_object_get(j, "solver"), "dt")) == 0.00025);
  json_decref(j);
  fr_doc_free(doc);
  /* missing mappings are created, also on an empty document */
  const char *const sets2[] = {"chassis.mass=900", "chassis.inertia=[1, 1, 1]",
                               "chassis.cg=[0, 0, 0]", "solver.dt=1e-3", NULL};
  assert_int_equal(load_read("empty", NULL, "", sets2, &v, NULL, &err), FR_OK);
  assert_true(v.mass == 900 && v.dt == 1e-3);
}

static void test_set_after_read(void **state) {
  (void)state;
  frError err;
  frDoc *doc = NULL;
  assert_int_equal(fr_doc_read_string("t", NULL, "a: 1\n", 5, &doc, &err), FR_OK);
  double a = 0;
  assert_int_equal(fr_cfg_real(fr_doc_root(doc), "a", FR_REQUIRED, FR_BOUND_ANY, &a, &err), FR_OK);
  assert_int_equal(fr_doc_set(doc, "a=2", &err), FR_ERR_USAGE);
  fr_doc_free(doc);
}

static void test_numbers(void **state) {
  (void)state;
  static const char *const ok[] = {"1", "-2", "+3", "1.5", ".5", "5.", "1e-3", "2.5E+4", NULL};
  static const char *const bad[] = {"0x10",  "1_000", "1e",  "e3", ".",  "-",
                                    "1.2.3", "inf",   "nan", "",   " 1", NULL};
  for (size_t i = 0; ok[i]; i++)
    assert_true(fr_text_is_number(ok[i]));
  for (size_t i = 0; bad[i]; i++)
    assert_false(fr_text_is_number(bad[i]));
  frError err;
  frDoc *doc = NULL;
  const char *text = "a: 3\nb: -7\nc: 2.0\nd: 99999999999999999999\ne: 0.1\n";
  assert_int_equal(fr_doc_read_string("n", NULL, text, strlen(text), &doc, &err), FR_OK);
  frCfg r = fr_doc_root(doc);
  long k = 0;
  assert_int_equal(fr_cfg_int(r, "a", FR_REQUIRED, 0, 10, &k, &err), FR_OK);
  assert_int_equal(k, 3);
  assert_int_equal(fr_cfg_int(r, "b", FR_REQUIRED, LONG_MIN, LONG_MAX, &k, &err), FR_OK);
  assert_int_equal(k, -7);
  assert_int_equal(fr_cfg_int(r, "c", FR_REQUIRED, 0, LONG_MAX, &k, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "n:3:4: c: expected an integer >= 0, found 2.0");
  assert_int_equal(fr_cfg_int(r, "d", FR_REQUIRED, LONG_MIN, LONG_MAX, &k, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "n:4:4: d: expected an integer, found 99999999999999999999");
  double x = 0;
  assert_int_equal(fr_cfg_real(r, "e", FR_REQUIRED, FR_BOUND_ANY, &x, &err), FR_OK);
  assert_true(x == 0.1); /* correctly rounded, as the C library's strtod */
  fr_doc_free(doc);
}

static void test_edit_distance(void **state) {
  (void)state;
  assert_int_equal(fr_edit_distance("dtt", "dt"), 1);
  assert_int_equal(fr_edit_distance("kitten", "sitting"), 3);
  assert_int_equal(fr_edit_distance("mass", "mass"), 0);
  assert_int_equal(fr_edit_distance("sitffness", "stiffness"), 1); /* transposition */
  assert_int_equal(fr_edit_distance("", "abc"), 3);
  const char *const names[] = {"dt", "settle", "duration"};
  assert_string_equal(fr_suggest("dtt", names, 3), "dt");
  assert_string_equal(fr_suggest("setle", names, 3), "settle");
  assert_null(fr_suggest("colour", names, 3));
}

static void test_walk(void **state) {
  (void)state;
  frError err;
  frDoc *doc = NULL;
  const char *text = "x: {p: 1, q: [1, 2, 3]}\n";
  assert_int_equal(fr_doc_read_string("w", NULL, text, strlen(text), &doc, &err), FR_OK);
  frCfg r = fr_doc_root(doc), x, q;
  assert_int_equal(fr_cfg_kind(r), FR_CFG_MAPPING);
  assert_int_equal(fr_cfg_map(r, "x", FR_REQUIRED, &x, &err), FR_OK);
  assert_int_equal(fr_cfg_size(x), 2);
  char key[16];
  assert_string_equal(fr_cfg_key_at(x, 1, key, sizeof key), "q");
  assert_null(fr_cfg_key_at(x, 2, key, sizeof key));
  size_t n = 0;
  assert_int_equal(fr_cfg_seq(x, "q", FR_REQUIRED, &q, &n, &err), FR_OK);
  assert_int_equal(fr_cfg_kind(q), FR_CFG_SEQUENCE);
  assert_int_equal(n, 3);
  double v = 0;
  assert_int_equal(fr_cfg_item_real(q, 2, FR_BOUND_ANY, &v, &err), FR_OK);
  assert_true(v == 3);
  assert_int_equal(fr_cfg_kind(fr_cfg_item(q, 0)), FR_CFG_SCALAR);
  /* an item past the end, as a number and as a string: an error at the list */
  fr_error_clear(&err);
  assert_int_equal(fr_cfg_item_real(q, 3, FR_BOUND_ANY, &v, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "w:1:15: x.q.3: expected an item 3, found none");
  char s[8];
  fr_error_clear(&err);
  assert_int_equal(fr_cfg_item_string(q, 4, s, sizeof s, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "w:1:15: x.q.4: expected an item 4, found none");
  assert_int_equal(fr_cfg_item_string(q, 1, s, sizeof s, &err), FR_OK);
  assert_string_equal(s, "2");
  /* p was never asked for */
  assert_int_equal(fr_doc_check_unknown(doc, &err), FR_ERR_INPUT);
  assert_string_equal(err.msg, "w:1:5: x.p: unknown key (known keys here: 'q')");
  fr_doc_free(doc);
}

/* ---- malformed inputs: tests/malformed/EXPECTED.tsv holds file, --set (or -), message ---- */

static void test_malformed(void **state) {
  (void)state;
  assert_int_equal(chdir(FR_SOURCE_DIR "/tests/malformed"), 0);
  FILE *f = fopen("EXPECTED.tsv", "r");
  assert_non_null(f);
  char line[2048];
  int cases = 0, failed = 0;
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\n")] = '\0';
    if (!line[0] || line[0] == '#') continue;
    char *file = line, *set = strchr(file, '\t'), *want = set ? strchr(set + 1, '\t') : NULL;
    assert_non_null(want);
    *set++ = '\0';
    *want++ = '\0';
    frDoc *doc = NULL;
    frError err;
    fr_error_clear(&err);
    tVehicle v;
    frStatus s = fr_doc_load(file, &doc, &err);
    if (s == FR_OK && strcmp(set, "-")) s = fr_doc_set(doc, set, &err);
    if (s == FR_OK) s = read_vehicle(doc, &v, &err);
    fr_doc_free(doc);
    cases++;
    if (s != FR_ERR_INPUT || fr_status_exit_code(s) != 2 || strcmp(err.msg, want)) {
      print_error("%s [%s]\n  want: %s\n  got:  %s (%s)\n", file, set, want, err.msg,
                  fr_status_str(s));
      failed++;
    }
  }
  fclose(f);
  assert_int_equal(failed, 0);
  assert_true(cases >= 25);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_good_values),        cmocka_unit_test(test_defaults_and_resolved),
      cmocka_unit_test(test_resolved_sequences), cmocka_unit_test(test_empty_section),
      cmocka_unit_test(test_relative_paths),     cmocka_unit_test(test_set_overrides),
      cmocka_unit_test(test_set_after_read),     cmocka_unit_test(test_numbers),
      cmocka_unit_test(test_edit_distance),      cmocka_unit_test(test_walk),
      cmocka_unit_test(test_malformed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
