/* The 1-D ride model: a free-free Euler-Bernoulli beam (the body) with stepped EI(x), m(x)
 * over given regions (Heaviside terms), carried by suspension springs/dampers to unsprung
 * masses on tire springs. Free vibration by an exact dynamic-stiffness method (Wittrick-
 * Williams count) and by Hermite FE; forced response to a road impulse by modal
 * superposition (CVODE) and, as an independent check, by Newmark on the full FE model;
 * a study moving a stiffened region along the beam. Plain C structs in, no file formats. */
#ifndef FLEXBODY_BEAM_H
#define FLEXBODY_BEAM_H

#include <stddef.h>

#include "flexbody/fb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define FB_BEAM_MAX_REGIONS 16
#define FB_BEAM_MAX_SUPPORTS 4
#define FB_BEAM_MAX_POINTS 8
#define FB_BEAM_MAX_MODES 64
#define FB_BEAM_DEFAULT_ELEMENTS 40

/* A stepped region: EI and m are raised by d_EI, d_m over [x_a, x_b] (paper Eq. 2). */
typedef struct fbBeamRegion {
  double x_a, x_b; /* region ends [m], 0 <= x_a < x_b <= L */
  double d_EI;     /* bending stiffness increment [N m^2] (EI + d_EI > 0) */
  double d_m;      /* mass per length increment [kg/m] (m + d_m > 0) */
} fbBeamRegion;

/* A suspension: spring k_s and damper c_s from beam point x to an unsprung mass m_u, which
 * rests on the road through a tire spring k_t and damper c_t. */
typedef struct fbBeamSupport {
  double x;   /* attachment position along the beam [m] */
  double k_s; /* suspension stiffness [N/m] (> 0) */
  double c_s; /* suspension damping [N s/m] (>= 0) */
  double m_u; /* unsprung mass [kg] (> 0) */
  double k_t; /* tire vertical stiffness [N/m] (> 0) */
  double c_t; /* tire vertical damping [N s/m] (>= 0) */
} fbBeamSupport;

/* The whole model. */
typedef struct fbBeamModel {
  double L;                                    /* beam length [m] */
  double EI;                                   /* base bending stiffness [N m^2] */
  double m;                                    /* base mass per length [kg/m] */
  size_t nregion;                              /* number of stepped regions */
  fbBeamRegion region[FB_BEAM_MAX_REGIONS];    /* stepped regions, non-overlapping */
  size_t nsupport;                             /* number of suspensions */
  fbBeamSupport support[FB_BEAM_MAX_SUPPORTS]; /* suspensions, front first */
  size_t npoint;                               /* number of output points */
  double point_x[FB_BEAM_MAX_POINTS];          /* output positions [m] (driver, rear seat) */
  double zeta[3];     /* modal damping ratio of elastic beam modes below 100 Hz, below
                         1 kHz, and above [-] (the usual 0.01, 0.1, 1) */
  size_t fe_elements; /* FE mesh: target element count over L (0: default 40) */
} fbBeamModel;

/* Physical consistency: L, EI, m > 0; regions inside [0, L], ordered ends, no overlap,
 * EI + d_EI > 0 and m + d_m > 0; supports inside [0, L] with k_s, m_u, k_t > 0 and
 * c_s, c_t >= 0; output points inside [0, L]; 0 <= zeta <= 10. FB_ERR_INPUT names the item. */
fbStatus fb_beam_validate(const fbBeamModel *m, fbError *err);

/* EI(x) [N m^2] and m(x) [kg/m] at x (a region edge belongs to the region on its right). */
void fb_beam_section(const fbBeamModel *m, double x, double *EI, double *mass);

/* Modal damping ratio [-] of an elastic beam mode at omega [rad/s] (its frequency band). */
double fb_beam_zeta(const fbBeamModel *m, double omega);

/* Sorted distinct break points: 0, L, region ends, support positions (with_supports) and
 * output points. Returns the count (at most max). */
size_t fb_beam_breaks(const fbBeamModel *m, int with_supports, int with_points, double *x,
                      size_t max);

/* Total mass [kg], centre of mass [m] and pitch inertia about it [kg m^2] of the beam. */
void fb_beam_rigid_props(const fbBeamModel *m, double *mass, double *x_cg, double *inertia);

/* ---- free vibration ---- */

/* Which system: the beam with its suspensions and unsprung masses on the tires, or the
 * free-free beam alone (two rigid-body modes at 0 Hz come first). */
typedef enum fbBeamSystem { FB_BEAM_COUPLED = 0, FB_BEAM_FREE = 1 } fbBeamSystem;

/* Exact natural frequencies: dynamic stiffness of piecewise-uniform members, unsprung masses
 * as extra DOFs, the Wittrick-Williams count J(omega) and bisection to 1e-13 relative, so
 * no mode is missed. omega[k] [rad/s] for the first nmode modes (rigid modes give 0). */
fbStatus fb_beam_exact_modes(const fbBeamModel *m, fbBeamSystem sys, size_t nmode, double *omega,
                             fbError *err);
/* Wittrick-Williams count: the number of natural frequencies below omega [rad/s]. */
fbStatus fb_beam_exact_count(const fbBeamModel *m, fbBeamSystem sys, double omega, long *count,
                             fbError *err);
/* Exact mode shape at natural frequency omega, mass-normalised (integral of m Y^2 plus
 * sum of m_u u^2 equals 1): Y at nx positions x into y, unsprung motions into u (may be
 * NULL; FB_BEAM_COUPLED only). Sign: the first break point whose |Y| exceeds half the
 * largest has Y > 0. */
fbStatus fb_beam_exact_shape(const fbBeamModel *m, fbBeamSystem sys, double omega, const double *x,
                             size_t nx, double *y, double *u, fbError *err);

/* The Hermite FE model: nodes at the break points, uniform subdivision between them. */
typedef struct fbBeamFE {
  fbBeamSystem sys; /* which system */
  size_t nnode;     /* beam nodes */
  double *x;        /* node positions [m] (nnode) */
  size_t ndof;      /* 2 nnode (+ nsupport unsprung DOFs if coupled) */
  double *K;        /* stiffness [N/m, N, N m] (ndof x ndof, row-major) */
  double *M;        /* mass [kg, kg m, kg m^2] (ndof x ndof) */
  double *C;        /* discrete dampers c_s, c_t [N s/m] (ndof x ndof) */
  double *omega;    /* natural frequencies [rad/s] (ndof), ascending */
  double *phi;      /* mass-normalised mode shapes, column k = mode k (ndof x ndof) */
  size_t support_dof[FB_BEAM_MAX_SUPPORTS];  /* DOF of each unsprung mass (coupled) */
  size_t support_node[FB_BEAM_MAX_SUPPORTS]; /* beam node at each support */
} fbBeamFE;

/* Build and solve (LAPACKE_dsygvd). nelem 0: the model's fe_elements. */
fbStatus fb_beam_fe_solve(const fbBeamModel *m, fbBeamSystem sys, size_t nelem, fbBeamFE *fe,
                          fbError *err);
void fb_beam_fe_free(fbBeamFE *fe);
/* Hermite interpolation at x of a nodal DOF vector whose DOF j is v[j * stride]. */
double fb_beam_fe_interp(const fbBeamFE *fe, const double *v, size_t stride, double x);

/* ---- forced vibration ---- */

/* The modal basis of the free-free beam (paper Eq. 6-7): mass-normalised modes, the two
 * rigid-body modes first, their values at the supports and the output points. */
typedef struct fbBeamBasis {
  size_t nmode;                                              /* modes kept, N */
  double omega[FB_BEAM_MAX_MODES];                           /* natural frequencies [rad/s] */
  double y_support[FB_BEAM_MAX_MODES][FB_BEAM_MAX_SUPPORTS]; /* Y_r at supports [1/sqrt(kg)] */
  double y_point[FB_BEAM_MAX_MODES][FB_BEAM_MAX_POINTS];     /* Y_r at points [1/sqrt(kg)] */
} fbBeamBasis;

/* Exact basis (fb_beam_exact_*) of N free-free modes (N >= 2, <= FB_BEAM_MAX_MODES). */
fbStatus fb_beam_basis_exact(const fbBeamModel *m, size_t nmode, fbBeamBasis *b, fbError *err);

/* The road: a haversine impulse z(s) = h/2 (1 - cos(2 pi s / w)) for 0 <= s <= w, met by
 * the first (front-most) support at t0 and by a support at x at t0 + (x - x_front) / v. */
typedef struct fbBeamRoad {
  double speed;  /* vehicle speed [m/s] (> 0) */
  double width;  /* impulse length along the road [m] (> 0) */
  double height; /* impulse height [m] */
  double t0;     /* time the front tire meets the impulse [s] (>= 0) */
} fbBeamRoad;

/* Road height [m] and its rate [m/s] under support i at time t. */
void fb_beam_road(const fbBeamModel *m, const fbBeamRoad *r, size_t i, double t, double *z,
                  double *zdot);

/* Run settings of a forced response. */
typedef struct fbBeamRun {
  double t_end;      /* record length [s] */
  double fs;         /* output sampling rate [Hz] */
  double rtol;       /* CVODE relative tolerance [-] (0: 1e-8) */
  double atol;       /* CVODE absolute tolerance on displacements [m] (0: 1e-12); on rates x100 */
  double newmark_dt; /* Newmark step [s] (0: 1/(20 fs) capped by the impulse duration / 20) */
} fbBeamRun;

/* A forced response record: vertical accelerations at the output points and the unsprung
 * masses, the road under each support; sampled at t_k = k / fs, k = 0 .. n-1. */
typedef struct fbBeamResponse {
  size_t n;        /* samples */
  double fs;       /* sampling rate [Hz] */
  size_t npoint;   /* output points */
  size_t nsupport; /* supports */
  double *acc;     /* point accelerations [m/s^2] (n x npoint, row-major) */
  double *disp;    /* point displacements [m] (n x npoint) */
  double *acc_u;   /* unsprung accelerations [m/s^2] (n x nsupport) */
  double *road;    /* road height under each support [m] (n x nsupport) */
  double *energy;  /* total mechanical energy [J] (n) */
  long nsteps;     /* integrator steps taken */
} fbBeamResponse;

/* Modal superposition (paper Eq. 8) of basis b coupled with the unsprung masses (Eq. 9),
 * modal damping fb_beam_zeta on the elastic modes, integrated by CVODE BDF; the Newton
 * systems are solved directly through the Schur complement of their second-order structure
 * (dense LU of N + S unknowns). Numerical failure names the time. */
fbStatus fb_beam_forced(const fbBeamModel *m, const fbBeamBasis *b, const fbBeamRoad *road,
                        const fbBeamRun *run, fbBeamResponse *out, fbError *err);
/* Direct integration of the full FE model (coupled, fe_elements mesh) by Newmark average
 * acceleration; modal damping as the equivalent matrix M Phi diag(2 zeta w) Phi^T M of all
 * free-free FE modes, plus the discrete dampers. */
fbStatus fb_beam_newmark(const fbBeamModel *m, const fbBeamRoad *road, const fbBeamRun *run,
                         fbBeamResponse *out, fbError *err);
void fb_beam_response_free(fbBeamResponse *r);

/* RMSI (paper Eq. 10) of a[k * stride] (k < n) by fb_rmsi (flexbody/fb_signal.h) into
 * out[n] (NULL: not kept), and its peak and mean over the record; NaN on bad arguments. */
void fb_beam_rmsi(const double *a, size_t n, size_t stride, double fs, double window_s, double *out,
                  double *peak, double *mean);

/* ---- the stiffened-region study ---- */

/* Study settings: a region of given length and increments whose centre moves over
 * positions (fractions of L), on the model without its own regions; and a scaling of the
 * model's front and rear regions (centre before / after L/2) increments by factors. */
typedef struct fbBeamStudy {
  size_t npos;      /* number of positions */
  double pos[32];   /* region centres as fractions of L [-] */
  double length;    /* moving region length [m] */
  double d_EI;      /* moving region stiffness increment [N m^2] */
  double d_m;       /* moving region mass increment [kg/m] */
  size_t nscale;    /* number of scale factors */
  double scale[16]; /* factors on the front or rear region increments [-] */
  size_t nmode;     /* modes in the modal superposition */
  double window_s;  /* RMSI window [s] */
} fbBeamStudy;

/* One case of the study: RMSI peak and mean [m/s^2] per output point. */
typedef struct fbBeamStudyCase {
  int kind;                             /* 0: moving region, 1: front scaled, 2: rear scaled */
  double value;                         /* position fraction (kind 0) or scale factor */
  double rmsi_peak[FB_BEAM_MAX_POINTS]; /* [m/s^2] */
  double rmsi_mean[FB_BEAM_MAX_POINTS]; /* [m/s^2] */
} fbBeamStudyCase;

/* Runs npos + 2 nscale cases into cases (caller array of that size). */
fbStatus fb_beam_study(const fbBeamModel *m, const fbBeamStudy *s, const fbBeamRoad *road,
                       const fbBeamRun *run, fbBeamStudyCase *cases, fbError *err);

#ifdef __cplusplus
}
#endif
#endif
