/* Tests of src/road/road_impulse.c: the (1 - cos) impulse has area
 * h w / 2 and its peak h at mid-width. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "road_internal.h"
#include "vehicle_test.h"

static void test_impulse(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  assert_int_equal(
      fr_road_feature_parse("{type: impulse, x: 1, height: 0.01, width: 0.01}", NULL, &f, &err),
      FR_OK);
  /* no breaks op: the table samples the extent in FR_ROAD_CHORDS chords; located at its x */
  assert_null(f.ops->breaks);
  assert_int_equal(fr_road_feature_breaks(&f, 0.75, 0.0, 3.0, NULL, 0), FR_ROAD_CHORDS + 1);
  double x = 0.0;
  assert_int_equal(fr_road_feature_position(&f, &x), 1);
  fr_assert_near(x, 1.0, 0);
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 3.0, &r, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  const frRoadTrack *t = &r->track[0];
  double a = 0.0;
  for (size_t i = 0; i + 1 < t->n; i++)
    a += 0.5 * (t->z[i] + t->z[i + 1]) * (t->x[i + 1] - t->x[i]);
  fr_assert_near(a / (0.5 * 0.01 * 0.01), 1.0, 1e-12); /* trapezoid rule exact on cosine */
  assert_int_equal(t->n, FR_ROAD_CHORDS + 1 + 2);      /* the chords and the road's ends */
  fr_assert_near(fr_road_height(r, 1, 1.005), 0.01, 1e-15);
  fr_assert_near(fr_road_height(r, 1, 0.999), 0.0, 1e-15);
  fr_road_free(r);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_impulse)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
