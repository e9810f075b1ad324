/* The tires' horizontal forces at the rolling speed V in the linear model, as first-order
 * states: per tire the longitudinal and lateral carcass deflections u (tire_model.c: u' = -V_s
 * - (V / sigma) u, force (C / sigma) u + c (-V_s - (V / sigma) u)) and the wheel's spin (its
 * inertia turned by the tire's moment about the spin axis), the contact's slip velocity V_s
 * from the coordinates' rates and the spin. The force evaluation's at-rest tire (free to roll:
 * no longitudinal deflection; the lateral deflection a spring on the contact's material point;
 * spin held in the carcass dampers) is taken out of K and C first. The model in first-order
 * form z = (q, q', u_x, u_y, spin): z' = A z + B0 u + B1 u' for the road heights u. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_base.h"
#include "linear_internal.h"
#include "tire_internal.h"
/* last: lapacke.h's complex.h I would clash with ODE's dMass field */
#include <complex.h>
#include <lapacke.h>
#undef I

/* Per coordinate j the generalised force of a unit force along e at the contact point (the
 * force at the wheel centre, its moment about the spin axis to the wheel, the rest to the
 * knuckle), which is also the contact point's velocity along e per unit rate (the wheel not
 * dragged about its bearing): a[j] = e.v_wc + w.((arm x e) - ((arm x e).s) s). */
static void fr_tire_dir(const frLinear *l, const frStatic *s, int kn, const double r_wc[3],
                        const double arm[3], const double sp[3], const double e[3], double *a) {
  double ax[3], dx[6 * FR_BODY_COUNT], v[3];
  fb_cross3(arm, e, ax);
  double as = fb_dot3(ax, sp);
  for (int k = 0; k < 3; k++)
    ax[k] -= as * sp[k];
  int slot = -1;
  for (size_t b = 0; b < l->nb; b++)
    if (l->body[b] == kn) slot = (int)b;
  for (size_t j = 0; j < l->n; j++) {
    for (size_t q = 0; q < l->nx; q++)
      dx[q] = l->N[q * l->n + j];
    fr_static_point_rate(s, dx, kn, r_wc, v);
    a[j] = fb_dot3(e, v) + (slot >= 0 ? fb_dot3(dx + 6 * slot + 3, ax) : 0.0);
  }
}

void fr_linear_tire_take(frLinear *l, const frVehicle *v, const frStatic *s,
                         const frStaticSpec *sp) {
  size_t n = l->n;
  for (int c = 0; c < l->nin; c++) {
    int i = l->in_corner[c], kn = fr_body_index(i, FR_ROLE_KNUCKLE);
    const frCornerData *d = &v->d.c[i];
    const frTireParams *p = &v->model->corner[i].tire;
    double slope = d->out.road_slope, nn = sqrt(1.0 + slope * slope);
    double nrm[3] = {-slope / nn, 0.0, 1.0 / nn}, lat[3], lon[3], arm[3], dx[6 * FR_BODY_COUNT];
    const double *spin = v->d.wheel[i].spin, *wc = v->d.wheel[i].wc;
    double sn = fb_dot3(spin, nrm);
    for (int k = 0; k < 3; k++)
      lat[k] = spin[k] - sn * nrm[k];
    double ln = fb_norm3(lat);
    for (int k = 0; k < 3; k++)
      lat[k] /= ln;
    fb_cross3(lat, nrm, lon);
    double rho = p->r0 - (wc[2] - d->out.road_height) * nrm[2];
    double rl = p->r0 - (rho > 0.0 ? rho : 0.0);
    for (int k = 0; k < 3; k++)
      arm[k] = -rl * nrm[k];
    double *alon = l->tire_a + (size_t)(3 * c) * n, *alat = alon + n, *blat = alat + n;
    fr_tire_dir(l, s, kn, v->geo.c[i].r_wc_knuckle, arm, spin, lon, alon);
    fr_tire_dir(l, s, kn, v->geo.c[i].r_wc_knuckle, arm, spin, lat, alat);
    /* the at-rest lateral deflection's material point, a knuckle point */
    for (size_t j = 0; j < n; j++) {
      double rate[3];
      for (size_t q = 0; q < l->nx; q++)
        dx[q] = l->N[q * n + j];
      fr_static_point_rate(s, dx, kn, sp->tire_r[i], rate);
      blat[j] = fb_dot3(lat, rate);
    }
    double sa[3], ml[3];
    fb_cross3(spin, arm, sa);
    fb_cross3(arm, lon, ml);
    frLinTire *t = &l->tire[c];
    t->d_spin = fb_dot3(lon, sa);  /* contact velocity along lon per unit spin [m] */
    t->m_spin = fb_dot3(ml, spin); /* spin moment per unit longitudinal force [m] */
    t->kx = p->c_kappa / p->sigma_x, t->ky = p->c_alpha / p->sigma_y;
    t->cx = p->c_x, t->cy = p->c_y;
    t->bx = l->speed / p->sigma_x, t->by = l->speed / p->sigma_y;
    t->inertia = v->geo.c[i].spin_inertia;
  }
}

/* Solve S y = b for upper Hessenberg S (ns x ns, overwritten) and nin right-hand sides b
 * (ns x nin, overwritten by y): elimination of the subdiagonal with the larger of each two
 * neighbouring rows as the pivot, then back substitution. 0 where S is singular. */
static int fr_hess_solve(size_t ns, size_t nin, double complex *S, double complex *b) {
  for (size_t k = 0; k + 1 < ns; k++) {
    double complex *r0 = S + k * ns, *r1 = S + (k + 1) * ns;
    if (cabs(r1[k]) > cabs(r0[k])) {
      for (size_t j = k; j < ns; j++) {
        double complex t = r0[j];
        r0[j] = r1[j], r1[j] = t;
      }
      for (size_t c = 0; c < nin; c++) {
        double complex t = b[k * nin + c];
        b[k * nin + c] = b[(k + 1) * nin + c], b[(k + 1) * nin + c] = t;
      }
    }
    if (r0[k] == 0.0) return 0;
    double complex f = r1[k] / r0[k];
    for (size_t j = k; j < ns; j++)
      r1[j] -= f * r0[j];
    for (size_t c = 0; c < nin; c++)
      b[(k + 1) * nin + c] -= f * b[k * nin + c];
  }
  for (size_t i = ns; i-- > 0;) {
    if (S[i * ns + i] == 0.0) return 0;
    for (size_t c = 0; c < nin; c++) {
      double complex a = b[i * nin + c];
      for (size_t j = i + 1; j < ns; j++)
        a -= S[i * ns + j] * b[j * nin + c];
      b[i * nin + c] = a / S[i * ns + i];
    }
  }
  return 1;
}

/* out (n x m) = M^-1 R (n x m). */
static frStatus fr_minv(const frLinear *l, const double *R, size_t m, double *out, frError *err) {
  size_t n = l->n;
  double *Mf = malloc(n * n * sizeof *Mf);
  lapack_int *piv = malloc(n * sizeof *piv);
  frStatus st = Mf && piv ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) {
    memcpy(Mf, l->M, n * n * sizeof *Mf);
    memcpy(out, R, n * m * sizeof *out);
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)m, Mf,
                                    (lapack_int)n, piv, out, (lapack_int)m);
    if (info != 0)
      st = fr_error_set(err, FR_ERR_NUMERIC, "linear: the mass matrix is singular (dgesv %d)",
                        (int)info);
  }
  free(Mf), free(piv);
  return st;
}

/* R (n x ns): the second-order rows' right-hand side -K' q - C v + tire forces; B (n x 2 nin):
 * Bk then Bc. */
static void fr_state_rhs(const frLinear *l, size_t ns, double *R, double *B) {
  size_t n = l->n, nin = (size_t)l->nin;
  int ts = l->opt.tire_states;
  memset(R, 0, n * ns * sizeof *R);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      R[i * ns + j] = -l->K[i * n + j];
      R[i * ns + n + j] = -l->C[i * n + j];
    }
  for (size_t c = 0; ts && c < nin; c++) {
    const frLinTire *t = &l->tire[c];
    const double *alon = l->tire_a + 3 * c * n, *alat = alon + n, *blat = alat + n;
    size_t ux = 2 * n + c, uy = 2 * n + nin + c, om = 2 * n + 2 * nin + c;
    for (size_t i = 0; i < n; i++) {
      for (size_t j = 0; j < n; j++) /* the at-rest lateral spring out */
        R[i * ns + j] += t->ky * alat[i] * blat[j];
      R[i * ns + ux] = alon[i] * (t->kx - t->cx * t->bx);
      R[i * ns + uy] = alat[i] * (t->ky - t->cy * t->by);
      R[i * ns + om] = -alon[i] * t->cx * t->d_spin;
    }
  }
  for (size_t i = 0; i < n; i++)
    for (size_t c = 0; c < nin; c++) {
      B[i * 2 * nin + c] = l->Bk[i * nin + c];
      B[i * 2 * nin + nin + c] = l->Bc[i * nin + c];
    }
}

/* The first-order rows of the tire states and the spins. */
static void fr_state_tires(const frLinear *l, size_t ns, double *A) {
  size_t n = l->n, nin = (size_t)l->nin;
  for (size_t c = 0; c < nin; c++) {
    const frLinTire *t = &l->tire[c];
    const double *alon = l->tire_a + 3 * c * n, *alat = alon + n;
    size_t ux = 2 * n + c, uy = 2 * n + nin + c, om = 2 * n + 2 * nin + c;
    for (size_t j = 0; j < n; j++) {
      A[ux * ns + n + j] = -alon[j];
      A[uy * ns + n + j] = -alat[j];
      A[om * ns + n + j] = -t->m_spin * t->cx * alon[j] / t->inertia;
    }
    A[ux * ns + om] = -t->d_spin, A[ux * ns + ux] = -t->bx;
    A[uy * ns + uy] = -t->by;
    A[om * ns + ux] = t->m_spin * (t->kx - t->cx * t->bx) / t->inertia;
    A[om * ns + om] = -t->m_spin * t->cx * t->d_spin / t->inertia;
  }
}

frStatus fr_linear_state(frLinear *l, frError *err) {
  size_t n = l->n, nin = (size_t)l->nin;
  size_t ns = 2 * n + (l->opt.tire_states ? 3 * nin : 0);
  l->ns = ns;
  l->A = calloc(ns * ns, sizeof *l->A);
  l->B0 = calloc(ns * nin, sizeof *l->B0), l->B1 = calloc(ns * nin, sizeof *l->B1);
  double *R = malloc(n * ns * sizeof *R), *B = malloc(n * 2 * nin * sizeof *B);
  double *MR = malloc(n * ns * sizeof *MR), *MB = malloc(n * 2 * nin * sizeof *MB);
  frStatus st = l->A && l->B0 && l->B1 && R && B && MR && MB
                    ? FR_OK
                    : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) {
    fr_state_rhs(l, ns, R, B);
    st = fr_minv(l, R, ns, MR, err);
  }
  if (st == FR_OK) st = fr_minv(l, B, 2 * nin, MB, err);
  if (st == FR_OK) {
    for (size_t i = 0; i < n; i++) {
      l->A[i * ns + n + i] = 1.0;
      memcpy(l->A + (n + i) * ns, MR + i * ns, ns * sizeof *l->A);
      memcpy(l->B0 + (n + i) * nin, MB + i * 2 * nin, nin * sizeof *l->B0);
      memcpy(l->B1 + (n + i) * nin, MB + i * 2 * nin + nin, nin * sizeof *l->B1);
    }
    if (l->opt.tire_states) fr_state_tires(l, ns, l->A);
  }
  free(R), free(B), free(MR), free(MB);
  return st;
}

/* The receptances' plan: A = Q H Q^T with H upper Hessenberg (dgehrd, dorghr), Q^T B0, Q^T B1
 * and the coordinates' rows of Q, so each frequency solves (i w I - H) y = Q^T (B0 + i w B1)
 * in O(ns^2) (Hessenberg elimination, partial pivoting between neighbouring rows). */
frStatus fr_linear_plan(frLinear *l, frError *err) {
  size_t ns = l->ns, nin = (size_t)l->nin;
  l->H = malloc(ns * ns * sizeof *l->H), l->Q = malloc(ns * ns * sizeof *l->Q);
  l->QB0 = calloc(ns * nin, sizeof *l->QB0), l->QB1 = calloc(ns * nin, sizeof *l->QB1);
  double *tau = malloc((ns + 1) * sizeof *tau);
  if (!l->H || !l->Q || !l->QB0 || !l->QB1 || !tau) {
    free(tau);
    return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  }
  memcpy(l->H, l->A, ns * ns * sizeof *l->H);
  lapack_int info = LAPACKE_dgehrd(LAPACK_ROW_MAJOR, (lapack_int)ns, 1, (lapack_int)ns, l->H,
                                   (lapack_int)ns, tau);
  if (info == 0) {
    memcpy(l->Q, l->H, ns * ns * sizeof *l->Q);
    info = LAPACKE_dorghr(LAPACK_ROW_MAJOR, (lapack_int)ns, 1, (lapack_int)ns, l->Q, (lapack_int)ns,
                          tau);
  }
  free(tau);
  if (info != 0)
    return fr_error_set(err, FR_ERR_NUMERIC, "linear: the Hessenberg reduction failed (%d)",
                        (int)info);
  for (size_t i = 0; i < ns; i++)
    for (size_t j = 0; j + 1 < i; j++)
      l->H[i * ns + j] = 0.0; /* below the subdiagonal: the reflectors, now in Q */
  for (size_t i = 0; i < ns; i++)
    for (size_t c = 0; c < nin; c++)
      for (size_t k = 0; k < ns; k++) {
        l->QB0[i * nin + c] += l->Q[k * ns + i] * l->B0[k * nin + c];
        l->QB1[i * nin + c] += l->Q[k * ns + i] * l->B1[k * nin + c];
      }
  return FR_OK;
}

frStatus fr_linear_receptance(const frLinear *l, double w, double *X, double *Z, frError *err) {
  size_t ns = l->ns, nin = (size_t)l->nin, n = l->n;
  double complex *S = malloc(ns * ns * sizeof *S), *y = (double complex *)Z;
  if (!S) return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  for (size_t i = 0; i < ns; i++) {
    for (size_t j = 0; j < ns; j++)
      S[i * ns + j] = (i == j ? _Complex_I * w : 0.0) - l->H[i * ns + j];
    for (size_t c = 0; c < nin; c++)
      y[i * nin + c] = l->QB0[i * nin + c] + _Complex_I * w * l->QB1[i * nin + c];
  }
  frStatus st = fr_hess_solve(ns, nin, S, y) ? FR_OK
                                             : fr_error_set(err, FR_ERR_NUMERIC,
                                                            "linear: the state matrix is "
                                                            "singular at %g Hz",
                                                            w / (2 * M_PI));
  double complex *x = (double complex *)X;
  for (size_t i = 0; st == FR_OK && i < n; i++) /* the coordinates' rows of Q y */
    for (size_t c = 0; c < nin; c++) {
      double complex a = 0.0;
      for (size_t k = 0; k < ns; k++)
        a += l->Q[i * ns + k] * y[k * nin + c];
      x[i * nin + c] = a;
    }
  free(S);
  return st;
}
