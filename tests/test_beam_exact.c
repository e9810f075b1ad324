/* Tests of flexbody/beam/beam_exact.c: the exact dynamic-stiffness method against the analytic
 * free-free beam (roots and mode shapes), its Wittrick-Williams count against the FE
 * eigenvalue count, and the mass normalisation of its shapes. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "beam_test.h"
#include "flexbody/beam.h"

#define PI 3.14159265358979323846

static fbBeamModel paper_model(void) { return fr_test_paper_model(0); }

/* Free-free uniform beam: beta_n L = 4.730041, 7.853205, 10.995608, 14.137165 (1e-6). */
static void test_free_free_roots(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbError err;
  double w[6];
  assert_int_equal(fb_beam_exact_modes(&m, FB_BEAM_FREE, 6, w, &err), FB_OK);
  assert_true(w[0] == 0.0 && w[1] == 0.0);
  const double ref[4] = {4.730041, 7.853205, 10.995608, 14.137165};
  double scale = sqrt(m.EI / (m.m * pow(m.L, 4)));
  for (int k = 0; k < 4; k++) {
    double bl = sqrt(w[k + 2] / scale);
    printf("beta_%d L = %.9f (reference %.6f, relative %.2e)\n", k + 1, bl, ref[k],
           bl / ref[k] - 1.0);
    assert_true(fabs(bl / ref[k] - 1.0) < 1e-6);
  }
}

/* Free-free first and third bending shapes against the analytic closed form. */
static void test_free_free_shape(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbError err;
  double w[5];
  assert_int_equal(fb_beam_exact_modes(&m, FB_BEAM_FREE, 5, w, &err), FB_OK);
  for (int k = 2; k <= 4; k += 2) {
    double beta = pow(m.m * w[k] * w[k] / m.EI, 0.25), bL = beta * m.L;
    double sig = (cosh(bL) - cos(bL)) / (sinh(bL) - sin(bL));
    double x[9], y[9], ya[9], norm = 0.0;
    /* Analytic shape; its mass norm by a fine midpoint rule. */
    for (int i = 0; i < 40000; i++) {
      double xx = (i + 0.5) * m.L / 40000, bx = beta * xx;
      double v = cosh(bx) + cos(bx) - sig * (sinh(bx) + sin(bx));
      norm += m.m * v * v * m.L / 40000;
    }
    for (int i = 0; i < 9; i++) {
      x[i] = m.L * i / 8.0;
      double bx = beta * x[i];
      ya[i] = (cosh(bx) + cos(bx) - sig * (sinh(bx) + sin(bx))) / sqrt(norm);
    }
    assert_int_equal(fb_beam_exact_shape(&m, FB_BEAM_FREE, w[k], x, 9, y, NULL, &err), FB_OK);
    double sgn = y[0] * ya[0] < 0 ? -1.0 : 1.0;
    for (int i = 0; i < 9; i++)
      assert_true(fabs(sgn * y[i] - ya[i]) < 1e-7 * fabs(ya[0]));
  }
}

/* The count J(omega) equals the number of FE eigenvalues below omega (stepped, coupled). */
static void test_count_matches_fe(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.nregion = 2;
  m.region[0] = (fbBeamRegion){0.2, 0.9, 3.0e6, 80.0};
  m.region[1] = (fbBeamRegion){3.1, 3.8, 1.5e6, 40.0};
  fbError err;
  fbBeamFE fe;
  assert_int_equal(fb_beam_fe_solve(&m, FB_BEAM_COUPLED, 160, &fe, &err), FB_OK);
  for (double f = 0.5; f < 400.0; f *= 1.37) {
    long J;
    double om = 2 * PI * f;
    assert_int_equal(fb_beam_exact_count(&m, FB_BEAM_COUPLED, om, &J, &err), FB_OK);
    long nfe = 0;
    while ((size_t)nfe < fe.ndof && fe.omega[nfe] < om)
      nfe++;
    assert_int_equal(J, nfe);
  }
  fb_beam_fe_free(&fe);
}

/* Modes are ordered, none repeated, and each count step is one mode. */
static void test_no_mode_missed(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  fbError err;
  double w[20];
  assert_int_equal(fb_beam_exact_modes(&m, FB_BEAM_COUPLED, 20, w, &err), FB_OK);
  for (int k = 0; k < 20; k++) {
    long lo, hi;
    assert_int_equal(fb_beam_exact_count(&m, FB_BEAM_COUPLED, w[k] * (1 - 1e-9), &lo, &err), 0);
    assert_int_equal(fb_beam_exact_count(&m, FB_BEAM_COUPLED, w[k] * (1 + 1e-9), &hi, &err), 0);
    assert_int_equal(lo, k);
    assert_int_equal(hi, k + 1);
  }
}

/* Coupled shapes: mass-orthogonal (beam integral plus unsprung masses), unit norm. */
static void test_shapes_orthonormal(void **state) {
  (void)state;
  fbBeamModel m = paper_model();
  m.nregion = 1;
  m.region[0] = (fbBeamRegion){1.0, 1.8, 2.0e6, 50.0};
  fbError err;
  double w[6];
  assert_int_equal(fb_beam_exact_modes(&m, FB_BEAM_COUPLED, 6, w, &err), FB_OK);
  enum { NX = 8001 };
  static double x[NX], y[6][NX];
  double u[6][2];
  for (int i = 0; i < NX; i++)
    x[i] = m.L * i / (NX - 1.0);
  for (int k = 0; k < 6; k++)
    assert_int_equal(fb_beam_exact_shape(&m, FB_BEAM_COUPLED, w[k], x, NX, y[k], u[k], &err), 0);
  for (int r = 0; r < 6; r++)
    for (int s = 0; s <= r; s++) {
      double sum = 0.0;
      for (int i = 0; i + 1 < NX; i++) { /* trapezoid on a fine grid, region edges on it */
        double mu, xm = 0.5 * (x[i] + x[i + 1]);
        fb_beam_section(&m, xm, NULL, &mu);
        sum += mu * 0.5 * (y[r][i] * y[s][i] + y[r][i + 1] * y[s][i + 1]) * (x[i + 1] - x[i]);
      }
      for (int j = 0; j < 2; j++)
        sum += m.support[j].m_u * u[r][j] * u[s][j];
      assert_true(fabs(sum - (r == s ? 1.0 : 0.0)) < 2e-5);
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_free_free_roots),    cmocka_unit_test(test_free_free_shape),
      cmocka_unit_test(test_count_matches_fe),   cmocka_unit_test(test_no_mode_missed),
      cmocka_unit_test(test_shapes_orthonormal),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
