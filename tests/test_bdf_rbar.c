/* Tests of the RBAR card (flexbody/bdf/bdf_rbar.c) and of rigid-element chains in the DOF
 * elimination (flexbody/fe/fe_dofs.c): an RBAR with all six independent components at one end
 * equals the RBE2 with one dependent grid (K and M), with CMA/CMB blank or given, from GA or
 * from GB; a chain of RBAR and RBE2 equals the one RBE2 fan from the chain's root, a chain
 * through a grid in a rotated CD frame equals the same chain in basic, a chain from a root in
 * a rotated CD frame has the basic K and M turned (trace and norm kept); bad splits, loops and
 * missing grids refused at file:line(:col) naming the field. */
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

/* A bar 1-2 clamped at 1; grids 3 and 4 off its end with masses and springs, tied by the
 * rigid elements appended; cd bit 1: grid 3 in CD 5 (a rotated system), bit 2: grid 2 too. */
static void deck(char *buf, size_t n, int cd, const char *rigid) {
  snprintf(buf, n,
           "CEND\nSPC = 1\nBEGIN BULK\nMAT1,1,2.0E11,8.0E10,,7800.\n"
           "PBAR,1,1,1.0E-3,2.0E-7,5.0E-7,3.0E-7\nGRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.,%s\n"
           "GRID,3,,2.3,0.5,-0.2,%s\nGRID,4,,2.9,0.1,0.4\n"
           "CORD2R,5,,0.,0.,0.,0.3,0.4,1.,+\n+,1.,0.2,0.\nCBAR,1,1,1,2,0.,1.,0.\n"
           "CONM2,11,3,,12.,0.1,0.,0.,+\n+,0.5,0.,0.4,0.,0.,0.3\nCONM2,12,4,,7.\n"
           "CELAS2,21,4.0E5,4,3\nCELAS2,22,2.0E5,4,1\nSPC1,1,123456,1\n%sENDDATA\n",
           cd & 2 ? "5" : "", cd & 1 ? "5" : "", rigid);
}

static fbFeModel *build(int cd, const char *rigid) {
  char buf[2048];
  deck(buf, sizeof buf, cd, rigid);
  return fe_test_build(buf, NULL);
}

/* Largest difference of K and M, relative to the largest term of each. */
static double km_diff(const fbFeModel *a, const fbFeModel *b) {
  assert_int_equal(a->n, b->n);
  double kmax = 0, mmax = 0, d = 0;
  for (size_t i = 0; i < a->n * a->n; i++)
    kmax = fmax(kmax, fabs(a->K[i])), mmax = fmax(mmax, fabs(a->M[i]));
  for (size_t i = 0; i < a->n * a->n; i++)
    d = fmax(d, fmax(fabs(a->K[i] - b->K[i]) / kmax, fabs(a->M[i] - b->M[i]) / mmax));
  return d;
}

static void expect_same(const char *ra, int cda, const char *rb, int cdb, double tol) {
  fbFeModel *a = build(cda, ra), *b = build(cdb, rb);
  double d = km_diff(a, b);
  print_message("K, M differ by %.1e from the equivalent deck\n", d);
  assert_true(d <= tol);
  fb_fe_free(a), fb_fe_free(b);
}

/* CNA 123456, CMB 123456: the RBE2 GN = GA, GM1 = GB; likewise its defaults and GB's end. */
static void test_rbar_equals_rbe2(void **state) {
  (void)state;
  const char *rbe2 = "RBE2,9,2,123456,3\nRBE2,10,3,123456,4\n";
  expect_same("RBAR,9,2,3,123456,,,123456\nRBE2,10,3,123456,4\n", 0, rbe2, 0, 0.0);
  expect_same("RBAR,9,2,3,123456\nRBAR,10,3,4,123456,,,,6.5-6\n", 0, rbe2, 0, 0.0);
  expect_same("RBAR,9,3,2,,123456\nRBAR,10,4,3,,123456,654321\n", 0, rbe2, 0, 0.0);
  expect_same("RBAR,9,2,3,123456,,,123\nRBE2,10,3,123,4\n", 0, "RBE2,9,2,123,3\nRBE2,10,3,123,4\n",
              0, 0.0);
  fbBdfDeck *d = NULL;
  fbError err;
  char buf[2048];
  deck(buf, sizeof buf, 0, "RBAR,9,4,3,,123456,,,2.5-5\n");
  assert_int_equal(fb_bdf_read_string(buf, "t.bdf", NULL, &d, &err), FB_OK);
  assert_int_equal(d->nrbe2, 1);
  assert_int_equal(d->rbe2s[0].gn, 3);
  assert_int_equal(d->rbe2s[0].dep[0], 4);
  assert_int_equal(d->rbe2s[0].cm, 123456);
  assert_true(d->rbe2s[0].alpha == 2.5e-5);
  fb_bdf_free(d);
}

/* A chain 2 -> 3 -> 4 (each element's independent grid the previous one's dependent grid), in
 * either order on the cards, equals the fan 2 -> 3, 4; a chain through grid 3 in the rotated
 * CD frame 5 equals the chain in basic (a dependent grid's frame does not change K or M). */
static void test_chains(void **state) {
  (void)state;
  const char *fan = "RBE2,9,2,123456,3,4\n";
  expect_same("RBAR,9,2,3,123456\nRBE2,10,3,123456,4\n", 0, fan, 0, 1e-13);
  expect_same("RBE2,10,3,123456,4\nRBAR,9,2,3,123456\n", 0, fan, 0, 1e-13);
  expect_same("RBAR,9,2,3,123456\nRBAR,10,3,4,123456\n", 1, fan, 0, 1e-13);
  /* a partial CM mid-chain: grid 3 keeps its rotations, 4 follows 3 rigidly */
  expect_same("RBE2,9,2,123,3\nRBAR,10,3,4,123456\n", 0, "RBE2,9,2,123,3\nRBE2,10,3,123456,4\n", 0,
              0.0);
}

/* Trace and Frobenius norm of a symmetric n x n matrix: unchanged by an orthogonal change of
 * the DOF directions (T' A T). */
static void invariants(const double *A, size_t n, double out[2]) {
  out[0] = out[1] = 0;
  for (size_t i = 0; i < n; i++) {
    out[0] += A[i * n + i];
    for (size_t j = 0; j < n; j++)
      out[1] += A[i * n + j] * A[i * n + j];
  }
}

/* The chain's root, grid 2, in the rotated CD frame 5: K and M are those in basic turned by
 * the frame's axes, T' K T (the same trace and norm), the chain carried alike. */
static void test_chain_root_cd(void **state) {
  (void)state;
  const char *chain = "RBAR,9,2,3,123456\nRBE2,10,3,123456,4\n";
  fbFeModel *a = build(0, chain), *b = build(3, chain);
  assert_int_equal(a->n, b->n);
  double ka[2], kb[2], ma[2], mb[2];
  invariants(a->K, a->n, ka), invariants(b->K, b->n, kb);
  invariants(a->M, a->n, ma), invariants(b->M, b->n, mb);
  print_message("root in CD 5: trace K %.12g / %.12g, M %.12g / %.12g\n", ka[0], kb[0], ma[0],
                mb[0]);
  for (int k = 0; k < 2; k++) {
    assert_true(fabs(ka[k] - kb[k]) <= 1e-12 * fabs(ka[k]));
    assert_true(fabs(ma[k] - mb[k]) <= 1e-12 * fabs(ma[k]));
  }
  double d = km_diff(a, b); /* and it is a turn, not the same matrices */
  assert_true(d > 1e-3);
  fb_fe_free(a), fb_fe_free(b);
}

static void fails(const char *rigid, const char *msg) {
  char buf[2048];
  deck(buf, sizeof buf, 0, rigid);
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(buf, "t.bdf", NULL, &d, &err);
  fbFeModel *fe = NULL;
  if (st == FB_OK) st = fb_fe_build(d, NULL, &fe, &err);
  print_message("%s\n", st == FB_OK ? "read" : err.msg);
  assert_int_equal(st, FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, msg));
  assert_null(fe);
  fb_bdf_free(d);
}

/* The deck's rigid element is on line 19 (free field: CNA at column 12). */
static void test_bad_rbar(void **state) {
  (void)state;
  fails("RBAR,9,2,3,1236,34\n",
        "t.bdf:19:12: RBAR field 5 (CNA): expected 123456 with CNB blank, or blank with CNB "
        "123456 (independent components split between GA and GB are not supported), found "
        "'1236'");
  fails("RBAR,9,2,3,12345\n",
        "t.bdf:19:12: RBAR field 5 (CNA): expected six independent components in CNA and CNB "
        "together, found '12345'");
  fails("RBAR,9,2,3,,\n", "t.bdf:19:13: RBAR field 6 (CNB): expected six independent");
  fails("RBAR,9,2,3,123456,,1\n",
        "t.bdf:19:20: RBAR field 7 (CMA): expected components not in CNA, found '1'");
  fails("RBAR,9,2,3,123456,,,1237\n",
        "t.bdf:19:21: RBAR field 8 (CMB): expected DOF digits 1-6, each once, found '1237'");
  fails("RBAR,9,2,2,123456\n",
        "t.bdf:19:10: RBAR field 4 (GB): expected a grid id > 0 other than GA");
  fails("RBAR,9,2,3,123456,,,,x\n", "t.bdf:19:22: RBAR field 9 (ALPHA): expected a real number");
  fails("RBAR,9,2,7,123456\n",
        "t.bdf:19:10: RBAR 9 field 4 (GB): expected a defined GRID, found 7");
  fails("RBAR,9,7,2,,123456\n",
        "t.bdf:19:8: RBAR 9 field 3 (GA): expected a defined GRID, found 7");
  fails("RBAR,10,2,1,123456\n",
        "t.bdf:19:11: RBAR 10: grid 1 component 6 is constrained by an SPC and dependent");
  fails("RBE2,9,2,123456,3\nRBAR,10,3,2,123456\n",
        "t.bdf:19:8: RBE2 9: independent grid 2 is dependent on its own dependent grids through a "
        "loop of RBE2/RBAR elements");
  fails("RBE2,9,4,123456,3\nRBAR,10,3,4,123456\n",
        "t.bdf:19:8: RBE2 9: independent grid 4 is dependent on its own dependent grids through a "
        "loop of RBE2/RBAR elements");
  fails("RBAR,9,2,3,123456\nRBE2,10,4,3,3\n",
        "t.bdf:20:13: RBE2 10: grid 3 component 3 is already dependent (in another RBE2 or RBAR)");
  fails("RBE3,8,,3,123,1.0,123,2,4\nRBAR,9,3,4,123456\n",
        "t.bdf:20:8: RBAR 9: independent grid 3 is the reference grid of RBE3 8");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rbar_equals_rbe2),
      cmocka_unit_test(test_chains),
      cmocka_unit_test(test_chain_root_cd),
      cmocka_unit_test(test_bad_rbar),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
