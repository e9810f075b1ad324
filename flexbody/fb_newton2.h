/* CVODE's Newton systems of a second-order system, x = [q; q'] (n each) with Jacobian
 * J = [0 I; -A -B]: (I - gamma J) x = b solved through the structure, S x2 = b2 - gamma A b1
 * with S = I + gamma B + gamma^2 A, then x1 = b1 + gamma x2 (an LU of n unknowns instead of
 * 2 n, refactored when CVODE's gamma changes). Used by the 1-D beam's modal response and the
 * modal body's CVODE method; each system makes S and the right-hand side in its own
 * arithmetic. */
#ifndef FLEXBODY_FB_NEWTON2_H
#define FLEXBODY_FB_NEWTON2_H

#include <stddef.h>
#include <sundials/sundials_linearsolver.h>

/* The system: its size and how S and the right-hand side are made. */
typedef struct fbNewton2Sys {
  size_t n;   /* unknowns of q [-] */
  void *user; /* the system's data, passed to fill and rhs */
  /* S = I + gamma B + gamma^2 A into S (n x n; row-major for the plain LU, column-major for
     LAPACK's) */
  void (*fill)(void *user, double gamma, double *S);
  /* w = b2 - gamma A b1 from b = [b1; b2] (2 n) into w (n) */
  void (*rhs)(void *user, double gamma, const double *b, double *w);
  int lapack; /* 1: LAPACK's LU (dgetrf, dgetrs); 0: fb_lu_factor (the same bits on every CPU) */
} fbNewton2Sys;

/* A matrix-embedded linear solver for CVODE memory cvode_mem (its current gamma read at each
 * setup and solve); NULL when out of memory. SUNLinSolFree frees it. */
SUNLinearSolver fb_newton2_new(SUNContext ctx, void *cvode_mem, const fbNewton2Sys *sys);

#endif
