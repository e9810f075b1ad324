/* The modal body's data: modal force, accelerations, attachment wrenches, the state as a flat
 * array, the static solve, point motions and the step (dispatched to the integrator). */
#include <cblas.h>
#include <math.h>
#include <string.h>

#include "dyn_internal.h"

void fb_modal_body_force(const fbModalBody *b, const double *r, const double *v, const double *load,
                         double *g) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  memset(g, 0, nq * sizeof *g);
  if (r && na6)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)na6, 1.0, b->PK, (int)na6, r, 1, 1.0, g,
                1);
  if (v && na6)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)na6, 1.0, b->PC, (int)na6, v, 1, 1.0, g,
                1);
  if (load && b->npt)
    cblas_dgemv(CblasRowMajor, CblasTrans, (int)(6 * b->npt), (int)nq, 1.0, b->phi, (int)nq, load,
                1, 1.0, g, 1);
}

void fb_modal_body_accel(const fbModalBody *b, const double *q, const double *qd, const double *g,
                         double *qdd) {
  int n = (int)b->nq;
  memcpy(qdd, g, b->nq * sizeof *qdd);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -1.0, b->Kt, n, q, 1, 1.0, qdd, 1);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, n, n, -1.0, b->Ct, n, qd, 1, 1.0, qdd, 1);
}

/* Phi_a x (6 natt) into u. */
static void fb_body_at_attach(const fbModalBody *b, const double *x, double *u) {
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(6 * b->natt), (int)b->nq, 1.0, b->phi, (int)b->nq,
              x, 1, 0.0, u, 1);
}

/* w = K_a (r - uq) + C_a (v - uv) per attachment (r, v NULL: 0). */
static void fb_body_wrench(const fbModalBody *b, const double *r, const double *v, const double *uq,
                           const double *uv, double *w) {
  for (size_t a = 0; a < b->natt; a++)
    for (int i = 0; i < 6; i++) {
      double s = 0.0;
      for (int j = 0; j < 6; j++) {
        size_t c = a * 6 + (size_t)j;
        s += b->Ka[a * 36 + (size_t)i * 6 + (size_t)j] * ((r ? r[c] : 0.0) - uq[c]) +
             b->Ca[a * 36 + (size_t)i * 6 + (size_t)j] * ((v ? v[c] : 0.0) - uv[c]);
      }
      w[a * 6 + (size_t)i] = s;
    }
}

/* End wrench and accelerations from the current state, inputs r, v and modal force g. */
static void fb_body_outputs(fbModalBody *b, const double *r, const double *v, const double *g) {
  double *uq = b->tmp, *uv = uq + 6 * b->natt;
  fb_modal_body_accel(b, b->q, b->qd, g, b->qdd);
  if (!b->natt) return;
  fb_body_at_attach(b, b->q, uq);
  fb_body_at_attach(b, b->qd, uv);
  fb_body_wrench(b, r, v, uq, uv, b->wrench);
}

void fb_modal_body_commit(fbModalBody *b, double t1, double h, const double *x1,
                          const fbModalBodyInput *in) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  double *s = b->tmp + 12 * b->npt, *dq = s + nq, *uq = b->tmp, *uv = uq + na6;
  for (size_t c = 0; c < na6; c++) {
    double r0 = in->r0 ? in->r0[c] : 0.0, v0 = in->v0 ? in->v0[c] : 0.0;
    b->r1[c] = in->r1 ? in->r1[c] : 0.0;
    b->v1[c] = in->v1 ? in->v1[c] : 0.0;
    b->ra[c] = 0.5 * (r0 + b->r1[c]);
    b->va[c] = 0.5 * (v0 + b->v1[c]);
  }
  /* mean of q over the step from the integrated equations: Kt q_mean = g_mean - dq'/h - Ct dq/h
   * (exact for the linear system); the trapezoid where Kt is singular */
  for (size_t k = 0; k < nq; k++) {
    dq[k] = (x1[k] - b->q[k]) / h;
    s[k] = 0.5 * (b->g0[k] + b->g1[k]) - (x1[nq + k] - b->qd[k]) / h;
  }
  if (na6) {
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)nq, -1.0, b->Ct, (int)nq, dq, 1, 1.0, s,
                1);
    if (b->Kt_ok)
      cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)na6, (int)nq, 1.0, b->W, (int)nq, s, 1, 0.0, uq,
                  1);
    else {
      for (size_t k = 0; k < nq; k++)
        s[k] = 0.5 * (b->q[k] + x1[k]);
      fb_body_at_attach(b, s, uq);
    }
    fb_body_at_attach(b, dq, uv);
    fb_body_wrench(b, b->ra, b->va, uq, uv, b->wrench_mean);
  }
  memcpy(b->q, x1, nq * sizeof *b->q);
  memcpy(b->qd, x1 + nq, nq * sizeof *b->qd);
  b->t = t1;
  fb_body_outputs(b, b->r1, b->v1, b->g1);
}

fbStatus fb_modal_body_check_finite(const fbModalBody *b, const double *x, double t, fbError *err) {
  for (size_t i = 0; i < 2 * b->nq; i++)
    if (!isfinite(x[i])) {
      size_t k = i % b->nq;
      return fb_error_set(err, FB_ERR_NUMERIC,
                          "modal body: mode %zu (%.6g Hz) %s non-finite at t = %.9g s",
                          b->mode[k] + 1, b->freq_hz[k], i < b->nq ? "q" : "q'", t);
    }
  return FB_OK;
}

size_t fb_modal_body_state_size(const fbModalBody *b) { return 1 + 3 * b->nq + 12 * b->natt; }

void fb_modal_body_state_get(const fbModalBody *b, double *x) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  x[0] = b->t;
  memcpy(x + 1, b->q, nq * sizeof *x);
  memcpy(x + 1 + nq, b->qd, nq * sizeof *x);
  memcpy(x + 1 + 2 * nq, b->qdd, nq * sizeof *x);
  memcpy(x + 1 + 3 * nq, b->wrench, na6 * sizeof *x);
  memcpy(x + 1 + 3 * nq + na6, b->wrench_mean, na6 * sizeof *x);
}

fbStatus fb_modal_body_state_set(fbModalBody *b, const double *x, fbError *err) {
  size_t n = fb_modal_body_state_size(b), nq = b->nq, na6 = 6 * b->natt;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(x[i]))
      return fb_error_set(err, FB_ERR_INPUT,
                          "modal body state: expected finite values, found "
                          "%g at %zu",
                          x[i], i);
  b->t = x[0];
  memcpy(b->q, x + 1, nq * sizeof *x);
  memcpy(b->qd, x + 1 + nq, nq * sizeof *x);
  memcpy(b->qdd, x + 1 + 2 * nq, nq * sizeof *x);
  memcpy(b->wrench, x + 1 + 3 * nq, na6 * sizeof *x);
  memcpy(b->wrench_mean, x + 1 + 3 * nq + na6, na6 * sizeof *x);
  b->restart = 1;
  return FB_OK;
}

fbStatus fb_modal_body_set(fbModalBody *b, double t, const double *q, const double *qdot,
                           const double *r, const double *v, const double *load, fbError *err) {
  size_t nq = b->nq;
  for (size_t k = 0; k < nq; k++)
    if (!isfinite(q ? q[k] : 0.0) || !isfinite(qdot ? qdot[k] : 0.0) || !isfinite(t))
      return fb_error_set(err, FB_ERR_INPUT, "modal body: expected finite t, q and q' (mode %zu)",
                          b->mode[k] + 1);
  for (size_t k = 0; k < nq; k++) {
    b->q[k] = q ? q[k] : 0.0;
    b->qd[k] = qdot ? qdot[k] : 0.0;
  }
  b->t = t;
  fb_modal_body_force(b, r, v, load, b->g1);
  fb_body_outputs(b, r, v, b->g1);
  memcpy(b->wrench_mean, b->wrench, 6 * b->natt * sizeof(double));
  b->restart = 1;
  return FB_OK;
}

fbStatus fb_modal_body_static(fbModalBody *b, const double *r, const double *load, fbError *err) {
  if (!b->Kt_ok)
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "modal body static solve: the modal stiffness is singular (rigid modes "
                        "not held by the attachments)");
  double *x = b->x1;
  fb_modal_body_force(b, r, NULL, load, x);
  if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)b->nq, 1, b->Kt_lu, (lapack_int)b->nq,
                     b->Kt_piv, x, (lapack_int)b->nq))
    return fb_error_set(err, FB_ERR_NUMERIC, "modal body static solve: LAPACK dgetrs failed");
  fbStatus s = fb_modal_body_check_finite(b, x, b->t, err);
  if (s) return s;
  return fb_modal_body_set(b, b->t, x, NULL, r, NULL, load, err);
}

void fb_modal_body_motion(const fbModalBody *b, double *disp, double *vel, double *acc) {
  const double *src[3] = {b->q, b->qd, b->qdd};
  double *dst[3] = {disp, vel, acc};
  for (int i = 0; i < 3; i++)
    if (dst[i] && b->npt)
      cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(6 * b->npt), (int)b->nq, 1.0, b->phi,
                  (int)b->nq, src[i], 1, 0.0, dst[i], 1);
}

fbStatus fb_modal_body_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                            fbError *err) {
  static const fbModalBodyInput none = {0};
  if (!in) in = &none;
  if (!(isfinite(t) && isfinite(h) && h > 0.0))
    return fb_error_set(err, FB_ERR_INPUT,
                        "modal body step: expected finite t and h > 0, found "
                        "t = %g s, h = %g s",
                        t, h);
  fb_modal_body_force(b, in->r0, in->v0, in->load0, b->g0);
  fb_modal_body_force(b, in->r1, in->v1, in->load1, b->g1);
  for (size_t k = 0; k < b->nq; k++)
    if (!isfinite(b->g0[k]) || !isfinite(b->g1[k]))
      return fb_error_set(err, FB_ERR_INPUT,
                          "modal body step at t = %.9g s: expected finite inputs, found a "
                          "non-finite modal force on mode %zu",
                          t, b->mode[k] + 1);
  if (b->method == FB_MODAL_BODY_CVODE) return fb_modal_body_cvode_step(b, t, h, in, err);
  return fb_modal_body_exact_step(b, t, h, in, err);
}
