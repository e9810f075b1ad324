/* Tests of flexbody/modes/modes_cb.c on the sedan body: Craig-Bampton frequencies match the full
 * free-free ones below half the cut-off within 0.5 %, six rigid modes, orthonormality; the
 * input point inertance at a mount converges to the direct FE solve with N; below the first
 * mode the residual flexibility or Craig-Bampton's constraint modes (the static correction)
 * beat free modes alone, printed as a table. */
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

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan_body.bdf"

static const int mounts[4] = {9001, 9002, 9003, 9004};

static fbFeModel *sedan(void) {
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_load(SEDAN, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fb_bdf_free(d);
  return fe;
}

static fbModal *cb_modes(const fbFeModel *fe, size_t nk, double *cut) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = nk;
  o.interface_ids = mounts;
  o.ninterface = 4;
  fbModal *m;
  fbError err;
  fbStatus st = fb_modes_craig_bampton(fe, &o, &m, cut, &err);
  if (st) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return m;
}

static fbModal *free_modes(const fbFeModel *fe, size_t n) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = n;
  fbModal *m;
  fbError err;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  return m;
}

static void test_cb_frequencies(void **state) {
  (void)state;
  fbFeModel *fe = sedan();
  fbModal *full = free_modes(fe, 60);
  double cut = 0;
  fbModal *cb = cb_modes(fe, 40, &cut);
  assert_int_equal(cb->nrigid, 6);
  assert_int_equal(cb->nmode, 24 + 40 - 6);
  assert_true(cb->ortho_mass < 1e-9);
  assert_true(cb->rigid_coupling < 1e-6);
  size_t checked = 0;
  double worst = 0;
  for (size_t j = 6; j < 6 + cb->nmode && cb->freq_hz[j] < 0.5 * cut; j++) {
    double r = cb->freq_hz[j] / full->freq_hz[j] - 1;
    worst = fmax(worst, fabs(r));
    assert_true(r > -1e-9); /* a reduced model is stiffer */
    assert_true(fabs(r) <= 5e-3);
    checked++;
  }
  print_message("Craig-Bampton (4 mounts, 40 fixed-interface modes, cut-off %.1f Hz): %zu modes "
                "below %.1f Hz, worst error %.3f %%\n",
                cut, checked, 0.5 * cut, 100 * worst);
  assert_true(checked >= 15);
  fb_modal_free(full);
  fb_modal_free(cb);
  fb_fe_free(fe);
}

static int dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Relative complex error of the IPI at mount 9001 (z) against the direct solve, per frequency;
 * with the residual flexibility of the dropped modes when residual is set. */
static void ipi_errors(const fbFeModel *fe, const fbModal *m, int residual, const double *f,
                       size_t nf, const double *dr, const double *di, double *e) {
  fbFrfPoint p = {9001, 2};
  double re[64], im[64], res = 0;
  fbError err;
  assert_int_equal(fb_frf_modal(m, p, &p, 1, f, nf, 1, 0, re, im, &err), FB_OK);
  if (residual) assert_int_equal(fb_frf_residual(fe, m, p, &p, 1, &res, &err), FB_OK);
  for (size_t k = 0; k < nf; k++) {
    re[k] -= pow(2 * 3.14159265358979323846 * f[k], 2) * res;
    e[k] = hypot(re[k] - dr[k], im[k] - di[k]) / hypot(dr[k], di[k]);
  }
}

/* The static-correction effect at the mount: N free modes alone, N free modes with the
 * residual flexibility, and Craig-Bampton with N fixed-interface modes, against the direct
 * FE solve, below and above the first elastic mode (26.7 Hz). */
static void test_static_correction(void **state) {
  (void)state;
  fbFeModel *fe = sedan();
  fbFrfDirect d;
  fbError err;
  assert_int_equal(fb_frf_direct_init(fe, &d, &err), FB_OK);
  enum { NF = 20, NQ = 5 };
  double f[NF], dr[NF], di[NF];
  for (int k = 0; k < NF; k++)
    f[k] = 1.0 + 1.0 * k; /* 1-20 Hz, below the first mode */
  static const double fq[NQ] = {5, 10, 20, 40, 60};
  double qr[NQ], qi[NQ];
  fbFrfPoint p = {9001, 2};
  assert_int_equal(fb_frf_direct(&d, p, &p, 1, f, NF, dr, di, &err), FB_OK);
  assert_int_equal(fb_frf_direct(&d, p, &p, 1, fq, NQ, qr, qi, &err), FB_OK);
  static const size_t nn[3] = {10, 20, 40};
  double med[3][3]; /* [N][free, free + static correction, cb] */
  static const char *const basis[3] = {"free", "free + static correction", "Craig-Bampton"};
  print_message("IPI 9001z: relative error against the direct FE solve\n");
  print_message("  %-25s %3s %7s %8s %8s %8s %8s %8s %10s\n", "basis", "N", "elastic", "5 Hz",
                "10 Hz", "20 Hz", "40 Hz", "60 Hz", "1-20 Hz med");
  for (int k = 0; k < 3; k++) {
    fbModal *mf = free_modes(fe, nn[k]), *mc = cb_modes(fe, nn[k], NULL);
    for (int b = 0; b < 3; b++) {
      const fbModal *m = b == 2 ? mc : mf;
      double e[NF], eq[NQ];
      ipi_errors(fe, m, b == 1, f, NF, dr, di, e);
      ipi_errors(fe, m, b == 1, fq, NQ, qr, qi, eq);
      qsort(e, NF, sizeof e[0], dcmp);
      med[k][b] = e[NF / 2];
      print_message("  %-25s %3zu %7zu %7.3f%% %7.3f%% %7.3f%% %7.2f%% %7.2f%% %9.3f%%\n", basis[b],
                    nn[k], m->nmode, 100 * eq[0], 100 * eq[1], 100 * eq[2], 100 * eq[3],
                    100 * eq[4], 100 * med[k][b]);
    }
    fb_modal_free(mf);
    fb_modal_free(mc);
  }
  /* below the first mode: the static correction (residual flexibility, or the constraint modes
   * of Craig-Bampton) takes the error far below that of free modes alone, which converge
   * slowly with N */
  for (int k = 0; k < 3; k++) {
    assert_true(med[k][1] < 0.1 * med[k][0]);
    assert_true(med[k][2] < med[k][0]);
  }
  assert_true(med[2][0] < med[0][0]);
  assert_true(med[2][2] < med[0][2]);
  fb_frf_direct_free(&d);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cb_frequencies),
      cmocka_unit_test(test_static_correction),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
