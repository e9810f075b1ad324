/* Direct time integration of the full FE model of the 1-D ride model by Newmark's average
 * acceleration rule (gamma = 1/2, beta = 1/4: unconditionally stable, no numerical damping,
 * energy-conserving for an undamped linear system). The beam's modal damping is the
 * equivalent matrix M Phi diag(2 zeta omega) Phi^T M of the free-free FE modes; the
 * suspension and tire dampers are discrete. An independent check of fb_beam_forced. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "beam_internal.h"

/* Add the beam's equivalent modal damping (free-free FE modes of the same mesh) to C. */
static fbStatus fb_newmark_damping(const fbBeamModel *m, const fbBeamFE *fc, double *C,
                                   fbError *err) {
  if (m->zeta[0] == 0.0 && m->zeta[1] == 0.0 && m->zeta[2] == 0.0) return FB_OK;
  fbBeamFE ff;
  fbStatus s = fb_beam_fe_solve(m, FB_BEAM_FREE, 0, &ff, err);
  if (s) return s;
  if (ff.nnode != fc->nnode) {
    fb_beam_fe_free(&ff);
    return fb_error_set(err, FB_ERR_INTERNAL, "newmark: free and coupled meshes differ");
  }
  size_t nb = ff.ndof, n = fc->ndof;
  double *G = fb_calloc(nb * nb, sizeof *G, err);
  if (!G) {
    fb_beam_fe_free(&ff);
    return FB_ERR_NOMEM;
  }
  /* G = M Phi, then C += G diag(2 zeta omega) G^T; the two rigid modes carry none. */
  for (size_t i = 0; i < nb; i++)
    for (size_t k = 0; k < nb; k++) {
      double g = 0.0;
      for (size_t j = 0; j < nb; j++)
        g += ff.M[i * nb + j] * ff.phi[j * nb + k];
      G[i * nb + k] = g;
    }
  for (size_t k = 2; k < nb; k++) {
    double d = 2.0 * fb_beam_zeta(m, ff.omega[k]) * ff.omega[k];
    for (size_t i = 0; i < nb; i++)
      for (size_t j = 0; j < nb; j++)
        C[i * n + j] += d * G[i * nb + k] * G[j * nb + k];
  }
  free(G);
  fb_beam_fe_free(&ff);
  return FB_OK;
}

/* Step size: an integer fraction of the output interval, at most 1/40 of the impulse
 * duration and 1/20 of the output interval unless given. */
static size_t fb_newmark_substeps(const fbBeamRoad *road, const fbBeamRun *run) {
  double target = run->newmark_dt > 0.0 ? run->newmark_dt
                                        : fmin(road->width / road->speed / 40.0, 0.05 / run->fs);
  size_t sub = (size_t)ceil(1.0 / (run->fs * target) - 1e-9);
  return sub ? sub : 1;
}

/* Sample k: point accelerations and displacements by Hermite interpolation, unsprung
 * accelerations, road, energy 1/2 v^T M v + 1/2 u^T K u. */
static void fb_newmark_sample(const fbBeamModel *m, const fbBeamRoad *road, const fbBeamFE *fe,
                              double t, const double *u, const double *v, const double *a,
                              fbBeamResponse *out, size_t k) {
  size_t n = fe->ndof;
  for (size_t p = 0; p < m->npoint; p++) {
    out->acc[k * m->npoint + p] = fb_beam_fe_interp(fe, a, 1, m->point_x[p]);
    out->disp[k * m->npoint + p] = fb_beam_fe_interp(fe, u, 1, m->point_x[p]);
  }
  for (size_t s = 0; s < m->nsupport; s++) {
    out->acc_u[k * m->nsupport + s] = a[fe->support_dof[s]];
    fb_beam_road(m, road, s, t, &out->road[k * m->nsupport + s], NULL);
  }
  double e = 0.0;
  for (size_t i = 0; i < n; i++) {
    double mv = 0.0, ku = 0.0;
    for (size_t j = 0; j < n; j++) {
      mv += fe->M[i * n + j] * v[j];
      ku += fe->K[i * n + j] * u[j];
    }
    e += 0.5 * (v[i] * mv + u[i] * ku);
  }
  out->energy[k] = e;
}

/* One step from (u, v, a) at t to t + dt with the factored effective stiffness L; the info
 * of the triangular solves (0: done). */
static lapack_int fb_newmark_step(const fbBeamModel *m, const fbBeamRoad *road, const fbBeamFE *fe,
                                  const double *C, const double *L, double t1, double dt, double *u,
                                  double *v, double *a, double *w) {
  size_t n = fe->ndof;
  double c0 = 4.0 / (dt * dt), c1 = 4.0 / dt, c2 = 2.0 / dt;
  double *w1 = w, *w2 = w + n, *r = w + 2 * n;
  for (size_t i = 0; i < n; i++) {
    w1[i] = c0 * u[i] + c1 * v[i] + a[i];
    w2[i] = c2 * u[i] + v[i];
  }
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
      s += fe->M[i * n + j] * w1[j] + C[i * n + j] * w2[j];
    r[i] = s;
  }
  for (size_t s = 0; s < m->nsupport; s++) {
    double z, zd;
    fb_beam_road(m, road, s, t1, &z, &zd);
    r[fe->support_dof[s]] += m->support[s].k_t * z + m->support[s].c_t * zd;
  }
  lapack_int info = LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'U', (lapack_int)n, 1, L, (lapack_int)n, r, 1);
  if (info != 0) return info;
  for (size_t i = 0; i < n; i++) {
    double du = r[i] - u[i];
    double an = c0 * du - c1 * v[i] - a[i];
    v[i] = c2 * du - v[i];
    a[i] = an;
    u[i] = r[i];
  }
  return 0;
}

static fbStatus fb_newmark_run(const fbBeamModel *m, const fbBeamRoad *road, const fbBeamRun *run,
                               const fbBeamFE *fe, double *C, fbBeamResponse *out, fbError *err) {
  fb_lapack_deterministic();
  size_t n = fe->ndof, sub = fb_newmark_substeps(road, run);
  double dt = 1.0 / (run->fs * (double)sub);
  double *L = fb_calloc(n * n, sizeof *L, err), *st = fb_calloc(6 * n, sizeof *st, err);
  if (!L || !st) {
    free(L);
    free(st);
    return FB_ERR_NOMEM;
  }
  for (size_t i = 0; i < n * n; i++)
    L[i] = fe->K[i] + 2.0 / dt * C[i] + 4.0 / (dt * dt) * fe->M[i];
  fbStatus s = FB_OK;
  if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'U', (lapack_int)n, L, (lapack_int)n) != 0)
    s = fb_error_set(err, FB_ERR_SOLVER, "newmark: effective stiffness not positive definite");
  double *u = st, *v = st + n, *a = st + 2 * n; /* zero: static equilibrium on a flat road */
  double *w = fb_calloc(3 * n, sizeof *w, err);
  if (!w) s = FB_ERR_NOMEM;
  if (!s) fb_newmark_sample(m, road, fe, 0.0, u, v, a, out, 0);
  for (size_t k = 1; !s && k < out->n; k++) {
    for (size_t j = 1; !s && j <= sub; j++) {
      double t1 = ((double)(k - 1) + (double)j / (double)sub) / run->fs;
      lapack_int info = fb_newmark_step(m, road, fe, C, L, t1, dt, u, v, a, w);
      if (info != 0)
        s = fb_error_set(err, FB_ERR_SOLVER, "newmark: dpotrs failed (info %d) at t = %.6g s",
                         (int)info, t1);
    }
    if (s) break;
    for (size_t i = 0; i < n; i++)
      if (!isfinite(u[i])) {
        s = fb_error_set(err, FB_ERR_NUMERIC, "newmark: non-finite DOF %zu at t = %.6g s", i,
                         (double)k / run->fs);
        break;
      }
    if (!s) fb_newmark_sample(m, road, fe, (double)k / run->fs, u, v, a, out, k);
  }
  out->nsteps = (long)((out->n - 1) * sub);
  free(w);
  free(L);
  free(st);
  return s;
}

fbStatus fb_beam_newmark(const fbBeamModel *m, const fbBeamRoad *road, const fbBeamRun *run,
                         fbBeamResponse *out, fbError *err) {
  memset(out, 0, sizeof *out);
  fbStatus s = fb_beam_validate_road(m, road, err);
  if (s) return s;
  fbBeamFE fe;
  if ((s = fb_beam_fe_solve(m, FB_BEAM_COUPLED, 0, &fe, err))) return s;
  size_t n = fe.ndof;
  double *C = fb_calloc(n * n, sizeof *C, err);
  if (!C) s = FB_ERR_NOMEM;
  if (!s) {
    memcpy(C, fe.C, n * n * sizeof *C);
    s = fb_newmark_damping(m, &fe, C, err);
  }
  if (!s) s = fb_beam_response_alloc(m, run, out, err);
  if (!s) s = fb_newmark_run(m, road, run, &fe, C, out, err);
  if (s) fb_beam_response_free(out);
  free(C);
  fb_beam_fe_free(&fe);
  return s;
}
