/* Forced response of the 1-D model by modal superposition: N mass-normalised free-free
 * modes of the beam (paper Eq. 6-8) coupled with the unsprung masses on their tires
 * (Eq. 9), modal damping on the elastic modes, integrated by CVODE BDF with a direct solver
 * of the Newton systems that uses their second-order structure (Schur complement). The
 * road impulse is resolved by stop times at its start and end under each tire and a step
 * limit while a tire is on it. */
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_linearsolver.h>

#include "beam_internal.h"
#include "fb_newton2.h"

/* The generalized second-order system M q'' + C q' + K q = f(t), q = [eta (N), u (S)]. */
typedef struct fbModalSys {
  const fbBeamModel *model;
  const fbBeamRoad *road;
  size_t N, S, P; /* modes, supports, P = N + S */
  double *K, *C;  /* P x P generalized stiffness and damping (row-major) */
  double minv[FB_BEAM_MAX_MODES + FB_BEAM_MAX_SUPPORTS]; /* inverse diagonal mass */
  char msg[512];                                         /* last CVODE error message */
} fbModalSys;

/* Assemble K and C of the modal system from basis b and the supports. */
static void fb_modal_assemble(fbModalSys *ms, const fbBeamBasis *b) {
  const fbBeamModel *m = ms->model;
  size_t N = ms->N, P = ms->P;
  memset(ms->K, 0, P * P * sizeof(double));
  memset(ms->C, 0, P * P * sizeof(double));
  for (size_t r = 0; r < N; r++) {
    ms->K[r * P + r] = b->omega[r] * b->omega[r];
    ms->C[r * P + r] = 2.0 * fb_beam_zeta(m, b->omega[r]) * b->omega[r];
    ms->minv[r] = 1.0;
  }
  for (size_t s = 0; s < ms->S; s++) {
    const fbBeamSupport *p = &m->support[s];
    size_t u = N + s;
    ms->minv[u] = 1.0 / p->m_u;
    ms->K[u * P + u] = p->k_s + p->k_t;
    ms->C[u * P + u] = p->c_s + p->c_t;
    for (size_t r = 0; r < N; r++) {
      double yr = b->y_support[r][s];
      ms->K[r * P + u] = ms->K[u * P + r] = -p->k_s * yr;
      ms->C[r * P + u] = ms->C[u * P + r] = -p->c_s * yr;
      for (size_t q = 0; q < N; q++) {
        ms->K[r * P + q] += p->k_s * yr * b->y_support[q][s];
        ms->C[r * P + q] += p->c_s * yr * b->y_support[q][s];
      }
    }
  }
}

/* Generalized accelerations a = M^-1 (f(t) - K q - C v). */
static void fb_modal_accel(const fbModalSys *ms, double t, const double *q, const double *v,
                           double *a) {
  size_t P = ms->P;
  for (size_t i = 0; i < P; i++) {
    double f = 0.0;
    for (size_t j = 0; j < P; j++)
      f -= ms->K[i * P + j] * q[j] + ms->C[i * P + j] * v[j];
    if (i >= ms->N) {
      const fbBeamSupport *p = &ms->model->support[i - ms->N];
      double z, zd;
      fb_beam_road(ms->model, ms->road, i - ms->N, t, &z, &zd);
      f += p->k_t * z + p->c_t * zd; /* paper Eq. 9, tire terms */
    }
    a[i] = ms->minv[i] * f;
  }
}

static int fb_modal_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user) {
  const fbModalSys *ms = user;
  const double *ys = N_VGetArrayPointer(y);
  double *yd = N_VGetArrayPointer(ydot);
  memcpy(yd, ys + ms->P, ms->P * sizeof(double));
  fb_modal_accel(ms, t, ys, ys + ms->P, yd + ms->P);
  return 0;
}

/* The Newton systems (I - gamma J) x = b of CVODE through the second-order structure
 * (fb_newton2.h): J = [0 I; -A_K -A_C] with A_K = M^-1 K, A_C = M^-1 C, a dense plain-C LU of
 * P = N + S unknowns instead of 2P. S = I + gamma A_C + gamma^2 A_K, row-major. */
static void fb_schur_fill(void *user, double g, double *S) {
  const fbModalSys *ms = user;
  size_t P = ms->P;
  for (size_t i = 0; i < P; i++)
    for (size_t j = 0; j < P; j++)
      S[i * P + j] =
          (i == j ? 1.0 : 0.0) + ms->minv[i] * (g * ms->C[i * P + j] + g * g * ms->K[i * P + j]);
}

/* w = b2 - gamma A_K b1. */
static void fb_schur_rhs(void *user, double g, const double *bb, double *w) {
  const fbModalSys *ms = user;
  size_t P = ms->P;
  for (size_t i = 0; i < P; i++) {
    double s = 0.0;
    for (size_t j = 0; j < P; j++)
      s += ms->K[i * P + j] * bb[j];
    w[i] = bb[P + i] - g * ms->minv[i] * s;
  }
}

static void fb_modal_errh(int code, const char *module, const char *fn, char *msg, void *user) {
  fbModalSys *ms = user;
  snprintf(ms->msg, sizeof ms->msg, "%s %s (%d): %s", module, fn, code, msg);
}

void fb_beam_response_free(fbBeamResponse *r) {
  if (!r) return;
  free(r->acc);
  free(r->disp);
  free(r->acc_u);
  free(r->road);
  free(r->energy);
  memset(r, 0, sizeof *r);
}

/* Allocate a record of t_end * fs + 1 samples. */
fbStatus fb_beam_response_alloc(const fbBeamModel *m, const fbBeamRun *run, fbBeamResponse *r,
                                fbError *err) {
  memset(r, 0, sizeof *r);
  if (!(run->fs > 0.0) || !(run->t_end > 0.0))
    return fb_error_set(err, FB_ERR_INPUT, "run: expected t_end > 0 and fs > 0");
  r->n = (size_t)floor(run->t_end * run->fs + 1e-9) + 1;
  r->fs = run->fs;
  r->npoint = m->npoint;
  r->nsupport = m->nsupport;
  r->acc = fb_calloc(r->n * (m->npoint ? m->npoint : 1), sizeof(double), err);
  r->disp = fb_calloc(r->n * (m->npoint ? m->npoint : 1), sizeof(double), err);
  r->acc_u = fb_calloc(r->n * (m->nsupport ? m->nsupport : 1), sizeof(double), err);
  r->road = fb_calloc(r->n * (m->nsupport ? m->nsupport : 1), sizeof(double), err);
  r->energy = fb_calloc(r->n, sizeof(double), err);
  if (!r->acc || !r->disp || !r->acc_u || !r->road || !r->energy) {
    fb_beam_response_free(r);
    return FB_ERR_NOMEM;
  }
  return FB_OK;
}

/* Times where the road input starts or ends under a tire, sorted, then t_end. */
size_t fb_beam_road_breaks(const fbBeamModel *m, const fbBeamRoad *road, double t_end, double *tb) {
  double x_front = m->support[0].x;
  for (size_t k = 1; k < m->nsupport; k++)
    x_front = fmin(x_front, m->support[k].x);
  size_t n = 0;
  for (size_t s = 0; s < m->nsupport; s++) {
    double ts = road->t0 + (m->support[s].x - x_front) / road->speed;
    double te = ts + road->width / road->speed;
    if (ts < t_end) tb[n++] = ts;
    if (te < t_end) tb[n++] = te;
  }
  /* insertion sort: at most 2 S entries */
  for (size_t i = 1; i < n; i++)
    for (size_t j = i; j > 0 && tb[j] < tb[j - 1]; j--) {
      double t = tb[j];
      tb[j] = tb[j - 1];
      tb[j - 1] = t;
    }
  tb[n++] = t_end;
  return n;
}

/* Store sample k of the record from the generalized state. */
static void fb_modal_sample(const fbModalSys *ms, const fbBeamBasis *b, double t, const double *y,
                            fbBeamResponse *out, size_t k) {
  size_t N = ms->N, P = ms->P;
  double a[FB_BEAM_MAX_MODES + FB_BEAM_MAX_SUPPORTS], e = 0.0;
  fb_modal_accel(ms, t, y, y + P, a);
  for (size_t p = 0; p < out->npoint; p++) {
    double acc = 0.0, dis = 0.0;
    for (size_t r = 0; r < N; r++) {
      acc += b->y_point[r][p] * a[r];
      dis += b->y_point[r][p] * y[r];
    }
    out->acc[k * out->npoint + p] = acc;
    out->disp[k * out->npoint + p] = dis;
  }
  for (size_t s = 0; s < ms->S; s++) {
    out->acc_u[k * ms->S + s] = a[N + s];
    fb_beam_road(ms->model, ms->road, s, t, &out->road[k * ms->S + s], NULL);
  }
  /* Energy: 1/2 v^T M v + 1/2 q^T K q (tire springs measured from the flat road). */
  for (size_t i = 0; i < P; i++) {
    double kq = 0.0;
    for (size_t j = 0; j < P; j++)
      kq += ms->K[i * P + j] * y[j];
    e += 0.5 * y[P + i] * y[P + i] / ms->minv[i] + 0.5 * y[i] * kq;
  }
  out->energy[k] = e;
}

typedef struct fbCvode {
  SUNContext ctx;
  N_Vector y, atol;
  SUNLinearSolver LS;
  void *mem;
} fbCvode;

static void fb_cvode_free(fbCvode *c) {
  if (c->mem) CVodeFree(&c->mem);
  if (c->LS) SUNLinSolFree(c->LS);
  if (c->y) N_VDestroy(c->y);
  if (c->atol) N_VDestroy(c->atol);
  if (c->ctx) SUNContext_Free(&c->ctx);
}

/* Create CVODE BDF on the 2P first-order system with tolerances from run. */
static fbStatus fb_cvode_setup(fbCvode *c, fbModalSys *ms, const fbBeamRun *run, fbError *err) {
  size_t n = 2 * ms->P;
  double rtol = run->rtol > 0 ? run->rtol : 1e-8, atol = run->atol > 0 ? run->atol : 1e-12;
  double M, xc, J;
  fb_beam_rigid_props(ms->model, &M, &xc, &J);
  if (SUNContext_Create(NULL, &c->ctx)) return fb_error_set(err, FB_ERR_SOLVER, "SUNContext");
  c->y = N_VNew_Serial((sunindextype)n, c->ctx);
  c->atol = N_VNew_Serial((sunindextype)n, c->ctx);
  c->mem = CVodeCreate(CV_BDF, c->ctx);
  if (!c->y || !c->atol || !c->mem)
    return fb_error_set(err, FB_ERR_NOMEM, "beam forced: CVODE allocation failed");
  N_VConst(0.0, c->y);
  double *at = N_VGetArrayPointer(c->atol);
  /* Modal coordinates scale as displacement x sqrt(mass); rates get 100 x the bound. */
  for (size_t i = 0; i < ms->P; i++) {
    at[i] = i < ms->N ? atol * sqrt(M) : atol;
    at[ms->P + i] = 100.0 * at[i];
  }
  const fbNewton2Sys sys = {ms->P, (void *)ms, fb_schur_fill, fb_schur_rhs, 0};
  c->LS = fb_newton2_new(c->ctx, c->mem, &sys);
  int f = CVodeSetErrHandlerFn(c->mem, fb_modal_errh, ms);
  f = f || CVodeInit(c->mem, fb_modal_rhs, 0.0, c->y);
  f = f || CVodeSVtolerances(c->mem, rtol, c->atol);
  f = f || CVodeSetUserData(c->mem, ms);
  f = f || !c->LS || CVodeSetLinearSolver(c->mem, c->LS, NULL);
  f = f || CVodeSetMaxNumSteps(c->mem, 10000000L);
  /* BDF orders 3-5 lose stability on the lightly damped oscillatory modes: detect it and
   * lower the order rather than the step (about 20 % fewer steps at the same accuracy). */
  f = f || CVodeSetStabLimDet(c->mem, SUNTRUE);
  if (f) return fb_error_set(err, FB_ERR_SOLVER, "beam forced: CVODE setup failed: %s", ms->msg);
  return FB_OK;
}

/* March over the road segments: stop at every impulse start/end, small steps on it. */
static fbStatus fb_modal_march(fbCvode *c, fbModalSys *ms, const fbBeamBasis *b,
                               fbBeamResponse *out, fbError *err) {
  double tb[2 * FB_BEAM_MAX_SUPPORTS + 1], t = 0.0;
  double t_last = (double)(out->n - 1) / out->fs;
  size_t nb = fb_beam_road_breaks(ms->model, ms->road, t_last, tb);
  double *y = N_VGetArrayPointer(c->y), hmax_on = ms->road->width / ms->road->speed / 20.0;
  size_t k = 0;
  for (size_t seg = 0; seg < nb; seg++) {
    if (tb[seg] <= t) continue;
    double mid = 0.5 * (t + tb[seg]), z, zd, on = 0.0;
    for (size_t s = 0; s < ms->S; s++) {
      fb_beam_road(ms->model, ms->road, s, mid, &z, &zd);
      on += fabs(z) + fabs(zd);
    }
    /* Restart at each break, so the step limit holds from the first step on the impulse
     * and the history does not straddle the kink of the road input. */
    if (seg > 0 && CVodeReInit(c->mem, t, c->y))
      return fb_error_set(err, FB_ERR_SOLVER, "beam forced: CVodeReInit failed at t = %.6g s", t);
    if (CVodeSetMaxStep(c->mem, on > 0.0 ? hmax_on : 0.0) || CVodeSetStopTime(c->mem, tb[seg]))
      return fb_error_set(err, FB_ERR_SOLVER,
                          "beam forced: CVODE step limits failed at t = %.6g s: %s", t, ms->msg);
    for (;;) {
      double tk = (double)k / out->fs;
      if (k < out->n && fabs(t - tk) <= 1e-12 * (1.0 + tk)) {
        fb_modal_sample(ms, b, tk, y, out, k++);
        continue;
      }
      if (t >= tb[seg] * (1.0 - 1e-15)) break;
      double tout = k < out->n && tk <= tb[seg] ? tk : tb[seg];
      int flag = CVode(c->mem, tout, c->y, &t, CV_NORMAL);
      if (flag < 0)
        return fb_error_set(err, FB_ERR_SOLVER, "beam forced: CVODE failed at t = %.6g s: %s", t,
                            ms->msg);
      for (size_t i = 0; i < 2 * ms->P; i++)
        if (!isfinite(y[i]))
          return fb_error_set(err, FB_ERR_NUMERIC,
                              "beam forced: non-finite state %zu at t = %.6g s", i, t);
    }
  }
  if (CVodeGetNumSteps(c->mem, &out->nsteps))
    return fb_error_set(err, FB_ERR_SOLVER, "beam forced: CVodeGetNumSteps failed: %s", ms->msg);
  return FB_OK;
}

fbStatus fb_beam_forced(const fbBeamModel *m, const fbBeamBasis *b, const fbBeamRoad *road,
                        const fbBeamRun *run, fbBeamResponse *out, fbError *err) {
  memset(out, 0, sizeof *out);
  fbStatus s = fb_beam_validate_road(m, road, err);
  if (s) return s;
  if (b->nmode < 2 || b->nmode > FB_BEAM_MAX_MODES)
    return fb_error_set(err, FB_ERR_INPUT, "basis: expected 2 .. %d modes", FB_BEAM_MAX_MODES);
  if ((s = fb_beam_response_alloc(m, run, out, err))) return s;
  fbModalSys ms = {.model = m, .road = road, .N = b->nmode, .S = m->nsupport};
  ms.P = ms.N + ms.S;
  ms.K = fb_calloc(ms.P * ms.P, sizeof(double), err);
  ms.C = fb_calloc(ms.P * ms.P, sizeof(double), err);
  fbCvode c = {0};
  if (!ms.K || !ms.C) s = FB_ERR_NOMEM;
  if (!s) {
    fb_modal_assemble(&ms, b);
    s = fb_cvode_setup(&c, &ms, run, err);
  }
  if (!s) s = fb_modal_march(&c, &ms, b, out, err);
  fb_cvode_free(&c);
  free(ms.K);
  free(ms.C);
  if (s) fb_beam_response_free(out);
  return s;
}
