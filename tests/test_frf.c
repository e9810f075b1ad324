/* Tests of flexbody/frf.c and frf_residual.c on a free-free beam: the rigid-body mass line
 * against the analytic 4/m at the end of a uniform beam, the modal FRF over all modes against
 * the direct FE solve (same damping), 60 modes within 2 % of it up to 1.2 kHz and the error
 * over the whole band below 0.7 x the highest retained frequency (it grows above 1 kHz,
 * where the default damping is 100 %), the truncation error of 12 modes and what the residual
 * flexibility (static correction) recovers, the NODE:DIR parser and errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"

#define NE 20
#define NF 120

static fbFeModel *beam(void) {
  char deck[8192];
  size_t n = 0;
  n += (size_t)snprintf(deck + n, sizeof deck - n,
                        "PARAM,COUPMASS,1\nMAT1,1,2.1E11,,0.3,7850.\n"
                        "PBAR,1,1,2.0E-3,8.0E-7,2.0E-6,1.5E-6\n");
  for (int i = 0; i <= NE; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "GRID,%d,,%.10g,0.,0.\n", i + 1, 3.0 * i / NE);
  for (int i = 0; i < NE; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "CBAR,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1,
                          i + 2);
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "beam.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fb_bdf_free(d);
  return fe;
}

static fbModal *modes(const fbFeModel *fe, size_t n) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = n;
  fbModal *m;
  fbError err;
  fbStatus st = fb_modes_solve(fe, &o, &m, &err);
  if (st) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return m;
}

static void test_point_parse(void **state) {
  (void)state;
  fbFrfPoint p;
  assert_true(fb_frf_point_parse("9001:z", &p) && p.node == 9001 && p.dof == 2);
  assert_true(fb_frf_point_parse("12:RX", &p) && p.node == 12 && p.dof == 3);
  assert_true(fb_frf_point_parse("7:6", &p) && p.dof == 5);
  assert_false(fb_frf_point_parse("9001", &p));
  assert_false(fb_frf_point_parse("9001:w", &p));
  assert_false(fb_frf_point_parse("x:z", &p));
}

static void test_mass_line(void **state) {
  (void)state;
  fbFeModel *fe = beam();
  fbModal *m = modes(fe, 10);
  /* uniform free beam, force at an end: a/F = 1/m + (L/2)^2 / (m L^2 / 12) = 4/m */
  double mass = 7850.0 * 2e-3 * 3.0, f = 0.05, re, im;
  fbFrfPoint p = {1, 2};
  fbError err;
  assert_int_equal(fb_frf_modal(m, p, &p, 1, &f, 1, 1, 0, &re, &im, &err), FB_OK);
  assert_true(fabs(re / (4.0 / mass) - 1) < 1e-4);
  assert_true(fabs(im) < 1e-6 * re);
  fbFrfPoint q = {99, 2};
  assert_int_equal(fb_frf_modal(m, q, &p, 1, &f, 1, 1, 0, &re, &im, &err), FB_ERR_INPUT);
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* Relative complex error of a modal FRF against the direct one, per frequency. */
static void errors(const double *re, const double *im, const double *dr, const double *di, size_t n,
                   double *e) {
  for (size_t k = 0; k < n; k++)
    e[k] = hypot(re[k] - dr[k], im[k] - di[k]) / hypot(dr[k], di[k]);
}

/* RMS of |H - H_direct| over the first n frequencies, relative to the RMS of |H_direct|. */
static double band_rms(const double *re, const double *im, const double *dr, const double *di,
                       int n, int o) {
  double se = 0, sd = 0;
  for (int k = 0; k < n; k++) {
    se += pow(re[2 * k + o] - dr[2 * k + o], 2) + pow(im[2 * k + o] - di[2 * k + o], 2);
    sd += pow(dr[2 * k + o], 2) + pow(di[2 * k + o], 2);
  }
  return sqrt(se / sd);
}

static void test_modal_vs_direct(void **state) {
  (void)state;
  fbFeModel *fe = beam();
  fbFrfDirect d;
  fbError err;
  assert_int_equal(fb_frf_direct_init(fe, &d, &err), FB_OK);
  assert_int_equal(d.nmodes, fe->n);
  double f[NF], dr[2 * NF], di[2 * NF], re[2 * NF], im[2 * NF], e[2 * NF];
  for (int k = 0; k < NF; k++)
    f[k] = 2.0 + 10.0 * k;
  fbFrfPoint in = {1, 2}, out[2] = {{1, 2}, {8, 2}}; /* IPI at the end, TPI to x = 1.05 m */
  assert_int_equal(fb_frf_direct(&d, in, out, 2, f, NF, dr, di, &err), FB_OK);
  /* all modes: the modal sum is the direct solution */
  fbModal *all = modes(fe, fe->n - 6);
  assert_int_equal(fb_frf_modal(all, in, out, 2, f, NF, 1, 0, re, im, &err), FB_OK);
  errors(re, im, dr, di, 2 * NF, e);
  double emax = 0;
  for (int k = 0; k < 2 * NF; k++)
    emax = fmax(emax, e[k]);
  print_message("all %zu modes: max error against the direct solve %.2e\n", all->nmode, emax);
  assert_true(emax < 1e-6);
  /* 60 elastic modes: within 2 % of the direct solve at every frequency of the grid, all of
   * which lie below 0.7 x the highest retained frequency */
  fbModal *m60 = modes(fe, 60);
  double ftop60 = m60->freq_hz[m60->nrigid + m60->nmode - 1];
  assert_true(f[NF - 1] < 0.7 * ftop60);
  assert_int_equal(fb_frf_modal(m60, in, out, 2, f, NF, 1, 0, re, im, &err), FB_OK);
  errors(re, im, dr, di, 2 * NF, e);
  double m60max[2] = {0, 0};
  for (int k = 0; k < NF; k++)
    for (int o = 0; o < 2; o++)
      m60max[o] = fmax(m60max[o], e[2 * k + o]);
  print_message("60 modes (top %.0f Hz), %d frequencies up to %.0f Hz: max error IPI %.2f %%, "
                "TPI %.2f %%\n",
                ftop60, NF, f[NF - 1], 100 * m60max[0], 100 * m60max[1]);
  assert_true(m60max[0] < 0.02 && m60max[1] < 0.02);
  /* the whole band below 0.7 x the highest retained frequency, 400 frequencies: within 2 %
   * up to 1 kHz (retained and dropped modes lightly damped, zeta <= 10 %); above, the error
   * grows with frequency, as the dropped modes with the default 100 % damping above 1 kHz
   * respond far below their resonance (|H_r| ~ w^2 / (w_r^2 + w^2), not ~ w^2 / w_r^2) */
  {
    enum { NB = 400 };
    static double fb[NB], br[2 * NB], bi[2 * NB], bdr[2 * NB], bdi[2 * NB], be[2 * NB];
    for (int k = 0; k < NB; k++)
      fb[k] = 2.0 + (0.7 * ftop60 - 2.0) * k / (NB - 1);
    assert_int_equal(fb_frf_direct(&d, in, out, 2, fb, NB, bdr, bdi, &err), FB_OK);
    assert_int_equal(fb_frf_modal(m60, in, out, 2, fb, NB, 1, 0, br, bi, &err), FB_OK);
    errors(br, bi, bdr, bdi, 2 * NB, be);
    double lmax[2] = {0, 0}, bmax[2] = {0, 0};
    for (int k = 0; k < NB; k++)
      for (int o = 0; o < 2; o++) {
        bmax[o] = fmax(bmax[o], be[2 * k + o]);
        if (fb[k] <= 1000.0) lmax[o] = fmax(lmax[o], be[2 * k + o]);
        if (k > 0 && fb[k] > 1000.0) assert_true(be[2 * k + o] >= be[2 * (k - 1) + o]);
      }
    print_message("60 modes, %d frequencies 2-%.0f Hz (0.7 x %.0f Hz): max error up to 1 kHz "
                  "IPI %.2f %%, TPI %.2f %%; up to %.0f Hz IPI %.2f %%, TPI %.2f %%\n",
                  NB, 0.7 * ftop60, ftop60, 100 * lmax[0], 100 * lmax[1], 0.7 * ftop60,
                  100 * bmax[0], 100 * bmax[1]);
    assert_true(lmax[0] < 0.02 && lmax[1] < 0.02);
  }
  fb_modal_free(m60);
  /* 12 elastic modes: the truncation error below 0.7 x the highest participating mode, and
   * what the residual flexibility of the dropped modes (static correction) recovers */
  fbModal *m = modes(fe, 12);
  double ftop = 0; /* y-bending modes have phi_z = 0 and do not take part */
  for (size_t j = m->nrigid; j < m->nrigid + m->nmode; j++)
    if (fabs(fb_modal_phi(m, j, 0, 2)) > 1e-9) ftop = m->freq_hz[j];
  assert_int_equal(fb_frf_modal(m, in, out, 2, f, NF, 1, 0, re, im, &err), FB_OK);
  errors(re, im, dr, di, 2 * NF, e);
  double tmax[2] = {0, 0}, cmax[2] = {0, 0}, trms[2], crms[2];
  int nchk = 0;
  for (int k = 0; k < NF && f[k] < 0.7 * ftop; k++, nchk++)
    for (int o = 0; o < 2; o++)
      tmax[o] = fmax(tmax[o], e[2 * k + o]);
  for (int o = 0; o < 2; o++)
    trms[o] = band_rms(re, im, dr, di, nchk, o);
  double res[2];
  assert_int_equal(fb_frf_residual(fe, m, in, out, 2, res, &err), FB_OK);
  /* against the dropped modes of the full eigensolution: sum phi_a phi_b / w^2 */
  double wtop = m->freq_hz[m->nrigid + m->nmode - 1] * (1 + 1e-9);
  for (int o = 0; o < 2; o++) {
    long ia = fb_modal_node_index(all, in.node), ib = fb_modal_node_index(all, out[o].node);
    double sd = 0;
    for (size_t j = all->nrigid; j < all->nrigid + all->nmode; j++)
      if (all->freq_hz[j] > wtop)
        sd += fb_modal_phi(all, j, (size_t)ia, in.dof) * fb_modal_phi(all, j, (size_t)ib, out[o].dof) /
              pow(2 * 3.14159265358979323846 * all->freq_hz[j], 2);
    print_message("residual flexibility %s: %.6e m/N, dropped modes of the full set %.6e (%.1e)\n",
                  o ? "TPI" : "IPI", res[o], sd, res[o] / sd - 1);
    assert_true(fabs(res[o] / sd - 1) < 1e-6);
  }
  for (int k = 0; k < NF; k++)
    for (int o = 0; o < 2; o++)
      re[2 * k + o] -= pow(2 * 3.14159265358979323846 * f[k], 2) * res[o];
  errors(re, im, dr, di, 2 * NF, e);
  for (int k = 0; k < nchk; k++)
    for (int o = 0; o < 2; o++)
      cmax[o] = fmax(cmax[o], e[2 * k + o]);
  for (int o = 0; o < 2; o++)
    crms[o] = band_rms(re, im, dr, di, nchk, o);
  print_message("12 modes (top participating %.0f Hz), %d frequencies below %.0f Hz: max error "
                "IPI %.2f %%, TPI %.2f %%; with the residual flexibility %.2f %%, %.2f %%\n",
                ftop, nchk, 0.7 * ftop, 100 * tmax[0], 100 * tmax[1], 100 * cmax[0], 100 * cmax[1]);
  print_message("  band RMS error IPI %.2f %% -> %.2f %%, TPI %.2f %% -> %.2f %%\n", 100 * trms[0],
                100 * crms[0], 100 * trms[1], 100 * crms[1]);
  /* at 2 Hz the static correction makes the truncated model exact to 1e-5 */
  assert_true(e[0] < 1e-5 && e[1] < 1e-5);
  for (int o = 0; o < 2; o++)
    assert_true(crms[o] < trms[o]);
  assert_true(cmax[0] < tmax[0]);
  fb_modal_free(all);
  fb_modal_free(m);
  fb_frf_direct_free(&d);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_point_parse),
      cmocka_unit_test(test_mass_line),
      cmocka_unit_test(test_modal_vs_direct),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
