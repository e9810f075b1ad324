/* Tests of the independent kinematic reference (tests/kc_reference.c): the BMW E90 front
 * MacPherson table of docs/kc-reference.md, the right corner mirroring the
 * left, the closure equations checked from the reported pose, the exact motion ratio and roll
 * centre height against central differences of solves, the bundled rear strut corner over
 * -80..80 mm, and the failures where a link cannot close. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/fb_math.h"
#include "fr_assert.h"
#include "kc_reference.h"

/* The E90 table: travel mm, camber, toe, caster, KPI deg, dx, dy mm, MR, RCH mm. */
static const double e90_table[5][9] = {
    {-80, -0.5063, 2.0812, 11.0744, 9.8460, 19.01, -5.39, 0.9221, 248.3},
    {-40, -1.4165, 0.9330, 11.0806, 11.1041, 9.55, -0.33, 0.9524, 130.2},
    {0, -2.0000, 0.0000, 11.0409, 12.0167, 0, 0, 0.9915, 2.8},
    {40, -2.1445, -0.8638, 10.9432, 12.5044, -9.95, -4.41, 1.0423, -144.1},
    {80, -1.6422, -1.8564, 10.7657, 12.4075, -20.77, -13.91, 1.1112, -328.7},
};

/* The rear strut corner's values of the table in kc_reference.h (same columns). */
static const double rear_table[5][9] = {
    {-80, 0.7140, 1.1657, -1.6670, 8.6474, 1.20, -11.30, 0.9000, 317.8},
    {-40, -0.5193, 0.6921, -1.7657, 10.0070, 0.68, -3.65, 0.9178, 220.4},
    {0, -1.5000, 0.1000, -1.8779, 11.1292, 0, 0, 0.9406, 121.2},
    {40, -2.1939, -0.6561, -2.0066, 11.9836, -0.90, -0.18, 0.9689, 16.8},
    {80, -2.5371, -1.6442, -2.1560, 12.5113, -2.14, -4.15, 1.0036, -97.5},
};

/* Asserts a row of a table; half is the fraction of the printed unit allowed (0.5: the value
 * rounds to the printed digits; 1.0: within one unit). */
static void assert_row(const kcrefResult *r, const double row[9], double half, double rch_tol) {
  fr_assert_near(r->camber_deg, row[1], half * 1e-4);
  fr_assert_near(r->toe_deg, row[2], half * 1e-4);
  fr_assert_near(r->caster_deg, row[3], half * 1e-4);
  fr_assert_near(r->kpi_deg, row[4], half * 1e-4);
  fr_assert_near(r->wc_dx_mm, row[5], half * 1e-2);
  fr_assert_near(r->wc_dy_mm, row[6], half * 1e-2);
  fr_assert_near(r->motion_ratio, row[7], half * 1e-4);
  fr_assert_near(r->rch_mm, row[8], rch_tol);
}

static void test_e90_table(void **state) {
  (void)state;
  kcrefCorner c;
  kcref_e90_front(&c);
  for (int i = 0; i < 5; i++) {
    kcrefResult r;
    assert_int_equal(kcref_solve(&c, KCREF_LEFT, e90_table[i][0] * 1e-3, &r), KCREF_OK);
    /* within 0.0001 deg, 0.01 mm, 0.0001 MR, 0.1 mm RCH */
    assert_row(&r, e90_table[i], 1.0, 0.1);
    /* and rounding to the printed digits, RCH included except at +80 mm (exact -328.649,
       printed -328.7: the table's central difference over +-1 mm, tested below) */
    assert_row(&r, e90_table[i], 0.5, i == 4 ? 0.051 : 0.05);
  }
}

static void test_e90_design_trail_scrub(void **state) {
  (void)state;
  kcrefCorner c;
  kcref_e90_front(&c);
  kcrefResult r;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &r), KCREF_OK);
  fr_assert_near(r.trail_mm, 69.75, 0.005); /* 69.748 */
  fr_assert_near(r.scrub_mm, 52.63, 0.005); /* 52.632 */
  fr_assert_near(r.strut_length_mm, 482.914, 0.0005);
  /* the contact is the lowest point of the wheel circle, r cos(camber) below the centre */
  fr_assert_near(r.contact[2], -0.3186 * cos(2.0 * FB_DEG), 1e-15);
  fr_assert_near(r.contact[1], 0.750062 + 0.3186 * sin(2.0 * FB_DEG), 1e-15);
}

/* Every reported scalar of the right corner equals the left's; its vectors mirror (y -> -y). */
static void assert_mirror(const kcrefResult *l, const kcrefResult *r) {
  const double tol = 1e-12;
  fr_assert_near(r->camber_deg, l->camber_deg, tol);
  fr_assert_near(r->toe_deg, l->toe_deg, tol);
  fr_assert_near(r->caster_deg, l->caster_deg, tol);
  fr_assert_near(r->kpi_deg, l->kpi_deg, tol);
  fr_assert_near(r->trail_mm, l->trail_mm, tol);
  fr_assert_near(r->scrub_mm, l->scrub_mm, tol);
  fr_assert_near(r->wc_dx_mm, l->wc_dx_mm, tol);
  fr_assert_near(r->wc_dy_mm, l->wc_dy_mm, tol);
  fr_assert_near(r->wc_dz_mm, l->wc_dz_mm, tol);
  fr_assert_near(r->strut_length_mm, l->strut_length_mm, tol);
  fr_assert_near(r->motion_ratio, l->motion_ratio, tol);
  fr_assert_near(r->rch_mm, l->rch_mm, tol);
  for (int i = 0; i < 3; i++) {
    double m = i == 1 ? -1.0 : 1.0;
    fr_assert_near(r->contact[i], m * l->contact[i], tol);
    fr_assert_near(r->wheel_centre[i], m * l->wheel_centre[i], tol);
    fr_assert_near(r->spin_axis[i], m * l->spin_axis[i], tol);
    fr_assert_near(r->steer_axis[i], m * l->steer_axis[i], tol);
    fr_assert_near(r->arm_ball[i], m * l->arm_ball[i], tol);
  }
  /* both wheels' actual y: the left outboard at +y, the right at -y */
  assert_true(l->wheel_centre[1] > 0 && r->wheel_centre[1] < 0);
}

static void test_right_mirrors_left(void **state) {
  (void)state;
  kcrefCorner c[2];
  kcref_e90_front(&c[0]);
  kcref_strut_rear(&c[1]);
  for (int k = 0; k < 2; k++)
    for (int i = -8; i <= 8; i++) {
      kcrefResult l, r;
      assert_int_equal(kcref_solve(&c[k], KCREF_LEFT, i * 0.01, &l), KCREF_OK);
      assert_int_equal(kcref_solve(&c[k], KCREF_RIGHT, i * 0.01, &r), KCREF_OK);
      assert_mirror(&l, &r);
    }
}

/* A rack moved 10 mm to +y steers both wheels the same way (left toe-in, right toe-out); the
 * right wheel at +shift mirrors the left at -shift. */
static void test_rack_shift(void **state) {
  (void)state;
  kcrefCorner c;
  kcref_e90_front(&c);
  kcrefResult l, r, lm;
  c.rack_shift = 0.01;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &l), KCREF_OK);
  assert_int_equal(kcref_solve(&c, KCREF_RIGHT, 0.0, &r), KCREF_OK);
  assert_true(l.toe_deg > 2.5 && r.toe_deg < -2.5);
  c.rack_shift = -0.01;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &lm), KCREF_OK);
  assert_mirror(&lm, &r);
}

/* The closure equations checked from the reported pose alone (not the solver's residual). */
static void assert_closure(const kcrefCorner *c, kcrefSide side, const kcrefResult *r) {
  const double tol = 1e-12;
  double m = side == KCREF_RIGHT ? -1.0 : 1.0;
  double hp[8][3];
  const double *src[8] = {c->lca_front,   c->lca_rear,   c->lca_ball,   c->strut_top,
                          c->strut_lower, c->link_inner, c->link_outer, c->wheel_centre};
  for (int i = 0; i < 8; i++)
    hp[i][0] = src[i][0], hp[i][1] = m * src[i][1], hp[i][2] = src[i][2];
  enum { FRONT, REAR, BALL, TOP, LOWER, INNER, OUTER, WC };
  double x[8][3]; /* the knuckle's points in the pose: rot p + trans */
  for (int p = 0; p < 8; p++)
    for (int i = 0; i < 3; i++)
      x[p][i] =
          r->rot[i][0] * hp[p][0] + r->rot[i][1] * hp[p][1] + r->rot[i][2] * hp[p][2] + r->trans[i];
  /* the pose is a rotation */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s = 0;
      for (int k = 0; k < 3; k++)
        s += r->rot[k][i] * r->rot[k][j];
      fr_assert_near(s, i == j ? 1.0 : 0.0, tol);
    }
  double d[3], e[3];
  /* ball joint: the knuckle's ball point is the arm's, which keeps its distances to both
     pivots (a revolute about the pivot axis) */
  for (int i = 0; i < 3; i++)
    fr_assert_near(x[BALL][i], r->arm_ball[i], tol);
  for (int p = FRONT; p <= REAR; p++) {
    fb_sub3(r->arm_ball, hp[p], d);
    fb_sub3(hp[BALL], hp[p], e);
    fr_assert_near(fb_norm3(d), fb_norm3(e), tol);
  }
  /* strut: strut_top on the knuckle's strut line */
  double dir[3], dir0[3], v[3], cr[3];
  fb_sub3(hp[TOP], hp[LOWER], dir0);
  for (int i = 0; i < 3; i++)
    dir[i] = r->rot[i][0] * dir0[0] + r->rot[i][1] * dir0[1] + r->rot[i][2] * dir0[2];
  fb_sub3(hp[TOP], x[LOWER], v);
  fb_cross3(v, dir, cr);
  fr_assert_near(fb_norm3(cr) / fb_norm3(dir), 0.0, tol);
  fr_assert_near(r->strut_length_mm, 1000.0 * fb_norm3(v), 1e-9);
  /* link length with the rack shifted inner point */
  double inner[3] = {hp[INNER][0], hp[INNER][1] + c->rack_shift, hp[INNER][2]};
  fb_sub3(x[OUTER], inner, d);
  fb_sub3(hp[OUTER], hp[INNER], e);
  fr_assert_near(fb_norm3(d), fb_norm3(e), tol);
  /* the wheel centre at its travel */
  fr_assert_near(x[WC][2] - hp[WC][2], r->travel, tol);
  for (int i = 0; i < 3; i++)
    fr_assert_near(x[WC][i], r->wheel_centre[i], tol);
  assert_true(r->residual < 1e-12);
}

static void test_closure(void **state) {
  (void)state;
  kcrefCorner c[2];
  kcref_e90_front(&c[0]);
  kcref_strut_rear(&c[1]);
  for (int k = 0; k < 2; k++)
    for (int side = KCREF_LEFT; side <= KCREF_RIGHT; side++)
      for (int i = -8; i <= 8; i += 2) {
        kcrefResult r;
        assert_int_equal(kcref_solve(&c[k], side, i * 0.01, &r), KCREF_OK);
        assert_closure(&c[k], side, &r);
      }
  c[0].rack_shift = 0.012;
  kcrefResult r;
  assert_int_equal(kcref_solve(&c[0], KCREF_LEFT, 0.05, &r), KCREF_OK);
  assert_closure(&c[0], KCREF_LEFT, &r);
}

/* The roll centre height of the knuckle point p (design position, left wheel) by a central
 * difference of the poses at travel +-h [mm]. */
static double rch_central(const kcrefCorner *c, double travel, double h, const double p[3]) {
  kcrefResult rp, rm, r0;
  assert_int_equal(kcref_solve(c, KCREF_LEFT, travel + h, &rp), KCREF_OK);
  assert_int_equal(kcref_solve(c, KCREF_LEFT, travel - h, &rm), KCREF_OK);
  assert_int_equal(kcref_solve(c, KCREF_LEFT, travel, &r0), KCREF_OK);
  double xp[3], xm[3], x0[3];
  for (int i = 0; i < 3; i++) {
    xp[i] = rp.rot[i][0] * p[0] + rp.rot[i][1] * p[1] + rp.rot[i][2] * p[2] + rp.trans[i];
    xm[i] = rm.rot[i][0] * p[0] + rm.rot[i][1] * p[1] + rm.rot[i][2] * p[2] + rm.trans[i];
    x0[i] = r0.rot[i][0] * p[0] + r0.rot[i][1] * p[1] + r0.rot[i][2] * p[2] + r0.trans[i];
  }
  return 1000.0 * x0[1] * (xp[1] - xm[1]) / (xp[2] - xm[2]);
}

/* The exact motion ratio and RCH (from the solved tangent) against central differences of
 * solves at +-10 um. */
static void test_derivatives_central(void **state) {
  (void)state;
  kcrefCorner c[2];
  kcref_e90_front(&c[0]);
  kcref_strut_rear(&c[1]);
  const double h = 1e-5;
  for (int k = 0; k < 2; k++) {
    kcrefResult d0;
    assert_int_equal(kcref_solve(&c[k], KCREF_LEFT, 0.0, &d0), KCREF_OK);
    double p[3]; /* the design contact point, a knuckle point */
    memcpy(p, d0.contact, sizeof p);
    for (int i = -8; i <= 8; i += 4) {
      double z = i * 0.01;
      kcrefResult r, rp, rm;
      assert_int_equal(kcref_solve(&c[k], KCREF_LEFT, z, &r), KCREF_OK);
      assert_int_equal(kcref_solve(&c[k], KCREF_LEFT, z + h, &rp), KCREF_OK);
      assert_int_equal(kcref_solve(&c[k], KCREF_LEFT, z - h, &rm), KCREF_OK);
      double mr = -(rp.strut_length_mm - rm.strut_length_mm) * 1e-3 / (2 * h);
      fr_assert_near(r.motion_ratio, mr, 1e-8);
      fr_assert_near(r.rch_mm, rch_central(&c[k], z, h, p), 1e-5);
      /* the carried point's rate: its z rate is near 1 (the wheel centre moves 1) */
      for (int j = 0; j < 3; j++)
        fr_assert_near(r.carried_rate[j], (rp.contact_carried[j] - rm.contact_carried[j]) / (2 * h),
                       1e-8);
    }
  }
  /* the E90 table's -328.7 mm at +80 mm: the central difference over +-1 mm */
  kcrefResult d0;
  assert_int_equal(kcref_solve(&c[0], KCREF_LEFT, 0.0, &d0), KCREF_OK);
  fr_assert_near(rch_central(&c[0], 0.08, 0.001, d0.contact), -328.7, 0.05);
}

static void test_rear_sweep(void **state) {
  (void)state;
  kcrefCorner c;
  kcref_strut_rear(&c);
  kcrefResult r[161];
  kcrefStatus st;
  for (int side = KCREF_LEFT; side <= KCREF_RIGHT; side++) {
    assert_int_equal(kcref_sweep(&c, side, -0.08, 0.001, 161, r, &st), 161);
    assert_int_equal(st, KCREF_OK);
    /* static camber and toe at travel 0 */
    fr_assert_near(r[80].travel, 0.0, 1e-15);
    fr_assert_near(r[80].camber_deg, -1.5, 1e-12);
    fr_assert_near(r[80].toe_deg, 0.1, 1e-12);
    fr_assert_near(r[80].wc_dx_mm, 0.0, 1e-12);
    fr_assert_near(r[80].wc_dy_mm, 0.0, 1e-12);
    fr_assert_near(r[80].trail_mm, -6.79, 0.005);
    fr_assert_near(r[80].scrub_mm, 36.84, 0.005);
    for (int i = 0; i < 161; i++) {
      assert_true(r[i].residual < 1e-12);
      fr_assert_near(r[i].wc_dz_mm, r[i].travel * 1000.0, 1e-9);
      /* bump: camber goes negative, toe out, the strut shortens */
      if (i > 0) {
        assert_true(r[i].camber_deg < r[i - 1].camber_deg);
        assert_true(r[i].toe_deg < r[i - 1].toe_deg);
        assert_true(r[i].strut_length_mm < r[i - 1].strut_length_mm);
      }
    }
    /* the table of kc_reference.h */
    for (int i = 0; i < 5; i++)
      assert_row(&r[40 * i], rear_table[i], 0.5, 0.05);
  }
}

/* A link that cannot close: a clear status, nothing reported; the sweep stops at it. */
static void test_no_closure(void **state) {
  (void)state;
  kcrefCorner c;
  kcref_e90_front(&c);
  kcrefResult r;
  /* E90: the loop folds at +201.9 mm and -325.2 mm of travel */
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.4, &r), KCREF_NO_CLOSURE);
  assert_true(r.iterations == 0 && r.camber_deg == 0.0);
  assert_int_equal(kcref_solve(&c, KCREF_RIGHT, 0.4, &r), KCREF_NO_CLOSURE);
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, -0.4, &r), KCREF_NO_CLOSURE);
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.2, &r), KCREF_OK);
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.203, &r), KCREF_NO_CLOSURE);
  kcrefResult sw[5];
  kcrefStatus st;
  assert_int_equal(kcref_sweep(&c, KCREF_LEFT, 0.0, 0.1, 5, sw, &st), 3);
  assert_int_equal(st, KCREF_NO_CLOSURE);
  /* a tie rod that cannot reach: the rack moved inboard past the fold at -0.1149 m (toe
     -51.1 deg, the tie rod normal to the path of its outer point about the steer axis) */
  c.rack_shift = -0.10;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &r), KCREF_OK);
  c.rack_shift = -0.15;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &r), KCREF_NO_CLOSURE);
  c.rack_shift = 0.0;
  /* a strut out of its length range (559.2 mm at -80 mm) */
  c.strut_max = 0.55;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, -0.07, &r), KCREF_OK);
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, -0.08, &r), KCREF_STRUT_RANGE);
  c.strut_max = 0.0;
  c.wheel_radius = 0.0;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, 0.0, &r), KCREF_BAD_INPUT);
  c.wheel_radius = 0.3186;
  assert_int_equal(kcref_solve(&c, KCREF_LEFT, NAN, &r), KCREF_BAD_INPUT);
  assert_non_null(strstr(kcref_status_text(KCREF_NO_CLOSURE), "cannot close"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_e90_table),
      cmocka_unit_test(test_e90_design_trail_scrub),
      cmocka_unit_test(test_right_mirrors_left),
      cmocka_unit_test(test_rack_shift),
      cmocka_unit_test(test_closure),
      cmocka_unit_test(test_derivatives_central),
      cmocka_unit_test(test_rear_sweep),
      cmocka_unit_test(test_no_closure),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
