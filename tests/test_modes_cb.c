/* Tests of flexbody/modes_cb.c on the sedan body: Craig-Bampton frequencies match the full
 * free-free ones below half the cut-off within 0.5 %, six rigid modes, orthonormality; the
 * input point inertance at a mount converges to the direct FE solve faster with Craig-Bampton
 * than with free modes alone (the static-correction effect), printed as a table. */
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

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan_body.bdf"

static const int mounts[4] = {9001, 9002, 9003, 9004};

static fbFeModel *sedan(void) {
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read(SEDAN, &d, &err), FB_OK);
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

/* Median relative error of the IPI at mount 9001 (z) against the direct solve. */
static double ipi_error(const fbModal *m, const double *f, size_t nf, const double *dr,
                        const double *di) {
  fbFrfPoint p = {9001, 2};
  double re[64], im[64], e[64];
  fbError err;
  assert_int_equal(fb_frf_modal(m, p, &p, 1, f, nf, 1, 0, re, im, &err), FB_OK);
  for (size_t k = 0; k < nf; k++)
    e[k] = hypot(re[k] - dr[k], im[k] - di[k]) / hypot(dr[k], di[k]);
  for (size_t a = 1; a < nf; a++)
    for (size_t b = a; b > 0 && e[b] < e[b - 1]; b--) {
      double t = e[b];
      e[b] = e[b - 1], e[b - 1] = t;
    }
  return e[nf / 2];
}

static void test_static_correction(void **state) {
  (void)state;
  fbFeModel *fe = sedan();
  fbFrfDirect d;
  fbError err;
  assert_int_equal(fb_frf_direct_init(fe, &d, &err), FB_OK);
  double f[20], dr[20], di[20];
  for (int k = 0; k < 20; k++)
    f[k] = 1.0 + 1.0 * k; /* 1-20 Hz, below the first mode */
  fbFrfPoint p = {9001, 2};
  assert_int_equal(fb_frf_direct(&d, p, &p, 1, f, 20, dr, di, &err), FB_OK);
  static const size_t nfree[3] = {20, 40, 80}, ncb[3] = {10, 20, 40};
  double ef[3], ec[3];
  print_message("IPI 9001z, 1-20 Hz, median error against the direct FE solve:\n");
  print_message("  %-24s %8s %10s\n", "basis", "elastic", "median");
  for (int k = 0; k < 3; k++) {
    fbModal *mf = free_modes(fe, nfree[k]), *mc = cb_modes(fe, ncb[k], NULL);
    ef[k] = ipi_error(mf, f, 20, dr, di);
    ec[k] = ipi_error(mc, f, 20, dr, di);
    print_message("  free modes %-13zu %8zu %9.3f%%\n", nfree[k], mf->nmode, 100 * ef[k]);
    print_message("  Craig-Bampton %2zu fixed   %8zu %9.3f%%\n", ncb[k], mc->nmode, 100 * ec[k]);
    fb_modal_free(mf);
    fb_modal_free(mc);
  }
  /* free modes converge slowly; Craig-Bampton with fewer elastic modes is already closer */
  assert_true(ef[2] < ef[0]);
  for (int k = 0; k < 3; k++)
    assert_true(ec[k] < ef[k]);
  assert_true(ec[0] < ef[2]); /* 28 CB modes beat 80 free modes */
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
