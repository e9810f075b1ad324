/* Conformance of every implementation of the road feature and tire contact model tables, by
 * iterating over their registries (as SUNDIALS test/unit_tests/nvector does for its vectors):
 * each type is reached from YAML by its name; a road feature is zero when its height or
 * amplitude is, continuous in height (and in slope where its shape is smooth), mirror-symmetric
 * where its shape is, linear between consecutive breaks (to round-off, or within the chord
 * error of a sampled curve), and its loader refuses bad parameters at file:line:col; a tire
 * model gives height 0 and slope 0 on a flat road, a continuous effective road (slope too
 * where the model's slope is continuous), a mirror-symmetric one over a symmetric bar, and
 * bad parameters are refused, and its effective road with a work (reused across calls in any
 * order) is the plain one bit for bit over a road of bars, ramps and a random profile. A type
 * without a case here fails the test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <regex.h>
#include <stdio.h>
#include <string.h>

#include "flexride/config.h"
#include "tire_internal.h"
#include "vehicle_test.h"

#define DIR FR_BINARY_DIR "/tests"
#define X0 -1.0 /* test window [m] */
#define X1 6.0
#define HALF_TRACK 0.75 /* [m] */
#define JUMP_TOL 1e-6   /* largest height change across 2e-9 m of a continuous profile [m] */
#define SLOPE_TOL 1e-3  /* largest slope change across 2e-7 m of a smooth profile [-] */
#define ROUND_TOL 1e-12 /* round-off of a height [m] */
#define NBAD 6

/* A refused parameter: the feature's or tire's flow mapping and the key the message names. */
typedef struct frBad {
  const char *yaml;
  const char *key;
} frBad;

/* A representative instance of a road feature type. */
typedef struct frShape {
  const char *yaml;
  double centre;    /* mirror plane x [m] on both tracks (NAN: not symmetric) */
  int odd;          /* 1: point-symmetric about (centre, half the end height) instead */
  int smooth;       /* 1: slope continuous everywhere */
  double chord_tol; /* 0: linear between breaks; else the chord error of its sampling [m] */
} frShape;

typedef struct frFeatureCase {
  const char *name;
  frShape shape[4]; /* ended by a NULL yaml */
  const char *zero; /* an instance of zero height or amplitude */
  frBad bad[NBAD];  /* ended by a NULL yaml */
  double position;  /* where the first shape sits (its x) [m]; NAN: spread along the road */
} frFeatureCase;

/* Chord errors: a 1 - cos pulse of height h, width w in 32 chords: h (2 pi / w)^2 / 2 (w / 32)^2
   / 8 = 2.4e-5 m (h 10 mm, w 0.1 m); a 20 mm half-round bar 80 mm wide (radius r 50 mm) in 32
   chords of 2.5 mm, curved most at its base edge (d = 40 mm): z'' = r^2 / (r^2 - d^2)^1.5 =
   92.6 /m, 92.6 (2.5 mm)^2 / 8 = 7.2e-5 m; the ISO road sampled every s: (sum a_i (2 pi n_i)^2
   + 2 sum a_i 2 pi n_i / fade_in) s^2 / 8 over its bands (amplitude a_i, frequency n_i), 4.9e-5 m
   for class C in 50 bands every 20 mm, 1.1e-4 m for G_d(n0) 1e-4 m^3 in 20 bands every 50 mm;
   a round kerb (a cylinder of radius 0.1 m, its axis 0.09 m below the road) in 32 chords of
   equal angle dt = 51 deg / 32: r (1 - cos dt/2) = 3.1e-6 m normal to it, up to 1.1e-5 m in
   height at its foot (measured; a log's steep side, resting on
   the road, is no smooth profile: test_road_obstacle); a hull from libccd's probe: planar to
   its 1e-10 m. */
static const frFeatureCase fr_features[] = {
    {"flat",
     {{"{type: flat, height: 0.05}", 2.0, 0, 1, 0.0}},
     "{type: flat}",
     {{"{type: flat, height: 20}", "height"}, {"{type: flat, height: .nan}", "height"}},
     NAN},
    {"bar",
     {{"{type: bar, x: 2, height: 0.01, width: 0.05}", 2.0, 0, 0, 0.0},
      {"{type: bar, x: 2, height: 0.02, width: 0.1, shape: trapezoidal, top_width: 0.04}", 2.0, 0,
       0, 0.0},
      {"{type: bar, x: 2, height: 0.02, width: 0.08, shape: half_round}", 2.0, 0, 0, 7.5e-5},
      {"{type: bar, x: 2, height: -0.01, width: 0.05, angle: 30, y_min: 0}", NAN, 0, 0, 0.0}},
     "{type: bar, x: 2, height: 0, width: 0.05}",
     {{"{type: bar, x: 2, height: 0.01, width: -0.05}", "width"},
      {"{type: bar, x: .nan, height: 0.01, width: 0.05}", "x"},
      {"{type: bar, x: 2, height: 0.01, width: 0.05, y_min: 1, y_max: 0}", "y_max"},
      {"{type: bar, x: 2, height: 0.01, width: 0.05, shape: trapezoidal, top_width: 0.06}",
       "top_width"},
      {"{type: bar, x: 2, height: -0.01, width: 0.05, shape: half_round}", "height"},
      {"{type: bar, x: 2, height: 0.01, width: 0.05, shape: oval}", "shape"}},
     2.0},
    {"impulse",
     {{"{type: impulse, x: 2, height: 0.01, width: 0.1}", 2.05, 0, 1, 3e-5}},
     "{type: impulse, x: 2, height: 0, width: 0.1}",
     {{"{type: impulse, x: 2, height: 0.01, width: -0.1}", "width"},
      {"{type: impulse, x: 2, height: .inf, width: 0.1}", "height"},
      {"{type: impulse, height: 0.01, width: 0.1}", "x"}},
     2.0},
    {"ramp",
     {{"{type: ramp, x: 1, length: 2, height: 0.1}", 2.0, 1, 0, 0.0}},
     "{type: ramp, x: 1, length: 2, height: 0}",
     {{"{type: ramp, x: 1, length: -2, height: 0.1}", "length"},
      {"{type: ramp, x: 1, length: 2, height: .nan}", "height"}},
     1.0},
    {"pothole",
     {{"{type: pothole, x: 2, length: 0.5, depth: 0.05, edge: 0.05}", 2.25, 0, 0, 0.0},
      {"{type: pothole, x: 2, length: 0.5, depth: 0.05, y_min: 0}", 2.25, 0, 0, 0.0}},
     "{type: pothole, x: 2, length: 0.5, depth: 0}",
     {{"{type: pothole, x: 2, length: -0.5, depth: 0.05}", "length"},
      {"{type: pothole, x: 2, length: 0.5, depth: 0.05, edge: 0.3}", "edge"},
      {"{type: pothole, x: 2, length: 0.5, depth: .nan}", "depth"},
      {"{type: pothole, x: 2, length: 0.5, depth: 0.05, y_min: 1, y_max: -1}", "y_max"}},
     2.0},
    {"iso8608",
     {{"{type: iso8608, class: C, seed: 3, bands: 50, x: 0.5, fade_in: 2}", NAN, 0, 0, 5e-5},
      {"{type: iso8608, gd_n0: 1e-4, bands: 20, identical_tracks: true, spacing: 0.05}", NAN, 0, 0,
       1.2e-4}},
     "{type: iso8608, gd_n0: 0, bands: 20}",
     {{"{type: iso8608, gd_n0: -1e-4}", "gd_n0"},
      {"{type: iso8608, n_min: 0.5, n_max: 0.1}", "n_max"},
      {"{type: iso8608, spacing: -0.02}", "spacing"},
      {"{type: iso8608, bands: 0}", "bands"},
      {"{type: iso8608, fade_in: .nan}", "fade_in"},
      {"{type: iso8608, class: Z}", "class"}},
     NAN},
    {"obstacle",
     {{"{type: obstacle, shape: box, x: 2, length: 0.1, width: 4, height: 0.01}", 2.0, 0, 0, 0.0},
      {"{type: obstacle, shape: cylinder, x: 2, radius: 0.1, z: -0.09, length: 4}", 2.0, 0, 0,
       2e-5},
      {"{type: obstacle, shape: hull, points: [[1.5, -3, 0], [2.5, -3, 0], [2.5, 3, 0], "
       "[1.5, 3, 0], [2, -3, 0.02], [2, 3, 0.02]]}",
       2.0, 0, 0, 1e-10}},
     "{type: obstacle, shape: box, x: 2, length: 0.1, width: 4, height: 0}",
     {{"{type: obstacle, shape: box, x: 2, length: -0.1, width: 4, height: 0.01}", "length"},
      {"{type: obstacle, shape: cylinder, x: 2, radius: 0.05, length: 4, z: -0.06}", "z"},
      {"{type: obstacle, shape: hull, points: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}", "points"},
      {"{type: obstacle, shape: box, x: .nan, length: 0.1, width: 4, height: 0.01}", "x"},
      {"{type: obstacle, shape: cone, x: 2}", "shape"}},
     2.0},
    {"kerb",
     {{"{type: kerb, x: 1, y: 0, height: 0.1, length: 2}", 2.0, 0, 0, 0.0},
      {"{type: kerb, x: 1, y: 0, side: right, height: 0.1}", NAN, 0, 0, 0.0}},
     "{type: kerb, x: 1, y: 0, height: 0}",
     {{"{type: kerb, x: 1, y: 0, height: -0.1}", "height"},
      {"{type: kerb, x: 1, height: 0.1}", "y"},
      {"{type: kerb, x: 1, y: 0, height: 0.1, length: 0.01, edge: 0.02}", "edge"},
      {"{type: kerb, x: 1, y: 0, height: 0.1, side: up}", "side"}},
     1.0},
    {"measured",
     {{"{type: measured, file: conf_profile.csv}", 2.0, 0, 0, 0.0}},
     "{type: measured, file: conf_zero.csv}",
     {{"{type: measured, file: conf_descending.csv}", "file"},
      {"{type: measured, file: conf_short.csv}", "file"},
      {"{type: measured, file: conf_missing.csv}", "file"},
      {"{type: measured, file: conf_inch.csv}", "file"}},
     NAN},
    {"crg", /* OpenCRG (road_crg.c): linear between its cross sections */
     {{"{type: crg, file: conf_profile.crg, x0: 0}", 2.0, 0, 0, 0.0},
      {"{type: crg, file: conf_profile.crg, x0: 0, offset: 0.1}", 2.0, 0, 0, 0.0}},
     "{type: crg, file: conf_zero.crg, x0: 0}",
     {{"{type: crg, file: conf_lies.crg, x0: 0}", "file"},
      {"{type: crg, file: conf_profile.crg}", "x0"},
      {"{type: crg, file: conf_missing.crg, x0: 0}", "file"},
      {"{type: crg, file: conf_profile.crg, x0: .nan}", "x0"}},
     NAN},
};
#define NFEATURE (sizeof fr_features / sizeof fr_features[0])

static void fr_write(const char *name, const char *text) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", DIR, name);
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

static int fr_setup(void **state) {
  (void)state;
  /* symmetric about x = 2 on both tracks, zero at its ends */
  fr_write("conf_profile.csv", "x[m],left[m],right[cm]\n0,0,0\n1,0.01,2\n2,0.03,0\n3,0.01,2\n"
                               "4,0,0\n");
  fr_write("conf_zero.csv", "x[m],left[m],right[m]\n0,0,0\n1,0,0\n4,0,0\n");
  fr_write("conf_descending.csv", "x[m],left[m],right[m]\n0,0,0\n2,0,0\n1,0,0\n");
  fr_write("conf_short.csv", "x[m],left[m],right[m]\n0,0,0\n");
  fr_write("conf_inch.csv", "x[m],left[in],right[m]\n0,0,0\n1,0,0\n");
  /* OpenCRG: symmetric about x = 2, zero at its ends; one whose END_U lies about its rows */
  static const char crg_head[] = "$CT\nconformance\n$\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n"
                                 "$\n$KD_Definition\n#:LRFI\nD:long section at v = -1,m\n"
                                 "D:long section at v = 1,m\n$\n$$$$\n";
  char crg[512];
  snprintf(crg, sizeof crg, "%s%s", crg_head,
           " 0.0000000 0.0000000\n 0.0100000 0.0200000\n"
           " 0.0300000 0.0000000\n 0.0100000 0.0200000\n 0.0000000 0.0000000\n");
  fr_write("conf_profile.crg", crg);
  snprintf(crg, sizeof crg, "%s%s", crg_head, " 0.0000000 0.0000000\n 0.0000000 0.0000000\n");
  fr_write("conf_zero.crg", crg);
  fr_write("conf_lies.crg", "$CT\nEND_U says 10 rows, the data holds 2\n$\n$ROAD_CRG\n"
                            "REFERENCE_LINE_INCREMENT = 1\nREFERENCE_LINE_END_U = 9\n$\n"
                            "$KD_Definition\n#:LRFI\nD:long section at v = -1,m\n"
                            "D:long section at v = 1,m\n$\n$$$$\n 0.0000000 0.0000000\n"
                            " 0.0000000 0.0000000\n");
  return 0;
}

/* Loads "road: [yaml]" as file c.yaml (line 2 holds the feature). */
static frStatus fr_load(const char *yaml, frRoadFeatureSpec *f, frError *err) {
  char text[512];
  snprintf(text, sizeof text, "road:\n  - %s\n", yaml);
  frDoc *doc = NULL;
  frCfg seq;
  size_t n = 0;
  memset(f, 0, sizeof *f);
  assert_int_equal(fr_doc_read_string("c.yaml", DIR, text, strlen(text), &doc, err), FR_OK);
  assert_int_equal(fr_cfg_seq(fr_doc_root(doc), "road", FR_REQUIRED, &seq, &n, err), FR_OK);
  frStatus st = fr_road_features_read(seq, n, f, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  fr_doc_free(doc);
  return st;
}

/* The message of a refused input names the file, line, column and key, then what was expected
 * (and what was found, unless the key is missing); an error inside a file the key names
 * (a measured profile) adds that file's own file:line:col: column: before it. */
static void fr_assert_message(const char *msg, const char *file, int line, const char *key) {
  char pattern[256];
  snprintf(pattern, sizeof pattern, "^%s:%d:[0-9]+: %s: ([^ ]+:[0-9]+:[0-9]+: [^ ]+: )?expected .+",
           file, line, key);
  regex_t re;
  assert_int_equal(regcomp(&re, pattern, REG_EXTENDED | REG_NOSUB), 0);
  int ok = regexec(&re, msg, 0, NULL, 0) == 0;
  regfree(&re);
  if (!ok) print_error("message '%s' does not match '%s'\n", msg, pattern);
  assert_true(ok);
}

static double fr_h(const frRoadFeatureSpec *f, double x, int track) {
  return f->ops->height(f, x, track == FR_TRACK_LEFT ? HALF_TRACK : -HALF_TRACK, track);
}

/* The breaks in the window with its ends, sorted, closer than 1e-9 m merged (as the road
   build does); count returned, at most cap. */
static size_t fr_breaks(const frRoadFeatureSpec *f, int track, double *x, size_t cap) {
  double y = track == FR_TRACK_LEFT ? HALF_TRACK : -HALF_TRACK;
  size_t need = fr_road_feature_breaks(f, y, X0, X1, NULL, 0);
  assert_true(need + 2 <= cap);
  if (need > 0) assert_int_equal(fr_road_feature_breaks(f, y, X0, X1, x, need - 1), 0);
  size_t n = fr_road_feature_breaks(f, y, X0, X1, x, cap - 2);
  assert_true(n <= need);
  x[n++] = X0, x[n++] = X1;
  for (size_t i = 1; i < n; i++) /* insertion sort */
    for (size_t j = i; j > 0 && x[j] < x[j - 1]; j--) {
      double t = x[j];
      x[j] = x[j - 1], x[j - 1] = t;
    }
  size_t m = 0;
  for (size_t i = 0; i < n; i++)
    if (x[i] >= X0 && x[i] <= X1 && (m == 0 || x[i] - x[m - 1] >= 1e-9)) x[m++] = x[i];
  return m;
}

static double fr_slope_jump(const frRoadFeatureSpec *f, double x, int track) {
  const double d = 1e-7;
  double h = fr_h(f, x, track);
  return fabs((fr_h(f, x + d, track) - h) / d - (h - fr_h(f, x - d, track)) / d);
}

/* Continuity at every break and on a grid; linearity between breaks; slope continuity inside
 * each segment (and at the breaks of a smooth shape). */
static void fr_check_profile(const frRoadFeatureSpec *f, const frShape *s, int track) {
  static double x[20000];
  size_t n = fr_breaks(f, track, x, sizeof x / sizeof x[0]);
  for (size_t i = 0; i < n; i++) {
    fr_assert_near(fr_h(f, x[i] + 1e-9, track), fr_h(f, x[i] - 1e-9, track), JUMP_TOL);
    if (s->smooth) assert_true(fr_slope_jump(f, x[i], track) <= SLOPE_TOL);
  }
  for (double g = X0 + 0.00137; g < X1; g += 0.00731)
    fr_assert_near(fr_h(f, g + 1e-9, track), fr_h(f, g - 1e-9, track), JUMP_TOL);
  for (size_t i = 0; i + 1 < n; i++) {
    double a = x[i], b = x[i + 1], ha = fr_h(f, a, track), hb = fr_h(f, b, track);
    for (int q = 1; q <= 3; q++) {
      double t = 0.25 * q, xm = a + t * (b - a);
      fr_assert_near(fr_h(f, xm, track), ha + t * (hb - ha), s->chord_tol + ROUND_TOL);
    }
    if (b - a > 1e-5) assert_true(fr_slope_jump(f, 0.5 * (a + b), track) <= SLOPE_TOL);
  }
}

static void fr_check_mirror(const frRoadFeatureSpec *f, const frShape *s, int track) {
  if (isnan(s->centre)) return;
  double c = s->centre, end = fr_h(f, X1, track);
  for (double d = 0.000731; d < 3.0; d += 0.00419) {
    double r = fr_h(f, c + d, track), l = fr_h(f, c - d, track);
    if (s->odd)
      fr_assert_near(r + l, end, ROUND_TOL);
    else
      fr_assert_near(r, l, ROUND_TOL);
  }
}

static const frFeatureCase *fr_feature_case(const char *name) {
  for (size_t i = 0; i < NFEATURE; i++)
    if (!strcmp(fr_features[i].name, name)) return &fr_features[i];
  return NULL;
}

static void fr_check_feature(const frRoadFeatureOps *ops, const frFeatureCase *c) {
  frRoadFeatureSpec f;
  frError err;
  for (size_t k = 0; k < 4 && c->shape[k].yaml; k++) {
    assert_int_equal(fr_load(c->shape[k].yaml, &f, &err), FR_OK);
    assert_ptr_equal(f.ops, ops); /* reached by its name */
    double x = NAN;
    if (k == 0) {
      assert_int_equal(fr_road_feature_position(&f, &x), !isnan(c->position));
      if (!isnan(c->position)) fr_assert_near(x, c->position, 0);
    }
    for (int track = 0; track < 2; track++) {
      fr_check_profile(&f, &c->shape[k], track);
      fr_check_mirror(&f, &c->shape[k], track);
    }
    fr_road_specs_free(&f, 1);
  }
  /* zero height or amplitude: zero everywhere, and so is the road built from it */
  assert_int_equal(fr_load(c->zero, &f, &err), FR_OK);
  frRoad *road = NULL;
  assert_int_equal(fr_road_build(&f, 1, HALF_TRACK, X0, X1, &road, &err), FR_OK);
  for (int track = 0; track < 2; track++) {
    for (double x = X0; x <= X1; x += 0.0037)
      assert_true(fr_h(&f, x, track) == 0.0);
    for (size_t i = 0; i < road->track[track].n; i++)
      assert_true(road->track[track].z[i] == 0.0);
  }
  fr_road_free(road);
  fr_road_specs_free(&f, 1);
  for (size_t k = 0; k < NBAD && c->bad[k].yaml; k++) {
    char key[64];
    snprintf(key, sizeof key, "road\\.0\\.%s", c->bad[k].key);
    assert_int_equal(fr_load(c->bad[k].yaml, &f, &err), FR_ERR_INPUT);
    fr_assert_message(err.msg, "c\\.yaml", 2, key);
    fr_road_specs_free(&f, 1);
  }
}

static void test_road_features(void **state) {
  (void)state;
  size_t n = 0;
  for (; fr_road_feature_types[n]; n++) {
    const frRoadFeatureOps *ops = fr_road_feature_types[n];
    const frFeatureCase *c = fr_feature_case(ops->name);
    if (!c) print_error("road feature '%s' has no conformance case\n", ops->name);
    assert_non_null(c);
    assert_non_null(ops->read);
    assert_non_null(ops->height);
    printf("road feature %s\n", ops->name);
    fr_check_feature(ops, c);
  }
  assert_int_equal(n, NFEATURE); /* and every case is a registered type */
}

/* ---- tire contact models ---- */
typedef struct frTireCase {
  const char *name;
  int smooth_slope; /* 1: effective slope continuous over a continuous road */
  frBad bad[NBAD];  /* the model's own keys (the common ones are checked for every model) */
} frTireCase;

static const frTireCase fr_tires[] = {
    {"cam",
     1,
     {{"ellips_order: 0.5", "ellips_order"},
      {"ellips_length: -1", "ellips_length"},
      {"ellips_shift: .nan", "ellips_shift"}}},
    {"point", 0, {{NULL, NULL}}},
};
#define NTIRE (sizeof fr_tires / sizeof fr_tires[0])
static const frBad fr_tire_bad_common[] = {{"width: -0.205", "width"},
                                           {"vertical_damping: .nan", "vertical_damping"},
                                           {"friction: 0", "friction"},
                                           {"model: ftire", "model"}};

/* Reads "tire: {model: name, r0: 0.3186, vertical_stiffness: 310500, extra}" from t.yaml. */
static frStatus fr_tire_read_string(const char *name, const char *extra, frTireParams *p,
                                    frError *err) {
  char text[512];
  snprintf(text, sizeof text, "tire: {model: %s, r0: 0.3186, vertical_stiffness: 310500%s%s}\n",
           name, extra ? ", " : "", extra ? extra : "");
  frDoc *doc = NULL;
  frCfg m;
  memset(p, 0, sizeof *p);
  assert_int_equal(fr_doc_read_string("t.yaml", NULL, text, strlen(text), &doc, err), FR_OK);
  assert_int_equal(fr_cfg_map(fr_doc_root(doc), "tire", FR_REQUIRED, &m, err), FR_OK);
  frStatus st = fr_tire_read(m, p, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  fr_doc_free(doc);
  return st;
}

static frRoad *fr_road_of(const char *yaml) {
  frRoadFeatureSpec f;
  frError err;
  frRoad *road = NULL;
  assert_int_equal(fr_road_feature_parse(yaml, NULL, &f, &err), FR_OK);
  assert_int_equal(fr_road_build(&f, 1, HALF_TRACK, X0, X1, &road, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  return road;
}

static void fr_check_tire(const frTireOps *ops, const frTireCase *c) {
  frTireParams p;
  frError err;
  double h, s, hl, sl, hr, sr;
  assert_int_equal(fr_tire_read_string(ops->name, NULL, &p, &err), FR_OK);
  assert_ptr_equal(p.ops, ops); /* reached by its name */
  /* flat road: height 0, slope 0 */
  frRoad *road = fr_road_of("{type: flat}");
  for (double x = X0 + 0.5; x < X1 - 0.5; x += 0.0913) {
    ops->effective_road(&p, &road->track[0], x, &h, &s);
    assert_true(h == 0.0 && s == 0.0);
  }
  fr_road_free(road);
  /* a 10 mm bar at x = 2: continuous height (and slope where the model's is), mirror symmetry
     (height even, slope odd about the bar) */
  road = fr_road_of("{type: bar, x: 2, height: 0.01, width: 0.05}");
  const frRoadTrack *t = &road->track[0];
  for (double x = 1.5; x < 2.5; x += 0.000317) {
    ops->effective_road(&p, t, x - 1e-9, &hl, &sl);
    ops->effective_road(&p, t, x + 1e-9, &hr, &sr);
    fr_assert_near(hl, hr, JUMP_TOL);
    if (c->smooth_slope) fr_assert_near(sl, sr, 1e-5);
    ops->effective_road(&p, t, 2.0 + (x - 1.5), &hr, &sr);
    ops->effective_road(&p, t, 2.0 - (x - 1.5), &hl, &sl);
    fr_assert_near(hr, hl, ROUND_TOL);
    fr_assert_near(sr, -sl, 1e-9);
  }
  fr_road_free(road);
  fr_tire_params_free(&p);
  /* bad parameters: the common ones and the model's own */
  for (size_t k = 0; k < sizeof fr_tire_bad_common / sizeof fr_tire_bad_common[0]; k++) {
    const frBad *b = &fr_tire_bad_common[k];
    const char *model = strncmp(b->yaml, "model:", 6) ? ops->name : "ftire";
    const char *extra = strncmp(b->yaml, "model:", 6) ? b->yaml : NULL;
    char key[64];
    snprintf(key, sizeof key, "tire\\.%s", b->key);
    assert_int_equal(fr_tire_read_string(model, extra, &p, &err), FR_ERR_INPUT);
    fr_assert_message(err.msg, "t\\.yaml", 1, key);
  }
  for (size_t k = 0; k < NBAD && c->bad[k].yaml; k++) {
    char key[64];
    snprintf(key, sizeof key, "tire\\.%s", c->bad[k].key);
    assert_int_equal(fr_tire_read_string(ops->name, c->bad[k].yaml, &p, &err), FR_ERR_INPUT);
    fr_assert_message(err.msg, "t\\.yaml", 1, key);
  }
}

/* A road of several features: bars (one skewed), a ramp up and down, a pothole and a random
   profile over them, x in [X0, X1] on both tracks. */
static frRoad *fr_road_mixed(void) {
  const char *yaml[] = {"{type: bar, x: 0.5, height: 0.01, width: 0.05}",
                        "{type: bar, x: 1.2, height: 0.02, width: 0.1, shape: trapezoidal, "
                        "top_width: 0.04}",
                        "{type: bar, x: 2.2, height: 0.015, width: 0.06, angle: 20}",
                        "{type: ramp, x: 2.8, length: 0.6, height: 0.04}",
                        "{type: ramp, x: 3.6, length: 0.4, height: -0.04}",
                        "{type: pothole, x: 4.3, length: 0.4, depth: 0.03, edge: 0.05}",
                        "{type: iso8608, class: D, seed: 5, bands: 40, x: -0.5, fade_in: 1, "
                        "spacing: 0.01}"};
  enum { NF = sizeof yaml / sizeof yaml[0] };
  frRoadFeatureSpec f[NF];
  frError err;
  frRoad *road = NULL;
  for (size_t i = 0; i < NF; i++)
    assert_int_equal(fr_road_feature_parse(yaml[i], NULL, &f[i], &err), FR_OK);
  assert_int_equal(fr_road_build(f, NF, HALF_TRACK, X0, X1, &road, &err), FR_OK);
  fr_road_specs_free(f, NF);
  return road;
}

/* The effective road with the work equals the one without, bit for bit, at x on track t. */
static int fr_tire_work_differs(const frTireParams *p, const frRoadTrack *t, double x, void *w) {
  double h0, s0, h1, s1;
  p->ops->effective_road(p, t, x, &h0, &s0);
  p->ops->effective_road_work(p, t, x, w, &h1, &s1);
  int d = memcmp(&h0, &h1, sizeof h0) != 0 || memcmp(&s0, &s1, sizeof s0) != 0;
  if (d)
    printf("%s: x = %.17g: %.17g %.17g against %.17g %.17g\n", p->ops->name, x, h0, s0, h1, s1);
  return d;
}

/* A model's work op against its plain op: one work reused over rolling sweeps forward and back
   on both tracks, then jumps at random (over and beyond the ends, track at random), then a
   second work started in the middle. */
static void fr_check_tire_work(const frTireOps *ops) {
  frTireParams p;
  frError err;
  if (!ops->effective_road_work) return; /* the plain op serves */
  assert_int_equal(fr_tire_read_string(ops->name, NULL, &p, &err), FR_OK);
  frRoad *road = fr_road_mixed();
  void *w = fr_tire_work_new(&p), *w2 = fr_tire_work_new(&p);
  assert_true(w != NULL && w2 != NULL);
  int bad = 0;
  for (int k = 0; k < 2; k++) {
    for (double x = X0; x < X1; x += 0.0041666)
      bad += fr_tire_work_differs(&p, &road->track[k], x, w);
    for (double x = X1; x > X0; x -= 0.0037)
      bad += fr_tire_work_differs(&p, &road->track[k], x, w);
  }
  uint64_t s = 11;
  for (int i = 0; i < 6000; i++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double x = X0 - 1.0 + (X1 - X0 + 2.0) * (double)(s >> 11) / 9007199254740992.0;
    bad += fr_tire_work_differs(&p, &road->track[(s >> 7) & 1], x, i & 1 ? w : w2);
  }
  assert_int_equal(bad, 0);
  fr_tire_work_free(w);
  fr_tire_work_free(w2);
  fr_road_free(road);
  fr_tire_params_free(&p);
}

static const frTireCase *fr_tire_case(const char *name) {
  for (size_t i = 0; i < NTIRE; i++)
    if (!strcmp(fr_tires[i].name, name)) return &fr_tires[i];
  return NULL;
}

static void test_tire_models(void **state) {
  (void)state;
  size_t n = 0;
  for (; fr_tire_models[n]; n++) {
    const frTireOps *ops = fr_tire_models[n];
    const frTireCase *c = fr_tire_case(ops->name);
    if (!c) print_error("tire model '%s' has no conformance case\n", ops->name);
    assert_non_null(c);
    assert_non_null(ops->effective_road);
    assert_ptr_equal(fr_tire_ops_find(ops->name), ops);
    printf("tire model %s\n", ops->name);
    fr_check_tire(ops, c);
    fr_check_tire_work(ops);
  }
  assert_int_equal(n, NTIRE);
  assert_null(fr_tire_ops_find("ftire"));
}

/* Every model's own keys are checked whichever model is chosen, so a file switches model by
 * its "model:" key alone: the cam's keys in a point tire are accepted, and refused when bad. */
static void test_tire_model_switch(void **state) {
  (void)state;
  frTireParams p;
  frError err;
  assert_int_equal(fr_tire_read_string("point", "ellips_order: 2", &p, &err), FR_OK);
  assert_ptr_equal(p.ops, &fr_tire_point_ops);
  fr_tire_params_free(&p);
  assert_int_equal(fr_tire_read_string("point", "ellips_order: 0.5", &p, &err), FR_ERR_INPUT);
  fr_assert_message(err.msg, "t\\.yaml", 1, "tire\\.ellips_order");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_road_features),
      cmocka_unit_test(test_tire_models),
      cmocka_unit_test(test_tire_model_switch),
  };
  return cmocka_run_group_tests(tests, fr_setup, NULL);
}
