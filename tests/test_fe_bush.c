/* Tests of flexbody/fe/fe_bush.c and bdf_bush.c: a CBUSH against the CELAS2 set in its frame
 * (K, and frequencies sqrt(K/m) with a CONM2), a CBUSH in a rotated CORD2R against R^T K R,
 * the rigid arms to the spring point against RBE2 legs, and located input errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"

#include "fe_test.h"

#define FB_PI 3.14159265358979323846

static fbFeModel *build(const char *text) { return fe_test_build(text, NULL); }

static void read_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(text, "t.bdf", NULL, &d, &err), FB_ERR_INPUT);
  assert_null(d);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

/* Largest |a - b| over K and M, relative to the largest entry of each. */
static double km_diff(const fbFeModel *a, const fbFeModel *b) {
  assert_int_equal(a->n, b->n);
  double kmax = 0, mmax = 0, d = 0;
  for (size_t i = 0; i < a->n * a->n; i++)
    kmax = fmax(kmax, fabs(a->K[i])), mmax = fmax(mmax, fabs(a->M[i]));
  for (size_t i = 0; i < a->n * a->n; i++)
    d = fmax(d, fmax(fabs(a->K[i] - b->K[i]) / kmax, fabs(a->M[i] - b->M[i]) / fmax(mmax, 1e-300)));
  return d;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

#define PBUSH_K "PBUSH,7,K,1.0E4,2.0E4,3.0E4,4.0E2,5.0E2,6.0E2\n"
#define MASS "CONM2,9,1,,2.0,,,,,\n,0.5,,0.7,,,0.9\n"

/* A mass on a grounded CBUSH (CID 0) is the mass on six grounded CELAS2: the same K and M,
 * and frequencies sqrt(K1..3 / m), sqrt(K4 / I11), sqrt(K5 / I22), sqrt(K6 / I33). */
static void test_grounded_equals_celas2(void **state) {
  (void)state;
  fbFeModel *a = build("GRID,1,,1.,2.,3.\nCBUSH,3,7,1,,,,,0\n" PBUSH_K MASS);
  fbFeModel *b = build("GRID,1,,1.,2.,3.\nCELAS2,1,1.0E4,1,1\nCELAS2,2,2.0E4,1,2\n"
                       "CELAS2,3,3.0E4,1,3\nCELAS2,4,4.0E2,1,4\nCELAS2,5,5.0E2,1,5\n"
                       "CELAS2,6,6.0E2,1,6\n" MASS);
  double dk = km_diff(a, b);
  assert_true(dk < 1e-12);
  fbModesOptions o = fb_modes_options_default();
  o.free_free = 0;
  o.nmodes = 6;
  fbModal *m;
  fbError err;
  assert_int_equal(fb_modes_solve(a, &o, &m, &err), FB_OK);
  assert_int_equal(m->nmode, 6);
  double want[6] = {sqrt(1e4 / 2),  sqrt(2e4 / 2),  sqrt(3e4 / 2),
                    sqrt(4e2 / .5), sqrt(5e2 / .7), sqrt(6e2 / .9)},
         worst = 0;
  for (int i = 0; i < 6; i++)
    want[i] /= 2 * FB_PI;
  qsort(want, 6, sizeof *want, cmp_double);
  for (int i = 0; i < 6; i++)
    worst = fmax(worst, fabs(m->freq_hz[i] / want[i] - 1));
  print_message("grounded CBUSH + CONM2: K, M against six CELAS2 %.1e; six frequencies against "
                "sqrt(K/m), sqrt(K/I): %.1e\n",
                dk, worst);
  assert_true(worst < 1e-12);
  fb_modal_free(m);
  fb_fe_free(a), fb_fe_free(b);
}

/* A CORD2R turned about z by 30 degrees and about the new x by 40: the CBUSH in it equals the
 * CELAS2 set on a grid displaced in that frame (CD), and in basic K = R^T diag(K) R. */
#define CORD "CORD2R,5,,1.,2.,3.,%.13f,%.13f,%.13f,\n,%.13f,%.13f,%.13f\n"
static void test_rotated_cid(void **state) {
  (void)state;
  const double a = 30 * FB_PI / 180, t = 40 * FB_PI / 180;
  const double R[3][3] = {{cos(a), sin(a), 0},
                          {-sin(a) * cos(t), cos(a) * cos(t), sin(t)},
                          {sin(a) * sin(t), -cos(a) * sin(t), cos(t)}};
  char cord[512], da[2048], db[2048];
  snprintf(cord, sizeof cord, CORD, 1 + R[2][0], 2 + R[2][1], 3 + R[2][2], 1 + R[0][0], 2 + R[0][1],
           3 + R[0][2]);
  snprintf(da, sizeof da, "%sGRID,1,,1.,2.,3.,5\nCBUSH,3,7,1,,,,,5\n" PBUSH_K MASS, cord);
  snprintf(db, sizeof db,
           "%sGRID,1,,1.,2.,3.,5\nCELAS2,1,1.0E4,1,1\nCELAS2,2,2.0E4,1,2\n"
           "CELAS2,3,3.0E4,1,3\nCELAS2,4,4.0E2,1,4\nCELAS2,5,5.0E2,1,5\n"
           "CELAS2,6,6.0E2,1,6\n" MASS,
           cord);
  fbFeModel *fa = build(da), *fb = build(db);
  double dk = km_diff(fa, fb);
  assert_true(dk < 1e-12);
  fb_fe_free(fa), fb_fe_free(fb);
  snprintf(da, sizeof da, "%sGRID,1,,1.,2.,3.\nCBUSH,3,7,1,,,,,5\n" PBUSH_K MASS, cord);
  fa = build(da);
  const double k[6] = {1e4, 2e4, 3e4, 4e2, 5e2, 6e2};
  double worst = 0;
  for (int blk = 0; blk < 2; blk++)
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++) {
        double w = 0;
        for (int e = 0; e < 3; e++)
          w += R[e][p] * k[3 * blk + e] * R[e][q];
        worst = fmax(worst, fabs(fa->K[(3 * blk + p) * 6 + 3 * blk + q] - w) / 3e4);
      }
  print_message("CBUSH in a rotated CORD2R: against CELAS2 in that CD frame %.1e, against "
                "R^T K R in basic %.1e\n",
                dk, worst);
  assert_true(worst < 1e-12);
  fb_fe_free(fa);
}

/* GA -> GB of length 2 along a skew direction, spring point at S: the same as two RBE2 legs to
 * coincident grids at the point and six CELAS2 between them in a CD frame of the element axes
 * (x along GA->GB, y in the plane of v). */
static void test_offset_arms_equal_rbe2(void **state) {
  (void)state;
  const double ex[3] = {0.6, 0.8, 0}, ey[3] = {0, 0, 1}, ez[3] = {0.8, -0.6, 0}, s = 0.3;
  const double pa[3] = {0.5, -1, 2}, L = 2;
  double pb[3], pt[3];
  for (int k = 0; k < 3; k++)
    pb[k] = pa[k] + L * ex[k], pt[k] = pa[k] + s * L * ex[k];
  char cord[512], da[4096], db[4096];
  snprintf(cord, sizeof cord, CORD, 1 + ez[0], 2 + ez[1], 3 + ez[2], 1 + ex[0], 2 + ex[1],
           3 + ex[2]);
  snprintf(da, sizeof da,
           "%sGRID,1,,%.13f,%.13f,%.13f\nGRID,2,,%.13f,%.13f,%.13f\n"
           "CBUSH,3,7,1,2,0.,0.,2.,,\n,0.3\n" PBUSH_K "SPC1,1,123456,1\n",
           cord, pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]);
  snprintf(db, sizeof db,
           "%sGRID,1,,%.13f,%.13f,%.13f\nGRID,2,,%.13f,%.13f,%.13f\n"
           "GRID,11,,%.13f,%.13f,%.13f,5\nGRID,12,,%.13f,%.13f,%.13f,5\nRBE2,21,1,123456,11\n"
           "RBE2,22,2,123456,12\nCELAS2,31,1.0E4,11,1,12,1\nCELAS2,32,2.0E4,11,2,12,2\n"
           "CELAS2,33,3.0E4,11,3,12,3\nCELAS2,34,4.0E2,11,4,12,4\nCELAS2,35,5.0E2,11,5,12,5\n"
           "CELAS2,36,6.0E2,11,6,12,6\nSPC1,1,123456,1\n",
           cord, pa[0], pa[1], pa[2], pb[0], pb[1], pb[2], pt[0], pt[1], pt[2], pt[0], pt[1],
           pt[2]);
  (void)ey;
  fbFeModel *fa = build(da), *fb = build(db);
  double dk = 0, kmax = 0;
  assert_int_equal(fa->n, fb->n);
  for (size_t i = 0; i < fa->n * fa->n; i++)
    kmax = fmax(kmax, fabs(fa->K[i])), dk = fmax(dk, fabs(fa->K[i] - fb->K[i]));
  print_message("CBUSH with arms to S = 0.3 against RBE2 legs and CELAS2: K %.1e\n", dk / kmax);
  assert_true(dk / kmax < 1e-12);
  fb_fe_free(fa), fb_fe_free(fb);
}

static void test_errors(void **state) {
  (void)state;
  const char *g = "GRID,1,,0.,0.,0.\nGRID,2,,0.,0.,0.\nGRID,3,,1.,0.,0.\n";
  char t[1024];
  snprintf(t, sizeof t, "%sCBUSH,3,8,1,3,0.,1.,0.\n" PBUSH_K, g);
  read_fails(t, "t.bdf:4:9: CBUSH 3 field 3 (PID): expected a PBUSH, found PBUSH 8 not defined");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,2\n" PBUSH_K, g);
  read_fails(t, "t.bdf:4:1: CBUSH 3 field 9 (CID): expected a coordinate system for a "
                "zero-length CBUSH, found blank");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1\n" PBUSH_K, g);
  read_fails(t, "t.bdf:4:1: CBUSH 3 field 9 (CID): expected a coordinate system for a grounded");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3\n" PBUSH_K, g);
  read_fails(t, "t.bdf:4:1: CBUSH 3: expected an orientation (X1-X3, G0 or CID), found none");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,2.,0.,0.\n" PBUSH_K, g);
  read_fails(t, "not parallel to GA->GB");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\n,,5\n" PBUSH_K, g);
  read_fails(t, "t.bdf:5:3: CBUSH field 3 (OCID): expected -1 or blank");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,9\n" PBUSH_K, g);
  read_fails(t, "CBUSH 3 field 9 (CID): expected a defined coordinate system, found 9");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\nPBUSH,7,K,1.0,-2.0\n", g);
  read_fails(t, "t.bdf:5:15: PBUSH field 5 (K1-K6): expected a finite value >= 0, found '-2.0'");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\nPBUSH,7,K,1.0,abc\n", g);
  read_fails(t, "t.bdf:5:15: PBUSH field 5 (K1-K6): expected a real number, found 'abc'");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\nPBUSH,7,K,1.0\n,,M,2.0\n", g);
  read_fails(t, "t.bdf:6:3: PBUSH field 3 (flag): expected K, B, GE or RCV");
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\nPBUSH,7,K,1.0\nPBUSH,7,K,2.0\n", g);
  read_fails(t, "t.bdf:6:1: PBUSH 7 defined twice");
  /* B and GE recorded, RCV accepted */
  fbBdfDeck *d = NULL;
  fbError err;
  snprintf(t, sizeof t, "%sCBUSH,3,7,1,3,,,,0\nPBUSH,7,K,1.0\n,,B,3.0\n,,GE,0.02\n,,RCV,1.\n", g);
  assert_int_equal(fb_bdf_read_string(t, "t.bdf", NULL, &d, &err), FB_OK);
  assert_int_equal(d->npbush, 1);
  assert_true(d->pbushes[0].b[0] == 3.0 && d->pbushes[0].ge[5] == 0.02);
  assert_true(d->bushes[0].k[0] == 1.0 && d->bushes[0].k[1] == 0.0);
  fb_bdf_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grounded_equals_celas2),
      cmocka_unit_test(test_rotated_cid),
      cmocka_unit_test(test_offset_arms_equal_rbe2),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
