/* The vehicle linearised about its static equilibrium at rest: the case's run settled (its
 * static solve), the equilibrium solved again with every body free and the tires' lateral
 * springs measured from there, then in minimal coordinates (an orthonormal basis of the null
 * space of the joints' Jacobian, SVD) M from the bodies' mass matrices and K, C by central
 * differences of the force evaluation (fr_static_eval) over the coordinates and their rates,
 * each at steps h and h/2 combined by Richardson and compared; the road input from the tire
 * element alone (fr_tire_eval at the road height and the wheel's rate moved). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_base.h"
#include "linear_internal.h"
#include "sim_run_internal.h"
#include "tire_internal.h"
/* last: complex.h's I (through lapacke.h) would clash with ODE's dMass field */
#include <lapacke.h>
#undef I

#define FR_LIN_H_POSE 1e-4    /* largest pose change of a stiffness step [m or rad] */
#define FR_LIN_H_VEL 1e-4     /* largest velocity of a damping step [m/s or rad/s] */
#define FR_LIN_STEP_TOL 1e-3  /* steps h and h/2 agree within it (of the largest column) */
#define FR_LIN_EQ_FTOL 1e-6   /* equilibrium: force residual [N] */
#define FR_LIN_EQ_MTOL 1e-6   /* equilibrium: moment residual [N m] */
#define FR_LIN_GIVEN_TOL 1e-3 /* the given state: residual at most this share of the weight */
#define FR_LIN_RANK_TOL 1e-10 /* joint Jacobian rank: singular values above it (of the largest) */

void fr_linear_options_default(frLinearOptions *o) {
  o->f_lo = 0.5, o->f_hi = 80.0, o->nfreq = 500;
  o->speed = -1.0, o->tire_states = 1;
}

/* The static problem of the whole vehicle at rest at its present pose (as
 * fr_vehicle_settle_static poses it), the tires' lateral springs holding the lateral
 * deflection they have (keep; the contact's material point that far along the lateral axis)
 * or none (the deflection a rolling tire relaxes). */
static void fr_linear_spec(frVehicle *v, const frRoad *road, int keep, frStaticSpec *sp) {
  memset(sp, 0, sizeof *sp);
  for (int k = 0; k < FR_BODY_COUNT; k++)
    if (v->body[k]) sp->free_mask |= 1u << k;
  sp->road = road;
  sp->fix_x = 1, sp->x_fixed = v->d.body[FR_BODY_CHASSIS].pos[0];
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(v->model, i)) continue;
    int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
    double wc[3], d[3], s[3], lat[3];
    fr_wheel_centre(v, i, wc, NULL);
    memcpy(sp->tire_p0[i], wc, sizeof wc);
    sp->tire_p0[i][2] = v->d.c[i].out.road_height;
    fb_sub3(sp->tire_p0[i], v->d.body[kn].pos, d);
    fr_ode_rot_t(v->d.rot[kn], d, sp->tire_r[i]);
    /* u_y = -(P - P0).lat: P0 = P + u_y lat (lat the spin axis in the road plane) */
    double slope = v->d.c[i].out.road_slope, nn = sqrt(1.0 + slope * slope);
    double n[3] = {-slope / nn, 0.0, 1.0 / nn};
    fr_wheel_axis_left(v, i, s);
    double sn = fb_dot3(s, n);
    for (int k = 0; k < 3; k++)
      lat[k] = s[k] - sn * n[k];
    double ln = fb_norm3(lat), uy = keep ? v->d.c[i].tire.uy : 0.0;
    for (int k = 0; k < 3; k++)
      sp->tire_p0[i][k] += uy * lat[k] / ln;
  }
}

/* The residual at rest r (6 nb + m) is an equilibrium, else FR_ERR_NUMERIC naming the body
 * and the component of the largest. */
frStatus fr_linear_check_eq(frLinear *l, const double *r, frError *err) {
  size_t worst = 0;
  double e = 0.0;
  l->f_res = l->m_res = 0.0;
  for (size_t q = 0; q < l->nx; q++) {
    double a = fabs(r[q]), tol = q % 6 < 3 ? FR_LIN_EQ_FTOL : FR_LIN_EQ_MTOL;
    if (q % 6 < 3)
      l->f_res = fmax(l->f_res, a);
    else
      l->m_res = fmax(l->m_res, a);
    if (!(a <= e) && !(a <= tol)) e = isfinite(a) ? a : INFINITY, worst = q;
  }
  if (e == 0.0) return FR_OK;
  static const char *const comp[6] = {"force x",  "force y",  "force z",
                                      "moment x", "moment y", "moment z"};
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "linear: the state is not an equilibrium: residual %.3g %s on the %s (%s; "
                      "tolerance %g)",
                      e, worst % 6 < 3 ? "N" : "N m", l->body_name[worst / 6], comp[worst % 6],
                      worst % 6 < 3 ? FR_LIN_EQ_FTOL : FR_LIN_EQ_MTOL);
}

/* N: an orthonormal basis of the null space of the joints' Jacobian J (m x nx), the chassis x
 * hold's row xrow left out (the vehicle free to roll fore and aft). */
static frStatus fr_linear_nullspace(frLinear *l, const double *J, int m, int xrow, frError *err) {
  size_t nx = l->nx, mr = 0;
  double *A = malloc(((size_t)m + 1) * nx * sizeof *A), *s = malloc((nx + 1) * sizeof *s);
  double *Vt = malloc(nx * nx * sizeof *Vt), *sup = malloc((nx + 1) * sizeof *sup);
  frStatus st =
      A && s && Vt && sup ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  for (int i = 0; st == FR_OK && i < m; i++)
    if (i != xrow) memcpy(A + nx * mr++, J + nx * (size_t)i, nx * sizeof *A);
  size_t rank = 0;
  if (st == FR_OK && mr > 0) {
    lapack_int info = LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', (lapack_int)mr, (lapack_int)nx, A,
                                     (lapack_int)nx, s, NULL, 1, Vt, (lapack_int)nx, sup);
    if (info != 0)
      st = fr_error_set(err, FR_ERR_NUMERIC, "linear: the joints' SVD failed (dgesvd %d)",
                        (int)info);
    for (size_t k = 0; st == FR_OK && k < mr && k < nx; k++)
      rank += s[k] > FR_LIN_RANK_TOL * s[0];
  } else if (st == FR_OK) {
    for (size_t k = 0; k < nx * nx; k++)
      Vt[k] = k / nx == k % nx;
  }
  l->n = nx - rank;
  if (st == FR_OK && !(l->N = malloc(nx * l->n * sizeof *l->N)))
    st = fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  for (size_t j = 0; st == FR_OK && j < l->n; j++)
    for (size_t q = 0; q < nx; q++)
      l->N[q * l->n + j] = Vt[(rank + j) * nx + q];
  free(A), free(s), free(Vt), free(sup);
  return st;
}

/* Mx: each free body's mass and its inertia about the centre of mass in world axes. */
static void fr_linear_mass(frLinear *l, const frVehicle *v) {
  memset(l->Mx, 0, l->nx * l->nx * sizeof *l->Mx);
  for (size_t j = 0; j < l->nb; j++) {
    int k = l->body[j];
    double mass, Ib[9];
    fr_body_mass_get(v, k, &mass, Ib);
    const double *R = v->d.rot[k];
    size_t o = 6 * j;
    for (int a = 0; a < 3; a++) {
      l->Mx[(o + a) * l->nx + o + a] = mass;
      for (int b = 0; b < 3; b++) {
        double x = 0.0; /* R I R^T, ODE's 3x4 rows */
        for (int p = 0; p < 3; p++)
          for (int q = 0; q < 3; q++)
            x += R[4 * a + p] * Ib[3 * p + q] * R[4 * b + q];
        l->Mx[(o + 3 + a) * l->nx + o + 3 + b] = x;
      }
    }
  }
}

/* out (n x n) = N^T A N for A nx x nx. */
static void fr_linear_project(const frLinear *l, const double *A, double *out) {
  size_t n = l->n, nx = l->nx;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double x = 0.0;
      for (size_t p = 0; p < nx; p++) {
        double ap = 0.0;
        for (size_t q = 0; q < nx; q++)
          ap += A[p * nx + q] * l->N[q * n + j];
        x += l->N[p * n + i] * ap;
      }
      out[i * n + j] = x;
    }
}

typedef struct frLinWork {
  frStatic *s;
  frStaticSpec *sp;
  frVehicle *v;
  double *dx, *r1, *r2;
} frLinWork;

/* Column j of the stiffness (vel 0) or damping (vel 1) at step h: -N^T (r(+h) - r(-h)) / 2h
 * into col (n), the tire loads' derivative into fz (nin). */
static frStatus fr_linear_column(frLinear *l, frLinWork *w, size_t j, int vel, double h,
                                 double *col, double *fz, frError *err) {
  double f1[FR_CORNER_COUNT], f2[FR_CORNER_COUNT];
  for (size_t q = 0; q < l->nx; q++)
    w->dx[q] = h * l->N[q * l->n + j];
  for (int sg = 0; sg < 2; sg++) {
    double *r = sg ? w->r2 : w->r1, *f = sg ? f2 : f1;
    if (sg)
      for (size_t q = 0; q < l->nx; q++)
        w->dx[q] = -w->dx[q];
    frStatus st = vel ? fr_static_eval(w->s, w->sp, NULL, 0.0, w->dx, r, NULL, err)
                      : fr_static_eval(w->s, w->sp, w->dx, 1.0, NULL, r, NULL, err);
    if (st != FR_OK) return st;
    l->nevals++;
    for (int i = 0; i < l->nin; i++)
      f[i] = w->v->d.c[l->in_corner[i]].out.tire_fz;
  }
  for (size_t i = 0; i < l->n; i++) {
    double x = 0.0;
    for (size_t q = 0; q < l->nx; q++)
      x += l->N[q * l->n + i] * (w->r1[q] - w->r2[q]);
    col[i] = -x / (2.0 * h);
  }
  for (int i = 0; i < l->nin; i++)
    fz[i] = (f1[i] - f2[i]) / (2.0 * h);
  return FR_OK;
}

static double fr_norm(const double *x, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += x[i] * x[i];
  return sqrt(s);
}

/* K (vel 0) or C (vel 1) into A (n x n) and the tire loads' rows into F (nin x n): each
 * column at the steps h and h/2 (h: the largest pose change or velocity of the coordinate
 * at FR_LIN_H_POSE or FR_LIN_H_VEL), Richardson's (4 A_h/2 - A_h) / 3; FR_ERR_NUMERIC where
 * the two steps' columns differ by more than FR_LIN_STEP_TOL of the largest column. */
static frStatus fr_linear_diff(frLinear *l, frLinWork *w, int vel, double *A, double *F,
                               frError *err) {
  size_t n = l->n, nin = (size_t)l->nin;
  double *c1 = malloc(2 * n * sizeof *c1), *d = malloc(n * sizeof *d), big = 0.0, worst = 0.0;
  size_t wj = 0;
  frStatus st = c1 && d ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  for (size_t j = 0; st == FR_OK && j < n; j++) {
    double a = 0.0, f1[FR_CORNER_COUNT], f2[FR_CORNER_COUNT];
    for (size_t q = 0; q < l->nx; q++)
      a = fmax(a, fabs(l->N[q * n + j]));
    double h = (vel ? FR_LIN_H_VEL : FR_LIN_H_POSE) / a;
    st = fr_linear_column(l, w, j, vel, h, c1, f1, err);
    if (st == FR_OK) st = fr_linear_column(l, w, j, vel, 0.5 * h, c1 + n, f2, err);
    for (size_t i = 0; st == FR_OK && i < n; i++) {
      d[i] = c1[n + i] - c1[i];
      A[i * n + j] = (4.0 * c1[n + i] - c1[i]) / 3.0;
    }
    for (size_t i = 0; st == FR_OK && i < nin; i++)
      F[i * n + j] = (4.0 * f2[i] - f1[i]) / 3.0;
    double e = fr_norm(d, n);
    if (e > worst) worst = e, wj = j;
    for (size_t i = 0; i < n; i++)
      c1[i] = A[i * n + j];
    big = fmax(big, fr_norm(c1, n));
  }
  if (st == FR_OK && vel) l->c_diff = big > 0.0 ? worst / big : 0.0;
  if (st == FR_OK && !vel) l->k_diff = big > 0.0 ? worst / big : 0.0;
  if (st == FR_OK && big > 0.0 && worst > FR_LIN_STEP_TOL * big) {
    size_t q0 = 0; /* the coordinate's dominant body */
    for (size_t q = 0; q < l->nx; q++)
      if (fabs(l->N[q * n + wj]) > fabs(l->N[q0 * n + wj])) q0 = q;
    st = fr_error_set(err, FR_ERR_NUMERIC,
                      "linear: the %s differences at steps h and h/2 disagree by %.3g of the "
                      "largest column at coordinate %zu (mostly the %s): a force that is not "
                      "smooth at the equilibrium (a stop at contact, a tire at lift-off)",
                      vel ? "damping" : "stiffness", worst / big, wj + 1, l->body_name[q0 / 6]);
  }
  free(c1), free(d);
  return st;
}

/* The tire element of corner i at rest as the tire stage evaluates it, with the road height
 * moved by dh, its slope by ds and the wheel centre's vertical velocity by dv: the generalised
 * force on the knuckle (6: force, moment about its centre of mass; the moment about the spin axis
 * turns the wheel, not the knuckle) into g and the normal load into *fz. */
static void fr_linear_tire(const frVehicle *v, int i, double dh, double ds, double dv, double g[6],
                           double *fz) {
  const frCornerData *d = &v->d.c[i];
  int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
  frTireIn in;
  memcpy(in.wc, v->d.wheel[i].wc, sizeof in.wc);
  memcpy(in.vwc, v->d.wheel[i].vwc, sizeof in.vwc);
  memcpy(in.spin, v->d.wheel[i].spin, sizeof in.spin);
  memset(in.omega, 0, sizeof in.omega);
  in.vwc[2] += dv;
  in.height = d->out.road_height + dh;
  in.slope = d->out.road_slope + ds;
  frTireOut o;
  fr_tire_eval(&v->model->corner[i].tire, &in, 0.0, &d->tire, &o);
  double r[3], m[3], arm[3], t[3];
  fb_sub3(o.point, in.wc, r);
  fb_cross3(r, o.f, m);
  double ms = fb_dot3(m, in.spin);
  fb_sub3(in.wc, v->d.body[kn].pos, arm);
  fb_cross3(arm, o.f, t);
  for (int k = 0; k < 3; k++)
    g[k] = o.f[k], g[3 + k] = m[k] - ms * in.spin[k] + t[k];
  *fz = o.fz;
}

/* Bk, Bc and the tire loads' road terms: per corner the tire's derivatives (central, exact
 * for the linear vertical spring and damper) in road height (u raises the road: the tire's
 * deflection grows) and in its rate (the deflection rate grows as the wheel's falls); rolling
 * at V, the road's slope u' / V tilts the normal force (its horizontal part). */
static void fr_linear_road(frLinear *l, const frVehicle *v) {
  const double dh = 1e-5, dv = 1e-4;
  size_t n = l->n, nin = (size_t)l->nin;
  for (size_t c = 0; c < nin; c++) {
    int i = l->in_corner[c], slot = -1;
    for (size_t j = 0; j < l->nb; j++)
      if (l->body[j] == fr_body_index(i, FR_ROLE_KNUCKLE)) slot = (int)j;
    double g[6][6], fz[6], ds = 1e-6;
    fr_linear_tire(v, i, dh, 0.0, 0.0, g[0], &fz[0]);
    fr_linear_tire(v, i, -dh, 0.0, 0.0, g[1], &fz[1]);
    fr_linear_tire(v, i, 0.0, 0.0, dv, g[2], &fz[2]);
    fr_linear_tire(v, i, 0.0, 0.0, -dv, g[3], &fz[3]);
    fr_linear_tire(v, i, 0.0, ds, 0.0, g[4], &fz[4]);
    fr_linear_tire(v, i, 0.0, -ds, 0.0, g[5], &fz[5]);
    double per_rate = l->speed > 0.0 ? 1.0 / l->speed : 0.0; /* slope per road rate [s/m] */
    for (size_t q = 0; q < n; q++) {
      double bk = 0.0, bc = 0.0;
      for (int k = 0; k < 6 && slot >= 0; k++) {
        double nq = l->N[(6 * (size_t)slot + k) * n + q];
        bk += nq * (g[0][k] - g[1][k]) / (2 * dh);
        bc -= nq * (g[2][k] - g[3][k]) / (2 * dv);
        bc += nq * per_rate * (g[4][k] - g[5][k]) / (2 * ds);
      }
      l->Bk[q * nin + c] = bk, l->Bc[q * nin + c] = bc;
    }
    for (size_t r = 0; r < nin; r++)
      l->Fu[r * nin + c] = l->Fud[r * nin + c] = 0.0;
    l->Fu[c * nin + c] = (fz[0] - fz[1]) / (2 * dh);
    l->Fud[c * nin + c] = -(fz[2] - fz[3]) / (2 * dv);
  }
}

/* P: the measurement points' velocity (on the chassis, rigid) per coordinate rate. */
static void fr_linear_points(frLinear *l, const frVehicle *v, const frStatic *s) {
  size_t n = l->n;
  double *dx = malloc(l->nx * sizeof *dx), rate[3];
  l->npoint = v->model->npoint;
  for (size_t p = 0; p < l->npoint; p++)
    snprintf(l->point_name[p], sizeof l->point_name[p], "%s", v->model->point[p].name);
  for (size_t j = 0; dx && j < n; j++) {
    for (size_t q = 0; q < l->nx; q++)
      dx[q] = l->N[q * n + j];
    for (size_t p = 0; p < l->npoint; p++) {
      fr_static_point_rate(s, dx, FR_BODY_CHASSIS, v->geo.r_point[p], rate);
      for (int k = 0; k < 3; k++)
        l->P[(3 * p + k) * n + j] = rate[k];
    }
  }
  free(dx);
}

void fr_linear_free(frLinear *l) {
  if (!l) return;
  free(l->N), free(l->Mx), free(l->M), free(l->C), free(l->K), free(l->Bk), free(l->Bc);
  free(l->P), free(l->Fq), free(l->Fv), free(l->Fu), free(l->Fud), free(l->mode);
  free(l->shape), free(l->name), free(l->share), free(l->chassis), free(l->road_n);
  free(l->tire_a), free(l->A), free(l->B0), free(l->B1), free(l->H), free(l->Q), free(l->QB0);
  free(l->QB1);
  free(l);
}

static frStatus fr_linear_alloc(frLinear *l, frError *err) {
  size_t n = l->n, nx = l->nx, nin = (size_t)l->nin;
  l->Mx = malloc(nx * nx * sizeof *l->Mx);
  l->M = malloc(n * n * sizeof *l->M), l->C = malloc(n * n * sizeof *l->C);
  l->K = malloc(n * n * sizeof *l->K);
  l->Bk = malloc(n * nin * sizeof *l->Bk), l->Bc = malloc(n * nin * sizeof *l->Bc);
  l->P = malloc((3 * FR_POINT_MAX + 1) * n * sizeof *l->P);
  l->Fq = malloc(nin * n * sizeof *l->Fq), l->Fv = malloc(nin * n * sizeof *l->Fv);
  l->Fu = malloc(nin * nin * sizeof *l->Fu), l->Fud = malloc(nin * nin * sizeof *l->Fud);
  size_t nm = n + 3 * nin; /* complex pairs of the first-order model at most */
  l->mode = malloc(nm * sizeof *l->mode), l->shape = malloc(2 * n * nm * sizeof *l->shape);
  l->name = malloc(nm * sizeof *l->name), l->share = malloc(nm * sizeof *l->share);
  l->chassis = malloc(nm * sizeof *l->chassis);
  l->tire_a = malloc((3 * nin + 1) * n * sizeof *l->tire_a);
  if (l->Mx && l->M && l->C && l->K && l->Bk && l->Bc && l->P && l->Fq && l->Fv && l->Fu &&
      l->Fud && l->mode && l->shape && l->name && l->share && l->chassis && l->tire_a)
    return FR_OK;
  return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
}

/* The given state an equilibrium to FR_LIN_GIVEN_TOL of the weight: the forces at it (r, nx;
 * the joints' Jacobian J, m x nx) with the joints' reactions that balance them best (least
 * squares), else FR_ERR_NUMERIC naming the body and the component of the largest residual. */
static frStatus fr_linear_given(frLinear *l, const frVehicle *v, double *r, double *J, int m,
                                frError *err) {
  size_t nx = l->nx;
  double *Jt = malloc(nx * ((size_t)m + 1) * sizeof *Jt), *b = malloc(nx * sizeof *b);
  if (!Jt || !b) {
    free(Jt), free(b);
    return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  }
  for (size_t q = 0; q < nx; q++) {
    b[q] = -r[q];
    for (int i = 0; i < m; i++)
      Jt[q * (size_t)m + (size_t)i] = J[(size_t)i * nx + q];
  }
  lapack_int info = m > 0 ? LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)nx, (lapack_int)m, 1,
                                          Jt, (lapack_int)m, b, 1)
                          : 0;
  for (size_t q = 0; q < nx && info == 0; q++) /* r + J^T lambda */
    for (int i = 0; i < m; i++)
      r[q] += J[(size_t)i * nx + q] * b[i];
  free(Jt), free(b);
  if (info != 0)
    return fr_error_set(err, FR_ERR_NUMERIC, "linear: the joints' reactions (dgels %d)", (int)info);
  double W = FR_LIN_GIVEN_TOL * fr_vehicle_model_mass(v->model) * 9.81;
  size_t worst = 0;
  for (size_t q = 0; q < nx; q++)
    if (!(fabs(r[q]) <= fabs(r[worst]))) worst = q;
  if (fabs(r[worst]) <= W) return FR_OK;
  static const char *const comp[6] = {"force x",  "force y",  "force z",
                                      "moment x", "moment y", "moment z"};
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "linear: the state is not an equilibrium: residual %.3g %s on the %s (%s; "
                      "tolerance %.3g, %g of the weight)",
                      r[worst], worst % 6 < 3 ? "N" : "N m", l->body_name[worst / 6],
                      comp[worst % 6], W, FR_LIN_GIVEN_TOL);
}

/* The given state checked, the equilibrium solved again from it with the tires' springs from
 * there and checked strictly; the coordinates, the mass matrix; the work arrays. */
static frStatus fr_linear_setup(frLinear *l, frVehicle *v, frLinWork *w, frError *err) {
  l->nx = fr_static_dof(w->s), l->nb = l->nx / 6;
  int m = (int)fr_static_mult_count(w->s);
  for (size_t j = 0; j < l->nb; j++) {
    l->body[j] = fr_static_body(w->s, (int)j);
    fr_body_name_of(v->model, l->body[j], l->body_name[j], sizeof l->body_name[j]);
  }
  size_t nr = l->nx + (size_t)m;
  double *J = malloc(((size_t)m + 1) * l->nx * sizeof *J);
  w->r1 = malloc(nr * sizeof *w->r1), w->r2 = malloc(nr * sizeof *w->r2);
  w->dx = malloc(l->nx * sizeof *w->dx);
  frStatus st = J && w->r1 && w->r2 && w->dx
                    ? FR_OK
                    : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) st = fr_static_eval(w->s, w->sp, NULL, 0.0, NULL, w->r1, J, err);
  if (st == FR_OK) st = fr_linear_given(l, v, w->r1, J, m, err);
  /* rolling, the tires' lateral deflections of the state at rest relax: the equilibrium
     without them */
  if (l->opt.tire_states && l->speed > 0.0) fr_linear_spec(v, w->sp->road, 0, w->sp);
  frStaticInfo info;
  if (st == FR_OK) st = fr_static_solve(w->s, w->sp, &info, err);
  if (st == FR_OK) st = fr_static_eval(w->s, w->sp, NULL, 0.0, NULL, w->r1, J, err);
  if (st == FR_OK) st = fr_linear_check_eq(l, w->r1, err);
  if (st == FR_OK) st = fr_linear_nullspace(l, J, m, fr_static_xfix_row(w->s), err);
  free(J);
  if (st == FR_OK) st = fr_linear_alloc(l, err);
  if (st == FR_OK) fr_linear_mass(l, v);
  return st;
}

/* The linear model of the settled vehicle v on road. */
static frStatus fr_linear_build(frLinear *l, frVehicle *v, const frRoad *road, frError *err) {
  frStaticSpec sp;
  fr_linear_spec(v, road, 1, &sp);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_corner_on(v->model, i)) l->in_corner[l->nin++] = i;
  frLinWork w = {NULL, &sp, v, NULL, NULL, NULL};
  frStatus st = fr_static_make(v, &sp, &w.s, err);
  if (st == FR_OK) st = fr_linear_setup(l, v, &w, err);
  if (st == FR_OK) {
    fr_linear_project(l, l->Mx, l->M);
    st = fr_linear_diff(l, &w, 0, l->K, l->Fq, err);
  }
  if (st == FR_OK) st = fr_linear_diff(l, &w, 1, l->C, l->Fv, err);
  /* the corner results at rest again, for the tire's own derivatives */
  if (st == FR_OK) st = fr_static_eval(w.s, &sp, NULL, 0.0, NULL, w.r1, NULL, err);
  if (st == FR_OK) {
    fr_linear_road(l, v);
    fr_linear_points(l, v, w.s);
    fr_linear_tire_take(l, v, w.s, &sp);
  }
  l->h_pose = FR_LIN_H_POSE, l->h_vel = FR_LIN_H_VEL;
  fr_static_free(w.s);
  free(w.dx), free(w.r1), free(w.r2);
  return st;
}

/* The damped modes, the rigid-body ones (below FR_LIN_RIGID_HZ) dropped, named. */
static frStatus fr_linear_modes_find(frLinear *l, frError *err) {
  size_t nm = 0, nr = 0, keep = 0, n = l->n;
  frStatus st = fr_linear_state(l, err);
  if (st == FR_OK) st = fr_linear_plan(l, err);
  if (st == FR_OK) st = fr_lin_modes_state(l->ns, l->A, n, l->mode, l->shape, &nm, &nr, err);
  if (st != FR_OK) return st;
  for (size_t j = 0; j < nm; j++) {
    if (l->mode[j].freq_hz < FR_LIN_RIGID_HZ) continue;
    l->mode[keep] = l->mode[j];
    memmove(l->shape + 2 * n * keep, l->shape + 2 * n * j, 2 * n * sizeof *l->shape);
    keep++;
  }
  l->nrigid = nm - keep, l->nmode = keep, l->nreal = nr;
  fr_linear_name_modes(l);
  return FR_OK;
}

frStatus fr_linear_vehicle(frVehicle *v, const frRoad *road, const frLinearOptions *o,
                           frLinear **out, frError *err) {
  *out = NULL;
  double t0 = fr_clock_seconds();
  frLinear *l = calloc(1, sizeof *l);
  if (!l) return fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (o)
    l->opt = *o;
  else
    fr_linear_options_default(&l->opt);
  l->speed = l->opt.speed >= 0.0 ? l->opt.speed : 0.0;
  l->flexible = v->flex.mb != NULL;
  l->wheelbase = v->model->wheelbase;
  if (l->flexible)
    fr_log(FR_LOG_WARNING, "linear: the flexible body's elastic coordinates are not in the "
                           "linear model: the body is rigid at its static deflection");
  frStatus st = fr_linear_build(l, v, road, err);
  if (st == FR_OK) st = fr_linear_modes_find(l, err);
  if (st != FR_OK) {
    fr_linear_free(l);
    return st;
  }
  l->wall_s = fr_clock_seconds() - t0;
  *out = l;
  return FR_OK;
}

frStatus fr_linear_make(const frCase *c, const frLinearOptions *o, frLinear **out, frError *err) {
  *out = NULL;
  double t0 = fr_clock_seconds();
  frLinearOptions oc;
  if (o)
    oc = *o;
  else
    fr_linear_options_default(&oc);
  if (oc.speed < 0.0) oc.speed = fr_case_speed(c);
  frRun *r = NULL;
  frStatus st = fr_run_make(c, NULL, &r, err);
  if (st == FR_OK && (st = fr_run_settle(r, err)) != FR_OK) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "linear: no equilibrium to linearise about: %.900s", err->msg);
    memcpy(err->msg, msg, sizeof msg);
  }
  if (st == FR_OK) fr_vehicle_set_damper_scale(r->veh, c->s.damper_scale); /* as at speed */
  if (st == FR_OK) st = fr_linear_vehicle(r->veh, fr_case_road(c), &oc, out, err);
  fr_run_free(r);
  if (st != FR_OK) return st;
  fr_linear_road_take(*out, c);
  (*out)->wall_s = fr_clock_seconds() - t0;
  return FR_OK;
}

size_t fr_linear_dof(const frLinear *l) { return l->n; }
const double *fr_linear_matrix(const frLinear *l, char which) {
  return which == 'M' ? l->M : which == 'C' ? l->C : which == 'K' ? l->K : NULL;
}
size_t fr_linear_mode_count(const frLinear *l) { return l->nmode; }
const frLinMode *fr_linear_mode(const frLinear *l, size_t j) {
  return j < l->nmode ? &l->mode[j] : NULL;
}
const char *fr_linear_mode_name(const frLinear *l, size_t j) {
  return j < l->nmode ? l->name[j] : NULL;
}
