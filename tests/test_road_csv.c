/* Tests of src/road/road_csv.c: a measured profile read from CSV through a scenario mapping and
 * interpolated per track; a descending x is an input error. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "road_internal.h"
#include "vehicle_test.h"

static frStatus fr_load_csv_feature(const char *csv, frRoadFeatureSpec *f, frError *err) {
  const char *dir = FR_BINARY_DIR "/tests";
  char path[1024];
  snprintf(path, sizeof path, "%s/road_profile.csv", dir);
  FILE *fp = fopen(path, "w");
  fputs(csv, fp);
  fclose(fp);
  const char *y = "m: {type: measured, file: road_profile.csv}\n";
  frDoc *doc = NULL;
  frStatus st = fr_doc_read_string("r.yaml", dir, y, strlen(y), &doc, err);
  assert_int_equal(st, FR_OK);
  frCfg m;
  fr_cfg_map(fr_doc_root(doc), "m", FR_REQUIRED, &m, err);
  memset(f, 0, sizeof *f);
  f->ops = &fr_road_csv_ops;
  st = f->ops->read(m, f, err);
  fr_doc_free(doc);
  return st;
}

static void test_profile(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(
      fr_load_csv_feature("x[m],left[m],right[m]\n0,0,0\n1,0.01,0.02\n2,0,0\n", &f, &err), FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -1.0, 3.0, &r, &err), FR_OK);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 0.5), 0.005, 1e-15);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 1.5), 0.01, 1e-15);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 2.5), 0.0, 0);
  fr_road_free(r);
  fr_road_specs_free(&f, 1);
  assert_int_equal(fr_load_csv_feature("x[m],left[m],right[m]\n0,0,0\n-1,0,0\n", &f, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "ascending"));
  fr_road_specs_free(&f, 1);
  /* heights of +-1e308 made NaN road heights (-inf times 0 at a measured point) */
  assert_int_equal(
      fr_load_csv_feature("x[m],left[m],right[m]\n0,1e308,0\n1,-1e308,0\n2,0,0\n", &f, &err),
      FR_ERR_INPUT);
  assert_non_null(
      strstr(err.msg, "r.yaml:1:27: m.file: expected left heights within +-1000 m in "));
  assert_non_null(strstr(err.msg, "road_profile.csv, found 1e+308 at line 2"));
  fr_road_specs_free(&f, 1);
  /* x from -1e308: the interpolation overflowed to -inf before the profile (fuzz_road_csv) */
  assert_int_equal(fr_load_csv_feature("x[m],left[m],right[m]\n-1e308,5,5\n280,0,0\n", &f, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "m.file: expected x within +-1e+07 m in "));
  assert_non_null(strstr(err.msg, "road_profile.csv, found -1e+308 at line 2"));
  fr_road_specs_free(&f, 1);
  /* a profile over 10000 km stays finite at every point */
  assert_int_equal(fr_load_csv_feature("x[m],left[m],right[m]\n-1e7,5,5\n1e7,-5,0\n", &f, &err),
                   FR_OK);
  frRoad *w = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -5.0, 200.0, &w, &err), FR_OK);
  for (double x = -5.0; x <= 200.0; x += 5.0)
    fr_assert_near(fr_road_height(w, FR_TRACK_LEFT, x), -5e-7 * x, 1e-12);
  fr_road_free(w);
  fr_road_specs_free(&f, 1);
}

/* Units in the header are honoured (mm, cm, m; the x column too); any other is refused at its
 * file:line:col; a column name given twice is refused. */
static void test_units(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(
      fr_load_csv_feature("x[mm],left[mm],right[cm]\n0,0,0\n1000,10,2\n2000,0,0\n", &f, &err),
      FR_OK);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -1.0, 3.0, &r, &err), FR_OK);
  fr_assert_near(fr_road_height(r, FR_TRACK_LEFT, 0.5), 0.005, 1e-15);
  fr_assert_near(fr_road_height(r, FR_TRACK_RIGHT, 1.5), 0.01, 1e-15);
  fr_road_free(r);
  fr_road_specs_free(&f, 1);
  assert_int_equal(
      fr_load_csv_feature("# profile\nx[m],left[in],right[m]\n0,0,0\n1,0,0\n", &f, &err),
      FR_ERR_INPUT);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "r.yaml:1:27: m.file: "));
  assert_non_null(
      strstr(err.msg, "road_profile.csv:2:6: left[in]: expected the unit m, cm or mm, found 'in'"));
  fr_road_specs_free(&f, 1);
  assert_int_equal(
      fr_load_csv_feature("x[m],left[m],right[m],left[mm]\n0,0,0,0\n1,0,0,0\n", &f, &err),
      FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "road_profile.csv:1:23: left[mm]: expected each column name "
                                  "once, found it again (first at column 6, 'left[m]')"));
  fr_road_specs_free(&f, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_profile), cmocka_unit_test(test_units)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
