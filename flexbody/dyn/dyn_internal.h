/* flexbody/dyn internals: the modal body's model (matrices of the coupled system) and data
 * (state, last outputs, integrator work), shared by its files. */
#ifndef FLEXBODY_DYN_INTERNAL_H
#define FLEXBODY_DYN_INTERNAL_H

#include <lapacke.h>

#include "flexbody/modal_body.h"

typedef struct fbModalBodyCvode fbModalBodyCvode;

struct fbModalBody {
  /* model: sizes and the matrices of the coupled system (row-major) */
  size_t nq, natt, nout, npt; /* coordinates, attachments, outputs, points (natt + nout) */
  size_t *mode;               /* modal model index of each coordinate (nq) */
  double *freq_hz;            /* frequency of each coordinate, sqrt(s) scaled [Hz] (nq) */
  double *phi;                /* shapes at the points: (6 npt) x nq */
  size_t *lpt, nlpt;          /* the points that take loads (nlpt; 0: every point) */
  double *Ka, *Ca;            /* attachment matrices (natt x 36) */
  double *Kt, *Ct;            /* coupled modal stiffness and damping (nq x nq) */
  double *PK, *PC;            /* Phi_a^T K_a, Phi_a^T C_a: nq x (6 natt) */
  double *Kt_lu;              /* LU factors of Kt (nq x nq), for the static solve */
  lapack_int *Kt_piv;         /* its pivots (nq) */
  int Kt_ok;                  /* 1: Kt is regular */
  double *W;                  /* Phi_a Kt^-1: (6 natt) x nq, for the mean wrench */
  fbModalBodyMethod method;
  double rtol, atol;
  /* data: state and the last outputs */
  double t;
  double *q, *qd, *qdd;         /* (nq) each */
  double *wrench, *wrench_mean; /* (6 natt) each */
  int restart;                  /* 1: CVODE starts a new history at the next step */
  /* work */
  double *g0, *g1; /* modal forces at the step ends (nq) */
  double *x0, *x1; /* [q, q', g0, g1] in, [q, q'] out (4 nq, 2 nq) */
  double *r1, *v1; /* end inputs, zero-filled where NULL (6 natt) */
  double *ra, *va; /* means of the inputs (6 natt) */
  double *tmp;     /* (12 npt + 2 nq) */
  /* exact method: x1 = G [x0, g0, g1], G = [F, G0 - G1, G1] (2 nq x 4 nq) */
  double h_exact; /* step of G (0: none) */
  double *G;
  double *aug, *expm, *expm_work; /* augmented matrix (4 nq)^2, its exponential, work */
  fbModalBodyCvode *cv;
  /* on demand (exact method): x1 = H [q, q', r0, v0, r1, v1], H = [F, (G0 - G1) P, G1 P],
     P = [PK PC] (2 nq x (2 nq + 24 natt)); the outputs of the last step computed when read */
  int on_demand;
  int stale;         /* FB_STALE_*: outputs of the last step not yet computed */
  double h_last;     /* the last step [s] */
  double *H, *xh;    /* the matrix, its input vector (2 nq + 24 natt) */
  double *q0, *qd0;  /* the state at the last step's start (nq each) */
  double *r0s, *v0s; /* the last step's start inputs (6 natt each) */
};
#define FB_STALE_QDD 1  /* q'' */
#define FB_STALE_END 2  /* the end wrench */
#define FB_STALE_MEAN 4 /* the mean wrench */
#define FB_STALE_ALL 7
/* The last step's outputs in want (FB_STALE_*) computed if stale (on demand; b's outputs
 * are a cache of its state). */
void fb_modal_body_fresh(const fbModalBody *b, int want);
/* The on-demand step: FB_OK, or FB_ERR_NUMERIC naming the mode. */
fbStatus fb_modal_body_exact_step_lean(fbModalBody *b, double t, double h,
                                       const fbModalBodyInput *in, fbError *err);

/* Modal force g (nq) from r, v (6 natt, NULL: 0) and loads (6 npt, NULL: none). */
void fb_modal_body_force(const fbModalBody *b, const double *r, const double *v, const double *load,
                         double *g);
/* q'' = g - Kt q - Ct q' into qdd. */
void fb_modal_body_accel(const fbModalBody *b, const double *q, const double *qd, const double *g,
                         double *qdd);
/* Commit a step's end state x1 = [q, q'] with the step's inputs; wrenches at the end and
 * mean over the step from q0, q'0 (the old state) and the inputs' means. */
void fb_modal_body_commit(fbModalBody *b, double t1, double h, const double *x1,
                          const fbModalBodyInput *in);
/* FB_ERR_NUMERIC naming the first non-finite coordinate of x (2 nq), FB_OK if none. */
fbStatus fb_modal_body_check_finite(const fbModalBody *b, const double *x, double t, fbError *err);

/* The exact method: (re)build G for step h; advance. */
fbStatus fb_modal_body_exact_prepare(fbModalBody *b, double h, fbError *err);
fbStatus fb_modal_body_exact_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                  fbError *err);
/* CVODE: create (at make), free, advance. */
fbStatus fb_modal_body_cvode_make(fbModalBody *b, fbError *err);
void fb_modal_body_cvode_free(fbModalBodyCvode *cv);
fbStatus fb_modal_body_cvode_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                  fbError *err);
long fb_modal_body_cvode_nsteps(const fbModalBodyCvode *cv);

#endif
