/* Residual modes on the sparse matrices (Sturm count from MUMPS's inertia, band modes by the
 * sparse eigen solver, G_d by sparse solves on the shifted factor) against the dense path on
 * the same deck: the same frequencies and the same static flexibility at the load points. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fe_test.h"
#include "flexbody/fb_math.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"

static fbFeModel *build_free(const char *rel) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FR_SOURCE_DIR, rel);
  fbBdfDeck *d = NULL;
  fbError err;
  if (fb_bdf_load(path, &d, &err) != FB_OK) return NULL;
  fbFeOptions o = fb_fe_options_default();
  o.spc_set = 0, o.ignore_ps = 1, o.dense = 1;
  fbFeModel *fe = NULL;
  if (fb_fe_build(d, &o, &fe, &err) != FB_OK) fe = NULL;
  fb_bdf_free(d);
  return fe;
}

/* Flexibility sum_r phi_a phi_b / w_r^2 over the elastic modes of m from r0 on. */
static double flex(const fbModal *m, size_t r0, fbFrfPoint a, fbFrfPoint b) {
  long ia = fb_modal_node_index(m, a.node), ib = fb_modal_node_index(m, b.node);
  assert_true(ia >= 0 && ib >= 0);
  double s = 0;
  for (size_t r = r0; r < m->nrigid + m->nmode; r++) {
    double w = FB_TWO_PI * m->freq_hz[r];
    s += fb_modal_phi(m, r, (size_t)ia, a.dof) * fb_modal_phi(m, r, (size_t)ib, b.dof) / (w * w);
  }
  return s;
}

/* The four mounts of the stick body, 20 kept modes (dropped bands 100 Hz - 1 kHz and above),
 * two blocks: dense and sparse residual modes agree to 1e-6. */
static void test_resvec_sparse_vs_dense(void **state) {
  (void)state;
  fbFeModel *fe = build_free("vehicles/sedan_body.bdf");
  assert_non_null(fe);
  assert_non_null(fe->K);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 20;
  o.solver = FB_SOLVER_SPARSE;
  fbModal *m = NULL, *d = NULL, *s = NULL;
  fbError err;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  fbFrfPoint pts[12];
  for (int k = 0; k < 4; k++)
    for (int c = 0; c < 3; c++)
      pts[3 * k + c] = (fbFrfPoint){9001 + k, c};
  size_t nd = 0, ns = 0;
  assert_int_equal(
      fb_modal_residual_modes_solver(fe, m, pts, 12, 2, FB_SOLVER_DENSE, &d, &nd, &err), FB_OK);
  assert_int_equal(
      fb_modal_residual_modes_solver(fe, m, pts, 12, 2, FB_SOLVER_SPARSE, &s, &ns, &err), FB_OK);
  assert_true(nd > 12);
  assert_int_equal(nd, ns);
  for (size_t r = 6; r < d->nrigid + d->nmode; r++)
    assert_true(fabs(d->freq_hz[r] - s->freq_hz[r]) <= 1e-6 * d->freq_hz[r]);
  size_t r0 = m->nrigid + m->nmode; /* the residual modes' own flexibility, then all of it */
  for (int pass = 0; pass < 2; pass++)
    for (size_t a = 0; a < 12; a++)
      for (size_t b = 0; b < 12; b++) {
        double fd = flex(d, pass ? 6 : r0, pts[a], pts[b]);
        double fs = flex(s, pass ? 6 : r0, pts[a], pts[b]);
        double scale = sqrt(
            fabs(flex(d, pass ? 6 : r0, pts[a], pts[a]) * flex(d, pass ? 6 : r0, pts[b], pts[b])));
        assert_true(fabs(fd - fs) <= 1e-6 * scale);
      }
  fb_modal_free(m), fb_modal_free(d), fb_modal_free(s);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_resvec_sparse_vs_dense),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
