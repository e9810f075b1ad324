/* The CVODE method: BDF on x = [q, q'], x' = A x + E g(t), g linear over each step. The
 * Jacobian A = [0 I; -Kt -Ct] is constant: the Newton systems (I - gamma A) x = b are solved
 * through their second-order structure, (I + gamma Ct + gamma^2 Kt) x2 = b2 - gamma Kt b1,
 * x1 = b1 + gamma x2 (a LAPACK LU of nq unknowns instead of 2 nq, refactored when CVODE's gamma
 * changes; fb_newton2.c, shared with flexbody/beam/beam_forced.c). One integration runs across
 * steps (each step ends at a stop time); it restarts where the state was set or the step does not
 * begin where the last one ended. Tolerances: rtol, atol on q and atol sqrt(Kt_ii) on q'. */
#include <cblas.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_linearsolver.h>

#include "dyn_internal.h"
#include "fb_newton2.h"

struct fbModalBodyCvode {
  const fbModalBody *b; /* the body (its matrices and step forces g0, g1) */
  SUNContext ctx;
  N_Vector y, atol;
  SUNLinearSolver LS;
  void *mem;
  double t0, h;  /* the current step, for g(t) */
  double *g;     /* g(t) (nq) */
  char msg[512]; /* last CVODE error message */
};

static int fb_cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  fbModalBodyCvode *cv = user;
  const fbModalBody *b = cv->b;
  size_t nq = b->nq;
  const double *x = N_VGetArrayPointer(y);
  double *xd = N_VGetArrayPointer(ydot), a = (t - cv->t0) / cv->h;
  for (size_t k = 0; k < nq; k++)
    cv->g[k] = b->g0[k] + a * (b->g1[k] - b->g0[k]);
  memcpy(xd, x + nq, nq * sizeof *xd);
  fb_modal_body_accel(b, x, x + nq, cv->g, xd + nq);
  return 0;
}

/* The Newton systems through the second-order structure (fb_newton2.h), LAPACK's LU:
 * S = I + gamma Ct + gamma^2 Kt (symmetric: its row-major array is the column-major one). */
static void fb_cv_fill(void *user, double g, double *S) {
  const fbModalBody *b = user;
  size_t nq = b->nq;
  for (size_t i = 0; i < nq * nq; i++)
    S[i] = g * b->Ct[i] + g * g * b->Kt[i];
  for (size_t i = 0; i < nq; i++)
    S[i * nq + i] += 1.0;
}

/* w = b2 - gamma Kt b1. */
static void fb_cv_rhs_newton(void *user, double g, const double *bb, double *w) {
  const fbModalBody *b = user;
  size_t nq = b->nq;
  memcpy(w, bb + nq, nq * sizeof *w);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)nq, -g, b->Kt, (int)nq, bb, 1, 1.0, w, 1);
}

static void fb_cv_errh(int code, const char *module, const char *fn, char *msg, void *user) {
  fbModalBodyCvode *cv = user;
  snprintf(cv->msg, sizeof cv->msg, "%s %s (%d): %s", module, fn, code, msg);
}

void fb_modal_body_cvode_free(fbModalBodyCvode *cv) {
  if (!cv) return;
  if (cv->mem) CVodeFree(&cv->mem);
  if (cv->LS) SUNLinSolFree(cv->LS);
  if (cv->y) N_VDestroy(cv->y);
  if (cv->atol) N_VDestroy(cv->atol);
  if (cv->ctx) SUNContext_Free(&cv->ctx);
  free(cv->g);
  free(cv);
}

fbStatus fb_modal_body_cvode_make(fbModalBody *b, fbError *err) {
  fbModalBodyCvode *cv = fb_calloc(1, sizeof *cv, err);
  if (!cv) return FB_ERR_NOMEM;
  b->cv = cv;
  cv->b = b;
  cv->h = 1.0;
  sunindextype n = (sunindextype)(2 * b->nq);
  if (SUNContext_Create(NULL, &cv->ctx))
    return fb_error_set(err, FB_ERR_SOLVER, "modal body: SUNContext_Create failed");
  cv->g = fb_calloc(b->nq, sizeof *cv->g, err);
  cv->y = N_VNew_Serial(n, cv->ctx);
  cv->atol = N_VNew_Serial(n, cv->ctx);
  cv->mem = CVodeCreate(CV_BDF, cv->ctx);
  if (!cv->g || !cv->y || !cv->atol || !cv->mem)
    return fb_error_set(err, FB_ERR_NOMEM, "modal body: CVODE allocation failed");
  const fbNewton2Sys sys = {b->nq, b, fb_cv_fill, fb_cv_rhs_newton, 1};
  cv->LS = fb_newton2_new(cv->ctx, cv->mem, &sys);
  N_VConst(0.0, cv->y);
  double *at = N_VGetArrayPointer(cv->atol);
  for (size_t k = 0; k < b->nq; k++) {
    double kk = b->Kt[k * b->nq + k];
    at[k] = b->atol;
    at[b->nq + k] = kk > 0.0 ? b->atol * sqrt(kk) : b->atol;
  }
  int f = CVodeSetErrHandlerFn(cv->mem, fb_cv_errh, cv);
  f = f || CVodeInit(cv->mem, fb_cv_rhs, 0.0, cv->y);
  f = f || CVodeSVtolerances(cv->mem, b->rtol, cv->atol);
  f = f || CVodeSetUserData(cv->mem, cv);
  f = f || !cv->LS || CVodeSetLinearSolver(cv->mem, cv->LS, NULL);
  f = f || CVodeSetMaxNumSteps(cv->mem, 1000000L);
  if (f) return fb_error_set(err, FB_ERR_SOLVER, "modal body: CVODE setup failed: %s", cv->msg);
  return FB_OK;
}

fbStatus fb_modal_body_cvode_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                  fbError *err) {
  fbModalBodyCvode *cv = b->cv;
  size_t nq = b->nq;
  double *y = N_VGetArrayPointer(cv->y);
  if (b->restart || fabs(t - b->t) > 1e-12 * fmax(1.0, fabs(t))) {
    memcpy(y, b->q, nq * sizeof *y);
    memcpy(y + nq, b->qd, nq * sizeof *y);
    if (CVodeReInit(cv->mem, t, cv->y))
      return fb_error_set(err, FB_ERR_SOLVER, "modal body: CVodeReInit failed at t = %.9g s: %s", t,
                          cv->msg);
    b->restart = 0;
  }
  cv->t0 = t;
  cv->h = h;
  double tret = t;
  if (CVodeSetStopTime(cv->mem, t + h))
    return fb_error_set(err, FB_ERR_SOLVER, "modal body: CVodeSetStopTime failed at t = %.9g s", t);
  int flag = CVode(cv->mem, t + h, cv->y, &tret, CV_NORMAL);
  if (flag < 0) {
    b->restart = 1;
    return fb_error_set(err, FB_ERR_SOLVER, "modal body: CVODE failed at t = %.9g s: %s", tret,
                        cv->msg);
  }
  fbStatus s = fb_modal_body_check_finite(b, y, t + h, err);
  if (s) {
    b->restart = 1;
    return s;
  }
  memcpy(b->x1, y, 2 * nq * sizeof *y);
  fb_modal_body_commit(b, t + h, h, b->x1, in);
  return FB_OK;
}

long fb_modal_body_cvode_nsteps(const fbModalBodyCvode *cv) {
  long n = 0;
  if (CVodeGetNumSteps(cv->mem, &n)) return -1;
  return n;
}
