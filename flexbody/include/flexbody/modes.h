/* Normal modes of an FE model: dense (LAPACKE) for small models, sparse (SLEPc Krylov-Schur,
 * shift-and-invert on a MUMPS factor, one process or MPI) for large ones; free-free (six rigid
 * modes kept apart, error if not six) or constrained, mass-normalised, orthogonality checked;
 * and Craig-Bampton reduction with interface nodes, orthonormalised by the secondary
 * eigenproblem. */
#ifndef FLEXBODY_MODES_H
#define FLEXBODY_MODES_H

#include "flexbody/fe.h"
#include "flexbody/modal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Eigen solver of fb_modes_solve. */
typedef enum fbModesSolver {
  FB_SOLVER_AUTO,  /* dense when the model has dense K and M (FB_FE_DENSE_MAX_DOF), else sparse */
  FB_SOLVER_DENSE, /* LAPACKE on the dense matrices (and its block Krylov above 1000 DOFs) */
  FB_SOLVER_SPARSE /* SLEPc on the sparse matrices; rigid modes exact from the geometry */
} fbModesSolver;

typedef struct fbModesOptions {
  size_t nmodes;            /* elastic modes wanted (free); fixed-interface modes (cb) [-] */
  int free_free;            /* 1: expect exactly six rigid-body modes; 0: a constrained model */
  double rigid_tol_hz;      /* modes below this are rigid-body modes [Hz] (default 0.5) */
  double shift_hz;          /* spectral shift of the solver [Hz] (default 10) */
  const int *node_ids;      /* nodes to keep shapes at (NULL: every grid) */
  size_t nnode;             /* number of node_ids */
  const int *interface_ids; /* Craig-Bampton interface nodes (all 6 DOFs) */
  size_t ninterface;
  fbModesSolver solver; /* eigen solver (default FB_SOLVER_AUTO) */
} fbModesOptions;

fbModesOptions fb_modes_options_default(void);

/* Lowest modes of (K, M): opt->nmodes elastic plus the rigid ones (free-free). */
fbStatus fb_modes_solve(const fbFeModel *fe, const fbModesOptions *opt, fbModal **out,
                        fbError *err);
/* Rank of this process among the MPI processes of the sparse solver (0 without MPI), and their
 * number: the solver runs on all of them, every rank gets the whole result; rank 0 writes. */
int fb_parallel_rank(void);
int fb_parallel_size(void);

/* Craig-Bampton: opt->nmodes fixed-interface modes and the interface constraint modes; the
 * reduced model's modes (secondary eigenproblem) with the six rigid ones first. */
fbStatus fb_modes_craig_bampton(const fbFeModel *fe, const fbModesOptions *opt, fbModal **out,
                                double *cutoff_hz, fbError *err);

/* A short description of mode `mode` from its shape ("torsion", "vertical bending", "lateral
 * bending", "local (node N)", "rigid body", ...), written to buf. Needs shapes at many nodes. */
void fb_modal_describe(const fbModal *m, size_t mode, char *buf, size_t size);

/* Lower-level: the lowest nwant eigenpairs of K x = lambda M x (dense, symmetric, M >= 0),
 * lambda ascending (nwant), X mass-normalised columns (n x nwant, row-major). A mode needs
 * mass: nwant above the DOFs with mass (M_ii > 0), or above the modes whose z'M z / z'(K +
 * shift M) z is over 1e-12 of the lowest mode's (M of lower rank), is FB_ERR_INPUT ("expected
 * at most N modes: the model has M DOFs with mass ..."), not round-off modes at GHz. */
fbStatus fb_eig_lowest(const double *K, const double *M, size_t n, size_t nwant, double shift,
                       double *lambda, double *X, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
