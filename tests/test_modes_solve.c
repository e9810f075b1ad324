/* Tests of flexbody/modes/modes_solve.c: the real NASTRAN deck in tests/nastran_beam_modes gives
 * MSC Nastran's ten eigenvalues and grid point weight generator numbers; a free-free beam gives
 * exactly six rigid modes and the analytic elastic ones; orthogonality; errors. */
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
#include "modes_internal.h"

#define FB_PI 3.14159265358979323846
#define REF_DECK FR_SOURCE_DIR "/tests/nastran_beam_modes/beam_modes.dat"

static void rel_close(double got, double want, double tol, const char *what) {
  double r = fabs(got - want) / fabs(want);
  if (r > tol) print_message("%s: got %.9g want %.9g (rel %.3g > %.3g)\n", what, got, want, r, tol);
  assert_true(r <= tol);
}

/* MSC Nastran 2005.1 eigenvalues (rad^2/s^2) of beam_modes.dat. */
static void test_reference_deck(void **state) {
  (void)state;
  static const double ev[10] = {8.232776E+06, 8.232776E+06, 2.824056E+08, 2.824056E+08,
                                4.989076E+08, 8.021004E+08, 1.733310E+09, 1.733310E+09,
                                4.874295E+09, 4.874295E+09};
  fbBdfDeck *d;
  fbError err;
  const char *path = REF_DECK;
  assert_int_equal(fb_bdf_load(path, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  assert_int_equal(fe->nautospc, 6); /* grid 12 */
  assert_int_equal(fe->n, 60);
  /* grid point weight generator */
  rel_close(fe->mass.mass, 2.610514E-02, 1e-6, "mass");
  rel_close(fe->mass.cg[0], 5.496071, 1e-6, "cg x");
  rel_close(fe->mass.I_cg[0][0], 3.765757E-03, 1e-6, "Ixx");
  rel_close(fe->mass.I_cg[1][1], 2.607946E-01, 1e-6, "Iyy");
  rel_close(fe->mass.I_cg[2][2], 2.607946E-01, 1e-6, "Izz");
  fbModesOptions o = fb_modes_options_default();
  o.free_free = 0;
  o.nmodes = 10;
  fbModal *m;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  assert_int_equal(m->nrigid, 0);
  assert_int_equal(m->nmode, 10);
  double worst = 0;
  print_message("%4s %16s %16s %10s\n", "mode", "eigenvalue", "MSC Nastran", "diff");
  for (int j = 0; j < 10; j++) {
    double w = 2 * FB_PI * m->freq_hz[j];
    char what[32];
    snprintf(what, sizeof what, "eigenvalue %d", j + 1);
    print_message("%4d %16.7e %16.6e %+9.1e\n", j + 1, w * w, ev[j], w * w / ev[j] - 1);
    worst = fmax(worst, fabs(w * w / ev[j] - 1));
    rel_close(w * w, ev[j], 1e-3, what);
    rel_close(w * w, ev[j], 1e-5, what); /* in fact far closer than 0.1 % */
  }
  print_message("reference deck: worst eigenvalue difference %.1e\n", worst);
  assert_true(m->ortho_mass < 1e-9);
  assert_true(m->ortho_stiff < 1e-9);
  /* free-free without the SPC: six rigid modes */
  fbFeOptions fo = fb_fe_options_default();
  fo.spc_set = 0;
  fbFeModel *ff;
  assert_int_equal(fb_fe_build(d, &fo, &ff, &err), FB_OK);
  fbModal *mf;
  o.free_free = 1;
  assert_int_equal(fb_modes_solve(ff, &o, &mf, &err), FB_OK);
  assert_int_equal(mf->nrigid, 6);
  assert_true(mf->freq_hz[6] > 100.0);
  assert_true(mf->rigid_coupling < 1e-8);
  /* the cantilever asked for as free-free: an error */
  fbModal *bad = NULL;
  assert_int_equal(fb_modes_solve(fe, &o, &bad, &err), FB_ERR_NUMERIC);
  assert_non_null(strstr(err.msg, "0 modes below 0.5 Hz where 6 rigid-body modes"));
  assert_null(bad);
  fb_modal_free(m);
  fb_modal_free(mf);
  fb_fe_free(fe);
  fb_fe_free(ff);
  fb_bdf_free(d);
}

/* A free-free Euler-Bernoulli beam (consistent mass, 40 elements): (beta L)^2 roots. */
static void test_free_free_beam(void **state) {
  (void)state;
  char deck[16384];
  size_t n = 0;
  const int ne = 40;
  const double L = 2.0;
  n += (size_t)snprintf(deck + n, sizeof deck - n,
                        "PARAM,COUPMASS,1\nMAT1,1,2.0E11,,0.3,7800.\n"
                        "PBAR,1,1,1.0E-3,2.0E-7,8.0E-7,1.0E-6\n");
  for (int i = 0; i <= ne; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "GRID,%d,,%.10g,0.,0.\n", i + 1, L * i / ne);
  for (int i = 0; i < ne; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "CBAR,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1,
                          i + 2);
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "ff.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 4;
  fbModal *m;
  fbStatus st = fb_modes_solve(fe, &o, &m, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  assert_int_equal(m->nrigid, 6);
  /* plane 1 (I1 = 2e-7, about z) and plane 2 (I2 = 8e-7): first free-free root 4.7300408 */
  double bl = 4.730040745, rhoA = 7800.0 * 1e-3;
  double f1 = bl * bl / (2 * FB_PI * L * L) * sqrt(2.0e11 * 2.0e-7 / rhoA);
  double f2 = bl * bl / (2 * FB_PI * L * L) * sqrt(2.0e11 * 8.0e-7 / rhoA);
  double bl2 = 7.853204624;
  double f3 = bl2 * bl2 / (2 * FB_PI * L * L) * sqrt(2.0e11 * 2.0e-7 / rhoA);
  rel_close(m->freq_hz[6], f1, 1e-3, "free-free plane 1 first");
  rel_close(m->freq_hz[7], f2, 1e-3, "free-free plane 2 first");
  rel_close(m->freq_hz[8], f3, 1e-3, "free-free plane 1 second");
  double worst = fmax(fabs(m->freq_hz[6] / f1 - 1),
                      fmax(fabs(m->freq_hz[7] / f2 - 1), fabs(m->freq_hz[8] / f3 - 1)));
  print_message("free-free beam, 40 CBARs: 3 analytic bending frequencies, worst difference "
                "%.4f %%\n",
                100 * worst);
  /* mass normalisation: sum over nodes of m_i phi_i^2 is 1 within the consistent mass */
  assert_true(m->ortho_mass < 1e-9);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_bdf_free(d);
}

/* The block Krylov solver (large models) against the dense one on the sedan body. */
static void test_krylov_vs_dense(void **state) {
  (void)state;
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_load(FR_SOURCE_DIR "/vehicles/sedan_body.bdf", &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  size_t n = fe->n, nw = 36;
  double s = pow(2 * FB_PI * 10.0, 2), lk[36], ld[36];
  double *Xk = malloc(n * nw * sizeof *Xk), *Xd = malloc(n * nw * sizeof *Xd);
  int ok = 0;
  assert_int_equal(fb_eig_lowest_krylov(fe->K, fe->M, n, nw, s, lk, Xk, &ok, &err), FB_OK);
  assert_true(ok);
  assert_int_equal(fb_eig_lowest_dense(fe->K, fe->M, n, nw, s, ld, Xd, &err), FB_OK);
  double lam7 = ld[6], worst = 0;
  for (size_t j = 0; j < nw; j++) {
    assert_true(fabs(lk[j] - ld[j]) <= 1e-9 * lam7 + 1e-9 * fabs(ld[j]));
    if (j >= 6) worst = fmax(worst, fabs(lk[j] / ld[j] - 1));
  }
  /* elastic shapes agree up to sign (the sedan's modes are distinct) */
  for (size_t j = 6; j < nw; j++) {
    double dot = 0;
    for (size_t i = 0; i < n; i++)
      for (size_t q = 0; q < n; q++)
        dot += Xk[i * nw + j] * fe->M[i * n + q] * Xd[q * nw + j];
    assert_true(fabs(fabs(dot) - 1) < 1e-6);
  }
  print_message("Krylov vs dense, %zu DOF, %zu modes: worst elastic eigenvalue difference %.1e\n",
                n, nw, worst);
  free(Xk);
  free(Xd);
  fb_fe_free(fe);
  fb_bdf_free(d);
}

/* A caller asking for more modes than the model has mass for: FB_ERR_INPUT, no round-off
 * modes. A grounded 4-spring chain with mass at DOFs 1-2 only has 2 modes (those of its
 * statically condensed model, k (3 -+ sqrt 5) / 2); a 3-DOF model whose mass matrix has every
 * diagonal term but rank 2 (to round-off) has 2. */
static void test_massless_dofs(void **state) {
  (void)state;
  const double k = 1000.0, s = pow(2 * FB_PI * 10.0, 2);
  double K[16] = {2 * k, -k, 0, 0, -k, 2 * k, -k, 0, 0, -k, 2 * k, -k, 0, 0, -k, k};
  double M[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  double lam[4], X[16];
  fbError err;
  assert_int_equal(fb_eig_lowest_dense(K, M, 4, 2, s, lam, X, &err), FB_OK);
  rel_close(lam[0], k * (3 - sqrt(5.0)) / 2, 1e-9, "condensed mode 1");
  rel_close(lam[1], k * (3 + sqrt(5.0)) / 2, 1e-9, "condensed mode 2");
  for (int pass = 0; pass < 2; pass++) {
    fbStatus st = pass ? fb_eig_lowest(K, M, 4, 3, s, lam, X, &err)
                       : fb_eig_lowest_dense(K, M, 4, 3, s, lam, X, &err);
    assert_int_equal(st, FB_ERR_INPUT);
    assert_string_equal(err.msg, "expected at most 2 modes: the model has 2 DOFs with mass (of "
                                 "4), found 3 asked for");
  }
  double K3[9] = {2 * k, -k, 0, -k, 2 * k, -k, 0, -k, k};
  /* DOFs 1-2 rigidly coupled, to round-off: rank 2 and a third eigenvalue of 5e-14 (the
     1e-300 check took it as a mode at 40 MHz) */
  double M3[9] = {1, 1, 0, 1, 1 + 1e-13, 0, 0, 0, 1};
  double l3[3], X3[9];
  assert_int_equal(fb_eig_lowest_dense(K3, M3, 3, 3, s, l3, X3, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "expected at most 2 modes: the model has 3 DOFs with mass but "
                                  "2 modes with mass"));
  assert_non_null(strstr(err.msg, "found 3 asked for"));
  assert_int_equal(fb_eig_lowest_dense(K3, M3, 3, 2, s, l3, X3, &err), FB_OK);
  for (int j = 0; j < 2; j++) /* the two real modes, well below the round-off ones */
    assert_true(l3[j] > 0 && l3[j] < 10 * k);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reference_deck),
      cmocka_unit_test(test_free_free_beam),
      cmocka_unit_test(test_krylov_vs_dense),
      cmocka_unit_test(test_massless_dofs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
