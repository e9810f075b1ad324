/* Tests of src/road/road_obstacle*.c and road_kerb.c: the top of a box, a cylinder (resting
 * and buried) and a hull from libccd's probe against the closed forms (1e-9 m) and against
 * values by hand; the profile of a 45 deg box cleat on the two tracks (the right track meets
 * it w tan 45 later, w the track width); a pothole's lateral extent by y and width; a kerb's
 * step beside y; the refused inputs. */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "fr_assert.h"
#include "road_internal.h"
#include "road_obstacle.h"

static frRoadFeatureSpec fr_feature(const char *yaml) {
  frRoadFeatureSpec f;
  frError err;
  frStatus st = fr_road_feature_parse(yaml, NULL, &f, &err);
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  return f;
}

/* Exact against libccd over a grid across the footprint: the tops agree to 1e-9 m where
 * both meet the solid, and they agree on meeting it but within 1e-6 m of its outline. */
static void fr_check_ccd(const char *yaml, double x0, double x1, double y0, double y1) {
  frRoadFeatureSpec f = fr_feature(yaml);
  const frRoadObstacle *o = f.content;
  size_t both = 0, edge = 0;
  double worst = 0.0;
  for (double x = x0; x <= x1; x += (x1 - x0) / 37.3)
    for (double y = y0; y <= y1; y += (y1 - y0) / 29.7) {
      int he, hc;
      double te = fr_obstacle_top_exact(o, x, y, &he), tc = fr_obstacle_top_ccd(o, x, y, &hc);
      if (he && hc) {
        worst = fmax(worst, fabs(te - tc)), both++;
        continue;
      }
      if (he == hc) continue;
      int h1, h2; /* a disagreement only at the outline: a step of 1e-6 m changes the answer */
      (void)fr_obstacle_top_exact(o, x + 1e-6, y, &h1),
          (void)fr_obstacle_top_exact(o, x - 1e-6, y, &h2);
      assert_true(h1 != h2 || he != h1);
      edge++;
    }
  if (worst > 1e-9) print_error("%s: ccd against exact %.3g m\n", yaml, worst);
  assert_true(worst <= 1e-9);
  print_message("%zu points on the solid, %zu at its outline, worst %.3g m\n", both, edge, worst);
  assert_true(both > 100);
  assert_true(edge < 5);
  fr_road_specs_free(&f, 1);
}

static void test_ccd_against_closed_form(void **state) {
  (void)state;
  fr_check_ccd("{type: obstacle, shape: box, x: 1, y: 0.2, yaw_deg: 30, length: 0.3, width: 0.8, "
               "height: 0.05}",
               0.4, 1.6, -0.4, 0.8);
  fr_check_ccd("{type: obstacle, shape: cylinder, x: 1, y: -0.1, yaw_deg: 20, radius: 0.06, "
               "length: 1.2}",
               0.7, 1.3, -0.8, 0.6);
  fr_check_ccd("{type: obstacle, shape: cylinder, x: 1, yaw_deg: -35, radius: 0.2, z: -0.15, "
               "length: 0.9}",
               0.5, 1.5, -0.6, 0.6);
  fr_check_ccd("{type: obstacle, shape: hull, points: [[0, -0.5, 0], [0.6, -0.4, 0], "
               "[0.7, 0.5, 0], [0.1, 0.4, 0], [0.3, 0, 0.08], [0.5, 0.1, 0.06], [0.2, 0.3, 0.03],"
               " [0.35, -0.2, 0.07]]}",
               -0.05, 0.75, -0.55, 0.55);
}

/* Tops by hand: a 45 deg box, a resting log, a pyramid of height 0.2 over [-0.5, 0.5]^2. */
static void test_tops_by_hand(void **state) {
  (void)state;
  frRoadFeatureSpec b = fr_feature("{type: obstacle, shape: box, x: 2, yaw_deg: 45, length: 0.1, "
                                   "width: 1, height: 0.01}"),
                    c = fr_feature("{type: obstacle, shape: cylinder, x: 2, radius: 0.05, "
                                   "length: 1}"),
                    p = fr_feature("{type: obstacle, shape: hull, method: exact, points: "
                                   "[[-0.5, -0.5, 0], [0.5, -0.5, 0], [0.5, 0.5, 0], "
                                   "[-0.5, 0.5, 0], [0, 0, 0.2]]}");
  fr_assert_near(b.ops->height(&b, 2.0 + 0.3, 0.3 * 1.0, 0), 0.0, 0); /* off along its width */
  fr_assert_near(b.ops->height(&b, 2.0 - 0.3, 0.3, 0), 0.01, 1e-15);  /* on its long axis */
  fr_assert_near(c.ops->height(&c, 2.03, 0.2, 0), 0.05 + 0.04, 1e-15);
  fr_assert_near(c.ops->height(&c, 2.03, 0.6, 0), 0.0, 0); /* beyond its end */
  fr_assert_near(p.ops->height(&p, 0.25, 0.1, 0), 0.1, 1e-15);
  fr_assert_near(p.ops->height(&p, -0.1, 0.3, 0), 0.2 * (1.0 - 0.3 / 0.5), 1e-15);
  double x;
  assert_int_equal(b.ops->position(&b, &x), 1);
  fr_assert_near(x, 2.0, 0);
  fr_road_specs_free(&b, 1), fr_road_specs_free(&c, 1), fr_road_specs_free(&p, 1);
}

/* The first x where a track rises above 1 mm. */
static double fr_rise(const frRoadTrack *t) {
  for (size_t i = 0; i < t->n; i++)
    if (t->z[i] > 1e-3) return t->x[i];
  return NAN;
}

/* A 10 mm box cleat at 45 deg across both tracks (1.5 m apart): the right track's edge lies
 * 1.5 tan 45 = 1.5 m behind the left's; the tracks built from either method agree. */
static void test_oblique_cleat(void **state) {
  (void)state;
  frError err;
  const char *y[2] = {"{type: obstacle, shape: box, x: 5, yaw_deg: 45, length: 0.05, width: 4, "
                      "height: 0.01}",
                      "{type: obstacle, shape: box, method: ccd, x: 5, yaw_deg: 45, length: 0.05, "
                      "width: 4, height: 0.01}"};
  frRoad *r[2];
  for (int k = 0; k < 2; k++) {
    frRoadFeatureSpec f = fr_feature(y[k]);
    assert_int_equal(fr_road_build(&f, 1, 0.75, 0.0, 10.0, &r[k], &err), FR_OK);
    fr_road_specs_free(&f, 1);
  }
  double xl = fr_rise(&r[0]->track[FR_TRACK_LEFT]), xr = fr_rise(&r[0]->track[FR_TRACK_RIGHT]);
  fr_assert_near(xr - xl, 1.5 * tan(45.0 * M_PI / 180.0), 1e-9);
  fr_assert_near(xl, 5.0 - 0.75 - 0.025 / cos(M_PI / 4) + 0.5 * FR_OBSTACLE_EDGE, 1e-9);
  for (int t = 0; t < 2; t++) {
    assert_int_equal(r[0]->track[t].n, r[1]->track[t].n);
    for (size_t i = 0; i < r[0]->track[t].n; i++)
      fr_assert_near(r[0]->track[t].z[i], r[1]->track[t].z[i], 1e-9);
  }
  fr_road_free(r[0]), fr_road_free(r[1]);
}

/* A pothole 0.4 m wide centred on the left track; a kerb raised left of y = 0.7. */
static void test_pothole_and_kerb(void **state) {
  (void)state;
  frRoadFeatureSpec p = fr_feature("{type: pothole, x: 2, length: 0.5, depth: 0.05, y: 0.75, "
                                   "width: 0.4}"),
                    k = fr_feature("{type: kerb, x: 1, y: 0.7, height: 0.1, edge: 0.02}");
  fr_assert_near(p.ops->height(&p, 2.25, 0.56, 0), -0.05, 1e-15);
  fr_assert_near(p.ops->height(&p, 2.25, 0.94, 0), -0.05, 1e-15);
  fr_assert_near(p.ops->height(&p, 2.25, 0.96, 0), 0.0, 0);
  fr_assert_near(p.ops->height(&p, 2.25, 0.54, 0), 0.0, 0);
  fr_assert_near(k.ops->height(&k, 1.01, 0.75, 0), 0.05, 1e-15);
  fr_assert_near(k.ops->height(&k, 5.0, 0.75, 0), 0.1, 0);
  fr_assert_near(k.ops->height(&k, 5.0, 0.65, 0), 0.0, 0);
  fr_assert_near(k.ops->height(&k, 0.99, 0.75, 0), 0.0, 0);
  fr_road_specs_free(&p, 1), fr_road_specs_free(&k, 1);
}

/* road.vtk of a box under the left track and one line beside it (two lines beside each
 * track): per side 3 lines x the union of their breaks as points (left: the ends and the
 * box's four; right: the ends), the quads between neighbouring lines, the box's top at its
 * two inner breaks on each of the two lines that cross it; the tracks alone: two polylines. */
static void test_vtk(void **state) {
  (void)state;
  frError err;
  frRoadFeatureSpec f = fr_feature("{type: obstacle, shape: box, x: 1, y: 0.79, length: 0.2, "
                                   "width: 0.1, height: 0.02}");
  double off[2] = {-0.05, 0.05};
  for (int lines = 0; lines < 2; lines++) {
    frRoad *r = NULL;
    assert_int_equal(fr_road_build_lines(&f, 1, 0.75, off, lines ? 2 : 0, 0.0, 2.0, NULL, &r, &err),
                     FR_OK);
    const char *path = FR_BINARY_DIR "/test_road_obstacle.vtk";
    assert_int_equal(fr_road_vtk_write(r, path, &err), FR_OK);
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    char line[256];
    size_t np = 0, ncell = 0, top = 0;
    int cells = 0;
    while (fgets(line, sizeof line, fp)) {
      double x, y, z;
      if (sscanf(line, "POINTS %zu", &np) == 1) continue;
      if (sscanf(line, lines ? "POLYGONS %zu" : "LINES %zu", &ncell) == 1) cells = 1;
      if (sscanf(line, "%lf %lf %lf", &x, &y, &z) == 3 && fabs(z - 0.02) < 1e-12) top++;
    }
    fclose(fp);
    assert_true(cells);
    size_t nx = r->track[0].n; /* the lines of the left track share the box's breaks */
    if (lines) {
      assert_int_equal(np, 3 * 6 + 3 * 2);
      assert_int_equal(ncell, 2 * 5 + 2 * 1);
      assert_int_equal(top, 2 * 2); /* y 0.75 and 0.80 cross the box (0.74..0.84), 2 each */
    } else {
      assert_int_equal(np, r->track[0].n + r->track[1].n);
      assert_int_equal(ncell, 2);
      assert_int_equal(nx, 6);
    }
    fr_road_free(r);
  }
  fr_road_specs_free(&f, 1);
}

static void test_refused(void **state) {
  (void)state;
  const char *bad[][2] = {
      {"{type: obstacle, shape: hull, points: [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]}",
       "points"},
      {"{type: obstacle, shape: hull, points: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]}", "points"},
      {"{type: obstacle, shape: hull, points: [[0, 0, -1], [1, 0, -1], [0, 1, -1], [0, 0, -2]]}",
       "points"},
      {"{type: obstacle, shape: cylinder, x: 1, radius: 0.1, z: -0.1, length: 1}", "z"},
      {"{type: obstacle, shape: box, x: 1, length: 0.1, width: 1, height: 0.01, radius: 1}",
       "radius"},
      {"{type: obstacle, shape: box, x: 1, yaw_deg: 100, length: 0.1, width: 1, height: 0.01}",
       "yaw_deg"},
      {"{type: obstacle, shape: sphere, x: 1}", "shape"},
      {"{type: pothole, x: 2, length: 0.5, depth: 0.05, y: 0.75, width: 0.4, y_min: 0}", "y_min"},
      {"{type: pothole, x: 2, length: 0.5, depth: 0.05, y: 0.75}", "width"},
      {"{type: kerb, x: 1, y: 0.7, height: 0.1, side: up}", "side"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    frRoadFeatureSpec f;
    frError err;
    assert_int_equal(fr_road_feature_parse(bad[i][0], NULL, &f, &err), FR_ERR_INPUT);
    if (!strstr(err.msg, bad[i][1])) print_error("%s: %s\n", bad[i][0], err.msg);
    assert_non_null(strstr(err.msg, bad[i][1]));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ccd_against_closed_form),
      cmocka_unit_test(test_tops_by_hand),
      cmocka_unit_test(test_oblique_cleat),
      cmocka_unit_test(test_pothole_and_kerb),
      cmocka_unit_test(test_refused),
      cmocka_unit_test(test_vtk),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
