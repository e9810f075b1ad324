/* Tests of flexbody/fe/fe_assemble.c, fe_dofs.c and fe_beam.c: a cantilever in the deck format
 * against its analytic frequencies, a frame with an RBE2 and a CELAS2 against K and M
 * assembled by hand, CONM2 mass properties, AUTOSPC, group scaling and located errors; the
 * sparse pattern (nonzero entries only), dense copies on demand, the fused K x, M x. */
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
#include "flexbody/modes.h"

#include "fe_test.h"

#define FB_PI 3.14159265358979323846

static fbFeModel *build(const char *text, const fbFeOptions *o) { return fe_test_build(text, o); }

static void build_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(text, "t.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe = NULL;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_ERR_INPUT);
  assert_null(fe);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
  fb_bdf_free(d);
}

static void rel_close(double got, double want, double tol, const char *what) {
  double r = fabs(got - want) / fabs(want);
  if (r > tol) print_message("%s: got %.10g want %.10g (rel %.2e)\n", what, got, want, r);
  assert_true(r <= tol);
}

/* Cantilever: 40 CBARs, consistent mass, clamped by the case-control SPC set. */
static void test_cantilever(void **state) {
  (void)state;
  char deck[16384];
  size_t n = 0;
  const int ne = 40;
  const double L = 1.5, E = 7.0e10, rho = 2700.0, A = 4.0e-4, I1 = 1.0e-8, I2 = 3.0e-8;
  n += (size_t)snprintf(deck + n, sizeof deck - n,
                        "CEND\nSPC = 1\nBEGIN BULK\nPARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.33,2700.\n"
                        "PBAR,1,1,4.0E-4,1.0E-8,3.0E-8,2.0E-8\nSPC1,1,123456,1\n");
  for (int i = 0; i <= ne; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "GRID,%d,,%.10g,0.,0.\n", i + 1, L * i / ne);
  for (int i = 0; i < ne; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "CBAR,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1,
                          i + 2);
  snprintf(deck + n, sizeof deck - n, "ENDDATA\n");
  fbFeModel *fe = build(deck, NULL);
  assert_int_equal(fe->n, 6 * ne);
  fbModesOptions o = fb_modes_options_default();
  o.free_free = 0;
  o.nmodes = 16;
  fbModal *m;
  fbError err;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  /* Euler-Bernoulli roots beta_n L; plane 1 (I1) and plane 2 (I2) */
  const double bl[3] = {1.875104069, 4.694091133, 7.854757438};
  double want[8];
  int k = 0;
  for (int r = 0; r < 3; r++) {
    want[k++] = bl[r] * bl[r] / (2 * FB_PI * L * L) * sqrt(E * I1 / (rho * A));
    want[k++] = bl[r] * bl[r] / (2 * FB_PI * L * L) * sqrt(E * I2 / (rho * A));
  }
  /* torsion: f = 1/(4L) sqrt(G J / (rho Ip)), Ip = I1 + I2 (CBAR consistent mass) */
  double G = E / (2 * 1.33);
  want[k++] = 1.0 / (4 * L) * sqrt(G * 2.0e-8 / (rho * (I1 + I2)));
  want[k++] = 1.0 / (4 * L) * sqrt(E / rho); /* axial */
  /* each analytic frequency is one of the computed ones, within 0.1 % */
  double worst = 0;
  for (int r = 0; r < 8; r++) {
    double best = 1e300;
    for (size_t j = 0; j < m->nmode; j++)
      best = fmin(best, fabs(m->freq_hz[j] / want[r] - 1));
    if (best > 1e-3)
      print_message("analytic %.6g Hz: nearest computed off by %.2e\n", want[r], best);
    assert_true(best <= 1e-3);
    worst = fmax(worst, best);
  }
  print_message("cantilever, 40 CBARs: 8 analytic frequencies (bending, torsion, axial), worst "
                "difference %.4f %%\n",
                100 * worst);
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* A bar 1-2 along x (grid 1 clamped), grid 3 carried by an RBE2 from grid 2 at r = (0, .5, 0),
 * a grounded CELAS2 on grid 3 z and a CONM2 on grid 3. Only grid 2's six DOFs remain. */
static void test_rbe2_celas2_frame(void **state) {
  (void)state;
  const char *deck = "CEND\nSPC = 1\nBEGIN BULK\nMAT1,1,2.0E11,8.0E10,,7800.\n"
                     "PBAR,1,1,1.0E-3,2.0E-7,5.0E-7,3.0E-7\nGRID,1,,0.,0.,0.\nGRID,2,,2.,0.,0.\n"
                     "GRID,3,,2.,0.5,0.\nCBAR,1,1,1,2,0.,1.,0.\nRBE2,2,2,123456,3\n"
                     "CELAS2,3,4.0E5,3,3\nCONM2,4,3,,12.0\nSPC1,1,123456,1\nENDDATA\n";
  fbFeModel *fe = build(deck, NULL);
  assert_int_equal(fe->n, 6);
  const double E = 2e11, G = 8e10, A = 1e-3, I1 = 2e-7, I2 = 5e-7, J = 3e-7, L = 2.0;
  const double ks = 4e5, m3 = 12.0, mb = 7800.0 * A * L / 2, ry = 0.5;
  double K[6][6] = {{0}}, M[6][6] = {{0}};
  /* end-B block of the bar, local = global (x axis, v along y): by hand */
  K[0][0] = E * A / L;
  K[1][1] = 12 * E * I1 / (L * L * L), K[1][5] = K[5][1] = -6 * E * I1 / (L * L);
  K[5][5] = 4 * E * I1 / L;
  K[2][2] = 12 * E * I2 / (L * L * L), K[2][4] = K[4][2] = 6 * E * I2 / (L * L);
  K[4][4] = 4 * E * I2 / L;
  K[3][3] = G * J / L;
  /* spring on u3z = u2z + (theta2 x r)_z = w2 + theta_x * ry: row (0 0 1 ry 0 0) */
  double t[6] = {0, 0, 1, ry, 0, 0};
  for (int p = 0; p < 6; p++)
    for (int q = 0; q < 6; q++)
      K[p][q] += ks * t[p] * t[q];
  /* lumped bar mass at grid 2, and the CONM2 carried rigidly: u3 = u2 + theta x r */
  double T[3][6] = {{1, 0, 0, 0, 0, -ry}, {0, 1, 0, 0, 0, 0}, {0, 0, 1, ry, 0, 0}};
  for (int p = 0; p < 3; p++)
    M[p][p] += mb;
  for (int p = 0; p < 6; p++)
    for (int q = 0; q < 6; q++)
      for (int a = 0; a < 3; a++)
        M[p][q] += m3 * T[a][p] * T[a][q];
  double dk = 0, dm = 0;
  for (int p = 0; p < 6; p++)
    for (int q = 0; q < 6; q++) {
      double sk = fabs(K[p][p]) + fabs(K[q][q]), sm = fabs(M[p][p]) + fabs(M[q][q]) + 1e-30;
      dk = fmax(dk, fabs(fe->K[p * 6 + q] - K[p][q]) / sk);
      dm = fmax(dm, fabs(fe->M[p * 6 + q] - M[p][q]) / sm);
      if (fabs(fe->K[p * 6 + q] - K[p][q]) > 1e-12 * sk ||
          fabs(fe->M[p * 6 + q] - M[p][q]) > 1e-12 * sm)
        print_message("K/M [%d][%d]: %g vs %g, %g vs %g\n", p, q, fe->K[p * 6 + q], K[p][q],
                      fe->M[p * 6 + q], M[p][q]);
      assert_true(fabs(fe->K[p * 6 + q] - K[p][q]) <= 1e-12 * sk);
      assert_true(fabs(fe->M[p * 6 + q] - M[p][q]) <= 1e-12 * sm);
    }
  print_message("RBE2 + CELAS2 + CONM2 frame against K and M by hand: max difference K %.1e, "
                "M %.1e (relative to the diagonal)\n",
                dk, dm);
  fb_fe_free(fe);
}

/* CONM2 with offset and inertia, two point masses: the mass properties by hand. */
static void test_mass_properties(void **state) {
  (void)state;
  const char *deck = "GRID,1,,1.,2.,3.\nGRID,2,,-1.,0.,1.\nCELAS2,1,1.0E3,1,1,2,1\n"
                     "CONM2,2,1,,10.0,0.1,0.2,0.3\n,1.0,0.1,2.0,0.2,0.3,2.5\nCONM2,3,2,,5.0\n";
  fbFeOptions o = fb_fe_options_default();
  fbFeModel *fe = build(deck, &o);
  const double m = 15.0, c[3] = {(10 * 1.1 + 5 * -1.0) / m, (10 * 2.2) / m, (10 * 3.3 + 5) / m};
  rel_close(fe->mass.mass, m, 1e-14, "mass");
  for (int k = 0; k < 3; k++)
    rel_close(fe->mass.cg[k], c[k], 1e-12, "cg");
  /* about the common centre of mass: the CONM2's own tensor plus both parallel-axis terms */
  double p1[3] = {1.1 - c[0], 2.2 - c[1], 3.3 - c[2]}, p2[3] = {-1 - c[0], 0 - c[1], 1 - c[2]};
  double Ic[3][3] = {{1.0, -0.1, -0.2}, {-0.1, 2.0, -0.3}, {-0.2, -0.3, 2.5}};
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double d1 = (a == b ? p1[0] * p1[0] + p1[1] * p1[1] + p1[2] * p1[2] : 0) - p1[a] * p1[b];
      double d2 = (a == b ? p2[0] * p2[0] + p2[1] * p2[1] + p2[2] * p2[2] : 0) - p2[a] * p2[b];
      double want = Ic[a][b] + 10 * d1 + 5 * d2;
      assert_true(fabs(fe->mass.I_cg[a][b] - want) < 1e-12 * (1 + fabs(want)));
    }
  fb_fe_free(fe);
}

static void test_autospc_and_scaling(void **state) {
  (void)state;
  /* grid 9 unconnected; grid 3 only on a spring in x: five DOFs without K or M removed */
  const char *base = "MAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0E-3,2.0E-7,5.0E-7,3.0E-7\n"
                     "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\nGRID,9,,5.,5.,5.\n"
                     "$GROUP ARM\nCBAR,1,1,1,2,0.,1.,0.\n$END GROUP\nCELAS2,2,1.0E3,2,1,3,1\n"
                     "CONM2,3,3,,1.0\n";
  fbFeModel *fe = build(base, NULL);
  assert_int_equal(fe->n, 15);       /* 12 of the bar + grid 3 x, y, z (y, z carry mass only) */
  assert_int_equal(fe->nautospc, 9); /* grid 9, and grid 3's rotations */
  fb_fe_free(fe);
  char deck[2048];
  snprintf(deck, sizeof deck, "%sPARAM,AUTOSPC,NO\n", base);
  build_fails(deck, "grid 3 component 4 has no stiffness and no mass");
  /* E scaled by 4 on the group: the bar's stiffness entries scale by 4 */
  const char *g = "ARM";
  double f = 4.0;
  fbFeOptions o = fb_fe_options_default();
  o.nscale = 1, o.scale_group = &g, o.scale_E = &f;
  fbFeModel *a = build(base, NULL), *b = build(base, &o);
  rel_close(b->K[0], 4.0 * a->K[0], 1e-12, "scaled axial");
  rel_close(b->K[1 * b->n + 1], 4.0 * a->K[1 * a->n + 1], 1e-12, "scaled bending");
  fb_fe_free(a);
  fb_fe_free(b);
}

/* Largest relative difference of two models' K and M (same DOF count). */
static double km_diff(const fbFeModel *a, const fbFeModel *b) {
  assert_int_equal(a->n, b->n);
  double kmax = 0, mmax = 0, d = 0;
  for (size_t i = 0; i < a->n * a->n; i++)
    kmax = fmax(kmax, fabs(a->K[i])), mmax = fmax(mmax, fabs(a->M[i]));
  for (size_t i = 0; i < a->n * a->n; i++)
    d = fmax(d, fmax(fabs(a->K[i] - b->K[i]) / kmax, fabs(a->M[i] - b->M[i]) / mmax));
  return d;
}

/* Offsets against RBE2 legs, G0 against the same vector, CELAS1 + PELAS against CELAS2, WTMASS,
 * and I12 against the principal section turned by the orientation vector. */
static void test_equivalent_decks(void **state) {
  (void)state;
  const char *head =
      "PARAM,COUPMASS,1\nMAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0E-3,2.0E-7,5.0E-7,3.0E-7\n"
      "GRID,1,,0.,0.,0.\nGRID,2,,2.,0.5,0.\nCELAS2,9,1.0E4,1,3\n";
  char a[2048], b[4096];
  snprintf(a, sizeof a, "%sCBAR,1,1,1,2,0.,0.,1.,\n,,,0.1,0.,0.2,0.,0.1,0.3\n", head);
  snprintf(b, sizeof b,
           "%sGRID,11,,0.1,0.,0.2\nGRID,12,,2.,0.6,0.3\nCBAR,1,1,11,12,0.,0.,1.\n"
           "RBE2,2,1,123456,11\nRBE2,3,2,123456,12\n",
           head);
  fbFeModel *fa = build(a, NULL), *fb = build(b, NULL);
  assert_true(km_diff(fa, fb) < 1e-12);
  fb_fe_free(fa), fb_fe_free(fb);
  snprintf(a, sizeof a,
           "%sGRID,3,,1.,2.,5.\nCBAR,1,1,1,2,3\nCONM2,4,3,,1.0\nCELAS2,5,1.0,3,1\n"
           "CELAS2,6,1.0,3,2\nCELAS2,7,1.0,3,3\n",
           head);
  snprintf(b, sizeof b,
           "%sGRID,3,,1.,2.,5.\nCBAR,1,1,1,2,1.,2.,5.\nCONM2,4,3,,1.0\n"
           "CELAS1,5,55,3,1\nPELAS,55,1.0\nCELAS1,6,55,3,2\nCELAS1,7,55,3,3\n",
           head);
  fa = build(a, NULL), fb = build(b, NULL);
  assert_true(km_diff(fa, fb) < 1e-12);
  fb_fe_free(fb);
  snprintf(b, sizeof b, "PARAM,WTMASS,0.5\n%s", a);
  fb = build(b, NULL);
  for (size_t i = 0; i < fa->n * fa->n; i++) {
    assert_true(fb->M[i] == 0.5 * fa->M[i]);
    assert_true(fb->K[i] == fa->K[i]);
  }
  assert_true(fabs(fb->mass.mass - 0.5 * fa->mass.mass) < 1e-12 * fa->mass.mass);
  fb_fe_free(fa), fb_fe_free(fb);
  /* I1 = 4e-7, I2 = 2e-7, I12 = 1e-7: principal 4.414e-7, 1.586e-7 at 22.5 degrees */
  const double c = cos(0.5 * atan2(2e-7, 2e-7)), sn = sin(0.5 * atan2(2e-7, 2e-7));
  const double r = sqrt(0.25 * 4e-14 + 1e-14), Ia = 3e-7 + r, Ib = 3e-7 - r;
  snprintf(a, sizeof a,
           "MAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0E-3,4.0E-7,2.0E-7,3.0E-7\n"
           ",,,,,,,,\n,,,1.0E-7\nGRID,1,,0.,0.,0.\nGRID,2,,1.5,0.,0.\nCBAR,1,1,1,2,0.,1.,0.\n");
  /* element y = global y turned by theta about x: v = (0, cos, sin) */
  snprintf(b, sizeof b,
           "MAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0E-3,%.10e,%.10e,3.0E-7\n"
           "GRID,1,,0.,0.,0.\nGRID,2,,1.5,0.,0.\nCBAR,1,1,1,2,0.,%.13f,%.13f\n",
           Ia, Ib, c, sn);
  fa = build(a, NULL), fb = build(b, NULL);
  assert_true(km_diff(fa, fb) < 1e-9);
  fb_fe_free(fa), fb_fe_free(fb);
}

static void test_errors(void **state) {
  (void)state;
  build_fails("MAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0E-3,2.0E-7,5.0E-7,3.0E-7\n"
              "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCBAR,7,1,1,2,2.,0.,0.\n",
              "t.bdf:5: CBAR 7: orientation vector parallel to the axis");
  build_fails("CEND\nSPC = 1\nBEGIN BULK\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
              "CELAS2,1,1.0,1,1,2,1\nRBE2,5,1,123456,2\nSPC1,1,3,2\nENDDATA\n",
              "RBE2 5: grid 2 component 3 is constrained by an SPC and dependent");
  build_fails("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\nCELAS2,1,1.0,1,1,3,1\n"
              "RBE2,5,1,123456,2\nRBE2,6,2,123456,1\n",
              "RBE2 5: independent grid 1 is dependent on its own dependent grids through a loop");
}

/* SPC1 G1 THRU G2 fixes the defined grids in the range, stored as one entry: a range to the
 * largest id was one entry per id (1 THRU 99999999: 2.4 GB, 6 s) and overflowed int at
 * 2147483647. */
static void test_spc1_thru(void **state) {
  (void)state;
  const char *springs = "CEND\nSPC = 1\nBEGIN BULK\nGRID,1,,0.,0.,0.\nGRID,5,,1.,0.,0.\n"
                        "GRID,9,,2.,0.,0.\nCELAS2,1,1.0,1,1,5,1\nCELAS2,2,1.0,5,1,9,1\n";
  char deck[512];
  snprintf(deck, sizeof deck, "%sSPC1,1,123456,2,THRU,2147483647\nENDDATA\n", springs);
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err), FB_OK);
  assert_int_equal(d->nspc, 1);
  fb_bdf_free(d);
  fbFeModel *fe = build(deck, NULL);
  assert_int_equal(fe->n, 1); /* grid 1 x (y, z, rotations by AUTOSPC); 5 and 9 fixed */
  assert_int_equal(fe->grid_id[fe->dof_grid[0]], 1);
  fb_fe_free(fe);
  snprintf(deck, sizeof deck, "%sSPC1,1,123456,1,THRU,1\nSPC1,1,1,9\nENDDATA\n", springs);
  fe = build(deck, NULL);
  assert_int_equal(fe->n, 1); /* x of grid 5 */
  assert_int_equal(fe->grid_id[fe->dof_grid[0]], 5);
  fb_fe_free(fe);
}

/* CONM1 holding the 6x6 mass matrix that a CONM2 with an offset and an inertia makes
 * (M = T'mT + diag(0, I), T = [I, -S(r)]) gives the same M and mass properties; with
 * PARAM,WTMASS both are scaled alike. */
static void test_conm1_equals_conm2(void **state) {
  (void)state;
  const char *g = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nCELAS2,1,1.e3,1,1,2,1\n";
  char a[1024], b[2048];
  snprintf(a, sizeof a, "%sCONM2,5,2,,2.,0.1,0.2,0.3,,+\n+,0.5,0.01,0.6,0.02,0.03,0.7\n", g);
  /* m = 2, r = (0.1, 0.2, 0.3): m S(r)' blocks and m (r.r I - r r') + I_cg */
  const double m = 2, r[3] = {0.1, 0.2, 0.3};
  const double Ic[3][3] = {{0.5, -0.01, -0.02}, {-0.01, 0.6, -0.03}, {-0.02, -0.03, 0.7}};
  double M[6][6] = {{0}};
  const double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
  for (int i = 0; i < 3; i++) {
    M[i][i] = m;
    for (int j = 0; j < 3; j++) {
      M[i][3 + j] = M[3 + j][i] = -m * S[i][j]; /* T'mT, T = [I, -S(r)] */
      double rr = (i == j ? r[0] * r[0] + r[1] * r[1] + r[2] * r[2] : 0) - r[i] * r[j];
      M[3 + i][3 + j] = m * rr + Ic[i][j];
    }
  }
  /* the lower triangle by rows, M11 in field 5, continued after fields 9 */
  int n = snprintf(b, sizeof b, "%sCONM1,5,2,", g);
  int f = 3;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j <= i; j++) {
      f++;
      n += snprintf(b + n, sizeof b - (size_t)n, ",%.10g", M[i][j]);
      if (f % 8 == 0 && f < 24) n += snprintf(b + n, sizeof b - (size_t)n, "\n+");
    }
  snprintf(b + n, sizeof b - (size_t)n, "\n");
  for (int wt = 0; wt < 2; wt++) {
    char a2[1200], b2[2200];
    snprintf(a2, sizeof a2, "%s%s", wt ? "PARAM,WTMASS,0.5\n" : "", a);
    snprintf(b2, sizeof b2, "%s%s", wt ? "PARAM,WTMASS,0.5\n" : "", b);
    fbFeOptions o = fb_fe_options_default();
    fbFeModel *fa = build(a2, &o), *fb = build(b2, &o);
    assert_int_equal(fa->n, fb->n);
    for (size_t k = 0; k < fa->n * fa->n; k++)
      assert_true(fabs(fa->M[k] - fb->M[k]) <= 1e-14 * (1 + fabs(fa->M[k])));
    rel_close(fb->mass.mass, wt ? 1.0 : 2.0, 1e-14, "CONM1 mass");
    rel_close(fb->mass.cg[2], fa->mass.cg[2], 1e-13, "CONM1 cg z");
    rel_close(fb->mass.I_cg[0][0], fa->mass.I_cg[0][0], 1e-13, "CONM1 Ixx");
    fb_fe_free(fa);
    fb_fe_free(fb);
  }
}

/* A flat CQUAD4 in the xy plane (membrane and bending uncoupled: zeros in its matrices) and a
 * CBAR: the pattern holds the nonzero entries only (the counting pass's upper bound of the
 * element blocks does not reach it); dense copies made on demand equal the default build's;
 * K x and M x in one sweep equal the two products bit for bit. */
static void test_pattern_dense_on_demand(void **state) {
  (void)state;
  const char *deck = "PARAM,K6ROT,100.\nMAT1,1,2.1E11,,0.3,7850.\nPSHELL,1,1,0.002,1,,1\n"
                     "PBAR,2,1,4.0E-4,1.0E-8,3.0E-8,2.0E-8\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
                     "GRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\nGRID,5,,0.,1.,1.\n"
                     "CQUAD4,1,1,1,2,3,4\nCBAR,2,2,4,5,1.,0.,0.\n";
  fbFeOptions o = fb_fe_options_default();
  fbFeModel *a = build(deck, NULL);
  o.dense = 0;
  fbFeModel *b = build(deck, &o);
  assert_non_null(a->K);
  assert_null(b->K);
  assert_null(b->M);
  size_t n = b->n, nz = 0;
  assert_int_equal(n, a->n);
  assert_int_equal(b->S.nnz, a->S.nnz);
  for (size_t p = 0; p < b->S.nnz; p++) /* a single contribution each: none cancels */
    assert_true(b->S.K[p] != 0.0 || b->S.M[p] != 0.0);
  fbError err;
  assert_int_equal(fb_fe_dense(b, &err), FB_OK);
  for (size_t i = 0; i < n * n; i++)
    nz += a->K[i] != 0.0 || a->M[i] != 0.0;
  assert_int_equal(nz, b->S.nnz);
  assert_true(nz < 24 * 24 + 12 * 12 - 6 * 6); /* fewer than the element blocks count */
  assert_memory_equal(a->K, b->K, n * n * sizeof *a->K);
  assert_memory_equal(a->M, b->M, n * n * sizeof *a->M);
  double x[64], k1[64], m1[64], k2[64], m2[64];
  assert_true(n <= 64);
  for (size_t i = 0; i < n; i++)
    x[i] = sin(1.0 + (double)i);
  fb_fe_spmv(b, 0, x, k1);
  fb_fe_spmv(b, 1, x, m1);
  fb_fe_spmv_km(b, x, k2, m2);
  assert_memory_equal(k1, k2, n * sizeof *k1);
  assert_memory_equal(m1, m2, n * sizeof *m1);
  fb_fe_free(a);
  fb_fe_free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cantilever),
      cmocka_unit_test(test_rbe2_celas2_frame),
      cmocka_unit_test(test_mass_properties),
      cmocka_unit_test(test_autospc_and_scaling),
      cmocka_unit_test(test_equivalent_decks),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_spc1_thru),
      cmocka_unit_test(test_conm1_equals_conm2),
      cmocka_unit_test(test_pattern_dense_on_demand),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
