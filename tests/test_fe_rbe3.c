/* Tests of the RBE3 card (flexbody/bdf/bdf_rbe3.c) and its elimination (flexbody/fe/fe_rbe3.c):
 * the reference DOFs' rows of the constraint against the closed-form weighted averages of a
 * square spider (translations: the weighted mean; rotations: sum w (r x u) / sum w r^2), a
 * rigid motion of an irregular spider reproduced exactly, a point mass on the reference against
 * its hand-assembled mass matrix, and bad cards refused at their
 * file:line:col. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"

#include "fe_test.h"

static fbFeModel *build(const char *text) { return fe_test_build(text, NULL); }

/* Coefficient of independent DOF (grid id gi, component ci 1..6) in DOF c (0..5) of grid g. */
static double coef(const fbFeModel *m, int g, int c, int gi, int ci) {
  const fbFeTerm *t = &m->terms[((size_t)fb_fe_grid_index(m, g) * 6 + (size_t)c) * FB_FE_MAXTERM];
  for (int k = 0; k < FB_FE_MAXTERM; k++)
    if (t[k].idx >= 0 && m->dof_grid[t[k].idx] == fb_fe_grid_index(m, gi) &&
        m->dof_comp[t[k].idx] == ci)
      return t[k].c;
  return 0.0;
}

/* Grounded springs on the translations of grids 1-4 (rotations left empty: AUTOSPC). */
#define SPRINGS                                                                                    \
  "CELAS2,11,1.e3,1,1\n"                                                                           \
  "CELAS2,12,1.e3,1,2\n"                                                                           \
  "CELAS2,13,1.e3,1,3\n"                                                                           \
  "CELAS2,21,1.e3,2,1\n"                                                                           \
  "CELAS2,22,1.e3,2,2\n"                                                                           \
  "CELAS2,23,1.e3,2,3\n"                                                                           \
  "CELAS2,31,1.e3,3,1\n"                                                                           \
  "CELAS2,32,1.e3,3,2\n"                                                                           \
  "CELAS2,33,1.e3,3,3\n"                                                                           \
  "CELAS2,41,1.e3,4,1\n"                                                                           \
  "CELAS2,42,1.e3,4,2\n"                                                                           \
  "CELAS2,43,1.e3,4,3\n"
#define SPIDER                                                                                     \
  "GRID,1,,1.,0.,0.\nGRID,2,,-1.,0.,0.\nGRID,3,,0.,1.,0.\nGRID,4,,0.,-1.,0.\n"                     \
  "GRID,100,,0.,0.,0.\n" SPRINGS

/* Equal weights: the reference translation is the mean of the four; the rotations follow
 * theta = sum (r x u) / sum r_perp^2 (2 about x and y, 4 about z for the unit square). */
static void test_equal_weights(void **state) {
  (void)state;
  fbFeModel *m = build(SPIDER "RBE3,9,,100,123456,1.,123,1,2,+\n+,3,4\n");
  assert_int_equal(m->n, 12); /* the reference's six DOFs eliminated, rotations empty */
  for (int g = 1; g <= 4; g++)
    for (int c = 0; c < 3; c++)
      for (int ci = 1; ci <= 3; ci++)
        assert_true(fabs(coef(m, 100, c, g, ci) - (c + 1 == ci ? 0.25 : 0.0)) < 1e-12);
  assert_true(fabs(coef(m, 100, 5, 1, 2) - 0.25) < 1e-12); /* theta_z = (x uy - y ux) / 4 */
  assert_true(fabs(coef(m, 100, 5, 3, 1) + 0.25) < 1e-12);
  assert_true(fabs(coef(m, 100, 3, 3, 3) - 0.5) < 1e-12); /* theta_x = y uz / 2 */
  assert_true(fabs(coef(m, 100, 3, 4, 3) + 0.5) < 1e-12);
  assert_true(fabs(coef(m, 100, 4, 1, 3) + 0.5) < 1e-12); /* theta_y = -x uz / 2 */
  assert_true(fabs(coef(m, 100, 3, 1, 3)) < 1e-12);
  fb_fe_free(m);
}

/* Index of independent DOF (grid id g, component c 1..6). */
static size_t dof(const fbFeModel *m, int g, int c) {
  for (size_t i = 0; i < m->n; i++)
    if (m->dof_grid[i] == fb_fe_grid_index(m, g) && m->dof_comp[i] == c) return i;
  fail_msg("grid %d component %d is not an independent DOF", g, c);
  return 0;
}

/* A 16 kg point mass on the reference, assembled by hand: its kinetic energy m/2 (mean u)^2
 * puts m/16 = 1 kg between every two same-direction translations of the four grids. */
static void test_mass_on_reference(void **state) {
  (void)state;
  fbFeModel *m = build(SPIDER "RBE3,9,,100,123456,1.,123,1,2,+\n+,3,4\nCONM2,20,100,,16.\n");
  assert_true(fabs(m->mass.mass - 16.0) < 1e-12);
  for (int c = 1; c <= 3; c++)
    for (int g = 1; g <= 4; g++)
      for (int h = 1; h <= 4; h++)
        for (int e = 1; e <= 3; e++)
          assert_true(fabs(m->M[dof(m, g, c) * m->n + dof(m, h, e)] - (c == e ? 1.0 : 0.0)) <
                      1e-12);
  fb_fe_free(m);
}

/* Unequal weights (3 on the x pair, 1 on the y pair, centroid unmoved): the weighted mean. */
static void test_unequal_weights(void **state) {
  (void)state;
  fbFeModel *m = build(SPIDER "RBE3,9,,100,123,3.,123,1,2,+\n+,1.,123,3,4\n");
  assert_int_equal(m->n, 12);
  assert_true(fabs(coef(m, 100, 0, 1, 1) - 3.0 / 8) < 1e-12);
  assert_true(fabs(coef(m, 100, 0, 4, 1) - 1.0 / 8) < 1e-12);
  assert_true(fabs(coef(m, 100, 2, 3, 3) - 1.0 / 8) < 1e-12);
  assert_true(fabs(coef(m, 100, 1, 2, 1)) < 1e-12);
  fb_fe_free(m);
}

/* An irregular spider with mixed weights and components: a rigid motion of the independent
 * grids gives the reference exactly that motion (least squares of a consistent system). */
static void test_rigid_motion(void **state) {
  (void)state;
  fbFeModel *m = build("GRID,1,,1.,0.2,0.\nGRID,2,,-0.7,0.1,0.3\nGRID,3,,0.1,1.3,-0.2\n"
                       "GRID,4,,0.3,-0.8,0.5\nGRID,100,,0.2,0.1,0.4\n"
                       "RBE3,9,,100,123456,2.5,123,1,2,+\n+,0.4,12,3,1.,13,4\n" SPRINGS);
  const double t[3] = {0.3, -0.2, 0.7}, th[3] = {0.05, -0.11, 0.08};
  double x100[3] = {0.2, 0.1, 0.4};
  double ref[6] = {0};
  for (int c = 0; c < 6; c++)
    for (int g = 1; g <= 4; g++) {
      const double *x = &m->xyz[3 * fb_fe_grid_index(m, g)];
      double r[3] = {x[0] - x100[0], x[1] - x100[1], x[2] - x100[2]};
      double u[3] = {t[0] + th[1] * r[2] - th[2] * r[1], t[1] + th[2] * r[0] - th[0] * r[2],
                     t[2] + th[0] * r[1] - th[1] * r[0]};
      for (int ci = 1; ci <= 3; ci++)
        ref[c] += coef(m, 100, c, g, ci) * u[ci - 1];
    }
  for (int c = 0; c < 3; c++) {
    assert_true(fabs(ref[c] - t[c]) < 1e-12);
    assert_true(fabs(ref[3 + c] - th[c]) < 1e-12);
  }
  fb_fe_free(m);
}

/* Bad cards: the read or the assembly fails with the card's location and RBE3 named. */
static void refused(const char *card, int at_build, const char *want) {
  char deck[1024];
  snprintf(deck, sizeof deck, SPIDER "%s\n", card);
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err);
  if (at_build) {
    assert_int_equal(st, FB_OK);
    fbFeModel *fe = NULL;
    st = fb_fe_build(d, NULL, &fe, &err);
    assert_null(fe);
  }
  fb_bdf_free(d);
  assert_int_equal(st, FB_ERR_INPUT);
  if (!strstr(err.msg, want)) print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, want));
}

static void test_bad_cards(void **state) {
  (void)state;
  refused("RBE3,9,,100,123456", 0, "t.bdf:18:20: RBE3 field 6 (WT1): expected a weight");
  refused("RBE3,9,,100,123456,1.,123", 0, "t.bdf:18:");
  refused("RBE3,9,,100,123456,1.,123,1,100", 0,
          "t.bdf:18:29: RBE3 field 9 (G): expected an "
          "independent grid other than REFGRID");
  refused("RBE3,9,,100,123456,0.,123,1,2", 0,
          "t.bdf:18:20: RBE3 field 6 (WT): expected a weight > 0");
  refused("RBE3,9,,100,123456,-1.,123,1,2", 0, "RBE3 field 6 (WT): expected a weight > 0");
  refused("RBE3,9,,100,123456,abc,123,1,2", 0,
          "RBE3 field 6 (WT): expected a weight > 0, found 'abc'");
  refused("RBE3,9,,100,123456,1.,123,1,7", 0,
          "t.bdf:18:29: RBE3 9 field 9 (G): expected a defined GRID, found 7");
  refused("RBE3,9,,77,123456,1.,123,1,2", 0,
          "t.bdf:18:9: RBE3 9 field 4 (REFGRID): expected a defined GRID, found 77");
  refused("RBE3,9,,100,123,1.,123,1,2,+\n+,3,UM,100,4", 0,
          "t.bdf:19:5: RBE3 field 3 (UM): expected");
  refused("RBE3,9,,100,123456,1.,123,1,2", 1,
          "t.bdf:18:9: RBE3 9: the independent components do "
          "not determine a rigid motion");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_equal_weights),   cmocka_unit_test(test_mass_on_reference),
      cmocka_unit_test(test_unequal_weights), cmocka_unit_test(test_rigid_motion),
      cmocka_unit_test(test_bad_cards),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
