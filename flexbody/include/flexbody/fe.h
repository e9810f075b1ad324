/* FE model assembled from a bulk-data deck: 3-D beams (Euler-Bernoulli, Timoshenko shear from
 * the K factors), lumped or consistent mass, scalar springs, concentrated masses, RBE2 by
 * elimination, SPC and AUTOSPC; CQUAD4 / CTRIA3 shells (MITC4 / MITC3+). Sparse symmetric K and
 * M over the independent DOFs (dense copies too for small models), the mass properties (grid
 * point weight generator); the inertia-relief static solve. */
#ifndef FLEXBODY_FE_H
#define FLEXBODY_FE_H

#include <stddef.h>
#include <stdint.h>

#include "flexbody/bdf.h"
#include "flexbody/fb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Mass properties of the unconstrained model, in the deck's mass unit times WTMASS. */
typedef struct fbMassProps {
  double mass;       /* total mass [kg] */
  double cg[3];      /* centre of mass in the basic frame [m] */
  double I_cg[3][3]; /* inertia tensor about the centre of mass, basic axes [kg m^2]
                        (diagonal: moments; off-diagonal: -products) */
} fbMassProps;

/* Options of the assembly. */
typedef struct fbFeOptions {
  int spc_set;   /* SPC set applied: -1 the case control's SPC (default), 0 none, > 0 that set */
  int ignore_ps; /* 1: ignore GRID PS permanent constraints (free-free body) */
  int coupmass;  /* -1 the deck's PARAM,COUPMASS (default), 0 lumped, 1 consistent */
  size_t nscale; /* number of group stiffness scalings */
  const char *const *scale_group;   /* named groups ($GROUP) whose beams get E scaled (nscale) */
  const double *scale_E;            /* factors on E (and G) of those beams [-] (nscale) */
  size_t nsection;                  /* number of group section scalings */
  const char *const *section_group; /* named groups whose beam sections are scaled (nsection) */
  const double *section_t;          /* factors on the wall thickness of those beams' sections [-]
                                       (nsection; see fb_fe_section_scaled) */
  int dense; /* dense K and M too: -1 up to FB_FE_DENSE_MAX_DOF DOFs (default), 0 never, 1 always */
} fbFeOptions;

/* Models of up to this many independent DOFs get dense K and M by default (8 n^2 bytes each:
 * 0.8 GB at the limit); larger ones are sparse only. */
#define FB_FE_DENSE_MAX_DOF 10000

/* The default options (case-control SPC, deck PARAMs). */
fbFeOptions fb_fe_options_default(void);

/* One term of a grid DOF expressed in independent DOFs: u_grid = sum c * x[idx]. */
typedef struct fbFeTerm {
  int idx;  /* independent DOF index, or -1 for an unused term */
  double c; /* coefficient [-, m or 1/m] */
} fbFeTerm;

/* Terms per grid DOF: an RBE2 dependent of an independent grid in a rotated CD frame moves with
 * its three translations and three rotations; an RBE3 reference with up to 8 grids' 123. */
#define FB_FE_MAXTERM 24

/* Sparse K and M on one pattern: compressed rows, both triangles, columns ascending in each
 * row; entries summed in element order, so the dense copies are bit for bit the same. */
typedef struct fbFeSparse {
  size_t nnz;     /* stored entries */
  size_t *rowptr; /* start of each row's entries (n + 1) */
  int *col;       /* column of each entry (nnz) */
  double *K, *M;  /* stiffness and mass values [SI] (nnz) */
} fbFeSparse;

typedef struct fbFeModel {
  size_t ngrid;      /* grids in the deck */
  int *grid_id;      /* grid ids (ngrid), ascending */
  double *xyz;       /* grid positions [m] (ngrid x 3) */
  double *grid_axes; /* rows: each grid's CD frame axes in basic (ngrid x 3 x 3) */
  fbFeTerm *terms;   /* each grid DOF, basic frame, as independent DOFs (ngrid x 6 x FB_FE_MAXTERM);
                        no term: constrained (SPC/AUTOSPC) */
  size_t n;          /* independent (analysis) DOFs */
  int *dof_grid;     /* grid index of each independent DOF (n) */
  int *dof_comp;     /* component 1..6 of each independent DOF in its grid's CD frame (n) */
  double *dof_axis;  /* direction of each independent DOF in basic (n x 3): a translation
                        (dof_comp 1-3) or a rotation (4-6) along it */
  fbFeSparse S;      /* stiffness and mass, sparse (always) */
  double *K, *M;     /* stiffness and mass, dense symmetric row-major (n x n) [SI]; NULL above
                        FB_FE_DENSE_MAX_DOF unless asked for (fbFeOptions.dense) */
  size_t nline;      /* element lines (beams, springs between grids, RBE2 legs) for plots */
  int (*lines)[2];   /* grid index pairs (nline) */
  fbMassProps mass;  /* mass properties of the unconstrained model */
  uint64_t checksum; /* checksum of the source deck */
  size_t nautospc;   /* DOFs removed by AUTOSPC */
} fbFeModel;

/* Assemble the model of a deck. Errors name the element and card location. */
fbStatus fb_fe_build(const fbBdfDeck *deck, const fbFeOptions *opt, fbFeModel **model,
                     fbError *err);
void fb_fe_free(fbFeModel *m);

/* The dense K and M of the model made from its sparse ones where it has none yet (a model
 * built with fbFeOptions.dense 0, for a dense consumer; 16 n^2 bytes). */
fbStatus fb_fe_dense(fbFeModel *m, fbError *err);
/* FB_OK when the model has dense K and M, else FB_ERR_INPUT naming `what` (the computation
 * that needs them) and the DOF count. */
fbStatus fb_fe_need_dense(const fbFeModel *m, const char *what, fbError *err);
/* Diagonal entry i of M (is_mass) or K, from the sparse matrices. */
double fb_fe_diag(const fbFeModel *m, size_t i, int is_mass);
/* y = A x for A the sparse K (is_mass 0) or M (is_mass 1), x and y of length n. */
void fb_fe_spmv(const fbFeModel *m, int is_mass, const double *x, double *y);
/* Kx = K x and Mx = M x in one sweep of the sparse rows (each as fb_fe_spmv sums it). */
void fb_fe_spmv_km(const fbFeModel *m, const double *x, double *Kx, double *Mx);
/* Write K and M in Matrix Market (coordinate real symmetric, lower triangle, 1-based) to the
 * files kpath and mpath. */
fbStatus fb_fe_write_mtx(const fbFeModel *m, const char *kpath, const char *mpath, fbError *err);

/* Index of a grid id in the model, -1 if absent. */
long fb_fe_grid_index(const fbFeModel *m, int id);

/* Row of the six rigid-body motions (basic translations, rotations about the point r is taken
 * from) at independent DOF i, r the grid's position relative to that point (D: 6 entries). */
void fb_fe_dof_rigid(const fbFeModel *m, size_t i, const double r[3], double *D);
/* Value of independent DOF i from the six basic-frame displacements u of its grid. */
double fb_fe_dof_value(const fbFeModel *m, size_t i, const double u[6]);

/* The six displacements u of grid index g turned from basic into its CD frame (to_cd) or back. */
void fb_fe_grid_frame(const fbFeModel *m, size_t g, int to_cd, double u[6]);

/* Displacements of every grid (ngrid x 6, basic frame) from independent DOFs x (n). */
void fb_fe_expand(const fbFeModel *m, const double *x, double *u);

/* Inertia-relief static deflection of the free model under nodal loads: the loads and the
 * d'Alembert loads of the rigid acceleration they cause, a = (D^T M D)^-1 D^T F (D the six
 * rigid-body motions about the centre of mass), so K u = F - M D a is self-balanced; solved on six
 * statically determinate supports, then the rigid motion removed by mass orthogonality: u in the
 * mean axes (D^T M u = 0), as the elastic modes give it. loads: 6 per load node (Fx Fy Fz Mx My
 * Mz [N, N m], basic frame); u: 6 per output node (T1 T2 T3 [m], R1 R2 R3 [rad]). A node that
 * is no grid, a non-finite load, a load on a constrained DOF or a model that is not free is
 * FB_ERR_INPUT; a mechanism (singular K on the supports) FB_ERR_NUMERIC. */
fbStatus fb_fe_inertia_relief(const fbFeModel *fe, const int *load_ids, const double *loads,
                              size_t nload, const int *out_ids, size_t nout, double *u,
                              fbError *err);

/* Mass properties from a 6x6 rigid-body mass matrix about the origin. */
void fb_mass_props_from_rigid(const double Mrr[6][6], fbMassProps *mp);

/* Element matrices in the basic frame at the grids (12 x 12, row-major; DOFs of GA then GB),
 * for tests and the assembly. Offsets wa, wb may be NULL. */
typedef struct fbBeamSection {
  double E, G, rho;         /* material [Pa, Pa, kg/m^3] */
  double A, I1, I2, I12, J; /* section [m^2, m^4] */
  double K1, K2;            /* shear factors (0: no shear flexibility) [-] */
  double nsm, nsi;          /* non-structural mass [kg/m] and its rotary inertia [kg m] */
  int is_beam;              /* CBEAM: lumped mass carries torsional inertia */
} fbBeamSection;
/* The section of a property with its wall thickness scaled by f > 0. PBARL/PBEAML: the
 * thickness DIMs scaled (TUBE: the wall ro - ri, the outer radius kept; BOX DIM3, DIM4; I DIM4..
 * DIM6; CHAN, T, L DIM3, DIM4) and the section recomputed, shear factors included; the solid
 * ROD and BAR, and PBAR/PBEAM (properties only), as a thin-walled section: A, I1, I2, I12, J
 * times f, K1, K2 kept. s gets A, I1, I2, I12, J, K1, K2; a wall that no longer fits the
 * section is FB_ERR_INPUT naming the property. */
fbStatus fb_fe_section_scaled(const fbBdfBeamProp *p, double f, fbBeamSection *s, fbError *err);
fbStatus fb_fe_beam_matrices(const fbBeamSection *s, const double xa[3], const double xb[3],
                             const double v[3], const double *wa, const double *wb, int consistent,
                             double *k, double *m, fbError *err);

/* A shell section (PSHELL with its MAT1s, group scaling applied) for CQUAD4 / CTRIA3. */
typedef struct fbShellSection {
  double E1, nu1, G1; /* membrane material (MID1) [Pa, -, Pa]; E1 0: no membrane stiffness */
  double E2, nu2, G2; /* bending material (MID2); E2 0: membrane only */
  double G3;          /* transverse shear modulus (MID3's G) [Pa]; 0: shear-rigid (thin) */
  double bend_ratio;  /* 12I/T^3 [-]: bending stiffness bend_ratio E2 t^3 / (12 (1 - nu2^2)) */
  double ts_ratio;    /* TS/T [-]: transverse shear stiffness ts_ratio t G3 */
  double rho;         /* density (MID1's, else MID2's) [kg/m^3] */
  double nsm;         /* non-structural mass per area [kg/m^2] */
  double k6rot;       /* PARAM,K6ROT: drilling penalty 1e-6 K6ROT G t on (theta_z - rotation)^2 */
} fbShellSection;

/* Warping coefficient of a quad above which it is refused: the height h of the corners over
 * the mean plane (through the centroid, parallel to both diagonals) over the mean diagonal. */
#define FB_SHELL_WARP_MAX 0.1
double fb_fe_shell_warp(int nn, const double x[][3]);
/* Element matrices of a CQUAD4 (nn 4) or CTRIA3 (nn 3) in the basic frame at its grids x,
 * corner thicknesses t [m]: k and m (6 nn x 6 nn row-major, 6 DOFs per grid in grid order).
 * MITC4 / MITC3+ bending and shear, QM6 / CST membrane, K6ROT drilling; lumped mass, or
 * consistent (with rotary inertia) when consistent. Coincident or collinear grids, an interior
 * angle of 180 deg or more, a Jacobian <= 0 at a Gauss point, a thickness <= 0 and a warping
 * coefficient above FB_SHELL_WARP_MAX are FB_ERR_INPUT. */
fbStatus fb_fe_shell_matrices(const fbShellSection *s, int nn, const double x[][3], const double *t,
                              int consistent, double *k, double *m, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
