/* Tests of src/road/road_iso8608.c: the class table, the synthesised variance against the
 * integral of G_d over the band (midpoint frequencies), the sample variance of a long
 * profile, seeding and independent left/right tracks. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "road_internal.h"
#include "vehicle_test.h"

static void test_class_table(void **state) {
  (void)state;
  const double expect[8] = {16, 64, 256, 1024, 4096, 16384, 65536, 262144};
  for (int c = 0; c < 8; c++)
    fr_assert_near(fr_iso8608_class_gd(c) / (expect[c] * 1e-6), 1.0, 1e-14);
}

static void test_variance(void **state) {
  (void)state;
  frRoadFeatureSpec f;
  frError err;
  double gd0 = fr_iso8608_class_gd(2), nmin = 0.011, nmax = 2.83;
  assert_int_equal(fr_road_feature_parse("{type: iso8608, class: C, n_min: 0.011, n_max: 2.83, "
                                         "bands: 200, seed: 7, spacing: 0.05, fade_in: 0}",
                                         NULL, &f, &err),
                   FR_OK);
  /* sum of component variances A^2/2 against the integral of G_d(n0) (n/n0)^-2 */
  double s = 0.0, exact = gd0 * 0.01 * (1.0 / nmin - 1.0 / nmax), n, amp;
  assert_int_equal(fr_iso8608_band(&f, 0, &n, &amp), 200);
  for (size_t i = 0; i < 200; i++)
    fr_iso8608_band(&f, i, &n, &amp), s += 0.5 * amp * amp;
  fr_assert_near(s / exact, 1.0, 5e-4);
  /* sample variance of a 5 km profile */
  frRoad *r = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 5000.0, &r, &err), FR_OK);
  const frRoadTrack *t = &r->track[0];
  double m = 0.0, v = 0.0;
  for (size_t i = 0; i < t->n; i++)
    m += t->z[i];
  m /= (double)t->n;
  for (size_t i = 0; i < t->n; i++)
    v += (t->z[i] - m) * (t->z[i] - m);
  v /= (double)t->n;
  fr_assert_near(v / exact, 1.0, 0.1);
  /* left and right tracks are independent */
  double c = 0.0, vr = 0.0;
  for (size_t i = 0; i < t->n; i++)
    c += (t->z[i] - m) * r->track[1].z[i], vr += r->track[1].z[i] * r->track[1].z[i];
  assert_true(fabs(c / sqrt(v * (double)t->n * vr)) < 0.3);
  fr_road_free(r);
  fr_road_specs_free(&f, 1);
}

static void test_seed(void **state) {
  (void)state;
  frRoadFeatureSpec a, b, c;
  frError err;
  const char *y3 = "{type: iso8608, gd_n0: 256e-6, bands: 100, seed: 3, fade_in: 0}";
  const char *y4 = "{type: iso8608, gd_n0: 256e-6, bands: 100, seed: 4, fade_in: 0}";
  assert_int_equal(fr_road_feature_parse(y3, NULL, &a, &err), FR_OK);
  assert_int_equal(fr_road_feature_parse(y3, NULL, &b, &err), FR_OK);
  assert_int_equal(fr_road_feature_parse(y4, NULL, &c, &err), FR_OK);
  double ha = a.ops->height(&a, 12.3, 0, 0), hb = b.ops->height(&b, 12.3, 0, 0);
  assert_memory_equal(&ha, &hb, sizeof ha);
  assert_true(ha != c.ops->height(&c, 12.3, 0, 0));
  fr_road_specs_free(&a, 1), fr_road_specs_free(&b, 1), fr_road_specs_free(&c, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_class_table),
      cmocka_unit_test(test_variance),
      cmocka_unit_test(test_seed),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
