/* Tests of flexbody/frf/frf.c and frf_residual.c on a free-free beam: the rigid-body mass line
 * against the analytic 4/m at the end of a uniform beam, the modal FRF over all modes against
 * the direct FE solve (same damping), 60 modes within 2 % of it up to 1.2 kHz and the error
 * over the whole band below 0.7 x the highest retained frequency (it grows above 1 kHz,
 * where the default damping is 100 %), the truncation error of 12 modes and what the residual
 * flexibility (static correction) recovers, the NODE:DIR parser and errors. */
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
        sd += fb_modal_phi(all, j, (size_t)ia, in.dof) *
              fb_modal_phi(all, j, (size_t)ib, out[o].dof) /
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

/* Max relative error of m's FRF against the direct one at nb frequencies f0..f1 (both pairs). */
static void band_max(const fbModal *m, const fbFrfDirect *d, fbFrfPoint in, const fbFrfPoint *out,
                     double f0, double f1, double emax[2]) {
  enum { NB = 400 };
  static double fb[NB], br[2 * NB], bi[2 * NB], bdr[2 * NB], bdi[2 * NB], be[2 * NB];
  fbError err;
  for (int k = 0; k < NB; k++)
    fb[k] = f0 + (f1 - f0) * k / (NB - 1);
  assert_int_equal(fb_frf_direct(d, in, out, 2, fb, NB, bdr, bdi, &err), FB_OK);
  assert_int_equal(fb_frf_modal(m, in, out, 2, fb, NB, 1, 0, br, bi, &err), FB_OK);
  errors(br, bi, bdr, bdi, 2 * NB, be);
  emax[0] = emax[1] = 0;
  for (int k = 0; k < 2 * NB; k++)
    emax[k % 2] = fmax(emax[k % 2], be[k]);
}

/* Sum over the modes of `all` above f_lo of phi_a phi_b / w^k (k = 2: flexibility). */
static double dropped_sum(const fbModal *all, double f_lo, fbFrfPoint a, fbFrfPoint b, int k) {
  long ia = fb_modal_node_index(all, a.node), ib = fb_modal_node_index(all, b.node);
  double s = 0;
  for (size_t j = all->nrigid; j < all->nrigid + all->nmode; j++)
    if (all->freq_hz[j] > f_lo)
      s += fb_modal_phi(all, j, (size_t)ia, a.dof) * fb_modal_phi(all, j, (size_t)ib, b.dof) /
           pow(2 * 3.14159265358979323846 * all->freq_hz[j], k);
  return s;
}

/* Residual modes (fb_modal_residual_modes): one vector is the dropped modes' static response
 * at its Rayleigh frequency; the static flexibility between the points is exact; the modes are
 * M-orthonormal and K-orthogonal to the kept ones; the FRF meets the direct solve up to 0.7 x
 * the highest retained frequency where the dropped modes carry 100 % damping (60 modes) and
 * where they straddle the 1 kHz jump of the damping law (12 modes); bad uses are errors. */
static void test_residual_modes(void **state) {
  (void)state;
  fbFeModel *fe = beam();
  fbModal *all = modes(fe, fe->n - 6), *m60 = modes(fe, 60), *r = NULL;
  fbFrfDirect d;
  fbError err;
  assert_int_equal(fb_frf_direct_init(fe, &d, &err), FB_OK);
  fbFrfPoint in = {1, 2}, out[2] = {{1, 2}, {8, 2}};
  size_t nadd = 0;
  double ftop60 = m60->freq_hz[m60->nrigid + m60->nmode - 1], e0[2], e1[2];
  /* one point, one block, all dropped modes above 1 kHz: one mode at the Rayleigh frequency
     w^2 = sum (phi_a^2 / w^2) / sum (phi_a^2 / w^4) of the dropped modes, damped 100 % */
  assert_int_equal(fb_modal_residual_modes(fe, m60, out, 1, 1, &r, &nadd, &err), FB_OK);
  assert_int_equal(nadd, 1);
  assert_int_equal(r->nresidual, 1);
  assert_int_equal(r->nmode, 61);
  double fr = r->freq_hz[r->nrigid + 60], w = 2 * 3.14159265358979323846 * fr;
  double fray = sqrt(dropped_sum(all, ftop60 * (1 + 1e-9), in, in, 2) /
                     dropped_sum(all, ftop60 * (1 + 1e-9), in, in, 4)) /
                (2 * 3.14159265358979323846);
  print_message("residual mode of the end point: %.3f Hz, Rayleigh frequency of the dropped "
                "modes of the full set %.3f Hz (%.1e)\n",
                fr, fray, fr / fray - 1);
  assert_true(fabs(fr / fray - 1) < 1e-6);
  assert_true(r->zeta[r->nrigid + 60] == 1.0);
  long ia = fb_modal_node_index(r, 1);
  double s1 = pow(fb_modal_phi(r, r->nrigid + 60, (size_t)ia, 2), 2) / (w * w);
  assert_true(fabs(s1 / dropped_sum(all, ftop60 * (1 + 1e-9), in, in, 2) - 1) < 1e-6);
  fb_modal_free(r);
  /* two points, two blocks: the static flexibility between them exact, the modes orthogonal */
  assert_int_equal(fb_modal_residual_modes(fe, m60, out, 2, 2, &r, &nadd, &err), FB_OK);
  assert_int_equal(nadd, 4);
  for (int o = 0; o < 2; o++) {
    long a = fb_modal_node_index(r, in.node), b = fb_modal_node_index(r, out[o].node);
    double s = 0, sd = dropped_sum(all, ftop60 * (1 + 1e-9), in, out[o], 2);
    for (size_t j = r->nrigid + 60; j < r->nrigid + r->nmode; j++)
      s += fb_modal_phi(r, j, (size_t)a, 2) * fb_modal_phi(r, j, (size_t)b, 2) /
           pow(2 * 3.14159265358979323846 * r->freq_hz[j], 2);
    print_message("static flexibility of the residual modes %s: %.9e m/N, dropped modes %.9e\n",
                  o ? "TPI" : "IPI", s, sd);
    /* to 1e-8 of the input point's own (the transfer term is 15 x smaller) */
    assert_true(fabs(s - sd) < 1e-8 * dropped_sum(all, ftop60 * (1 + 1e-9), in, in, 2));
  }
  {
    size_t n = fe->n, nt = r->nrigid + r->nmode;
    double *X = malloc(n * nt * sizeof *X), ortm = 0, ortk = 0, kmax = 0;
    for (size_t i = 0; i < n; i++) {
      long at = fb_modal_node_index(r, fe->grid_id[fe->dof_grid[i]]);
      for (size_t j = 0; j < nt; j++)
        X[i * nt + j] = fb_modal_phi(r, j, (size_t)at, fe->dof_comp[i] - 1);
    }
    for (size_t a = r->nrigid; a < nt; a++)
      for (size_t b = r->nrigid; b < nt; b++) {
        if (a < r->nrigid + 60 && b < r->nrigid + 60) continue; /* kept with kept: not ours */
        double sm = 0, sk = 0;
        for (size_t i = 0; i < n; i++)
          for (size_t k = 0; k < n; k++) {
            sm += X[i * nt + a] * fe->M[i * n + k] * X[k * nt + b];
            sk += X[i * nt + a] * fe->K[i * n + k] * X[k * nt + b];
          }
        ortm = fmax(ortm, fabs(sm - (a == b)));
        if (a != b) ortk = fmax(ortk, fabs(sk));
        kmax = fmax(kmax, fabs(sk));
      }
    print_message("residual modes: max |X'MX - I| %.1e, max |X'KX| off the diagonal / max %.1e\n",
                  ortm, ortk / kmax);
    assert_true(ortm < 1e-9 && ortk < 1e-9 * kmax);
    free(X);
  }
  band_max(m60, &d, in, out, 2.0, 0.7 * ftop60, e0);
  band_max(r, &d, in, out, 2.0, 0.7 * ftop60, e1);
  print_message("60 modes, 2-%.0f Hz: max error IPI %.2f %%, TPI %.2f %%; with 4 residual modes "
                "%.3f %%, %.3f %%\n",
                0.7 * ftop60, 100 * e0[0], 100 * e0[1], 100 * e1[0], 100 * e1[1]);
  assert_true(e1[0] < 0.02 && e1[1] < 0.02);
  /* a model of residual modes is not extended again; a model without every grid's shape has
     no full vectors to project off */
  fbModal *rr = r;
  assert_int_equal(fb_modal_residual_modes(fe, rr, out, 2, 1, &r, &nadd, &err), FB_ERR_INPUT);
  assert_null(r);
  fb_modal_free(rr);
  int ids[2] = {1, 8};
  fbModal *sub;
  assert_int_equal(fb_modal_subset(m60, ids, 2, &sub, &err), FB_OK);
  assert_int_equal(fb_modal_residual_modes(fe, sub, out, 2, 1, &r, &nadd, &err), FB_ERR_INPUT);
  print_message("subset: %s\n", err.msg);
  assert_non_null(strstr(err.msg, "grid 2 has no mode shape"));
  assert_int_equal(fb_modal_residual_modes(fe, m60, out, 0, 1, &r, &nadd, &err), FB_ERR_INPUT);
  fbFrfPoint bad = {99, 2};
  assert_int_equal(fb_modal_residual_modes(fe, m60, &bad, 1, 1, &r, &nadd, &err), FB_ERR_INPUT);
  fb_modal_free(sub);
  /* a square section: bending in y and z repeated; a cut through such a pair is refused */
  {
    char deck[4096];
    size_t k = (size_t)snprintf(deck, sizeof deck,
                                "PARAM,COUPMASS,1\nMAT1,1,2.1E11,,0.3,7850.\n"
                                "PBAR,1,1,2.0E-3,1.0E-6,1.0E-6,1.5E-6\n");
    for (int i = 0; i <= 10; i++)
      k += (size_t)snprintf(deck + k, sizeof deck - k, "GRID,%d,,%.10g,0.,0.\n", i + 1, 0.3 * i);
    for (int i = 0; i < 10; i++)
      k += (size_t)snprintf(deck + k, sizeof deck - k, "CBAR,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1,
                            i + 2);
    fbBdfDeck *dk;
    fbFeModel *sq;
    assert_int_equal(fb_bdf_read_string(deck, "square.bdf", NULL, &dk, &err), FB_OK);
    assert_int_equal(fb_fe_build(dk, NULL, &sq, &err), FB_OK);
    fbModal *m1 = modes(sq, 1), *m2 = modes(sq, 2);
    assert_true(fabs(m2->freq_hz[7] / m2->freq_hz[6] - 1) < 1e-9); /* the repeated pair */
    assert_int_equal(fb_modal_residual_modes(sq, m1, out, 1, 1, &r, &nadd, &err), FB_ERR_INPUT);
    print_message("split pair: %s\n", err.msg);
    assert_non_null(strstr(err.msg, "modes 7 and 8 are a repeated pair"));
    assert_int_equal(fb_modal_residual_modes(sq, m2, out, 1, 1, &r, &nadd, &err), FB_OK);
    fb_modal_free(r);
    fb_modal_free(m1);
    fb_modal_free(m2);
    fb_fe_free(sq);
    fb_bdf_free(dk);
  }
  /* 12 modes (top 578 Hz): the dropped modes up to 1 kHz (10 %) and above (100 %) reduced
     apart, each residual mode in its band; the error falls as blocks are added */
  fbModal *m12 = modes(fe, 12);
  double ftop = m12->freq_hz[m12->nrigid + 11], eb[3][2];
  for (size_t nb = 1; nb <= 3; nb++) {
    assert_int_equal(fb_modal_residual_modes(fe, m12, out, 2, nb, &r, &nadd, &err), FB_OK);
    size_t nlow = 0, nhigh = 0;
    for (size_t j = r->nrigid + 12; j < r->nrigid + r->nmode; j++) {
      double f = r->freq_hz[j];
      assert_true(f > ftop);
      assert_true(r->zeta[j] == (f < 1000.0 ? 0.1 : 1.0));
      if (f < 1000.0)
        nlow++;
      else
        nhigh++;
    }
    band_max(r, &d, in, out, 2.0, 0.7 * ftop, eb[nb - 1]);
    print_message("12 modes (top %.0f Hz), %zu block(s): %zu residual modes below 1 kHz, %zu "
                  "above; max error 2-%.0f Hz IPI %.3f %%, TPI %.3f %%\n",
                  ftop, nb, nlow, nhigh, 0.7 * ftop, 100 * eb[nb - 1][0], 100 * eb[nb - 1][1]);
    assert_true(nlow > 0 && nhigh > 0);
    fb_modal_free(r);
  }
  band_max(m12, &d, in, out, 2.0, 0.7 * ftop, e0);
  print_message("12 modes without residual modes: IPI %.2f %%, TPI %.2f %%\n", 100 * e0[0],
                100 * e0[1]);
  for (int o = 0; o < 2; o++)
    assert_true(eb[1][o] < 0.02 && eb[2][o] < eb[0][o] && eb[0][o] < e0[o]);
  fb_modal_free(m12);
  fb_modal_free(m60);
  fb_modal_free(all);
  fb_frf_direct_free(&d);
  fb_fe_free(fe);
}

/* The same modal model: every frequency, damping ratio and shape bit for bit. */
static void assert_same_modal(const fbModal *a, const fbModal *b) {
  assert_int_equal(a->nrigid, b->nrigid);
  assert_int_equal(a->nmode, b->nmode);
  assert_int_equal(a->nresidual, b->nresidual);
  assert_int_equal(a->nnode, b->nnode);
  for (size_t j = 0; j < a->nrigid + a->nmode; j++) {
    assert_true(a->freq_hz[j] == b->freq_hz[j] && a->zeta[j] == b->zeta[j]);
    for (size_t k = 0; k < a->nnode; k++)
      for (int d = 0; d < 6; d++)
        assert_true(fb_modal_phi(a, j, k, d) == fb_modal_phi(b, j, k, d));
  }
}

/* fb_modes_solve_residual: no blocks, the modes of fb_modes_solve; with blocks at the x, y, z
 * loads of two nodes (fb_frf_points_xyz), those modes with fb_modal_residual_modes_solver's
 * appended; a failed solve said to be the solve's. */
static void test_modes_solve_residual(void **state) {
  (void)state;
  fbFeModel *fe = beam();
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 20;
  const int nodes[2] = {1, 8};
  fbFrfPoint pts[6];
  assert_int_equal(fb_frf_points_xyz(nodes, 2, pts), 6);
  assert_true(pts[4].node == 8 && pts[4].dof == 1 && pts[2].node == 1 && pts[2].dof == 2);
  fbModal *m = modes(fe, 20), *a = NULL, *r = NULL, *b = NULL;
  fbError err;
  int solved = -1;
  assert_int_equal(fb_modes_solve_residual(fe, &o, pts, 6, 0, &a, &solved, &err), FB_OK);
  assert_int_equal(solved, 1);
  assert_same_modal(a, m);
  assert_int_equal(fb_modal_residual_modes_solver(fe, m, pts, 6, 2, o.solver, &r, NULL, &err),
                   FB_OK);
  assert_int_equal(fb_modes_solve_residual(fe, &o, pts, 6, 2, &b, &solved, &err), FB_OK);
  assert_true(b->nresidual > 0);
  assert_same_modal(b, r);
  fb_modal_free(b);
  o.rigid_tol_hz = 1e9; /* every mode below it: not the six rigid-body modes of a free body */
  assert_int_not_equal(fb_modes_solve_residual(fe, &o, pts, 6, 2, &b, &solved, &err), FB_OK);
  assert_int_equal(solved, 0);
  assert_null(b);
  fb_modal_free(a), fb_modal_free(r), fb_modal_free(m);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_point_parse),          cmocka_unit_test(test_mass_line),
      cmocka_unit_test(test_modal_vs_direct),      cmocka_unit_test(test_residual_modes),
      cmocka_unit_test(test_modes_solve_residual),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
