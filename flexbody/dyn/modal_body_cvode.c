/* The CVODE method: BDF on x = [q, q'], x' = A x + E g(t), g linear over each step. The
 * Jacobian A = [0 I; -Kt -Ct] is constant: the Newton systems (I - gamma A) x = b are solved
 * through their second-order structure, (I + gamma Ct + gamma^2 Kt) x2 = b2 - gamma Kt b1,
 * x1 = b1 + gamma x2 (a LAPACK LU of nq unknowns instead of 2 nq, refactored when CVODE's gamma
 * changes), as flexbody/beam/beam_forced.c does. One integration runs across steps
 * (each step ends at a stop time); it restarts where the state was set or the step does not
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

struct fbModalBodyCvode {
  const fbModalBody *b; /* the body (its matrices and step forces g0, g1) */
  SUNContext ctx;
  N_Vector y, atol;
  SUNLinearSolver LS;
  void *mem;
  double t0, h;    /* the current step, for g(t) */
  double *g;       /* g(t) (nq) */
  double gamma;    /* gamma of the factorisation (0: none) */
  double *S;       /* LU factors of I + gamma Ct + gamma^2 Kt (nq x nq) */
  lapack_int *piv; /* its pivots (nq) */
  double *w;       /* work (nq) */
  char msg[512];   /* last CVODE error message */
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

static SUNLinearSolver_Type fb_cv_ls_type(SUNLinearSolver LS) {
  (void)LS;
  return SUNLINEARSOLVER_MATRIX_EMBEDDED;
}

static int fb_cv_factor(fbModalBodyCvode *cv) {
  const fbModalBody *b = cv->b;
  size_t nq = b->nq;
  double g = 0.0;
  if (CVodeGetCurrentGamma(cv->mem, &g)) return SUNLS_PACKAGE_FAIL_REC;
  if (g == cv->gamma) return SUNLS_SUCCESS;
  fb_lapack_deterministic();
  for (size_t i = 0; i < nq * nq; i++)
    cv->S[i] = g * b->Ct[i] + g * g * b->Kt[i];
  for (size_t i = 0; i < nq; i++)
    cv->S[i * nq + i] += 1.0;
  lapack_int n = (lapack_int)nq;
  lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, cv->S, n, cv->piv);
  cv->gamma = info == 0 ? g : 0.0;
  return info == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

static int fb_cv_ls_setup(SUNLinearSolver LS, SUNMatrix A) {
  (void)A;
  return fb_cv_factor(LS->content);
}

/* Kt and Ct are symmetric: their row-major arrays are the column-major ones LAPACK reads. */
static int fb_cv_ls_solve(SUNLinearSolver LS, SUNMatrix A, N_Vector x, N_Vector bv,
                          sunrealtype tol) {
  (void)A, (void)tol;
  fbModalBodyCvode *cv = LS->content;
  int f = fb_cv_factor(cv);
  if (f) return f;
  const fbModalBody *b = cv->b;
  size_t nq = b->nq;
  const double *bb = N_VGetArrayPointer(bv);
  double *xx = N_VGetArrayPointer(x), g = cv->gamma;
  memcpy(cv->w, bb + nq, nq * sizeof *cv->w);
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)nq, (int)nq, -g, b->Kt, (int)nq, bb, 1, 1.0, cv->w,
              1);
  lapack_int n = (lapack_int)nq;
  /* a failed solve is unrecoverable: CVODE stops and its handler names the call */
  if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', n, 1, cv->S, n, cv->piv, cv->w, n) != 0)
    return SUNLS_PACKAGE_FAIL_UNREC;
  for (size_t i = 0; i < nq; i++) {
    xx[nq + i] = cv->w[i];
    xx[i] = bb[i] + g * cv->w[i];
  }
  return SUNLS_SUCCESS;
}

static int fb_cv_ls_free(SUNLinearSolver LS) {
  if (!LS) return SUNLS_SUCCESS;
  LS->content = NULL; /* owned by fbModalBodyCvode */
  SUNLinSolFreeEmpty(LS);
  return SUNLS_SUCCESS;
}

static SUNLinearSolver fb_cv_ls_new(fbModalBodyCvode *cv) {
  SUNLinearSolver LS = SUNLinSolNewEmpty(cv->ctx);
  if (!LS) return NULL;
  LS->content = cv;
  LS->ops->gettype = fb_cv_ls_type;
  LS->ops->setup = fb_cv_ls_setup;
  LS->ops->solve = fb_cv_ls_solve;
  LS->ops->free = fb_cv_ls_free;
  return LS;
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
  free(cv->S);
  free(cv->piv);
  free(cv->w);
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
  cv->S = fb_calloc(b->nq * b->nq, sizeof *cv->S, err);
  cv->piv = fb_calloc(b->nq, sizeof *cv->piv, err);
  cv->w = fb_calloc(b->nq, sizeof *cv->w, err);
  cv->y = N_VNew_Serial(n, cv->ctx);
  cv->atol = N_VNew_Serial(n, cv->ctx);
  cv->mem = CVodeCreate(CV_BDF, cv->ctx);
  if (!cv->g || !cv->S || !cv->piv || !cv->w || !cv->y || !cv->atol || !cv->mem)
    return fb_error_set(err, FB_ERR_NOMEM, "modal body: CVODE allocation failed");
  cv->LS = fb_cv_ls_new(cv);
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
