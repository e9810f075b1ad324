/* The linearised vehicle inside the library (flexride/linear.h): its coordinates, matrices,
 * road input and output maps, modes and their energy shares, shared by the build
 * (linear_vehicle.c), the mode names (linear_modes.c) and the files (linear_out.c). */
#ifndef FLEXRIDE_LINEAR_INTERNAL_H
#define FLEXRIDE_LINEAR_INTERNAL_H

#include "flexride/linear.h"
#include "vehicle_internal.h"

#define FR_LIN_NAME 64
#define FR_LIN_RIGID_HZ 0.01 /* modes below it: rigid-body motion (the free fore-aft roll) */

/* A tire's horizontal forces as states at speed (linear_tire.c). */
typedef struct frLinTire {
  double kx, ky;  /* carcass springs C / sigma [N/m] */
  double cx, cy;  /* carcass dampers [N s/m] */
  double bx, by;  /* relaxation rates V / sigma [1/s] */
  double d_spin;  /* contact velocity along the longitudinal axis per unit spin [m] */
  double m_spin;  /* moment about the spin axis per unit longitudinal force [m] */
  double inertia; /* the wheel's spin inertia [kg m^2] */
} frLinTire;

struct frLinear {
  frLinearOptions opt;
  size_t n;                /* minimal coordinates */
  size_t nb, nx;           /* free bodies, their pose rates (6 nb) */
  int body[FR_BODY_COUNT]; /* slot -> body index */
  char body_name[FR_BODY_COUNT][FR_LIN_NAME];
  double *N;         /* null space of the joints' Jacobian: pose rates per coordinate (nx x n) */
  double *Mx;        /* the bodies' mass matrices in pose rates (nx x nx, block diagonal) */
  double *M, *C, *K; /* n x n [kg.., N s/m.., N/m..] */
  int nin;           /* road inputs: the corners on */
  int in_corner[FR_CORNER_COUNT];
  double *Bk, *Bc; /* road height and its rate to generalised force (n x nin) */
  size_t npoint;   /* measurement points */
  char point_name[FR_POINT_MAX][32];
  double *P;        /* their velocity per coordinate rate (3 npoint x n), world */
  double *Fq, *Fv;  /* tire loads per coordinate and its rate (nin x n) [N/..] */
  double *Fu, *Fud; /* tire loads per road height and its rate (nin x nin) */
  frLinTire tire[FR_CORNER_COUNT];
  double *tire_a;      /* per input: a_lon, a_lat, b_lat (n each): the contact's generalised
                          directions and the at-rest lateral spring's material point */
  size_t ns;           /* first-order states: q, q', then per tire u_x, u_y, spin */
  double *A, *B0, *B1; /* z' = A z + B0 u + B1 u' (ns x ns, ns x nin) */
  double *H, *Q;       /* A = Q H Q^T, H upper Hessenberg (ns x ns) */
  double *QB0, *QB1;   /* Q^T B0, Q^T B1 (ns x nin) */
  size_t nmode, nreal, nrigid;
  frLinMode *mode; /* the elastic modes (rigid-body ones dropped) */
  double *shape;   /* their shapes, n complex each */
  char (*name)[FR_LIN_NAME];
  double (*share)[FR_BODY_COUNT]; /* kinetic energy share per body slot [-] */
  double (*chassis)[6];           /* the chassis share split: x y z roll pitch yaw [-] */
  /* the build's figures */
  double speed;          /* the scenario's [m/s] */
  int flexible;          /* 1: the case's body is flexible (held rigid at its static deflection) */
  double f_res, m_res;   /* equilibrium residual [N, N m] */
  double k_diff, c_diff; /* largest relative change of a column between steps h and h/2 */
  double h_pose, h_vel;  /* the steps' largest pose [m or rad] and velocity [m/s, rad/s] */
  long nevals;
  /* the scenario's ISO 8608 road (linear_psd.c) */
  size_t road_bands;  /* its bands (0: the road has none) */
  double *road_n;     /* per band: n_i [cycles/m], amplitude [m] (2 bands) */
  int road_identical; /* 1: both tracks the same profile */
  double wheelbase;   /* [m] */
  double wall_s;
};

/* The residual r (6 per free body, at rest) is an equilibrium (FR_OK), else FR_ERR_NUMERIC
 * naming the largest component and its body (l->f_res, l->m_res set). */
frStatus fr_linear_check_eq(frLinear *l, const double *r, frError *err);
/* The outputs at w of the receptances X (n x nin): the points' accelerations (3 npoint) then
 * the tire loads (nin), each x nin complex, into Y (linear_out.c). */
void fr_linear_outputs(const frLinear *l, double w, const double _Complex *X, double _Complex *Y);
/* The scenario's first ISO 8608 road feature's bands (none: road_bands 0) and the wheelbase;
 * psd.csv and summary.json of the response to it (nothing without one or at rest). */
void fr_linear_road_take(frLinear *l, const frCase *c);
frStatus fr_linear_psd_write(const frLinear *l, const char *dir, frError *err);
/* The tires at speed (linear_tire.c): their directions at the settled state; the first-order
 * model (A, B0, B1; without tire states: q, q' alone); the receptance X (n x nin complex, the
 * coordinates' rows of Z, ns x nin complex work) at w. */
void fr_linear_tire_take(frLinear *l, const frVehicle *v, const frStatic *s,
                         const frStaticSpec *sp);
frStatus fr_linear_state(frLinear *l, frError *err);
frStatus fr_linear_plan(frLinear *l, frError *err);
frStatus fr_linear_receptance(const frLinear *l, double w, double *X, double *Z, frError *err);
/* Name the modes and their energy shares (l->mode, l->shape set). */
void fr_linear_name_modes(frLinear *l);

#endif
