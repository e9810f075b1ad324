/* Normal modes of a large model by SLEPc: Krylov-Schur on the shift-inverted pencil, the shift
 * below the spectrum (K - sigma M positive definite, sigma = -(2 pi shift_hz)^2, as the dense
 * path's B = K + s M), factored by CHOLMOD on one process (supernodal Cholesky, METIS
 * ordering) or MUMPS on several (distributed LDL^T, PORD ordering: Debian's MUMPS has neither
 * METIS nor SCOTCH), MUMPS also where CHOLMOD finds K - sigma M not positive definite; the six
 * rigid-body motions of a free body from the geometry, M-orthonormalised, as the deflation
 * space, so that the elastic modes come out M-orthogonal to them. Runs on one process or under
 * mpirun (rows split over the ranks, every rank gets the whole result). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "modes_internal.h"

#ifndef FB_HAVE_SLEPC
int fb_parallel_rank(void) { return 0; }
int fb_parallel_size(void) { return 1; }
fbStatus fb_eig_sparse(const fbFeModel *fe, size_t nwant, double shift, const double *R,
                       size_t nrigid, double *lambda, double *X, fbError *err) {
  (void)fe, (void)nwant, (void)shift, (void)R, (void)nrigid, (void)lambda, (void)X;
  return fb_error_set(err, FB_ERR_INPUT,
                      "sparse eigen solver: expected a build with SLEPc (FLEXRIDE_WITH_SLEPC), "
                      "found none");
}
fbStatus fb_eig_sparse_factor(const fbFeModel *fe, double shift, double *seconds, double *entries,
                              int *ordering, fbError *err) {
  (void)fe, (void)shift, (void)seconds, (void)entries, (void)ordering;
  return fb_eig_sparse(fe, 0, 0, NULL, 0, NULL, NULL, err);
}
fbStatus fb_sp_factor_new(const fbFeModel *fe, double sigma, fbSpFactor **f, size_t *nneg,
                          fbError *err) {
  (void)sigma, (void)nneg;
  *f = NULL;
  return fb_eig_sparse(fe, 0, 0, NULL, 0, NULL, NULL, err);
}
fbStatus fb_sp_factor_solve(const fbSpFactor *f, const double *b, double *x, fbError *err) {
  (void)f, (void)b, (void)x;
  return fb_error_set(err, FB_ERR_INPUT, "sparse factor: a build without SLEPc");
}
void fb_sp_factor_free(fbSpFactor *f) { (void)f; }
#else
#include <slepceps.h>

static void fb_slepc_finalize(void) { SlepcFinalize(); }

/* The factor package: CHOLMOD alone on one process (unless retry), else MUMPS. */
static MatSolverType fb_factor_package(int retry) {
#ifdef PETSC_HAVE_SUITESPARSE
  if (!retry && fb_parallel_size() == 1) return MATSOLVERCHOLMOD;
#endif
  (void)retry;
  return MATSOLVERMUMPS;
}

/* SLEPc (and PETSc, MPI) started once per process; PETSc errors returned, never printed. */
static fbStatus fb_slepc_init(fbError *err) {
  PetscBool up = PETSC_FALSE;
  SlepcInitialized(&up);
  if (up) return FB_OK;
  PetscOptionsSetValue(NULL, "-no_signal_handler", NULL);
  if (SlepcInitializeNoArguments() != 0)
    return fb_error_set(err, FB_ERR_SOLVER, "sparse eigen solver: SLEPc failed to start");
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  atexit(fb_slepc_finalize);
  return FB_OK;
}

int fb_parallel_rank(void) {
  PetscBool up = PETSC_FALSE;
  SlepcInitialized(&up);
  if (up) {
    PetscMPIInt r = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &r);
    return r;
  }
  static const char *const env[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", NULL};
  for (int k = 0; env[k]; k++) /* launched by mpirun, before the solver started MPI */
    if (getenv(env[k])) return atoi(getenv(env[k]));
  return 0;
}

int fb_parallel_size(void) {
  PetscBool up = PETSC_FALSE;
  SlepcInitialized(&up);
  PetscMPIInt s = 1;
  if (up) MPI_Comm_size(PETSC_COMM_WORLD, &s);
  return s;
}

/* This rank's rows [r0, r0 + nl) of K or M (is_mass) as a PETSc AIJ matrix, symmetric. */
static PetscErrorCode fb_petsc_mat(const fbFeModel *fe, int is_mass, PetscInt r0, PetscInt nl,
                                   Mat *A) {
  const fbFeSparse *S = &fe->S;
  PetscInt N = (PetscInt)fe->n, *ii, *jj;
  PetscScalar *vv;
  size_t b = S->rowptr[r0], nz = S->rowptr[r0 + nl] - b;
  PetscCall(PetscMalloc3(nl + 1, &ii, nz + 1, &jj, nz + 1, &vv));
  for (PetscInt i = 0; i <= nl; i++)
    ii[i] = (PetscInt)(S->rowptr[r0 + i] - b);
  for (size_t p = 0; p < nz; p++)
    jj[p] = S->col[b + p], vv[p] = (is_mass ? S->M : S->K)[b + p];
  PetscCall(MatCreate(PETSC_COMM_WORLD, A));
  PetscCall(MatSetSizes(*A, nl, nl, N, N));
  PetscCall(MatSetType(*A, MATAIJ));
  PetscCall(MatSeqAIJSetPreallocationCSR(*A, ii, jj, vv));
  PetscCall(MatMPIAIJSetPreallocationCSR(*A, ii, jj, vv));
  PetscCall(MatSetOption(*A, MAT_SYMMETRIC, PETSC_TRUE));
  PetscCall(MatSetOption(*A, MAT_SYMMETRY_ETERNAL, PETSC_TRUE));
  PetscCall(PetscFree3(ii, jj, vv));
  return 0;
}

/* The six rigid vectors (R: n x 6 row-major) as distributed vectors. */
static PetscErrorCode fb_petsc_rigid(Mat K, const double *R, size_t nrigid, Vec *V) {
  PetscInt r0, r1;
  for (size_t k = 0; k < nrigid; k++) {
    PetscCall(MatCreateVecs(K, &V[k], NULL));
    PetscCall(VecGetOwnershipRange(V[k], &r0, &r1));
    PetscScalar *a;
    PetscCall(VecGetArray(V[k], &a));
    for (PetscInt i = r0; i < r1; i++)
      a[i - r0] = R[(size_t)i * nrigid + k];
    PetscCall(VecRestoreArray(V[k], &a));
  }
  return 0;
}

/* Krylov-Schur, shift-and-invert at the target, MUMPS Cholesky (LDL^T); options from
 * PETSC_OPTIONS (-eps_*, -mat_mumps_*) on top. */
static PetscErrorCode fb_petsc_eps(EPS eps, Mat K, Mat M, PetscInt nev, double target, Vec *V,
                                   size_t nrigid, MatSolverType pkg) {
  ST st;
  KSP ksp;
  PC pc;
  PetscCall(EPSSetOperators(eps, K, M));
  PetscCall(EPSSetProblemType(eps, EPS_GHEP));
  PetscCall(EPSSetType(eps, EPSKRYLOVSCHUR));
  PetscCall(EPSSetWhichEigenpairs(eps, EPS_TARGET_MAGNITUDE));
  PetscCall(EPSSetTarget(eps, target));
  /* SLEPc's 2 nev basis vectors: 2 nev + 20 solves the 30 modes of a 3e5-DOF shell cylinder
   * with 113 solves instead of 133, no faster there nor at 1e6 DOF, and 0.8 GB more at 1e6 */
  PetscCall(EPSSetDimensions(eps, nev, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(EPSSetTolerances(eps, 1e-12, 500));
  PetscCall(EPSGetST(eps, &st));
  PetscCall(STSetType(st, STSINVERT));
  PetscCall(STSetMatStructure(st, SAME_NONZERO_PATTERN));
  PetscCall(STGetKSP(st, &ksp));
  PetscCall(KSPSetType(ksp, KSPPREONLY));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCCHOLESKY));
  PetscCall(PCFactorSetMatSolverType(pc, pkg));
  if (nrigid) PetscCall(EPSSetDeflationSpace(eps, (PetscInt)nrigid, V));
  PetscCall(EPSSetFromOptions(eps));
  return 0;
}

/* Eigenpair j gathered on every rank into column j of X (n x m row-major). */
static PetscErrorCode fb_petsc_pair(EPS eps, PetscInt j, Vec x, Vec xall, VecScatter sc, size_t n,
                                    size_t m, size_t col, double *lambda, double *X) {
  PetscScalar kr;
  PetscCall(EPSGetEigenpair(eps, j, &kr, NULL, x, NULL));
  PetscCall(VecScatterBegin(sc, x, xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(sc, x, xall, INSERT_VALUES, SCATTER_FORWARD));
  const PetscScalar *a;
  PetscCall(VecGetArrayRead(xall, &a));
  for (size_t i = 0; i < n; i++)
    X[i * m + col] = a[i];
  PetscCall(VecRestoreArrayRead(xall, &a));
  *lambda = kr;
  return 0;
}

typedef struct fbEpsRun {
  Mat K, M;
  EPS eps;
  Vec V[6], x, xall;
  VecScatter sc;
} fbEpsRun;

static PetscErrorCode fb_petsc_solve(const fbFeModel *fe, fbEpsRun *r, size_t nwant, double shift,
                                     const double *R, size_t nrigid, double *lambda, double *X,
                                     PetscInt *nconv, MatSolverType pkg) {
  PetscInt N = (PetscInt)fe->n, nl = PETSC_DECIDE, r0 = 0;
  PetscCall(PetscSplitOwnership(PETSC_COMM_WORLD, &nl, &N));
  PetscCallMPI(MPI_Exscan(&nl, &r0, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  if (fb_parallel_rank() == 0) r0 = 0; /* MPI_Exscan leaves rank 0's undefined */
  PetscCall(fb_petsc_mat(fe, 0, r0, nl, &r->K));
  PetscCall(fb_petsc_mat(fe, 1, r0, nl, &r->M));
  PetscCall(fb_petsc_rigid(r->K, R, nrigid, r->V));
  PetscCall(EPSCreate(PETSC_COMM_WORLD, &r->eps));
  PetscCall(fb_petsc_eps(r->eps, r->K, r->M, (PetscInt)nwant, -shift, r->V, nrigid, pkg));
  PetscCall(EPSSolve(r->eps));
  PetscCall(EPSGetConverged(r->eps, nconv));
  if (*nconv < (PetscInt)nwant) return 0;
  size_t m = nrigid + nwant;
  PetscCall(MatCreateVecs(r->K, &r->x, NULL));
  PetscCall(VecScatterCreateToAll(r->x, &r->sc, &r->xall));
  for (PetscInt j = 0; j < (PetscInt)nwant; j++)
    PetscCall(fb_petsc_pair(r->eps, j, r->x, r->xall, r->sc, fe->n, m, nrigid + (size_t)j,
                            &lambda[nrigid + (size_t)j], X));
  return 0;
}

static void fb_eps_free(fbEpsRun *r) {
  for (int k = 0; k < 6; k++)
    VecDestroy(&r->V[k]);
  VecDestroy(&r->x);
  VecDestroy(&r->xall);
  VecScatterDestroy(&r->sc);
  EPSDestroy(&r->eps);
  MatDestroy(&r->K);
  MatDestroy(&r->M);
}

/* The factor of K + shift M as the solver's ST makes it: time; MUMPS: entries, ordering. */
static PetscErrorCode fb_petsc_factor(const fbFeModel *fe, double shift, double *seconds,
                                      double *entries, int *ordering) {
  PetscInt N = (PetscInt)fe->n, nl = PETSC_DECIDE, r0 = 0;
  PetscCall(PetscSplitOwnership(PETSC_COMM_WORLD, &nl, &N));
  PetscCallMPI(MPI_Exscan(&nl, &r0, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  if (fb_parallel_rank() == 0) r0 = 0;
  Mat K, M, F;
  PetscCall(fb_petsc_mat(fe, 0, r0, nl, &K));
  PetscCall(fb_petsc_mat(fe, 1, r0, nl, &M));
  PetscCall(MatAXPY(K, shift, M, SAME_NONZERO_PATTERN));
  PetscCall(MatSetOption(K, MAT_SPD, PETSC_FALSE));
  PetscLogDouble t0, t1;
  PetscCall(PetscTime(&t0));
  MatSolverType pkg = fb_factor_package(0);
  PetscCall(MatGetFactor(K, pkg, MAT_FACTOR_CHOLESKY, &F));
  PetscCall(MatSetOptionsPrefix(F, "st_"));
  PetscCall(MatSetFromOptions(F));
  MatFactorInfo info;
  PetscCall(MatFactorInfoInitialize(&info));
  PetscCall(MatCholeskyFactorSymbolic(F, K, NULL, &info));
  PetscCall(MatCholeskyFactorNumeric(F, K, &info));
  PetscCall(PetscTime(&t1));
  *seconds = t1 - t0;
  *entries = 0, *ordering = -1; /* CHOLMOD: not reported */
  if (!strcmp(pkg, MATSOLVERMUMPS)) {
    PetscInt ord = 0, e1 = 0;
    PetscCall(MatMumpsGetInfog(F, 7, &ord));
    PetscCall(MatMumpsGetInfog(F, 29, &e1)); /* entries in the factors (negative: millions) */
    *entries = e1 < 0 ? -1e6 * (double)e1 : (double)e1;
    *ordering = (int)ord;
  }
  PetscCall(MatDestroy(&F));
  PetscCall(MatDestroy(&K));
  PetscCall(MatDestroy(&M));
  return 0;
}

fbStatus fb_eig_sparse_factor(const fbFeModel *fe, double shift, double *seconds, double *entries,
                              int *ordering, fbError *err) {
  fbStatus st = fb_slepc_init(err);
  if (st == FB_OK && fb_parallel_size() > 1)
    st = fb_error_set(err, FB_ERR_INPUT, "factor timing: one process only");
  if (st != FB_OK) return st;
  PetscErrorCode pe = fb_petsc_factor(fe, shift, seconds, entries, ordering);
  if (pe != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "MUMPS factorisation failed (PETSc error %d)",
                        (int)pe);
  return FB_OK;
}

fbStatus fb_eig_sparse(const fbFeModel *fe, size_t nwant, double shift, const double *R,
                       size_t nrigid, double *lambda, double *X, fbError *err) {
  fbStatus st = fb_slepc_init(err);
  if (st != FB_OK) return st;
  fbEpsRun r;
  memset(&r, 0, sizeof r);
  PetscInt nconv = 0;
  MatSolverType pkg = fb_factor_package(0);
  PetscErrorCode pe = fb_petsc_solve(fe, &r, nwant, shift, R, nrigid, lambda, X, &nconv, pkg);
  if (pe != 0 && pkg != fb_factor_package(1)) { /* not positive definite: LDL^T */
    fb_eps_free(&r);
    memset(&r, 0, sizeof r);
    pe = fb_petsc_solve(fe, &r, nwant, shift, R, nrigid, lambda, X, &nconv, fb_factor_package(1));
  }
  if (pe != 0) {
    const char *text = NULL;
    PetscErrorMessage(pe, &text, NULL);
    st = fb_error_set(err, pe == PETSC_ERR_MEM ? FB_ERR_NOMEM : FB_ERR_NUMERIC,
                      "sparse eigen solver (SLEPc, %zu DOFs): %s (PETSc error %d; K - s M "
                      "singular: a mechanism with no mass?)",
                      fe->n, text ? text : "failed", (int)pe);
  } else if (nconv < (PetscInt)nwant) {
    st = fb_error_set(err, FB_ERR_SOLVER,
                      "sparse eigen solver: %d of %zu modes converged (Krylov-Schur, 500 "
                      "restarts)",
                      (int)nconv, nwant);
  }
  fb_eps_free(&r);
  return st;
}

struct fbSpFactor {
  size_t n;
  Mat A, F;
  Vec b, x, xall;
  VecScatter sc;
};

void fb_sp_factor_free(fbSpFactor *f) {
  if (!f) return;
  VecScatterDestroy(&f->sc);
  VecDestroy(&f->b), VecDestroy(&f->x), VecDestroy(&f->xall);
  MatDestroy(&f->F), MatDestroy(&f->A);
  free(f);
}

/* K - sigma M factored by MUMPS LDL^T; its inertia needs ICNTL(24) = 1 (null pivots
 * detected) and, on several ranks, ICNTL(13) = 1 (no ScaLAPACK root). */
static PetscErrorCode fb_sp_factor_make(const fbFeModel *fe, double sigma, fbSpFactor *f,
                                        PetscInt *nneg) {
  PetscInt N = (PetscInt)fe->n, nl = PETSC_DECIDE, r0 = 0, nz = 0, np = 0;
  PetscCall(PetscSplitOwnership(PETSC_COMM_WORLD, &nl, &N));
  PetscCallMPI(MPI_Exscan(&nl, &r0, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  if (fb_parallel_rank() == 0) r0 = 0;
  Mat M;
  PetscCall(fb_petsc_mat(fe, 0, r0, nl, &f->A));
  PetscCall(fb_petsc_mat(fe, 1, r0, nl, &M));
  PetscCall(MatAXPY(f->A, -sigma, M, SAME_NONZERO_PATTERN));
  PetscCall(MatDestroy(&M));
  PetscCall(MatSetOption(f->A, MAT_SPD, PETSC_FALSE));
  PetscCall(MatGetFactor(f->A, MATSOLVERMUMPS, MAT_FACTOR_CHOLESKY, &f->F));
  PetscCall(MatMumpsSetIcntl(f->F, 13, 1));
  PetscCall(MatMumpsSetIcntl(f->F, 24, 1));
  MatFactorInfo info;
  PetscCall(MatFactorInfoInitialize(&info));
  PetscCall(MatCholeskyFactorSymbolic(f->F, f->A, NULL, &info));
  PetscCall(MatCholeskyFactorNumeric(f->F, f->A, &info));
  PetscCall(MatGetInertia(f->F, nneg, &nz, &np));
  PetscCall(MatCreateVecs(f->A, &f->x, &f->b));
  PetscCall(VecScatterCreateToAll(f->x, &f->sc, &f->xall));
  return 0;
}

fbStatus fb_sp_factor_new(const fbFeModel *fe, double sigma, fbSpFactor **f, size_t *nneg,
                          fbError *err) {
  *f = NULL;
  fbStatus st = fb_slepc_init(err);
  if (st != FB_OK) return st;
  fbSpFactor *a = calloc(1, sizeof *a);
  if (!a) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  a->n = fe->n;
  PetscInt neg = 0;
  PetscErrorCode pe = fb_sp_factor_make(fe, sigma, a, &neg);
  if (pe != 0) {
    fb_sp_factor_free(a);
    return fb_error_set(err, pe == PETSC_ERR_MEM ? FB_ERR_NOMEM : FB_ERR_NUMERIC,
                        "sparse LDL^T of K - %.6g M (MUMPS, %zu DOFs) failed (PETSc error %d)",
                        sigma, fe->n, (int)pe);
  }
  if (nneg) *nneg = (size_t)neg;
  *f = a;
  return FB_OK;
}

static PetscErrorCode fb_sp_solve_petsc(const fbSpFactor *f, const double *b, double *x) {
  PetscInt r0, r1;
  PetscScalar *a;
  PetscCall(VecGetOwnershipRange(f->b, &r0, &r1));
  PetscCall(VecGetArray(f->b, &a));
  for (PetscInt i = r0; i < r1; i++)
    a[i - r0] = b[i];
  PetscCall(VecRestoreArray(f->b, &a));
  PetscCall(MatSolve(f->F, f->b, f->x));
  PetscCall(VecScatterBegin(f->sc, f->x, f->xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(f->sc, f->x, f->xall, INSERT_VALUES, SCATTER_FORWARD));
  const PetscScalar *c;
  PetscCall(VecGetArrayRead(f->xall, &c));
  for (size_t i = 0; i < f->n; i++)
    x[i] = c[i];
  PetscCall(VecRestoreArrayRead(f->xall, &c));
  return 0;
}

fbStatus fb_sp_factor_solve(const fbSpFactor *f, const double *b, double *x, fbError *err) {
  PetscErrorCode pe = fb_sp_solve_petsc(f, b, x);
  if (pe != 0)
    return fb_error_set(err, FB_ERR_NUMERIC, "sparse solve failed (PETSc error %d)", (int)pe);
  return FB_OK;
}
#endif
