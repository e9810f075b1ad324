/* The OpenCRG road (road_crg*.c): a hand-made text file's grid and its bilinear heights, the
 * reference line's slope and banking, the binary forms, the refusals (a header that lies
 * about the data size, a partial binary row, NaN under a track, long sections that miss a
 * track, missing keys, a bad number) with the line or byte named, and the round trip of an
 * ISO 8608 road written in each format and read back. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "road_crg.h"
#include "road_internal.h"

#define DIR FR_BINARY_DIR "/tests"

static const char fr_head[] = "* a comment line\n$CT  ! the comment block\ntest road\n$\n"
                              "$ROAD_CRG\nREFERENCE_LINE_START_U = 1.0\n"
                              "REFERENCE_LINE_END_U   = 3.0  ! three rows\n"
                              "REFERENCE_LINE_INCREMENT = 1.0\nLONG_SECTION_V_RIGHT = -1.0\n"
                              "LONG_SECTION_V_LEFT = 1.0\n$\n$KD_Definition\n#:LRFI\n"
                              "U:reference line u,m,1,1\n"
                              "D:long section at v = -1.0,m\nD:long section at v = 0.0,m\n"
                              "D:long section at v = 1.0,m\n$!****\n"
                              "$$$$$$$$10$$$$$$$$20$$$$$$$$30\n";

static void fr_write_file(const char *name, const char *text, size_t n) {
  FILE *f = fopen(name, "wb");
  assert_non_null(f);
  fwrite(text, 1, n, f);
  fclose(f);
}

/* head + data as DIR/name; the path into buf. */
static const char *fr_crg_file(const char *name, const char *head, const char *data, char *buf,
                               size_t n) {
  char text[4096];
  snprintf(buf, n, "%s/%s", DIR, name);
  snprintf(text, sizeof text, "%s%s", head, data);
  fr_write_file(buf, text, strlen(text));
  return buf;
}

static void fr_assert_has(const char *msg, const char *part) {
  if (!strstr(msg, part)) print_error("message '%s' lacks '%s'\n", msg, part);
  assert_non_null(strstr(msg, part));
}

static void test_crg_text(void **state) {
  (void)state;
  char path[1024];
  frCrgGrid g;
  frError err;
  fr_crg_file("crg_text.crg", fr_head,
              " 0.0000000 0.0100000 0.0200000\n"
              " 0.1000000********** 0.3000000\n\n 1.0000000 2.0d-1    3.0000E-1\n",
              path, sizeof path);
  assert_int_equal(fr_crg_read(path, &g, &err), FR_OK);
  assert_int_equal(g.nu, 3);
  assert_int_equal(g.nv, 3);
  assert_true(g.u0 == 1.0 && g.du == 1.0 && g.v[0] == -1.0 && g.v[2] == 1.0);
  assert_int_equal(g.row_at[1], 21); /* the second row's line */
  assert_true(g.nan[4] && !g.nan[3]);
  /* the NaN cell takes its cross section's nearest valid cell, the right one first */
  assert_true(g.z[4] == 0.1);
  /* bilinear: the cell's four corners weighted by (1 - a)(1 - b), a (1 - b), ... */
  double a = 0.25, b = 0.5; /* u = 2.25, v = 0.5 between columns 1 and 2 */
  double want = (1 - a) * ((1 - b) * 0.1 + b * 0.3) + a * ((1 - b) * 0.2 + b * 0.3);
  assert_true(fabs(fr_crg_eval(&g, 2.25, 0.5) - want) < 1e-15);
  assert_true(fr_crg_eval(&g, 1.0, -1.0) == 0.0);
  assert_true(fabs(fr_crg_eval(&g, 3.0, 1.0) - 0.3) < 1e-15);
  /* outside the grid the edge values are kept (OpenCRG's default border mode) */
  assert_true(fr_crg_eval(&g, -5.0, -9.0) == 0.0);
  assert_true(fabs(fr_crg_eval(&g, 9.0, 9.0) - 0.3) < 1e-15);
  fr_crg_free(&g);
}

/* Slope integrated along u (the first row's unused), banking times v added. */
static void test_crg_slope_banking(void **state) {
  (void)state;
  static const char head[] = "$CT\nsloped, banked\n$\n$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 2\n"
                             "$\n$KD_Definition\n#:LRFI\nD:reference line slope,m/m\n"
                             "D:reference line banking,m/m\nD:long section 1,m\n"
                             "D:long section 2,m\n$\n$ROAD_CRG\nLONG_SECTION_V_RIGHT = -0.5\n"
                             "LONG_SECTION_V_INCREMENT = 1\n$\n$$$$\n";
  char path[1024];
  frCrgGrid g;
  frError err;
  fr_crg_file("crg_slope.crg", head,
              "**unused** 0.0000000 0.0000000 0.0000000\n"
              " 0.0100000 0.1000000 0.0000000 0.0000000\n"
              " 0.0200000 0.0000000 0.0010000 0.0000000\n",
              path, sizeof path);
  assert_int_equal(fr_crg_read(path, &g, &err), FR_OK);
  assert_true(g.v[0] == -0.5 && g.v[1] == 0.5);
  assert_true(fabs(g.z[2] - (0.02 - 0.05)) < 1e-15); /* u = 2: 0.01 * 2 - 0.1 * 0.5 */
  assert_true(fabs(g.z[3] - (0.02 + 0.05)) < 1e-15);
  assert_true(fabs(g.z[4] - (0.06 + 0.001)) < 1e-15); /* u = 4: 0.02 + 0.02 * 2 */
  fr_crg_free(&g);
}

/* Each format written and read back: the grid to the format's number precision. */
static void test_crg_formats(void **state) {
  (void)state;
  double v[3] = {-1.0, 0.25, 1.0}, z[12];
  for (int i = 0; i < 12; i++)
    z[i] = 0.0123456789012345 * sin(1.7 * i) * (i == 5 ? 1000 : 1);
  frCrgGrid g = {.nu = 4, .nv = 3, .u0 = -2.0, .du = 0.5, .v = v, .z = z}, h;
  static const double tol[4] = {5e-8, 1e-12, 6e-8, 0.0}; /* relative for the binary reals */
  frError err;
  for (int f = 0; f < 4; f++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/crg_format_%d.crg", DIR, f);
    assert_int_equal(fr_crg_write(path, &g, (frCrgFormat)f, "a comment\n", &err), FR_OK);
    assert_int_equal(fr_crg_read(path, &h, &err), FR_OK);
    assert_int_equal(h.format, f);
    assert_true(h.nu == 4 && h.nv == 3 && h.u0 == -2.0 && h.du == 0.5);
    for (int i = 0; i < 12; i++) {
      double e = fabs(h.z[i] - z[i]), big = f == 0 && fabs(z[i]) >= 10 ? 5e-3 : 0.0;
      assert_true(e <= (f == 1 || f == 2 ? tol[f] * fabs(z[i]) : tol[f]) + big);
    }
    fr_crg_free(&h);
  }
}

/* fr_crg_read of head + data fails with a message holding part. */
static void fr_refused(const char *head, const char *data, const char *part) {
  char path[1024];
  frCrgGrid g;
  frError err;
  fr_crg_file("crg_bad.crg", head, data, path, sizeof path);
  assert_int_equal(fr_crg_read(path, &g, &err), FR_ERR_INPUT);
  fr_assert_has(err.msg, part);
}

static void test_crg_refused(void **state) {
  (void)state;
  static const char rows[] = " 0.0000000 0.0100000 0.0200000\n 0.0000000 0.0100000 0.0200000\n";
  /* END_U says 3 rows, 2 are there: refused at END_U's line */
  fr_refused(fr_head, rows, "crg_bad.crg:7:1: REFERENCE_LINE_END_U: expected 2 m (2 rows");
  /* a short field, a bad number (line:column), a row cut short */
  fr_refused(fr_head, " 0.0000000 0.01000\n",
             "crg_bad.crg:20:1: data: expected 3 values of 10 characters");
  fr_refused(fr_head, " 0.0000000 0.0x00000 0.0200000\n",
             "crg_bad.crg:20:11: data: expected a number");
  char head[2048];
  snprintf(head, sizeof head, "%s", fr_head);
  memcpy(strstr(head, "3.0  ! three rows"), "2.0  ! three rows", 3);
  fr_refused(head, " 0.0000000 0.0100000 0.0200000\n 0.0000000\n",
             "crg_bad.crg:21:1: data: expected 3 "
             "values of 10");
  /* the borders against the long sections, v not ascending, a missing increment */
  fr_refused("$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\nLONG_SECTION_V_LEFT = 2\n$\n$KD_Definition\n"
             "#:LRFI\nD:long section at v = -1,m\nD:long section at v = 1,m\n$\n$$$$\n",
             rows,
             "crg_bad.crg:3:1: LONG_SECTION_V_LEFT: expected the leftmost long section's v = 1 m");
  fr_refused("$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$\n$KD_Definition\n#:LRFI\n"
             "D:long section at v = 1,m\nD:long section at v = -1,m\n$\n$$$$\n",
             rows, "crg_bad.crg:7:1: D:long section: expected v ascending");
  fr_refused(
      "$ROAD_CRG\nREFERENCE_LINE_END_U = 1\n$\n$KD_Definition\n#:LRFI\n"
      "D:long section at v = 1,m\nD:long section at v = 2,m\n$\n$$$$\n",
      rows, "crg_bad.crg:1:1: REFERENCE_LINE_INCREMENT: expected the key in $ROAD_CRG, found none");
  fr_refused("$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$\n", "",
             "expected a '$$$$' line followed by the road data");
  fr_refused("$ROAD_CRG_MODS\n$\n$$$$\n", "",
             "crg_bad.crg:1:1: $ROAD_CRG_MODS: expected a file "
             "without modifiers");
}

/* A binary file whose data ends inside a row: refused at the byte where that row starts. */
static void test_crg_binary_partial(void **state) {
  (void)state;
  double v[2] = {-1.0, 1.0}, z[4] = {0.0, 0.01, 0.02, 0.03};
  frCrgGrid g = {.nu = 2, .nv = 2, .u0 = 0.0, .du = 1.0, .v = v, .z = z}, h;
  char path[1024];
  frError err;
  snprintf(path, sizeof path, "%s/crg_partial.crg", DIR);
  assert_int_equal(fr_crg_write(path, &g, FR_CRG_KRBI, NULL, &err), FR_OK);
  FILE *f = fopen(path, "ab");
  assert_non_null(f);
  fwrite("\0\0\0\0", 1, 4, f); /* 4 bytes of a third row */
  long size = ftell(f);
  fclose(f);
  assert_int_equal(fr_crg_read(path, &h, &err), FR_ERR_INPUT);
  char part[128];
  snprintf(part, sizeof part, "crg_partial.crg: byte %ld: data: expected whole rows of 80 bytes",
           size - 4);
  fr_assert_has(err.msg, part);
}

/* The road feature: NaN under a track and long sections that miss a track are refused when the
 * road is built (the scenario's file key, the .crg's line); NaN elsewhere is not. */
static void test_crg_feature_tracks(void **state) {
  (void)state;
  char path[1024];
  frRoadFeatureSpec f;
  frRoad *road = NULL;
  frError err;
  static const char head[] = "$ROAD_CRG\nREFERENCE_LINE_INCREMENT = 1\n$\n$KD_Definition\n"
                             "#:LRFI\nD:long section at v = -1.5,m\nD:long section at v = -0.5,m\n"
                             "D:long section at v = 0.5,m\nD:long section at v = 1.5,m\n$\n$$$$\n";
  fr_crg_file("crg_nan.crg", head,
              " 0.0000000 0.0000000 0.0000000 0.0000000\n"
              "********** 0.0000000 0.0000000 0.0000000\n"
              "********** 0.0000000 0.0000000 0.0000000\n",
              path, sizeof path);
  assert_int_equal(fr_road_feature_parse("{type: crg, file: crg_nan.crg, x0: 10}", DIR, &f, &err),
                   FR_OK);
  /* the tracks at v = +-0.4 lie between the inner sections: the NaN are outside them */
  assert_int_equal(fr_road_build(&f, 1, 0.4, 0.0, 20.0, &road, &err), FR_OK);
  assert_true(fabs(fr_road_height(road, FR_TRACK_LEFT, 11.0)) < 1e-15);
  fr_road_free(road);
  /* at +-0.75 the right track runs over the NaN of line 13 (u = 1, x = 11) */
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 20.0, &road, &err), FR_ERR_INPUT);
  fr_assert_has(err.msg, "feature:1:");
  fr_assert_has(err.msg,
                "crg_nan.crg:13:1: data: expected finite elevations under the right track (v = "
                "-0.75 m), found NaN in the long section at v = -1.5 m at u = 1 m");
  /* ... and not where the road ends before it */
  assert_int_equal(fr_road_build(&f, 1, 0.75, -5.0, 10.5, &road, &err), FR_ERR_INPUT);
  fr_road_specs_free(&f, 1);
  assert_int_equal(fr_road_feature_parse("{type: crg, file: crg_nan.crg, x0: 12}", DIR, &f, &err),
                   FR_OK);
  assert_int_equal(fr_road_build(&f, 1, 0.75, -5.0, 12.0, &road, &err), FR_OK);
  fr_road_free(road);
  /* a road wholly beyond the grid runs on its last row, which has NaN under the right track */
  assert_int_equal(fr_road_build(&f, 1, 0.75, 20.0, 30.0, &road, &err), FR_ERR_INPUT);
  fr_assert_has(err.msg, "crg_nan.crg:14:1: data: expected finite elevations under the right");
  fr_road_specs_free(&f, 1);
  /* an offset that takes the left track beyond the long sections */
  assert_int_equal(
      fr_road_feature_parse("{type: crg, file: crg_nan.crg, x0: 0, offset: 1}", DIR, &f, &err),
      FR_OK);
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 20.0, &road, &err), FR_ERR_INPUT);
  fr_assert_has(err.msg, "expected long sections covering the left track at v = 1.75 m");
  fr_road_specs_free(&f, 1);
  /* missing keys */
  assert_int_equal(fr_road_feature_parse("{type: crg, file: crg_nan.crg}", DIR, &f, &err),
                   FR_ERR_INPUT);
  fr_assert_has(err.msg, "x0");
  assert_int_equal(fr_road_feature_parse("{type: crg, x0: 0}", DIR, &f, &err), FR_ERR_INPUT);
  fr_assert_has(err.msg, "file");
}

/* An ISO 8608 road written in each format and read back: the same profiles under the tracks
 * (at the cross sections and between them), within the format's number precision. */
static void test_crg_round_trip(void **state) {
  (void)state;
  frRoadFeatureSpec iso, back;
  frRoad *a = NULL, *b = NULL;
  frError err;
  const double x0 = -3.0, x1 = 60.0, ht = 0.78;
  assert_int_equal(
      fr_road_feature_parse("{type: iso8608, class: D, seed: 7, bands: 100}", NULL, &iso, &err),
      FR_OK);
  assert_int_equal(fr_road_build(&iso, 1, ht, x0, x1, &a, &err), FR_OK);
  static const double tol[4] = {5e-8, 1e-13, 5e-9, 1e-14}; /* LRFI LDFI KRBI KDBI [m] */
  for (int fmt = 0; fmt < 4; fmt++) {
    char path[1024], yaml[1200];
    snprintf(path, sizeof path, "%s/crg_iso_%d.crg", DIR, fmt);
    double r0, r1;
    fr_road_range(a, &r0, &r1);
    assert_int_equal(fr_road_export_crg(a, r0, r1, 0.02, 0.1, (frCrgFormat)fmt, path, &r0, &err),
                     FR_OK);
    snprintf(yaml, sizeof yaml, "{type: crg, file: %s, x0: %.17g}", path, r0);
    assert_int_equal(fr_road_feature_parse(yaml, NULL, &back, &err), FR_OK);
    assert_int_equal(fr_road_build(&back, 1, ht, x0, x1, &b, &err), FR_OK);
    double worst = 0.0;
    for (double x = x0; x <= x1 - 0.02; x += 0.00731)
      for (int k = 0; k < 2; k++)
        worst = fmax(worst, fabs(fr_road_height(b, k, x) - fr_road_height(a, k, x)));
    printf("round trip %s: largest difference %.3g m\n", fr_crg_format_name((frCrgFormat)fmt),
           worst);
    assert_true(worst <= tol[fmt]);
    fr_road_free(b);
    fr_road_specs_free(&back, 1);
  }
  fr_road_free(a);
  fr_road_specs_free(&iso, 1);
}

/* The fuzz seeds (tests/fuzz/corpus_crg) read: every format, slope, banking, u and heading
 * channels, numbered sections, NaN placeholders, wrapped rows, CRLF lines, D exponents. */
static void test_crg_seeds(void **state) {
  (void)state;
  static const char *const seeds[] = {"export_lrfi",   "export_ldfi",  "export_krbi", "export_kdbi",
                                      "sloped_banked", "numbered_nan", "minimal_ldfi"};
  for (size_t i = 0; i < sizeof seeds / sizeof seeds[0]; i++) {
    char path[1024];
    frCrgGrid g;
    frError err;
    snprintf(path, sizeof path, "%s/tests/fuzz/corpus_crg/%s.crg", FR_SOURCE_DIR, seeds[i]);
    frStatus st = fr_crg_read(path, &g, &err);
    if (st != FR_OK) print_error("%s\n", err.msg);
    assert_int_equal(st, FR_OK);
    assert_true(g.nu >= 2 && g.nv >= 2);
    fr_crg_free(&g);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_crg_text),           cmocka_unit_test(test_crg_slope_banking),
      cmocka_unit_test(test_crg_formats),        cmocka_unit_test(test_crg_refused),
      cmocka_unit_test(test_crg_binary_partial), cmocka_unit_test(test_crg_feature_tracks),
      cmocka_unit_test(test_crg_round_trip),     cmocka_unit_test(test_crg_seeds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
