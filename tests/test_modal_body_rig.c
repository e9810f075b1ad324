/* The modal body on a rig, against the full FE model: a steel ladder frame (two rails and four
 * cross members of box-section bars, four 20 kg masses, 3 m x 1.2 m) held at its four corner
 * nodes by 6-DOF bushings (4 MN/m, 2 kN m/rad) to fixed points. The modal body (its six rigid
 * modes, 20 free-free elastic modes and the residual modes of the four corners, undamped) is
 * stepped in free decay at h = 0.25 ms for 4 s; the frequencies of its response (peaks of the
 * Hann-windowed spectrum of q') are the first 14 eigenvalues of the FE model with the bushings as
 * grounded springs (CELAS2) within 0.5 % (and not without the residual modes). The static solve
 * under loads at the corners equals the FE direct solve at every node. The same for the sedan
 * body (vehicles/sedan_body.bdf) on its four top-mount bushings at 9001-9004, 8 s of free decay
 * (its modes 10 and 11 lie 0.95 % apart, the 10th, the steering wheel's, 13 times weaker in the
 * spectrum: each is found as the highest local maximum of its window). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/frf.h"
#include "flexbody/modal_body.h"
#include "flexbody/modes.h"
#include "modal_body_test.h"

#define KT 4e6    /* bushing translational rate [N/m] */
#define KR 2e3    /* bushing rotational rate [N m/rad] */
#define NCHECK 14 /* frequencies compared: the first 14 of the FE model on its bushings */
#define H 2.5e-4

static const int corners[4] = {1, 13, 101, 113}, frame_outs[2] = {7, 222};
static const int sedan_mounts[4] = {9001, 9002, 9003, 9004}, sedan_outs[2] = {9101, 9103};
static const int *mounts = corners, *outs = frame_outs; /* the body on the rig */
static int nstep = 16000;                               /* steps of the free decay */

/* The ladder frame deck; with springs, the bushings as grounded CELAS2 at the corners. */
static fbFeModel *frame(int springs) {
  static char deck[32768];
  size_t n = 0;
#define PUT(...) n += (size_t)snprintf(deck + n, sizeof deck - n, __VA_ARGS__)
  PUT("MAT1,1,2.1E11,,0.3,7850.\nPBAR,1,1,3.8E-4,1.5E-7,1.5E-7,2.3E-7\n");
  for (int s = 0; s < 2; s++)
    for (int i = 0; i <= 12; i++)
      PUT("GRID,%d,,%.4f,%.4f,0.\n", 100 * s + i + 1, 0.25 * i, s ? -0.6 : 0.6);
  int eid = 1;
  for (int s = 0; s < 2; s++)
    for (int i = 0; i < 12; i++)
      PUT("CBAR,%d,1,%d,%d,0.,0.,1.\n", eid++, 100 * s + i + 1, 100 * s + i + 2);
  for (int c = 0; c < 4; c++) { /* cross members at x = 0, 1, 2, 3 m, 4 bars each */
    int g0 = 200 + 10 * c;
    for (int j = 1; j <= 3; j++)
      PUT("GRID,%d,,%.4f,%.4f,0.\n", g0 + j, 1.0 * c, 0.6 - 0.3 * j);
    int ends[5] = {4 * c + 1, g0 + 1, g0 + 2, g0 + 3, 100 + 4 * c + 1};
    for (int j = 0; j < 4; j++)
      PUT("CBAR,%d,1,%d,%d,0.,0.,1.\n", eid++, ends[j], ends[j + 1]);
  }
  static const int mass_at[4] = {5, 9, 105, 109};
  for (int k = 0; k < 4; k++)
    PUT("CONM2,%d,%d,,20.\n", 1000 + k, mass_at[k]);
  for (int k = 0; springs && k < 4; k++)
    for (int c = 1; c <= 6; c++)
      PUT("CELAS2,%d,%.6g,%d,%d\n", 2000 + 10 * k + c, c <= 3 ? KT : KR, corners[k], c);
#undef PUT
  fbBdfDeck *d;
  fbError err;
  fbStatus s = fb_bdf_read_string(deck, "frame.bdf", NULL, &d, &err);
  if (s) print_message("%s\n", err.msg);
  assert_int_equal(s, FB_OK);
  fbFeModel *fe;
  fbFeOptions o = fb_fe_options_default();
  o.coupmass = 1;
  assert_int_equal(fb_fe_build(d, &o, &fe, &err), FB_OK);
  fb_bdf_free(d);
  return fe;
}

/* Free-free modes of the body (20 elastic) with the residual modes of its four mounts. */
static fbModal *frame_modes(const fbFeModel *fe) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 20;
  fbModal *m, *mr;
  fbError err;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  fbFrfPoint pts[24];
  for (int k = 0; k < 24; k++)
    pts[k] = (fbFrfPoint){mounts[k / 6], k % 6};
  size_t nadded = 0;
  fbStatus s = fb_modal_residual_modes(fe, m, pts, 24, 1, &mr, &nadded, &err);
  if (s) print_message("%s\n", err.msg);
  assert_int_equal(s, FB_OK);
  print_message("body: %zu DOF, %.2f kg, elastic modes %.2f .. %.2f Hz, %zu residual modes "
                "%.0f .. %.0f Hz\n",
                fe->n, fe->mass.mass, mr->freq_hz[6], mr->freq_hz[6 + 19], nadded,
                mr->freq_hz[6 + 20], mr->freq_hz[6 + mr->nmode - 1]);
  fb_modal_free(m);
  for (size_t j = 0; j < mr->nrigid + mr->nmode; j++)
    mr->zeta[j] = 0.0;
  return mr;
}

static fbModalBody *rig_body(const fbModal *m, int residual) {
  fbModalAttach a[4];
  for (int k = 0; k < 4; k++)
    a[k] = mbt_attach(mounts[k], KT, KR, 0.0, 0.0);
  fbModalBodyOptions o = fb_modal_body_options_default();
  o.rigid = 1;
  o.attach = a;
  o.nattach = 4;
  o.output_ids = outs;
  o.noutput = 2;
  o.residual = residual;
  return mbt_make(m, &o);
}

/* Sum over the channels of |sum_n w_n y_n e^(-i 2 pi f n dt)|^2 (y: ns x nc, w: Hann). */
static double power(const double *y, size_t ns, size_t nc, double dt, double f) {
  double p = 0, c = cos(FB_TWO_PI * f * dt), s = -sin(FB_TWO_PI * f * dt);
  double *re = calloc(nc, sizeof *re), *im = calloc(nc, sizeof *im);
  double zr = 1, zi = 0;
  for (size_t n = 0; n < ns; n++) {
    double w = 0.5 - 0.5 * cos(FB_TWO_PI * (double)n / (double)(ns - 1));
    for (size_t k = 0; k < nc; k++) {
      re[k] += w * y[n * nc + k] * zr;
      im[k] += w * y[n * nc + k] * zi;
    }
    double t = zr * c - zi * s;
    zi = zr * s + zi * c, zr = t;
    if (n % 256 == 255) { /* renormalise the rotation */
      double r = hypot(zr, zi);
      zr /= r, zi /= r;
    }
  }
  for (size_t k = 0; k < nc; k++)
    p += re[k] * re[k] + im[k] * im[k];
  free(re), free(im);
  return p;
}

/* The spectrum's peak within 0.75 % of f0: the highest local maximum inside a grid of 61
 * (a stronger neighbouring mode's flank rising to the window's edge is not a peak), then
 * golden-section refinement. Returns -1 when the window holds no local maximum. */
static double peak(const double *y, size_t ns, size_t nc, double dt, double f0) {
  double lo = 0.9925 * f0, step = 0.015 * f0 / 60, best = -1, fb = lo, p[61];
  for (int i = 0; i <= 60; i++)
    p[i] = power(y, ns, nc, dt, lo + step * i);
  for (int i = 1; i < 60; i++)
    if (p[i] >= p[i - 1] && p[i] >= p[i + 1] && p[i] > best) best = p[i], fb = lo + step * i;
  if (best < 0) return -1;
  double a = fb - step, b = fb + step, g = 0.5 * (sqrt(5.0) - 1);
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double p1 = power(y, ns, nc, dt, x1), p2 = power(y, ns, nc, dt, x2);
  while (b - a > 1e-6 * f0) {
    if (p1 > p2)
      b = x2, x2 = x1, p2 = p1, x1 = b - g * (b - a), p1 = power(y, ns, nc, dt, x1);
    else
      a = x1, x1 = x2, p1 = p2, x2 = a + g * (b - a), p2 = power(y, ns, nc, dt, x2);
  }
  return 0.5 * (a + b);
}

/* Free decay of the modal body (with or without residual modes) from q' of every coordinate;
 * the largest relative error of the spectrum's peaks against the reference frequencies. */
static double free_decay_error(const fbModal *m, const fbModal *ref, int residual) {
  fbModalBody *b = rig_body(m, residual);
  fbError err;
  size_t nq = fb_modal_body_nq(b), dec = 4, ns = (size_t)nstep / dec;
  double *qd0 = calloc(nq, sizeof *qd0), *y = calloc(ns * nq, sizeof *y);
  for (size_t k = 0; k < nq; k++)
    qd0[k] = 0.5 + cos(3.0 * (double)k);
  assert_int_equal(fb_modal_body_set(b, 0, NULL, qd0, NULL, NULL, NULL, &err), FB_OK);
  for (int i = 0; i < nstep; i++) {
    assert_int_equal(fb_modal_body_step(b, i * H, H, NULL, &err), FB_OK);
    if (i % (int)dec == 0) memcpy(&y[(size_t)i / dec * nq], fb_modal_body_qdot(b), nq * sizeof *y);
  }
  assert_true(ref->freq_hz[NCHECK - 1] < 0.4 / (H * (double)dec));
  double emax = 0;
  print_message("%zu coordinates (%s residual modes):\n", nq, residual ? "with" : "without");
  for (int j = 0; j < NCHECK; j++) {
    double f = peak(y, ns, nq, H * (double)dec, ref->freq_hz[j]);
    double e = f > 0 ? f / ref->freq_hz[j] - 1 : INFINITY;
    if (f > 0)
      print_message("mode %2d: FE on bushings %8.3f Hz, modal body free decay %8.3f Hz (%+.3f "
                    "%%)\n",
                    j + 1, ref->freq_hz[j], f, 100 * e);
    else
      print_message("mode %2d: FE on bushings %8.3f Hz, modal body: no peak within 0.75 %%\n",
                    j + 1, ref->freq_hz[j]);
    emax = fmax(emax, fabs(e));
  }
  free(qd0), free(y);
  fb_modal_body_free(b);
  return emax;
}

/* The reference: the first NCHECK modes of the full FE model on its bushings (fes). */
static fbModal *rig_reference(const fbFeModel *fes) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = NCHECK;
  o.free_free = 0;
  fbModal *ref;
  fbError err;
  assert_int_equal(fb_modes_solve(fes, &o, &ref, &err), FB_OK);
  assert_true(ref->nrigid == 0 && ref->nmode == NCHECK);
  return ref;
}

/* Modes 13 and 14 of this frame lie 0.07 % apart: the 4 s record shows them as one peak. */
static void test_rig_frequencies(void **state) {
  (void)state;
  fbFeModel *fe = frame(0), *fes = frame(1);
  fbModal *m = frame_modes(fe), *ref = rig_reference(fes);
  assert_true(free_decay_error(m, ref, 1) <= 0.005);
  /* without the residual modes the truncated free-free modes make the corners too stiff */
  assert_true(free_decay_error(m, ref, 0) > 0.005);
  fb_modal_free(ref);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_fe_free(fes);
}

/* Static: loads at the corners (weight-like and lateral), other ends fixed at 0: every node's
 * displacement (Phi q, rigid modes included) against (K + K_bushings) x = F. */
static void test_rig_static(void **state) {
  (void)state;
  fbFeModel *fe = frame(0), *fes = frame(1);
  fbModal *m = frame_modes(fe);
  fbModalBody *b = rig_body(m, 1);
  fbError err;
  double load[36] = {0};
  for (int k = 0; k < 4; k++) {
    load[k * 6 + 2] = -1500.0 - 200.0 * k;
    load[k * 6 + 1] = 300.0 * (k % 2 ? 1 : -1);
    load[k * 6 + 3] = 40.0 * k;
  }
  assert_int_equal(fb_modal_body_static(b, NULL, load, &err), FB_OK);
  double u[36];
  fb_modal_body_motion(b, u, NULL, NULL);
  /* direct: the loads on the independent DOFs of the corner grids */
  size_t n = fes->n;
  double *K = malloc(n * n * sizeof *K), *x = calloc(n, sizeof *x);
  lapack_int *piv = malloc(n * sizeof *piv);
  memcpy(K, fes->K, n * n * sizeof *K);
  for (int k = 0; k < 4; k++) {
    long g = fb_fe_grid_index(fes, corners[k]);
    for (int c = 0; c < 6; c++)
      for (int t = 0; t < FB_FE_MAXTERM; t++) {
        const fbFeTerm *tm = &fes->terms[((size_t)g * 6 + (size_t)c) * FB_FE_MAXTERM + (size_t)t];
        if (tm->idx >= 0) x[tm->idx] += tm->c * load[k * 6 + c];
      }
  }
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, 1, K, (lapack_int)n, piv, x, 1),
                   0);
  double *ug = malloc(fes->ngrid * 6 * sizeof *ug);
  fb_fe_expand(fes, x, ug);
  static const int ids[6] = {1, 13, 101, 113, 7, 222};
  double e = 0, s = 0;
  for (int p = 0; p < 6; p++) {
    long g = fb_fe_grid_index(fes, ids[p]);
    for (int c = 0; c < 6; c++) {
      e = fmax(e, fabs(u[p * 6 + c] - ug[(size_t)g * 6 + (size_t)c]));
      s = fmax(s, fabs(ug[(size_t)g * 6 + (size_t)c]));
    }
  }
  print_message("static on the rig: max |u_modal - u_FE| %.3g of %.3g (corners, node 7, node "
                "222)\n",
                e, s);
  assert_true(e <= 1e-6 * s);
  free(K), free(x), free(piv), free(ug);
  fb_modal_body_free(b);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_fe_free(fes);
}

/* The sedan body (vehicles/sedan_body.bdf); with springs, the top-mount bushings as grounded
 * CELAS2 at its four mount nodes. */
static fbFeModel *sedan(int springs) {
  fbError err;
  size_t len;
  char *text =
      fb_file_load(FR_SOURCE_DIR "/vehicles/sedan_body.bdf", FB_READ_MAX_DECK, "deck", &len, &err);
  assert_non_null(text);
  char *end = strstr(text, "ENDDATA");
  assert_non_null(end);
  size_t cap = len + 4096, n = (size_t)(end - text);
  char *deck = malloc(cap);
  memcpy(deck, text, n);
  for (int k = 0; springs && k < 4; k++)
    for (int c = 1; c <= 6; c++)
      n += (size_t)snprintf(deck + n, cap - n, "CELAS2,%d,%.6g,%d,%d\n", 990000 + 10 * k + c,
                            c <= 3 ? KT : KR, sedan_mounts[k], c);
  snprintf(deck + n, cap - n, "ENDDATA\n");
  free(text);
  fbBdfDeck *d;
  fbStatus s = fb_bdf_read_string(deck, "sedan_rig.bdf", FR_SOURCE_DIR "/vehicles", &d, &err);
  if (s) print_message("%s\n", err.msg);
  assert_int_equal(s, FB_OK);
  free(deck);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fb_bdf_free(d);
  return fe;
}

/* The sedan on its four top-mount bushings: the first 14 frequencies within 0.5 %. */
static void test_sedan_rig(void **state) {
  (void)state;
  mounts = sedan_mounts, outs = sedan_outs, nstep = 32000;
  fbFeModel *fe = sedan(0), *fes = sedan(1);
  fbModal *m = frame_modes(fe), *ref = rig_reference(fes);
  assert_true(free_decay_error(m, ref, 1) <= 0.005);
  fb_modal_free(ref);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_fe_free(fes);
  mounts = corners, outs = frame_outs, nstep = 16000;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rig_frequencies),
      cmocka_unit_test(test_rig_static),
      cmocka_unit_test(test_sedan_rig),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
