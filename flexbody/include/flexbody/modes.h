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

/* What a mode's description is made from: its kinetic energy (node masses times the squared
 * shape, rotary inertias times the squared rotations) and the part of it in the body's
 * beam-like motion, each of FB_DESC_NSLICE slices along x moving rigidly (a mass-weighted
 * least-squares fit); torsion is the slices' rotation about x, vertical bending their z
 * translation and pitch, lateral bending their y translation and yaw. */
typedef struct fbModeShape {
  double energy;       /* the mode's kinetic energy, sum m |u|^2 + j |r|^2 [-] */
  double global;       /* share of it in the slices' rigid motion [-] */
  double part[4];      /* shares of that motion: torsion, vertical bending, lateral bending,
                          longitudinal [-] (sum 1) */
  double anti;         /* antisymmetric share about y = 0 of the energy at mirrored nodes [-] */
  double paired;       /* share of the energy at nodes with a mirror node or on y = 0 [-] */
  int region;          /* the body region with the most energy (fb_modal_region_name) */
  double region_share; /* its share of the energy [-] (both sides, where both_sides) */
  int both_sides;      /* 1: its mirror region holds at least half as much, named as a pair */
} fbModeShape;

/* A short description of mode `mode` from its shape ("torsion", "vertical bending", "lateral
 * bending", "longitudinal", two of them joined ("torsion + lateral bending"), "local: roof",
 * "rigid body", "residual"), written to buf: global when at least half of the mode's kinetic
 * energy is in the slices' rigid motion (fbModeShape), else local, named by the region that
 * holds most energy. A description m keeps (m->desc) is given as kept; else it is made with
 * unit node masses from 40 nodes or more, and is "elastic" below (a file cut to a vehicle's
 * few nodes without its descriptions). */
void fb_modal_describe(const fbModal *m, size_t mode, char *buf, size_t size);
/* Each mode's description from the shapes m holds now, kept in m->desc (a cut to fewer
 * nodes, fb_modal_subset, keeps them; the modal file stores them), with unit node masses. */
void fb_modal_describe_keep(fbModal *m);
/* The same with the masses of the FE model m was solved from (fb_modal_node_masses): the
 * descriptions of a shell body, whose light panel nodes are many. FB_ERR_NOMEM. */
fbStatus fb_modal_describe_keep_fe(fbModal *m, const fbFeModel *fe, fbError *err);
/* The node masses [kg] and rotary inertias [kg m^2] (m->nnode each) of the FE model at m's
 * nodes: the row sums of M over the rigid translations, the rotational diagonal; 0 at a node
 * without independent DOFs (an RBE2 dependent grid) or not in fe. */
fbStatus fb_modal_node_masses(const fbModal *m, const fbFeModel *fe, double *mass, double *rot,
                              fbError *err);
/* The measures of mode `mode` of m with node masses and rotary inertias (NULL: unit). */
fbStatus fb_modal_mode_shape(const fbModal *m, const double *mass, const double *rot, size_t mode,
                             fbModeShape *s, fbError *err);
/* A region's name ("roof", "floor", "sill L", "door ring R", "front L", "rear end", ...), or
 * the pair's ("sills") with both_sides. */
const char *fb_modal_region_name(int region, int both_sides);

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
