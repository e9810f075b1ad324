/* flexbody/dyn internals: the modal body's model (matrices of the coupled system) and data
 * (state, last outputs, integrator work), shared by its files. */
#ifndef FLEXBODY_DYN_INTERNAL_H
#define FLEXBODY_DYN_INTERNAL_H

#include <lapacke.h>

#include "flexbody/modal_body.h"

typedef struct fbModalBodyCvode fbModalBodyCvode;

/* The exact step in the coupled system's eigen-coordinates (modal_body_blocks.c): x = S z,
 * S^-1 A S = T block diagonal, xi = z - Z1 u the stepping state of the blocks stepped (the
 * first nstep, ns coordinates), the others (eigenvalues above the cutoff) at their
 * quasi-static response z = Zs u. */
typedef struct fbModalBodyBlocks {
  size_t m;                  /* inputs u: r, v (nact each), the load points' loads (6 nlpt) */
  size_t nblk, kmax, *n;     /* blocks, the largest, their sizes (nblk) */
  size_t nstep, ns;          /* the blocks stepped (the first nstep) and their coordinates */
  double cutoff;             /* blocks whose eigenvalues all exceed it are condensed [rad/s] */
  double cond, resid;        /* condition number of S, off-block residual of S^-1 A S */
  double *S, *S_lu;          /* the basis (2 nq x 2 nq) and its LU (of S^T, column-major) */
  lapack_int *piv;           /* its pivots (2 nq) */
  double *T, *F;             /* the blocks of T and of exp(T h), packed */
  double *Bz, *D, *Z1;       /* S^-1 [0; B] (2 nq x m); (F G1 + G0 - G1) Bz, G1 Bz (ns x m) */
  double *Zs;                /* the condensed blocks' -T_c^-1 Bz_c ((2 nq - ns) x m) */
  double *X, *Y;             /* [S_s, S_s Z1 + S_c Zs] (2 nq x (ns + m); S_s, S_c the columns
                                of S stepped and condensed), its point rows (as y) */
  double *xu, *xu0;          /* [xi, u1] now, [xi0, u0] at the last step's start (ns + m) */
  double *u, *xn, *y;        /* work: inputs (2 m), new xi (ns); the motion Y [xi, u1]
                                (the attachments' disp, vel: 2 nact; then the outputs'
                                translations, disp, vel: 6 nout) */
  int pts;                   /* 1: the outputs' rows of y are current */
  double *l0, *l1;           /* the last step's loads per point (6 npt), zero elsewhere */
  int loads;                 /* 1: the last step had loads */
  double *aug, *expw, *work; /* work of the blocks' exponentials and of the solves */
  int single;                /* 1: D and the attachments' rows of Y stepped in binary32 */
  float *Dp, *Yp;            /* single: D (ns x m) and Y's first 2 nact rows packed (fb_blk_pack) */
  double *Fd, *Fl, *Fr;      /* single, every stepped block 1 x 1 or 2 x 2 (else NULL): F by
                                rows, its diagonal and the entries left and right of it in the
                                row's block (0 where none) (panels(ns) FB_PANEL each) */
  double *xu_mem;            /* xu's allocation: a zero before xu, the left neighbour of xi's
                                first entry */
  double h;                  /* the step of F, D, Z1 (0: none) */
  double xh;                 /* the step xi belongs to (0: none; q, q' hold the state, xi is
                                set from them at the next step) */
} fbModalBodyBlocks;

struct fbModalBody {
  /* model: sizes and the matrices of the coupled system (row-major) */
  size_t nq, natt, nout, npt; /* coordinates, attachments, outputs, points (natt + nout) */
  size_t *mode;               /* modal model index of each coordinate (nq) */
  double *freq_hz;            /* frequency of each coordinate, sqrt(s) scaled [Hz] (nq) */
  double *phi;                /* shapes at the points: (6 npt) x nq */
  size_t *lpt, nlpt;          /* the points that take loads (nlpt; 0: every point) */
  double *Ka, *Ca;            /* attachment matrices (natt x 36) */
  size_t nact, *act;          /* the attachment DOFs that are inputs and outputs (of 6 natt:
                                 all, or those K or C holds: held_dofs_only), in order */
  size_t *act_of;             /* each DOF's place in act, SIZE_MAX where none (6 natt) */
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
  fbModalBodyBlocks *blk;     /* the block-diagonal exact step (NULL: none) */
  double blk_cond, blk_resid; /* its basis' condition number and residual (also where refused) */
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
#define FB_STALE_X 8   /* q, q' not yet computed from xi */
#define FB_STALE_X0 16 /* the last step's start q0, q'0 not yet computed from xi0 */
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
/* The block-diagonal step: made at make where S is well-conditioned (b->blk left NULL where
 * not: the dense H step then); freed; a step (FB_OK, FB_ERR_INPUT or FB_ERR_NUMERIC); q, q'
 * from xi, or (start) the last step's start from xi0 (FB_STALE_X, X0); xi from q, q' at the
 * next step. */
fbStatus fb_modal_body_blocks_make(fbModalBody *b, double cond_max, double cutoff_hz, int single,
                                   fbError *err);
void fb_modal_body_blocks_free(fbModalBodyBlocks *k);
fbStatus fb_modal_body_blocks_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                   fbError *err);
void fb_modal_body_blocks_x(fbModalBody *b, int start);
/* F, D, Z1, X, Y for step h; the attachments' motion Y [xi, u1] (12 natt) into y. */
fbStatus fb_modal_body_blocks_prepare(fbModalBody *b, double h, fbError *err);
void fb_modal_body_blocks_y(const fbModalBody *b, double *y);
/* The outputs' rows of y, if not current (the outputs' motion is a cache of xi). */
void fb_modal_body_blocks_points(const fbModalBody *b);
/* A condensed body's q'' (nq), the rate of its q': the stepped blocks' S_s z_s' (z_s' = T_s
 * z_s + Bz_s u1), the condensed ones' the rate of their quasi-static q'_c = S_c,q' Zs u +
 * S_c,q Zs [v, 0, 0], the inputs' rates from their change over the last step (their own
 * equation of motion does not hold for it to first order in f / f_blk): 1, or 0 (q''
 * untouched) where no block is condensed or xi is not set. */
int fb_modal_body_blocks_qdd(const fbModalBody *b, double *qdd);
/* The last step's loads (6 npt) at its start and end, NULL where it had none. */
const double *fb_modal_body_load0(const fbModalBody *b);
const double *fb_modal_body_load1(const fbModalBody *b);

/* The binary32 products (modal_body_single.c): rows a panel (FB_PANEL), the panels of nr rows;
 * A (nr x nc, row-major with leading dimension lda) rounded into P (panel by panel, each column's
 * FB_PANEL rows together, zero past nr: panels(nr) FB_PANEL nc floats); y = P x + e o z + f o w
 * + g o v (nr, from x: nc; the rows' own terms where dg is given, its six arrays read to
 * panels(nr) FB_PANEL), in double. */
#define FB_PANEL 24
typedef struct fbBlkDiag {
  const double *e, *z, *f, *w, *g, *v;
} fbBlkDiag;
size_t fb_blk_panels(size_t nr);
void fb_blk_pack(const double *A, size_t nr, size_t nc, size_t lda, float *P);
void fb_blk_pmv(const float *P, size_t nr, size_t nc, const double *x, const fbBlkDiag *dg,
                double *y);

/* CVODE: create (at make), free, advance. */
fbStatus fb_modal_body_cvode_make(fbModalBody *b, fbError *err);
void fb_modal_body_cvode_free(fbModalBodyCvode *cv);
fbStatus fb_modal_body_cvode_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                  fbError *err);
long fb_modal_body_cvode_nsteps(const fbModalBodyCvode *cv);

#endif
