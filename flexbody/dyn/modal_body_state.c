/* The modal body's data: modal force, accelerations, attachment wrenches, the state as a flat
 * array, the static solve, point motions and the step (dispatched to the integrator). */
#include <cblas.h>
#include <math.h>
#include <stdint.h>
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
  if (load && b->npt && !b->nlpt)
    cblas_dgemv(CblasRowMajor, CblasTrans, (int)(6 * b->npt), (int)nq, 1.0, b->phi, (int)nq, load,
                1, 1.0, g, 1);
  for (size_t i = 0; load && i < b->nlpt; i++) {
    size_t p = b->lpt[i];
    cblas_dgemv(CblasRowMajor, CblasTrans, 6, (int)nq, 1.0, b->phi + 6 * p * nq, (int)nq,
                load + 6 * p, 1, 1.0, g, 1);
  }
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

/* End wrench from the current state and inputs r, v. */
static void fb_body_end_wrench(fbModalBody *b, const double *r, const double *v) {
  double *uq = b->tmp, *uv = uq + 6 * b->natt;
  if (!b->natt) return;
  fb_body_at_attach(b, b->q, uq);
  fb_body_at_attach(b, b->qd, uv);
  fb_body_wrench(b, r, v, uq, uv, b->wrench);
}

/* End wrench and accelerations from the current state, inputs r, v and modal force g. */
static void fb_body_outputs(fbModalBody *b, const double *r, const double *v, const double *g) {
  fb_modal_body_accel(b, b->q, b->qd, g, b->qdd);
  fb_body_end_wrench(b, r, v);
}

/* The mean wrench over a step from qo, q'o to x1 = [q, q'] with the step's modal forces g0,
 * g1 and the inputs' means ra, va. */
static void fb_body_mean(fbModalBody *b, const double *qo, const double *qdo, const double *x1,
                         double h) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  double *s = b->tmp + 12 * b->npt, *dq = s + nq, *uq = b->tmp, *uv = uq + na6;
  /* mean of q over the step from the integrated equations: Kt q_mean = g_mean - dq'/h - Ct dq/h
   * (exact for the linear system); the trapezoid where Kt is singular */
  for (size_t k = 0; k < nq; k++) {
    dq[k] = (x1[k] - qo[k]) / h;
    s[k] = 0.5 * (b->g0[k] + b->g1[k]) - (x1[nq + k] - qdo[k]) / h;
  }
  if (na6) {
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)nq, -1.0, b->Ct, (int)nq, dq, 1, 1.0, s,
                1);
    if (b->Kt_ok)
      cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)na6, (int)nq, 1.0, b->W, (int)nq, s, 1, 0.0, uq,
                  1);
    else {
      for (size_t k = 0; k < nq; k++)
        s[k] = 0.5 * (qo[k] + x1[k]);
      fb_body_at_attach(b, s, uq);
    }
    fb_body_at_attach(b, dq, uv);
    fb_body_wrench(b, b->ra, b->va, uq, uv, b->wrench_mean);
  }
}

/* The inputs' means over the step into ra, va; the end inputs into r1, v1. */
static void fb_body_inputs(fbModalBody *b, const double *r0, const double *v0, const double *r1,
                           const double *v1) {
  for (size_t c = 0; c < 6 * b->natt; c++) {
    b->r1[c] = r1 ? r1[c] : 0.0;
    b->v1[c] = v1 ? v1[c] : 0.0;
    b->ra[c] = 0.5 * ((r0 ? r0[c] : 0.0) + b->r1[c]);
    b->va[c] = 0.5 * ((v0 ? v0[c] : 0.0) + b->v1[c]);
  }
}

void fb_modal_body_commit(fbModalBody *b, double t1, double h, const double *x1,
                          const fbModalBodyInput *in) {
  size_t nq = b->nq;
  fb_body_inputs(b, in->r0, in->v0, in->r1, in->v1);
  fb_body_mean(b, b->q, b->qd, x1, h);
  b->stale = 0;
  memcpy(b->q, x1, nq * sizeof *b->q);
  memcpy(b->qd, x1 + nq, nq * sizeof *b->qd);
  b->t = t1;
  fb_body_outputs(b, b->r1, b->v1, b->g1);
}

void fb_modal_body_fresh(const fbModalBody *cb, int want) {
  fbModalBody *b = (fbModalBody *)cb; /* the outputs are a cache of the state */
  if (want && (b->stale & FB_STALE_X)) {
    fb_modal_body_blocks_x(b, 0);
    b->stale &= ~FB_STALE_X;
  }
  if ((want & FB_STALE_MEAN) && (b->stale & FB_STALE_X0)) {
    fb_modal_body_blocks_x(b, 1);
    b->stale &= ~FB_STALE_X0;
  }
  int stale = b->stale & want;
  if (!stale) return;
  b->stale &= ~stale;
  const double *l0 = fb_modal_body_load0(b), *l1 = fb_modal_body_load1(b);
  if (stale & (FB_STALE_QDD | FB_STALE_MEAN)) fb_modal_body_force(b, b->r1, b->v1, l1, b->g1);
  if (stale & FB_STALE_MEAN) {
    double *x = b->x1; /* [q, q'] now, the end of the last step */
    memcpy(x, b->q, b->nq * sizeof *x);
    memcpy(x + b->nq, b->qd, b->nq * sizeof *x);
    fb_modal_body_force(b, b->r0s, b->v0s, l0, b->g0);
    fb_body_inputs(b, b->r0s, b->v0s, b->r1, b->v1);
    fb_body_mean(b, b->q0, b->qd0, x, b->h_last);
  }
  if ((stale & FB_STALE_QDD) && !fb_modal_body_blocks_qdd(b, b->qdd))
    fb_modal_body_accel(b, b->q, b->qd, b->g1, b->qdd);
  if (stale & FB_STALE_END) fb_body_end_wrench(b, b->r1, b->v1);
}

fbStatus fb_modal_body_exact_step_lean(fbModalBody *b, double t, double h,
                                       const fbModalBodyInput *in, fbError *err) {
  size_t nq = b->nq, na6 = 6 * b->natt, n = 2 * nq + 4 * na6;
  const double *src[4] = {in->r0, in->v0, in->r1, in->v1};
  double *xh = b->xh;
  memcpy(xh, b->q, nq * sizeof *xh);
  memcpy(xh + nq, b->qd, nq * sizeof *xh);
  for (int i = 0; i < 4; i++)
    for (size_t c = 0; c < na6; c++) {
      double u = src[i] ? src[i][c] : 0.0;
      if (!isfinite(u))
        return fb_error_set(err, FB_ERR_INPUT,
                            "modal body step at t = %.9g s: expected finite inputs, found a "
                            "non-finite input of attachment %zu",
                            t, c / 6);
      xh[2 * nq + (size_t)i * na6 + c] = u;
    }
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(2 * nq), (int)n, 1.0, b->H, (int)n, xh, 1, 0.0,
              b->x1, 1);
  fbStatus s = fb_modal_body_check_finite(b, b->x1, t + h, err);
  if (s) return s;
  memcpy(b->q0, b->q, nq * sizeof *b->q0); /* the last step's outputs, if unread, are dropped */
  memcpy(b->qd0, b->qd, nq * sizeof *b->qd0);
  memcpy(b->q, b->x1, nq * sizeof *b->q);
  memcpy(b->qd, b->x1 + nq, nq * sizeof *b->qd);
  memcpy(b->r0s, xh + 2 * nq, na6 * sizeof *xh);
  memcpy(b->v0s, xh + 2 * nq + na6, na6 * sizeof *xh);
  memcpy(b->r1, xh + 2 * nq + 2 * na6, na6 * sizeof *xh);
  memcpy(b->v1, xh + 2 * nq + 3 * na6, na6 * sizeof *xh);
  b->t = t + h, b->h_last = h, b->stale = FB_STALE_ALL;
  return FB_OK;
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

/* The state: t, q, q', q'', the wrenches; with the block step also the step of xi (0: none)
 * and [xi, u1]. */
size_t fb_modal_body_state_size(const fbModalBody *b) {
  return 1 + 3 * b->nq + 12 * b->natt + (b->blk ? 1 + b->blk->ns + b->blk->m : 0);
}

void fb_modal_body_state_get(const fbModalBody *b, double *x) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  fb_modal_body_fresh(b, FB_STALE_ALL | FB_STALE_X | FB_STALE_X0);
  x[0] = b->t;
  memcpy(x + 1, b->q, nq * sizeof *x);
  memcpy(x + 1 + nq, b->qd, nq * sizeof *x);
  memcpy(x + 1 + 2 * nq, b->qdd, nq * sizeof *x);
  memcpy(x + 1 + 3 * nq, b->wrench, na6 * sizeof *x);
  memcpy(x + 1 + 3 * nq + na6, b->wrench_mean, na6 * sizeof *x);
  if (!b->blk) return;
  x[1 + 3 * nq + 2 * na6] = b->blk->xh;
  memcpy(x + 2 + 3 * nq + 2 * na6, b->blk->xu, (b->blk->ns + b->blk->m) * sizeof *x);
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
  b->restart = 1, b->stale = 0;
  if (b->blk) { /* xi's matrices, so the attachments' motion is the step's own */
    b->blk->xh = x[1 + 3 * nq + 2 * na6];
    memcpy(b->blk->xu, x + 2 + 3 * nq + 2 * na6, (b->blk->ns + b->blk->m) * sizeof *x);
    b->blk->pts = 0;
    if (b->blk->xh < 0.0 || (b->blk->xh != b->blk->h && b->blk->xh > 0.0 &&
                             fb_modal_body_blocks_prepare(b, b->blk->xh, err)))
      b->blk->xh = 0.0;
  }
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
  b->restart = 1, b->stale = 0;
  if (b->blk) b->blk->xh = 0.0; /* xi from q, q' at the next step */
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
  fb_modal_body_fresh(b, FB_STALE_X | (acc ? FB_STALE_QDD : 0));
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
  int loads = in->load0 || in->load1;
  if (b->blk && (!loads || b->nlpt)) return fb_modal_body_blocks_step(b, t, h, in, err);
  if (b->on_demand && b->method == FB_MODAL_BODY_EXACT && !loads) {
    fbStatus s = h != b->h_exact ? fb_modal_body_exact_prepare(b, h, err) : FB_OK;
    return s ? s : fb_modal_body_exact_step_lean(b, t, h, in, err);
  }
  fb_modal_body_fresh(b, FB_STALE_X); /* the regular step from q, q' */
  if (b->blk) b->blk->xh = 0.0;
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

/* The active DOFs' entries of y (nact, in order) into x (6 natt), zeros elsewhere. */
static void fb_body_scatter(const fbModalBody *b, const double *y, double *x) {
  if (b->nact == 6 * b->natt) {
    memcpy(x, y, b->nact * sizeof *x);
    return;
  }
  for (size_t c = 0; c < 6 * b->natt; c++)
    x[c] = b->act_of[c] == SIZE_MAX ? 0.0 : y[b->act_of[c]];
}

void fb_modal_body_attach_motion(const fbModalBody *b, double *disp, double *vel) {
  size_t na6 = 6 * b->natt, na = b->nact;
  if (b->blk && b->blk->xh != 0.0) { /* the block step's own, Y [xi, u1] */
    if (!(b->stale & FB_STALE_X)) fb_modal_body_blocks_y(b, b->blk->y); /* after a restore */
    if (disp) fb_body_scatter(b, b->blk->y, disp);
    if (vel) fb_body_scatter(b, b->blk->y + na, vel);
    return;
  }
  if (disp && na6)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)na6, (int)b->nq, 1.0, b->phi, (int)b->nq, b->q, 1,
                0.0, disp, 1);
  if (vel && na6)
    cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)na6, (int)b->nq, 1.0, b->phi, (int)b->nq, b->qd,
                1, 0.0, vel, 1);
  for (size_t c = 0; na < na6 && c < na6; c++) /* the DOFs not followed */
    if (b->act_of[c] == SIZE_MAX) {
      if (disp) disp[c] = 0.0;
      if (vel) vel[c] = 0.0;
    }
}

void fb_modal_body_point_motion(const fbModalBody *b, size_t p, double *disp, double *vel,
                                double *acc) {
  if (p >= b->npt) return;
  const fbModalBodyBlocks *k = b->blk;
  if (k && k->xh != 0.0) { /* Y [xi, u1], as the attachments' */
    size_t na = b->nact, n3 = 3 * b->nout, o = 3 * (p - b->natt);
    if (p < b->natt) {
      fb_modal_body_attach_motion(b, NULL, NULL);
      for (size_t d = 0; d < 3; d++) { /* the active DOFs' rows, zero where not followed */
        size_t j = b->act_of[6 * p + d];
        if (disp) disp[d] = j == SIZE_MAX ? 0.0 : k->y[j];
        if (vel) vel[d] = j == SIZE_MAX ? 0.0 : k->y[na + j];
      }
    } else {
      fb_modal_body_blocks_points(b);
      if (disp) memcpy(disp, k->y + 2 * na + o, 3 * sizeof *disp);
      if (vel) memcpy(vel, k->y + 2 * na + n3 + o, 3 * sizeof *vel);
    }
    disp = vel = NULL;
  }
  fb_modal_body_fresh(b, (disp || vel ? FB_STALE_X : 0) | (acc ? FB_STALE_QDD : 0));
  const double *src[3] = {b->q, b->qd, b->qdd};
  double *dst[3] = {disp, vel, acc};
  for (int i = 0; i < 3; i++)
    if (dst[i])
      cblas_dgemv(CblasRowMajor, CblasNoTrans, 3, (int)b->nq, 1.0, b->phi + 6 * p * b->nq,
                  (int)b->nq, src[i], 1, 0.0, dst[i], 1);
}

int fb_modal_body_step_blocks(const fbModalBody *b, size_t *nblock, double *cond, double *resid) {
  if (nblock) *nblock = b->blk ? b->blk->nblk : 0;
  if (cond) *cond = b->blk_cond;
  if (resid) *resid = b->blk_resid;
  return b->blk != NULL;
}
