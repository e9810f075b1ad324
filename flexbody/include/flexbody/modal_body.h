/* The modal dynamics of a flexible body, stepped by a host: the elastic modal coordinates q of
 * a body whose rigid motion is carried elsewhere (an ODE body, mean-axis floating frame),
 * coupled at attachment nodes through linear 6-DOF spring-dampers to other ends whose motion
 * the host gives at the start and end of each step. The spring-damper forces depend on q
 * inside the update (implicit coupling), so stiff mounts on stiff, heavily damped residual
 * modes stay stable at any step. Two integrators: the exact discretisation of the coupled
 * linear system with a first-order hold, and CVODE BDF as a cross-check. */
#ifndef FLEXBODY_MODAL_BODY_H
#define FLEXBODY_MODAL_BODY_H

#include <stddef.h>

#include "flexbody/fb_base.h"
#include "flexbody/modal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The equations, in the body frame, per modal coordinate set q (nq):
 *   q'' + Ct q' + Kt q = g(t),
 *   Kt = s Omega^2 + sum_a Phi_a^T K_a Phi_a,  Ct = 2 zeta sqrt(s) Omega + sum_a Phi_a^T C_a Phi_a,
 *   g  = sum_a Phi_a^T (K_a r_a + C_a v_a) + sum_p Phi_p^T F_p,
 * Phi_a the 6 x nq shapes at attachment a (T1 T2 T3 R1 R2 R3), r_a and v_a the displacement and
 * velocity of its other end (6-vectors, body frame, relative to the undeformed node carried by
 * the rigid motion), F_p external loads at the points p. The wrench of attachment a on the body
 * is K_a (r_a - Phi_a q) + C_a (v_a - Phi_a q'). Mean-axis frame: the rigid frame's
 * acceleration does not load the elastic modes (mass orthogonality, fbModal.rigid_coupling
 * says how well that holds); the frame's rotation-rate terms are left out. */

typedef enum fbModalBodyDamping {
  FB_MODAL_BODY_ZETA_FILE,    /* the modal model's zeta per mode */
  FB_MODAL_BODY_ZETA_DEFAULT, /* fb_modal_default_zeta of each mode's (unscaled) frequency */
} fbModalBodyDamping;

typedef enum fbModalBodyMethod {
  FB_MODAL_BODY_EXACT, /* exact discretisation, first-order hold (default) */
  FB_MODAL_BODY_CVODE, /* CVODE BDF, constant Jacobian, dense direct solver */
} fbModalBodyMethod;

/* A linear 6-DOF spring-damper between a node of the body and another end. */
typedef struct fbModalAttach {
  int node;       /* node id (must have shapes in the modal model) */
  double K[6][6]; /* stiffness, body frame, DOFs T1 T2 T3 R1 R2 R3 [N/m, N/rad, N m/m, N m/rad] */
  double C[6][6]; /* damping, same layout [N s/m, ..., N m s/rad] */
} fbModalAttach;
/* A bushing's K and C in the body frame from its rates along the axes of its own frame R
 * (rows: the axes x y z in the body frame): R^T diag(k) R per translation and rotation block,
 * k and c 6 rates each (x y z, then rx ry rz). */
void fb_modal_attach_axes(fbModalAttach *a, const double R[3][3], const double k[6],
                          const double c[6]);

typedef struct fbModalBodyOptions {
  size_t nmodes;               /* normal elastic modes: the first nmodes of the non-residual ones */
  int residual;                /* 1: add the model's residual modes (fbModal.nresidual) */
  int rigid;                   /* 1: add the model's rigid-body modes as coordinates (a body held
                                  only by its attachments, e.g. on a rig; no host rigid motion) */
  fbModalBodyDamping damping;  /* damping law */
  double stiffness_scale;      /* s: modal stiffness s Omega^2, zeta kept (rigid limit) [-] */
  const fbModalAttach *attach; /* attachments (nattach) */
  size_t nattach;              /* number of attachments */
  const int *output_ids;       /* output nodes (noutput) */
  size_t noutput;              /* number of output nodes */
  fbModalBodyMethod method;    /* integrator */
  double rtol;                 /* CVODE relative tolerance [-] (default 1e-8) */
  double atol;                 /* CVODE absolute tolerance on q [sqrt(kg) m] (default 1e-12);
                                  on q' it is atol times the mode's sqrt(Kt_ii) */
  int on_demand;               /* exact method, steps without point loads: each step advances
                                  q and q' alone, straight from the attachments' inputs
                                  (x1 = F x0 + H0 [r0 v0] + H1 [r1 v1]); q'', the wrenches and
                                  the state are computed when asked for (default 0: every
                                  step computes them) */
  const size_t *load_points;   /* the points that take loads (indices: the attachments
                                  0 .. nattach-1, then the outputs), nload_points of them; the
                                  load arrays stay 6 per point, the other points' entries are
                                  not read. nload_points 0: every point takes loads */
  size_t nload_points;
  int dense_step;        /* on demand: 1 steps with the dense H above (the cross-check);
                            0 (default) steps in the coupled system's eigen-coordinates
                            (block diagonal, the same exact first-order hold; steps with
                            loads at the load points too) where its basis is
                            well-conditioned, else with H */
  double step_cond_max;  /* the largest condition number of that basis accepted
                            (0: 1e8) */
  double step_cutoff_hz; /* the eigen-coordinate step: the blocks whose eigenvalues all
                            exceed 2 pi step_cutoff_hz in magnitude are not stepped but take
                            their quasi-static response -T_blk^-1 Bz_blk u to the inputs, with
                            its rate from the other ends' velocity (static condensation: exact
                            at zero frequency, the block's inertia lost, an error of order
                            f / f_blk in its share at frequency f); 0 (default): every block
                            stepped */
  int held_dofs_only;    /* 1: an attachment DOF whose row and column of K and C are all zero
                            (held by neither) is no input of the step and its elastic motion
                            is no output (reported 0: the attachment does not follow the
                            body there), so the step's products shrink; 0 (default): every
                            DOF of every attachment */
  int single_step;       /* the eigen-coordinate step: 1 stores the matrices each step reads
                            (the inputs' D, the attachments' rows of Y) in binary32, every
                            product and sum in double: half the bytes read per step, each
                            product within 2^-24 (6e-8) of sum |A_ic x_c| of the double one,
                            the propagator F in double (modal_body_single.c); 0 (default):
                            double */
} fbModalBodyOptions;

/* Defaults: every normal mode (nmodes = SIZE_MAX), residual modes on, no rigid modes, the
 * file's zeta, s = 1, the exact method, rtol 1e-8, atol 1e-12. */
fbModalBodyOptions fb_modal_body_options_default(void);

typedef struct fbModalBody fbModalBody;

/* Make a body from m (copied: m may be freed after). Every attachment and output id is checked
 * (FB_ERR_INPUT naming it), nmodes against the model's normal modes, the matrices finite and
 * symmetric. Points: the attachments 0 .. nattach-1, then the outputs; loads and motions are
 * given per point, 6 values each. State at rest, t = 0. */
fbStatus fb_modal_body_make(const fbModal *m, const fbModalBodyOptions *opt, fbModalBody **out,
                            fbError *err);
void fb_modal_body_free(fbModalBody *b);

size_t fb_modal_body_nq(const fbModalBody *b);     /* modal coordinates */
size_t fb_modal_body_npoint(const fbModalBody *b); /* nattach + noutput */
size_t fb_modal_body_nattach(const fbModalBody *b);
/* Index in the modal model (rigid modes counted) of coordinate k, and its frequency [Hz]
 * (scaled by sqrt(s)). */
size_t fb_modal_body_mode(const fbModalBody *b, size_t k);
double fb_modal_body_freq_hz(const fbModalBody *b, size_t k);
/* Current modal coordinates, rates and accelerations (nq each), and the time [s]. */
const double *fb_modal_body_q(const fbModalBody *b);
const double *fb_modal_body_qdot(const fbModalBody *b);
const double *fb_modal_body_qddot(const fbModalBody *b);
double fb_modal_body_time(const fbModalBody *b);

/* The whole state as a flat array: t, q, q', q'' and the last wrenches (end and mean), so a
 * restore gives back every output bit for bit. */
size_t fb_modal_body_state_size(const fbModalBody *b);
void fb_modal_body_state_get(const fbModalBody *b, double *x);
/* Restore (non-finite values: FB_ERR_INPUT); the next CVODE step restarts its history. */
fbStatus fb_modal_body_state_set(fbModalBody *b, const double *x, fbError *err);
/* Set q and q' (NULL: zero) at time t, accelerations and wrenches from the inputs at t (r, v
 * per attachment, loads per point; NULL: zero); the next CVODE step restarts. */
fbStatus fb_modal_body_set(fbModalBody *b, double t, const double *q, const double *qdot,
                           const double *r, const double *v, const double *load, fbError *err);

/* Static solve: q = Kt^-1 g with q' = 0, the attachments' other ends at r (6 per attachment,
 * NULL: 0) and constant loads (6 per point, NULL: none); t kept, the next CVODE step restarts.
 * Rigid modes the attachments do not hold make Kt singular (FB_ERR_NUMERIC). */
fbStatus fb_modal_body_static(fbModalBody *b, const double *r, const double *load, fbError *err);

/* Inputs of one step over [t, t+h], linear in between: other-end displacement r and velocity
 * v per attachment (nattach x 6) at the start (0) and end (1), loads per point (npoint x 6)
 * at the start and end (NULL: none). r and v NULL: zero. */
typedef struct fbModalBodyInput {
  const double *r0, *v0, *r1, *v1;
  const double *load0, *load1;
} fbModalBodyInput;

/* Advance from t to t + h (t need not follow the last step; CVODE restarts when it does not).
 * The exact method computes its transition matrices when h changes (matrix exponential of the
 * augmented system, no allocation). A non-finite result leaves the state as it was and returns
 * FB_ERR_NUMERIC naming the mode and the time; a CVODE failure FB_ERR_SOLVER. */
fbStatus fb_modal_body_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                            fbError *err);

/* Wrench of each attachment on the body (nattach x 6: force, moment) at the end of the last
 * step, and its mean over the step (what an explicit rigid side applies over it): the mean of
 * q from Kt q_mean = g_mean - (q'(t+h) - q'(t))/h - Ct (q(t+h) - q(t))/h, exact for the linear
 * system; the trapezoid of q where Kt is singular. */
const double *fb_modal_body_wrench(const fbModalBody *b);
const double *fb_modal_body_wrench_mean(const fbModalBody *b);
/* Elastic motion at each point (npoint x 6: T1 T2 T3 R1 R2 R3) from Phi q, Phi q', Phi q''
 * (any may be NULL). */
void fb_modal_body_motion(const fbModalBody *b, double *disp, double *vel, double *acc);
/* The attachments' elastic motion alone (natt x 6 each, any may be NULL), what a host's
 * mounts need every step: the block step computes it with the step, the others from q, q'. */
void fb_modal_body_attach_motion(const fbModalBody *b, double *disp, double *vel);
/* Point p's elastic translation (T1 T2 T3: 3 each of Phi_p q, Phi_p q', Phi_p q''; any may
 * be NULL), what a host's measurement points need: the block step computes the outputs'
 * displacement and rate together, once after a step, when first asked. */
void fb_modal_body_point_motion(const fbModalBody *b, size_t p, double *disp, double *vel,
                                double *acc);
/* 1 where the body steps in its eigen-coordinates (opt.on_demand, opt.dense_step 0): the
 * number of diagonal blocks; the basis' condition number and the relative off-block residual
 * of S^-1 A S, also where the body was refused it and steps with H (0 where not tried). */
int fb_modal_body_step_blocks(const fbModalBody *b, size_t *nblock, double *cond, double *resid);
/* A body that steps in eigen-blocks: its stepping state z now, [xi; u] (the stepped
 * eigen-coordinates and the step's end inputs, fb_modal_body_eigen_size values; [q; q'] =
 * X z with X fixed while the step is): 1, or 0 (z untouched) where the body steps otherwise
 * or its state is held in q, q' (set, restored or solved static, not yet stepped: read them).
 * z costs a copy where q and q' cost a (2 nq x (ns + m)) product: a host that keeps many
 * states (a record's statistics) recovers their q and q' together, n states z (n x
 * fb_modal_body_eigen_size, row-major) into x (n x 2 nq: q, q' per row) in one matrix
 * product (with the X of the step the states were taken with). */
int fb_modal_body_eigen_coords(const fbModalBody *b, double *z);
void fb_modal_body_eigen_states(const fbModalBody *b, const double *z, size_t n, double *x);
/* The number of values of z above (the stepped eigen-coordinates and the inputs: ns + m, the
 * states of x = X z, X fixed while the step h is), 0 where the body steps otherwise; and the
 * eigen-coordinates stepped (ns: 2 nq where no block is condensed). */
size_t fb_modal_body_eigen_size(const fbModalBody *b);
/* The q rows alone of fb_modal_body_eigen_states (n states z into q: n x nq); and the rows of
 * X that give C q (rate 0) or C q' (rate 1) from z, C (nr x nq) into out (nr x
 * fb_modal_body_eigen_size): a host's linear combinations of q or q' straight from z. */
void fb_modal_body_eigen_q(const fbModalBody *b, const double *z, size_t n, double *q);
void fb_modal_body_eigen_rows(const fbModalBody *b, const double *c, size_t nr, int rate,
                              double *out);
/* A host's sums over many states z (rows of fb_modal_body_eigen_size values), as products:
 * out (n x nr) = z (n x ne) R^T for rows R (nr x ne, e.g. from fb_modal_body_eigen_rows), and
 * acc (nr x ne) += A^T W (A: n x nr, W: n x ne). */
void fb_modal_body_eigen_dot(const fbModalBody *b, const double *R, size_t nr, const double *z,
                             size_t n, double *out);
void fb_modal_body_eigen_accumulate(const fbModalBody *b, const double *A, size_t nr,
                                    const double *W, size_t n, double *acc);
size_t fb_modal_body_eigen_stepped(const fbModalBody *b);
/* X itself (2 nq x fb_modal_body_eigen_size, row-major: the q rows, then the q' rows; fixed
 * while the step is), NULL where the body steps otherwise: a host's products of some rows. */
const double *fb_modal_body_eigen_x(const fbModalBody *b);
/* CVODE internal steps taken so far (0 for the exact method). */
long fb_modal_body_cvode_steps(const fbModalBody *b);

/* exp(A) of an n x n row-major matrix into E (Higham's scaling and squaring with the
 * degree-13 Pade approximant, after LAPACK balancing), with fb_expm_work_size(n) doubles of
 * work; no allocation. */
size_t fb_expm_work_size(size_t n);
fbStatus fb_expm(size_t n, const double *A, double *E, double *work, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
