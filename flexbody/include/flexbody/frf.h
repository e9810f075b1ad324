/* Frequency response (inertance, (m/s^2)/N) of a flexible body: from the modal model,
 * H_ab = sum_r phi_ar phi_br (-w^2) / (w_r^2 - w^2 + 2 i zeta_r w_r w), rigid modes giving the
 * mass line; and, as a check, from the direct FE solve (K - w^2 M + i w C) x = F with the
 * modal-equivalent damping C = M Phi diag(2 zeta_r w_r) Phi^T M over all modes. */
#ifndef FLEXBODY_FRF_H
#define FLEXBODY_FRF_H

#include <stddef.h>

#include "flexbody/fe.h"
#include "flexbody/modal.h"
#include "flexbody/modes.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A response or excitation point: a node and a DOF 0..5 (T1 T2 T3 R1 R2 R3). */
typedef struct fbFrfPoint {
  int node;
  int dof;
} fbFrfPoint;

/* Parse "NODE:DIR" with DIR one of x y z rx ry rz (or 1..6); 0 on failure. */
int fb_frf_point_parse(const char *s, fbFrfPoint *p);

/* Modal inertance from input to each output at nf frequencies: re, im (nf x nout, row-major).
 * include_rigid: add the rigid modes' mass line (a free body). nmax: use at most this many
 * elastic modes (0: all). */
fbStatus fb_frf_modal(const fbModal *m, fbFrfPoint in, const fbFrfPoint *out, size_t nout,
                      const double *f_hz, size_t nf, int include_rigid, size_t nmax, double *re,
                      double *im, fbError *err);

/* Residual flexibility (static correction) of the truncated free-free modal model m of fe
 * from input to each output: res[o] = G_ab - sum over m's elastic modes phi_a phi_b / w_r^2,
 * G the elastic (inertia-relief) flexibility [m/N]. Add -w^2 res to the modal inertance. */
fbStatus fb_frf_residual(const fbFeModel *fe, const fbModal *m, fbFrfPoint in,
                         const fbFrfPoint *out, size_t nout, double *res, fbError *err);
/* Residual modes (NASTRAN's RESVEC, carried to higher order and split by the damping law):
 * the truncated free-free modal model m of fe (six rigid modes, normal modes only) with nblock
 * blocks of residual vectors per load point pts appended as modes (out->nresidual of them).
 * Block 0 is the dropped modes' static response to a unit load at each point, block j+1 their
 * flexibility times M times block j; Rayleigh-Ritz on the span gives the residual modes'
 * frequencies (above the kept ones) and shapes, M-orthonormal and K-orthogonal to the kept
 * modes and to each other. One block reproduces the dropped modes' static flexibility between
 * the points exactly; each further block matches two more terms of their response in w^2.
 * The dropped spectrum is reduced separately in each band where the default damping law is
 * uniform (the dropped modes below its highest jump are solved for), so every residual mode
 * takes the damping of the modes it stands for. Needs m's shapes at every grid with
 * independent DOFs, and m to be fe's own modes; nadded (may be NULL): residual modes appended
 * (vectors that add nothing new are left out). */
fbStatus fb_modal_residual_modes(const fbFeModel *fe, const fbModal *m, const fbFrfPoint *pts,
                                 size_t npt, size_t nblock, fbModal **out, size_t *nadded,
                                 fbError *err);
/* The same with the solver of m's modes: FB_SOLVER_SPARSE (or AUTO on a model without dense
 * K and M) works on the sparse matrices alone: the Sturm count from the inertia of a sparse
 * LDL^T (MUMPS), the band modes by the sparse eigen solver, G_d by sparse solves. */
fbStatus fb_modal_residual_modes_solver(const fbFeModel *fe, const fbModal *m,
                                        const fbFrfPoint *pts, size_t npt, size_t nblock,
                                        fbModesSolver solver, fbModal **out, size_t *nadded,
                                        fbError *err);
/* The modes of fe as fb_modes_solve finds them with opt, with nblock blocks of residual modes
 * for unit loads at pts appended (fb_modal_residual_modes_solver with opt->solver); nblock 0
 * or npt 0: the normal modes alone. solved (may be NULL): 1 once the normal modes are found,
 * so a failure is known to be of the solve (0) or of the residual modes (1). */
fbStatus fb_modes_solve_residual(const fbFeModel *fe, const fbModesOptions *opt,
                                 const fbFrfPoint *pts, size_t npt, size_t nblock, fbModal **out,
                                 int *solved, fbError *err);
/* Unit loads x, y, z at each of n nodes: pts[3 i + d] = (nodes[i], d) (3 n of them); 3 n. */
size_t fb_frf_points_xyz(const int *nodes, size_t n, fbFrfPoint *pts);
/* The modal-equivalent damping matrix of an FE model (n x n): all modes with mass, each with
 * the default damping for its frequency. */
typedef struct fbFrfDirect {
  const fbFeModel *fe; /* the model (not owned) */
  double *C;           /* damping matrix (n x n) [N s/m] */
  size_t nmodes;       /* modes with mass used to build C */
} fbFrfDirect;
fbStatus fb_frf_direct_init(const fbFeModel *fe, fbFrfDirect *d, fbError *err);
void fb_frf_direct_free(fbFrfDirect *d);
/* Direct inertance at nf frequencies (one complex LU solve per frequency, LAPACKE zgesv). */
fbStatus fb_frf_direct(const fbFrfDirect *d, fbFrfPoint in, const fbFrfPoint *out, size_t nout,
                       const double *f_hz, size_t nf, double *re, double *im, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
