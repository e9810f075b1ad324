/* CVODE's Newton systems of a second-order system solved through the structure
 * (fb_newton2.h): S = I + gamma B + gamma^2 A factorised once per gamma, x2 = S^-1 (b2 -
 * gamma A b1), x1 = b1 + gamma x2. */
#include "fb_newton2.h"

#include <cvode/cvode.h>
#include <lapacke.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>

#include "flexbody/fb_base.h"

typedef struct fbNewton2 {
  fbNewton2Sys sys;
  void *cvode;      /* CVODE memory, for the current gamma */
  double gamma;     /* gamma of the factorisation (0: none) */
  double *S;        /* LU factors of S (n x n) */
  int *piv;         /* pivots of the plain LU (n) */
  lapack_int *lpiv; /* pivots of LAPACK's (n) */
  double *w;        /* right-hand side, then x2 (n) */
} fbNewton2;

static SUNLinearSolver_Type fb_newton2_type(SUNLinearSolver LS) {
  (void)LS;
  return SUNLINEARSOLVER_MATRIX_EMBEDDED;
}

static int fb_newton2_factor(fbNewton2 *s) {
  double g = 0.0;
  if (CVodeGetCurrentGamma(s->cvode, &g)) return SUNLS_PACKAGE_FAIL_REC;
  if (g == s->gamma) return SUNLS_SUCCESS;
  s->sys.fill(s->sys.user, g, s->S);
  long info;
  if (s->sys.lapack) {
    fb_lapack_deterministic();
    lapack_int n = (lapack_int)s->sys.n;
    info = (long)LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n, n, s->S, n, s->lpiv);
  } else {
    info = fb_lu_factor(s->sys.n, s->S, s->piv);
  }
  s->gamma = info == 0 ? g : 0.0;
  return info == 0 ? SUNLS_SUCCESS : SUNLS_LUFACT_FAIL;
}

static int fb_newton2_setup(SUNLinearSolver LS, SUNMatrix A) {
  (void)A;
  return fb_newton2_factor(LS->content);
}

static int fb_newton2_solve(SUNLinearSolver LS, SUNMatrix A, N_Vector x, N_Vector b,
                            sunrealtype tol) {
  (void)A, (void)tol;
  fbNewton2 *s = LS->content;
  int f = fb_newton2_factor(s);
  if (f) return f;
  size_t n = s->sys.n;
  const double *bb = N_VGetArrayPointer(b);
  double *xx = N_VGetArrayPointer(x), g = s->gamma;
  s->sys.rhs(s->sys.user, g, bb, s->w);
  if (s->sys.lapack) {
    lapack_int ln = (lapack_int)n;
    /* a failed solve is unrecoverable: CVODE stops and its handler names the call */
    if (LAPACKE_dgetrs_work(LAPACK_COL_MAJOR, 'N', ln, 1, s->S, ln, s->lpiv, s->w, ln) != 0)
      return SUNLS_PACKAGE_FAIL_UNREC;
  } else {
    fb_lu_solve(n, s->S, s->piv, s->w);
  }
  for (size_t i = 0; i < n; i++) {
    xx[n + i] = s->w[i];
    xx[i] = bb[i] + g * s->w[i];
  }
  return SUNLS_SUCCESS;
}

static int fb_newton2_free(SUNLinearSolver LS) {
  if (!LS) return SUNLS_SUCCESS;
  fbNewton2 *s = LS->content;
  if (s) {
    free(s->S);
    free(s->piv);
    free(s->lpiv);
    free(s->w);
    free(s);
  }
  LS->content = NULL;
  SUNLinSolFreeEmpty(LS);
  return SUNLS_SUCCESS;
}

SUNLinearSolver fb_newton2_new(SUNContext ctx, void *cvode_mem, const fbNewton2Sys *sys) {
  SUNLinearSolver LS = SUNLinSolNewEmpty(ctx);
  fbNewton2 *s = calloc(1, sizeof *s);
  if (!LS || !s) {
    free(s);
    if (LS) SUNLinSolFreeEmpty(LS);
    return NULL;
  }
  LS->content = s;
  LS->ops->gettype = fb_newton2_type;
  LS->ops->setup = fb_newton2_setup;
  LS->ops->solve = fb_newton2_solve;
  LS->ops->free = fb_newton2_free;
  s->sys = *sys;
  s->cvode = cvode_mem;
  size_t n = sys->n ? sys->n : 1;
  s->S = calloc(n * n, sizeof *s->S);
  s->w = calloc(n, sizeof *s->w);
  if (sys->lapack)
    s->lpiv = calloc(n, sizeof *s->lpiv);
  else
    s->piv = calloc(n, sizeof *s->piv);
  if (!s->S || !s->w || !(s->lpiv || s->piv)) {
    fb_newton2_free(LS);
    return NULL;
  }
  return LS;
}
