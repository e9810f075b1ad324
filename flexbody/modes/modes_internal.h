/* Internal pieces shared by the free-free and Craig-Bampton mode solvers. Not installed. */
#ifndef FLEXBODY_MODES_INTERNAL_H
#define FLEXBODY_MODES_INTERNAL_H

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "flexbody/modes.h"

/* Relative residual ||K x - lambda M x|| / (||K x|| + (|lambda| + s) ||M x||) a mode of the
 * sparse solver must meet (modes_solve_sparse.c). The eigenvalue is the Rayleigh quotient, in
 * error by the order of the residual squared (1e-12 at the limit); the solver's own test
 * (1e-12 on the inverted problem) leaves 1e-13 on the test decks and 1.6e-8 on a 10^6-DOF
 * shell cylinder; a broken mode (a massless direction left in it) shows 1e-3. */
#define FB_SPARSE_RESIDUAL 1e-6

/* Build the modal model from m eigenpairs (lambda, X n x m row-major, nrigid first). */
fbStatus fb_modes_pack(const fbFeModel *fe, const fbModesOptions *o, const double *lambda,
                       const double *X, size_t m, size_t nrigid, const char *method, fbModal **out,
                       fbError *err);
/* Orthogonality residuals of X (n x m row-major, the first out->nrigid rigid) against the
 * model's M and K: out->ortho_mass, ortho_stiff and rigid_coupling (NaN when constrained). */
void fb_modes_ortho(const fbFeModel *fe, const double *X, size_t m, const double *lambda,
                    fbModal *out, fbError *err);
/* Count rigid modes below o->rigid_tol_hz; an error unless 6 (free-free) or 0. */
fbStatus fb_modes_rigid_count(const double *lambda, size_t m, const fbModesOptions *o,
                              size_t *nrigid, fbError *err);

/* The dense solver (LAPACKE_dsygvx), used for small models and as the Krylov fallback. */
fbStatus fb_eig_lowest_dense(const double *K, const double *M, size_t n, size_t nwant, double shift,
                             double *lambda, double *X, fbError *err);
/* Krylov (shift-invert block) solver for a few of the lowest modes of a large model; sets
 * *converged to 0 (and returns FB_OK) when it cannot meet its residual check. */
fbStatus fb_eig_lowest_krylov(const double *K, const double *M, size_t n, size_t nwant,
                              double shift, double *lambda, double *X, int *converged,
                              fbError *err);

/* Sparse eigen solver (modes_sparse.c): nwant elastic eigenpairs of K x = lambda M x nearest
 * above -shift into lambda[nrigid..] and columns nrigid.. of X (n x (nrigid + nwant),
 * row-major), M-orthogonal to the nrigid deflation vectors R (n x nrigid, row-major). */
fbStatus fb_eig_sparse(const fbFeModel *fe, size_t nwant, double shift, const double *R,
                       size_t nrigid, double *lambda, double *X, fbError *err);
/* Time of one factorisation of K + shift M [s] as the sparse solver makes it (benchmark,
 * modes_sparse.c, one process); MUMPS: its entries and the fill-reducing ordering it used
 * (INFOG(7)); CHOLMOD: entries 0, ordering -1. */
fbStatus fb_eig_sparse_factor(const fbFeModel *fe, double shift, double *seconds, double *entries,
                              int *ordering, fbError *err);
/* A sparse LDL^T factor of K - sigma M (MUMPS through PETSc, on every MPI rank), for the
 * residual modes: its inertia (the Sturm count) and solves. */
typedef struct fbSpFactor fbSpFactor;
/* Factor K - sigma M into *f; nneg (may be NULL): its negative pivots, the eigenvalues of
 * K x = lambda M x below sigma. */
fbStatus fb_sp_factor_new(const fbFeModel *fe, double sigma, fbSpFactor **f, size_t *nneg,
                          fbError *err);
/* x (n) <- (K - sigma M)^-1 b (n); x may be b. */
fbStatus fb_sp_factor_solve(const fbSpFactor *f, const double *b, double *x, fbError *err);
void fb_sp_factor_free(fbSpFactor *f);
/* The sparse path of fb_modes_solve (modes_solve_sparse.c). */
fbStatus fb_modes_solve_sparse(const fbFeModel *fe, const fbModesOptions *o, fbModal **out,
                               fbError *err);

/* Text files of modes (modal file, punch): the next blank-separated token of line s at or
 * after *pos: *start its first character, *pos moved past it; returns its length (0 at the
 * end of the line). */
static inline size_t fb_text_token(const char *s, size_t *pos, size_t *start) {
  while (s[*pos] == ' ' || s[*pos] == '\t')
    ++*pos;
  *start = *pos;
  while (s[*pos] && !strchr(" \t\r\n", s[*pos]))
    ++*pos;
  return *pos - *start;
}

#endif
