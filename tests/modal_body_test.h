/* Helpers of the modal body tests: a synthetic modal model (normal modes over a band, residual
 * modes at kHz, pseudo-random mass-normalised shapes at a few nodes) and the closed-form
 * response of a damped oscillator to a force linear in time. */
#ifndef FLEXRIDE_TESTS_MODAL_BODY_TEST_H
#define FLEXRIDE_TESTS_MODAL_BODY_TEST_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/modal.h"
#include "flexbody/modal_body.h"

/* A body made from m with o; a refusal fails the test with its message (the includer has
 * cmocka.h included). */
static inline fbModalBody *mbt_make(const fbModal *m, const fbModalBodyOptions *o) {
  fbModalBody *b;
  fbError err;
  fbStatus s = fb_modal_body_make(m, o, &b, &err);
  if (s) print_message("%s\n", err.msg);
  assert_int_equal(s, FB_OK);
  return b;
}

/* Deterministic uniform numbers in [-1, 1). */
static inline double mbt_rand(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 4503599627370496.0 - 1.0;
}

/* nnormal modes log-spaced over f_lo..f_hi [Hz] and nres residual modes over 600..5000 Hz at
 * nodes 1..nnode (shapes: translations uniform in +-amp, +-res_amp for the residual modes,
 * rotations half of that), six rigid modes first (frequency 0), default damping;
 * nresidual = nres. */
static inline fbModal *mbt_model(size_t nnormal, size_t nres, size_t nnode, double f_lo,
                                 double f_hi, double amp, double res_amp) {
  fbError err;
  fbModal *m = fb_modal_alloc(6, nnormal + nres, nnode, &err);
  if (!m) return NULL;
  m->nresidual = nres;
  uint64_t s = 12345;
  for (size_t k = 0; k < nnode; k++) {
    m->node_id[k] = (int)k + 1;
    m->xyz[3 * k] = (double)k;
  }
  for (size_t j = 0; j < 6 + nnormal + nres; j++) {
    double f = 0.0;
    if (j >= 6 && j < 6 + nnormal)
      f = f_lo * pow(f_hi / f_lo, nnormal > 1 ? (double)(j - 6) / (double)(nnormal - 1) : 0.0);
    else if (j >= 6 + nnormal)
      f = 600.0 * pow(5000.0 / 600.0, nres > 1 ? (double)(j - 6 - nnormal) / (nres - 1.0) : 0.0);
    m->freq_hz[j] = f;
    m->zeta[j] = j < 6 ? 0.0 : fb_modal_default_zeta(f);
    double a = j >= 6 + nnormal ? res_amp : amp;
    for (size_t k = 0; k < nnode; k++)
      for (int d = 0; d < 6; d++)
        m->phi[(j * nnode + k) * 6 + (size_t)d] = a * mbt_rand(&s) * (d < 3 ? 1.0 : 0.5);
  }
  strcpy(m->method, "free");
  return m;
}

/* A diagonal attachment at node: translational k_t, rotational k_r, dampers c_t, c_r. */
static inline fbModalAttach mbt_attach(int node, double k_t, double k_r, double c_t, double c_r) {
  fbModalAttach a;
  memset(&a, 0, sizeof a);
  a.node = node;
  for (int i = 0; i < 6; i++) {
    a.K[i][i] = i < 3 ? k_t : k_r;
    a.C[i][i] = i < 3 ? c_t : c_r;
  }
  return a;
}

/* q(t) of q'' + c q' + k q = alpha + beta t from q(0) = q0, q'(0) = v0 (underdamped); its
 * rate in *qd. */
static inline double mbt_oscillator(double k, double c, double alpha, double beta, double q0,
                                    double v0, double t, double *qd) {
  double b = beta / k, a = (alpha - c * b) / k; /* particular a + b t */
  double sg = 0.5 * c, wd = sqrt(k - sg * sg);
  double A = q0 - a, B = (v0 - b + sg * A) / wd;
  double e = exp(-sg * t), cs = cos(wd * t), sn = sin(wd * t);
  if (qd) *qd = b + e * (-sg * (A * cs + B * sn) + wd * (-A * sn + B * cs));
  return a + b * t + e * (A * cs + B * sn);
}

#endif
