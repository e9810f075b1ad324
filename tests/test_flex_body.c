/* Tests of src/flex/flex_body.c: the sedan body (vehicles/sedan_body.fbm: 6 rigid and 20
 * elastic modes) as an ODE body carrying the rigid motion plus the modal body, on four 6-axis
 * bushings to the world at its mount nodes, in free decay after a kick. Its frequencies
 * against an independent second model: the eigenvalues of the same body on the same
 * bushings in modal coordinates alone (rigid and elastic modes as coordinates, M = I,
 * K = Omega^2 + sum Phi_a^T K_a Phi_a, LAPACK), which has no ODE, no partition and no frame:
 * every rig mode is kicked to move the nodes 10 um, the spectrum of the motion of the
 * eight nodes (seats, floor, steering wheel, mounts) over 6 s peaks at each rig frequency.
 * Also: bad node ids refused, the mass of the model. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/flex.h"

#include <lapacke.h> /* after ODE: complex.h defines I, a parameter name of ODE */

#define FBM FR_SOURCE_DIR "/vehicles/sedan_body.fbm"
#define KT 4e6 /* bushing translational rate [N/m] */
#define KR 2e3 /* rotational [N m/rad] */
#define H 2.5e-4
#define T_END 6.0
#define EVERY 4 /* samples every EVERY steps */
#define NSIG 24 /* x y z of the 8 nodes */

static const int mounts[4] = {9001, 9002, 9003, 9004};
static const int points[8] = {9101, 9102, 9103, 9104, 9001, 9002, 9003, 9004};

static fbModal *load(void) {
  fbModal *m = NULL;
  fbError fe;
  assert_int_equal(fb_modal_file_load(FBM, &m, &fe), FB_OK);
  return m;
}

static void attachments(frFlexAttach att[4]) {
  memset(att, 0, 4 * sizeof *att);
  for (int a = 0; a < 4; a++) {
    att[a].node = mounts[a];
    for (int k = 0; k < 3; k++)
      att[a].k[k] = KT, att[a].k[3 + k] = KR;
  }
}

/* The rig eigenfrequencies in modal coordinates [Hz], ascending (n of them), and with vec
 * (n x n, row-major, column k the mode k; may be NULL) the eigenvectors. */
static size_t rig_freqs(const fbModal *m, double *f, double *vec) {
  size_t n = m->nrigid + m->nmode;
  double *K = calloc(n * n, sizeof *K), *w = calloc(n, sizeof *w);
  for (size_t i = 0; i < n; i++)
    K[i * n + i] = pow(FB_TWO_PI * m->freq_hz[i], 2);
  for (int a = 0; a < 4; a++) {
    long nd = fb_modal_node_index(m, mounts[a]);
    assert_true(nd >= 0);
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        double s = 0.0;
        for (int d = 0; d < 6; d++)
          s += fb_modal_phi(m, i, (size_t)nd, d) * (d < 3 ? KT : KR) *
               fb_modal_phi(m, j, (size_t)nd, d);
        K[i * n + j] += s;
      }
  }
  assert_int_equal(
      LAPACKE_dsyev(LAPACK_ROW_MAJOR, vec ? 'V' : 'N', 'U', (lapack_int)n, K, (lapack_int)n, w), 0);
  for (size_t i = 0; i < n; i++)
    f[i] = sqrt(fmax(w[i], 0.0)) / FB_TWO_PI;
  if (vec) memcpy(vec, K, n * n * sizeof *K);
  free(K), free(w);
  return n;
}

/* Energy of the recorded signals at frequency f (a Hann-windowed DFT at one frequency, summed
 * over the signals). */
static double power(const double *x, size_t ns, double dt, double f) {
  double re[NSIG] = {0}, im[NSIG] = {0}, p = 0.0;
  for (size_t i = 0; i < ns; i++) {
    double ph = FB_TWO_PI * f * (double)i * dt, hann = 0.5 - 0.5 * cos(FB_TWO_PI * i / ns);
    double c = hann * cos(ph), sn = hann * sin(ph);
    for (int s = 0; s < NSIG; s++)
      re[s] += x[i * NSIG + s] * c, im[s] -= x[i * NSIG + s] * sn;
  }
  for (int s = 0; s < NSIG; s++)
    p += re[s] * re[s] + im[s] * im[s];
  return p;
}

/* The peak of the spectrum within +-span of f0 (a grid, then a parabola through the top). */
static double peak_near(const double *x, size_t ns, double dt, double f0, double span) {
  enum { NG = 201 };
  double best = -1.0, fb = f0, p[NG];
  int ib = 0;
  for (int g = 0; g < NG; g++) {
    double f = f0 * (1.0 - span + 2.0 * span * g / (NG - 1));
    p[g] = power(x, ns, dt, f);
    if (p[g] > best) best = p[g], fb = f, ib = g;
  }
  if (ib > 0 && ib < NG - 1) {
    double df = 2.0 * span * f0 / (NG - 1), den = p[ib - 1] - 2.0 * p[ib] + p[ib + 1];
    if (den < 0.0) fb += 0.5 * df * (p[ib - 1] - p[ib + 1]) / den;
  }
  return fb;
}

static void test_rig_frequencies(void **state) {
  (void)state;
  fbModal *m = load();
  dWorldID w = dWorldCreate(); /* no gravity: free decay about the unloaded state */
  dBodyID b = dBodyCreate(w);
  dMass dm;
  frError err;
  assert_int_equal(fr_flex_mass(m, &dm, &err), FR_OK);
  dBodySetMass(b, &dm);
  dBodySetPosition(b, m->mass.cg[0], m->mass.cg[1], m->mass.cg[2]);
  frFlexAttach att[4];
  attachments(att);
  fbModalBodyOptions opt = fb_modal_body_options_default();
  frFlexBody *f = NULL;
  assert_int_equal(fr_flex_make(b, m, &opt, att, 4, points, 8, &f, &err), FR_OK);
  /* the kick: every rig mode at the same modal velocity amplitude, the rigid part as the host
     body's rates (read from the rigid shapes at a node), the elastic part as q' */
  double fr[64], vec[64 * 64];
  size_t n = rig_freqs(m, fr, vec), nr = m->nrigid;
  size_t nq = fb_modal_body_nq(fr_flex_modal(f));
  assert_int_equal(nq, n - nr);
  double *eta = calloc(n, sizeof *eta), *qd = calloc(nq, sizeof *qd);
  for (size_t k = 0; k < n; k++) { /* each mode 10 um at the nodes, so that every one shows */
    double norm = 0.0;
    for (int p = 0; p < 8; p++) {
      long nd = fb_modal_node_index(m, points[p]);
      for (int d = 0; d < 3; d++) {
        double u = 0.0;
        for (size_t i = 0; i < n; i++)
          u += fb_modal_phi(m, i, (size_t)nd, d) * vec[i * n + k];
        norm += u * u;
      }
    }
    double amp = 1e-5 * FB_TWO_PI * fr[k] / sqrt(norm) * (k % 2 ? -1.0 : 1.0);
    for (size_t i = 0; i < n; i++)
      eta[i] += amp * vec[i * n + k];
  }
  for (size_t k = 0; k < nq; k++)
    qd[k] = eta[nr + k];
  long nd = fb_modal_node_index(m, points[0]);
  double u[6] = {0};
  for (size_t i = 0; i < nr; i++)
    for (int d = 0; d < 6; d++)
      u[d] += fb_modal_phi(m, i, (size_t)nd, d) * eta[i];
  double rel[3], wxr[3];
  for (int d = 0; d < 3; d++)
    rel[d] = m->xyz[3 * (size_t)nd + (size_t)d] - m->mass.cg[d];
  fb_cross3(u + 3, rel, wxr);
  dBodySetLinearVel(b, u[0] - wxr[0], u[1] - wxr[1], u[2] - wxr[2]);
  dBodySetAngularVel(b, u[3], u[4], u[5]);
  fbError fe;
  assert_int_equal(
      fb_modal_body_set((fbModalBody *)fr_flex_modal(f), 0.0, NULL, qd, NULL, NULL, NULL, &fe),
      FB_OK);
  long nstep = lround(T_END / H);
  size_t ns = (size_t)(nstep / EVERY);
  double *x = calloc(ns * NSIG, sizeof *x);
  double p0[8][3];
  for (int p = 0; p < 8; p++)
    assert_int_equal(fr_flex_point(f, (size_t)p, p0[p], NULL, NULL, NULL, NULL), FR_OK);
  for (long k = 0; k < nstep; k++) {
    assert_int_equal(fr_flex_step(f, w, (double)k * H, H, &err), FR_OK);
    if ((k + 1) % EVERY) continue;
    size_t i = (size_t)((k + 1) / EVERY - 1);
    for (int p = 0; p < 8; p++) {
      double pos[3];
      fr_flex_point(f, (size_t)p, pos, NULL, NULL, NULL, NULL);
      for (int d = 0; d < 3; d++)
        x[i * NSIG + 3 * p + d] = pos[d] - p0[p][d];
    }
  }
  double worst = 0.0;
  int checked = 0;
  printf("  mode  rig eigenvalue [Hz]  ODE + modal body [Hz]  difference\n");
  for (size_t k = 0; k < 20 && k < n; k++) {
    double fp = peak_near(x, ns, H * EVERY, fr[k], 0.01), d = fp / fr[k] - 1.0;
    /* two modes under 1 % apart are one peak in a 6 s record: not checked one by one */
    int pair =
        (k > 0 && fr[k] / fr[k - 1] - 1.0 < 0.01) || (k + 1 < n && fr[k + 1] / fr[k] - 1.0 < 0.01);
    printf("  %4zu %20.4f %22.4f %10.3f %%%s\n", k + 1, fr[k], fp, 100.0 * d,
           pair ? "  (a pair under 1 % apart)" : "");
    if (pair) continue;
    worst = fmax(worst, fabs(d));
    checked++;
  }
  printf("  worst %.3f %% of %d modes (6 rigid on the bushings, then elastic)\n", 100.0 * worst,
         checked);
  assert_true(checked >= 18);
  assert_true(worst < 1e-3);
  free(x), free(qd), free(eta);
  fr_flex_free(f);
  dWorldDestroy(w);
  fb_modal_free(m);
}

/* A node the modal model has no shapes at, as attachment or output: refused, naming it. */
static void test_bad_nodes(void **state) {
  (void)state;
  fbModal *m = load();
  dWorldID w = dWorldCreate();
  dBodyID b = dBodyCreate(w);
  frFlexAttach att[4];
  attachments(att);
  att[2].node = 777;
  fbModalBodyOptions opt = fb_modal_body_options_default();
  frFlexBody *f = NULL;
  frError err;
  assert_int_equal(fr_flex_make(b, m, &opt, att, 4, points, 4, &f, &err), FR_ERR_INPUT);
  assert_null(f);
  assert_non_null(strstr(err.msg, "node 777"));
  attachments(att);
  int bad[1] = {9999};
  assert_int_equal(fr_flex_make(b, m, &opt, att, 4, bad, 1, &f, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "node 9999"));
  dMass dm;
  assert_int_equal(fr_flex_mass(m, &dm, &err), FR_OK);
  assert_true(fabs(dm.mass - m->mass.mass) == 0.0);
  m->mass.mass = -1.0;
  assert_int_equal(fr_flex_mass(m, &dm, &err), FR_ERR_INPUT);
  dWorldDestroy(w);
  fb_modal_free(m);
}

static int up(void **state) {
  (void)state;
  return dInitODE2(0) && dAllocateODEDataForThread(dAllocateFlagBasicData) ? 0 : -1;
}

static int down(void **state) {
  (void)state;
  dCloseODE();
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rig_frequencies),
      cmocka_unit_test(test_bad_nodes),
  };
  return cmocka_run_group_tests(tests, up, down);
}
