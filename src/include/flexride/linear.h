/* The vehicle in the frequency domain: its equations of motion linearised about the static
 * equilibrium at rest (M q'' + C q' + K q = Bk u + Bc u', q the minimal coordinates of the
 * jointed bodies, u the road height under each tire), the damped modes named by their
 * dominant motion, and the frequency responses from the road to the measurement points'
 * accelerations and to the tire loads; the files modes.csv, modes.json and frf.csv. The
 * frequency-domain core (eigenvalues and FRFs of any M, C, K) works on plain matrices.
 * Definitions, steps and what is left out: docs/linear.md. */
#ifndef FLEXRIDE_LINEAR_H
#define FLEXRIDE_LINEAR_H

#include <stddef.h>

#include "flexride/flexride.h"
#include "flexride/run.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- the frequency-domain core (row-major n x n matrices) ---- */
/* One damped mode: an eigenvalue lambda = -zeta wn + i wd of the state-space matrix
 * [0 I; -M^-1 K  -M^-1 C] with wd > 0 (a complex pair's upper one), and its shape. */
typedef struct frLinMode {
  double freq_hz;   /* undamped natural frequency |lambda| / 2 pi [Hz] */
  double damped_hz; /* damped frequency Im lambda / 2 pi [Hz] */
  double zeta;      /* damping ratio -Re lambda / |lambda| [-] */
  double re, im;    /* lambda [1/s] */
} frLinMode;

/* The damped modes of M, C, K (LAPACKE_dgeev on the state-space matrix), sorted by
 * frequency, at most n of them into modes; shapes (may be NULL): mode j's displacement
 * shape, n complex values (re, im interleaved) from shapes + 2 n j, scaled to a largest
 * component of 1. *nmode gets the number of complex pairs; *nreal (may be NULL) the real
 * eigenvalues (overdamped or rigid-body motion). FR_ERR_NUMERIC where M is singular or LAPACK
 * fails. */
frStatus fr_lin_modes(size_t n, const double *M, const double *C, const double *K, frLinMode *modes,
                      double *shapes, size_t *nmode, size_t *nreal, frError *err);
/* The receptance at circular frequency w [rad/s] for nin inputs: X = (K - w^2 M + i w C)^-1
 * (Bk + i w Bc), Bk and Bc n x nin (Bc may be NULL), X n x nin complex (re, im interleaved,
 * row-major). FR_ERR_NUMERIC where the matrix is singular at w. */
frStatus fr_lin_frf(size_t n, const double *M, const double *C, const double *K, size_t nin,
                    const double *Bk, const double *Bc, double w, double *X, frError *err);

/* The same for a first-order system z' = A z (ns x ns): the damped modes (at most ns / 2), the
 * shapes the first nshape entries of z (n complex each from shapes + 2 nshape j). */
frStatus fr_lin_modes_state(size_t ns, const double *A, size_t nshape, frLinMode *modes,
                            double *shapes, size_t *nmode, size_t *nreal, frError *err);
/* The response of z' = A z + B0 u + B1 u' at w [rad/s]: Z = (i w I - A)^-1 (B0 + i w B1), B0
 * and B1 ns x nin (B1 may be NULL), Z ns x nin complex (re, im interleaved). */
frStatus fr_lin_frf_state(size_t ns, const double *A, size_t nin, const double *B0,
                          const double *B1, double w, double *Z, frError *err);

/* ---- the linearised vehicle ---- */
typedef struct frLinearOptions {
  double f_lo, f_hi; /* FRF grid, log-spaced [Hz] (default 0.5, 80) */
  size_t nfreq;      /* FRF frequencies (default 500) */
  double speed;      /* the tires' rolling speed [m/s] (< 0, the default: the scenario's) */
  int tire_states;   /* 1 (default): the tires' relaxation and the wheels' spin as states;
                        0: the tires as at rest (free to roll, the lateral carcass spring) */
} frLinearOptions;
void fr_linear_options_default(frLinearOptions *o);

typedef struct frLinear frLinear;
/* The case's vehicle built, settled at rest on its road (the run's static solve), and
 * linearised there: FR_ERR_NUMERIC where it does not settle or the state reached is not an
 * equilibrium (the message names the largest residual), or where the stiffness or damping
 * differences at two steps disagree (names the coordinate). */
frStatus fr_linear_make(const frCase *c, const frLinearOptions *o, frLinear **out, frError *err);
/* A host's vehicle linearised at its present state on road: the state must be its static
 * equilibrium at rest (as fr_vehicle_settle leaves it; the joints' reactions that balance the
 * forces best leave at most 1e-3 of the weight, else FR_ERR_NUMERIC naming the residual, its
 * body and component); the equilibrium is then solved again from there to the static
 * solver's tolerance (rolling, with the tires' lateral deflections relaxed) and the vehicle
 * left at it. The tires roll at o->speed (< 0: at rest); no road response (psd) without a
 * case. */
frStatus fr_linear_vehicle(frVehicle *v, const frRoad *road, const frLinearOptions *o,
                           frLinear **out, frError *err);
void fr_linear_free(frLinear *l);
/* Minimal coordinates, and M, C, K (row-major n x n, owned by l). */
size_t fr_linear_dof(const frLinear *l);
const double *fr_linear_matrix(const frLinear *l, char which); /* 'M', 'C' or 'K' */
/* The modes found (sorted by frequency) and mode j's name ("bounce", "FL wheel hop"). */
size_t fr_linear_mode_count(const frLinear *l);
const frLinMode *fr_linear_mode(const frLinear *l, size_t j);
const char *fr_linear_mode_name(const frLinear *l, size_t j);
/* modes.csv, modes.json and frf.csv into dir. */
frStatus fr_linear_write(const frLinear *l, const char *dir, frError *err);

#ifdef __cplusplus
}
#endif

#endif
