/* Tests of flexbody/fe/fe_static.c (fb_fe_inertia_relief): a free-free uniform beam in
 * three-point bending (self-balanced) and under one end force (inertia relief), against the
 * closed-form Euler-Bernoulli deflections in the mean axes (FE beams are nodally exact); the
 * sedan body under its four static mount loads against the modal static deflection of 20 modes,
 * without and with residual modes; the input errors. */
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
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"

#define NE 40
#define LEN 2.0
#define E_PA 2.1e11
#define I2_M4 2.0e-6

/* A free uniform steel beam along x (NE CBARs, nodes 1..NE+1, consistent mass), with extra
 * bulk data appended (a second beam, an SPC). */
static fbFeModel *beam(const char *extra, const fbFeOptions *opt) {
  char deck[8192];
  size_t n = (size_t)snprintf(deck, sizeof deck,
                              "PARAM,COUPMASS,1\nMAT1,1,%.6g,,0.3,7850.\n"
                              "PBAR,1,1,2.0E-3,8.0E-7,%.6g,1.5E-6\n",
                              E_PA, I2_M4);
  for (int i = 0; i <= NE; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "GRID,%d,,%.10g,0.,0.\n", i + 1, LEN * i / NE);
  for (int i = 0; i < NE; i++)
    n += (size_t)snprintf(deck + n, sizeof deck - n, "CBAR,%d,1,%d,%d,0.,1.,0.\n", i + 1, i + 1,
                          i + 2);
  snprintf(deck + n, sizeof deck - n, "%s", extra ? extra : "");
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "beam.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe;
  fbStatus st = fb_fe_build(d, opt, &fe, &err);
  if (st) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  fb_bdf_free(d);
  return fe;
}

/* Largest |T3 - w| and |R2 - theta| over the nodes relative to the largest |w|, |theta|; the
 * other components must vanish. */
static void compare_beam(const double *u, const double *w, const double *th, const char *what) {
  double ew = 0, et = 0, mw = 0, mt = 0, other = 0;
  for (int i = 0; i <= NE; i++) {
    ew = fmax(ew, fabs(u[6 * i + 2] - w[i])), mw = fmax(mw, fabs(w[i]));
    et = fmax(et, fabs(u[6 * i + 4] - th[i])), mt = fmax(mt, fabs(th[i]));
    other = fmax(other, fmax(fabs(u[6 * i]), fabs(u[6 * i + 1])));
    other = fmax(other, fmax(fabs(u[6 * i + 3]), fabs(u[6 * i + 5])));
  }
  print_message("%s: max |w| %.6e m, error %.2e; max |theta| %.6e rad, error %.2e\n", what, mw,
                ew / mw, mt, et / mt);
  assert_true(ew / mw < 1e-6);
  assert_true(et / mt < 1e-6);
  assert_true(other < 1e-9 * mw);
}

static void all_nodes(int *ids) {
  for (int i = 0; i <= NE; i++)
    ids[i] = i + 1;
}

/* Three-point bending of the free beam: F up at both ends, 2F down at the centre. A simply
 * supported beam under P = 2F: w = -P x (3L^2 - 4x^2) / (48 EI) for x <= L/2, mean
 * -5 P L^3 / (384 EI) (uniform mass: the mean axes subtract it; no rotation by symmetry). The
 * beam's weight added changes nothing (a rigid acceleration field). */
static void test_three_point(void **state) {
  (void)state;
  fbFeModel *fe = beam(NULL, NULL);
  const double F = 1000.0, P = 2 * F, EI = E_PA * I2_M4, L = LEN;
  int lid[3] = {1, NE / 2 + 1, NE + 1}, oid[NE + 1];
  double loads[18] = {0}, u[6 * (NE + 1)], w[NE + 1], th[NE + 1];
  loads[2] = F, loads[8] = -P, loads[14] = F;
  all_nodes(oid);
  fbError err;
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 3, oid, NE + 1, u, &err), FB_OK);
  /* the weight (consistent nodal loads M D g) added at every node changes nothing */
  double gl[6 * (NE + 1)] = {0}, ug[6 * (NE + 1)], du = 0, umax = 0;
  for (size_t i = 0; i < fe->n; i++)
    for (size_t j = 0; j < fe->n; j++)
      if (fe->dof_comp[j] == 3)
        gl[6 * fe->dof_grid[i] + fe->dof_comp[i] - 1] -= 9.81 * fe->M[i * fe->n + j];
  for (int k = 0; k < 3; k++)
    gl[6 * (lid[k] - 1) + 2] += loads[6 * k + 2];
  assert_int_equal(fb_fe_inertia_relief(fe, oid, gl, NE + 1, oid, NE + 1, ug, &err), FB_OK);
  for (int i = 0; i < 6 * (NE + 1); i++)
    du = fmax(du, fabs(ug[i] - u[i])), umax = fmax(umax, fabs(u[i]));
  print_message("weight added: change %.2e of the largest displacement\n", du / umax);
  assert_true(du < 1e-10 * umax);
  for (int i = 0; i <= NE; i++) {
    double x = L * i / NE, s = x <= L / 2 ? x : L - x, sg = x <= L / 2 ? 1.0 : -1.0;
    w[i] = -P * s * (3 * L * L - 4 * s * s) / (48 * EI) + 5 * P * L * L * L / (384 * EI);
    th[i] = sg * P * (3 * L * L - 12 * s * s) / (48 * EI); /* R2 = -dw/dx */
  }
  compare_beam(u, w, th, "three-point bending");
  fb_fe_free(fe);
}

/* One end force F (z, at x = 0) on the free beam: rigid acceleration F/m (4 - 6 xi), xi = x/L,
 * its inertia load -(F/L)(4 - 6 xi); EI w'' = F x - (F/L)(2 x^2 - x^3/L) = F L xi (1 - xi)^2,
 * so w = (F L^3/EI)(xi^3/6 - xi^4/6 + xi^5/20 + c0 + c1 xi) with c0 = 1/105, c1 = -11/210 from
 * int w = int w xi = 0 (the mean axes of a uniform beam). The nodal values of the FE solve are
 * exact; its mean axes integrate the cubic interpolant, an O(h^4) error (3.6e-6 of the largest
 * deflection with 20 elements, 2.3e-7 with 40). */
static void test_end_force(void **state) {
  (void)state;
  fbFeModel *fe = beam(NULL, NULL);
  const double F = 1000.0, EI = E_PA * I2_M4, L = LEN, c0 = 1.0 / 105, c1 = -11.0 / 210;
  int lid[1] = {1}, oid[NE + 1];
  double loads[6] = {0, 0, F, 0, 0, 0}, u[6 * (NE + 1)], w[NE + 1], th[NE + 1];
  all_nodes(oid);
  fbError err;
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 1, oid, NE + 1, u, &err), FB_OK);
  for (int i = 0; i <= NE; i++) {
    double xi = (double)i / NE, x2 = xi * xi;
    w[i] = F * L * L * L / EI * (x2 * xi / 6 - x2 * x2 / 6 + x2 * x2 * xi / 20 + c0 + c1 * xi);
    th[i] = -F * L * L / EI * (x2 / 2 - 2 * x2 * xi / 3 + x2 * x2 / 4 + c1);
  }
  compare_beam(u, w, th, "end force, inertia relief");
  fb_fe_free(fe);
}

/* The modal static deflection at the output nodes (translations, 3 per node): the elastic
 * modes' q_r = phi_r^T F / w_r^2 under vertical loads fz at the mounts. */
static void modal_static(const fbModal *m, const int *lid, const double *fz, size_t nl,
                         const int *oid, size_t no, double *u) {
  memset(u, 0, 3 * no * sizeof *u);
  for (size_t r = m->nrigid; r < m->nrigid + m->nmode; r++) {
    double w = FB_TWO_PI * m->freq_hz[r], q = 0;
    for (size_t l = 0; l < nl; l++)
      q += fb_modal_phi(m, r, (size_t)fb_modal_node_index(m, lid[l]), 2) * fz[l];
    q /= w * w;
    for (size_t o = 0; o < no; o++)
      for (int c = 0; c < 3; c++)
        u[3 * o + (size_t)c] += fb_modal_phi(m, r, (size_t)fb_modal_node_index(m, oid[o]), c) * q;
  }
}

/* Largest |modal - FE| over the output translations, relative to the largest FE translation. */
static double rel_diff(const double *um, const double *u6, size_t no) {
  double d = 0, umax = 0;
  for (size_t o = 0; o < no; o++)
    for (int c = 0; c < 3; c++) {
      d = fmax(d, fabs(um[3 * o + (size_t)c] - u6[6 * o + (size_t)c]));
      umax = fmax(umax, fabs(u6[6 * o + (size_t)c]));
    }
  return d / umax;
}

/* The sedan body under its static wheel loads at the strut mounts (up: 3.9 kN front, 3.2 kN
 * rear each): the inertia-relief solve of the full FE model against the modal static deflection
 * of 20 modes, without and with residual modes at the mounts (the residual modes hold the
 * dropped modes' static response to mount loads, so they close the gap). */
static void test_sedan(void **state) {
  (void)state;
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_load(FR_SOURCE_DIR "/vehicles/sedan_body.bdf", &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fb_bdf_free(d);
  enum { NL = 4, NO = 8 };
  const int lid[NL] = {9001, 9002, 9003, 9004};
  const int oid[NO] = {9101, 9102, 9103, 9104, 9001, 9002, 9003, 9004};
  const double fz[NL] = {3900.0, 3900.0, 3200.0, 3200.0};
  double loads[6 * NL] = {0}, u[6 * NO], um[3 * NO];
  for (int l = 0; l < NL; l++)
    loads[6 * l + 2] = fz[l];
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, NL, oid, NO, u, &err), FB_OK);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 20;
  fbModal *m, *mr;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  fbFrfPoint pts[3 * NL];
  for (int l = 0; l < NL; l++)
    for (int c = 0; c < 3; c++)
      pts[3 * l + c] = (fbFrfPoint){lid[l], c};
  size_t nadd = 0;
  assert_int_equal(fb_modal_residual_modes(fe, m, pts, 3 * NL, 2, &mr, &nadd, &err), FB_OK);
  double u20[3 * NO];
  modal_static(m, lid, fz, NL, oid, NO, u20);
  double e20 = rel_diff(u20, u, NO), e20_seats = rel_diff(u20, u, 4);
  modal_static(mr, lid, fz, NL, oid, NO, um);
  double eres = rel_diff(um, u, NO);
  for (int k = 0; k < NO; k++)
    print_message("node %d: FE %+.4e %+.4e %+.4e m; 20 modes %+.4e %+.4e %+.4e m; "
                  "with residual %+.4e %+.4e %+.4e m\n",
                  oid[k], u[6 * k], u[6 * k + 1], u[6 * k + 2], u20[3 * k], u20[3 * k + 1],
                  u20[3 * k + 2], um[3 * k], um[3 * k + 1], um[3 * k + 2]);
  print_message("20 modes at the seats 9101-9104 alone: %.3f %% of their largest deflection\n",
                100 * e20_seats);
  print_message("largest difference, of the largest deflection: 20 modes %.3f %%, "
                "20 modes + %zu residual modes %.2e %%\n",
                100 * e20, nadd, 100 * eres);
  assert_true(eres < 0.01);
  assert_true(eres < e20);
  fb_modal_free(mr);
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* Unknown nodes, non-finite loads, loads on constrained DOFs, a constrained model and a
 * mechanism (two unconnected beams). */
static void test_errors(void **state) {
  (void)state;
  fbFeModel *fe = beam(NULL, NULL);
  int lid[1] = {1}, bad[1] = {999}, oid[1] = {NE + 1};
  double loads[6] = {0, 0, 1.0, 0, 0, 0}, u[6];
  fbError err;
  assert_int_equal(fb_fe_inertia_relief(fe, bad, loads, 1, oid, 1, u, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "load node 999"));
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 1, bad, 1, u, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "output node 999"));
  loads[4] = NAN;
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 1, oid, 1, u, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "node 1 component 5: expected a finite value"));
  loads[4] = 0;
  fb_fe_free(fe);
  /* a cantilever: the load at the clamp is refused, one elsewhere finds the model not free */
  fbFeOptions opt = fb_fe_options_default();
  opt.spc_set = 1;
  fe = beam("SPC,1,1,123456,0.\n", &opt);
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 1, oid, 1, u, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "node 1 component 3 acts on a constrained DOF"));
  assert_int_equal(fb_fe_inertia_relief(fe, oid, loads, 1, oid, 1, u, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "expected a free body"));
  fb_fe_free(fe);
  /* a second beam, unconnected: twelve rigid-body motions, six supports leave a mechanism */
  fe = beam("GRID,101,,0.,1.,0.\nGRID,102,,1.,1.,0.\nCBAR,101,1,101,102,0.,0.,1.\n", NULL);
  assert_int_equal(fb_fe_inertia_relief(fe, lid, loads, 1, oid, 1, u, &err), FB_ERR_NUMERIC);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "a mechanism"));
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_three_point),
      cmocka_unit_test(test_end_force),
      cmocka_unit_test(test_sedan),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
