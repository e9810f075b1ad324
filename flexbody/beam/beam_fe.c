/* Hermite-cubic FE model of the stepped beam: consistent mass, nodes at every break point
 * (region edges, supports, output points) with uniform subdivision between them, suspension
 * springs, unsprung masses and tire springs as extra DOFs, and the generalized symmetric
 * eigenproblem K phi = omega^2 M phi solved by LAPACKE_dsygvd. */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "beam_internal.h"

#define FB_FE_MAX_BREAKS (2 + 2 * FB_BEAM_MAX_REGIONS + FB_BEAM_MAX_SUPPORTS + FB_BEAM_MAX_POINTS)

void fb_beam_fe_free(fbBeamFE *fe) {
  if (!fe) return;
  free(fe->x);
  free(fe->K);
  free(fe->M);
  free(fe->C);
  free(fe->omega);
  free(fe->phi);
  memset(fe, 0, sizeof *fe);
}

/* Node positions: break points, each interval cut into ceil(len / (L / nelem)) elements. */
static fbStatus fb_fe_mesh(const fbBeamModel *m, size_t nelem, fbBeamFE *fe, fbError *err) {
  double xb[FB_FE_MAX_BREAKS];
  size_t nb = fb_beam_breaks(m, 1, 1, xb, FB_FE_MAX_BREAKS);
  double h = m->L / (double)nelem;
  size_t nn = 1;
  for (size_t i = 0; i + 1 < nb; i++) {
    size_t k = (size_t)ceil((xb[i + 1] - xb[i]) / h - 1e-9);
    nn += k ? k : 1;
  }
  fe->x = fb_calloc(nn, sizeof *fe->x, err);
  if (!fe->x) return FB_ERR_NOMEM;
  size_t j = 0;
  fe->x[j++] = xb[0];
  for (size_t i = 0; i + 1 < nb; i++) {
    size_t k = (size_t)ceil((xb[i + 1] - xb[i]) / h - 1e-9);
    if (!k) k = 1;
    for (size_t q = 1; q <= k; q++)
      fe->x[j++] = q == k ? xb[i + 1] : xb[i] + (xb[i + 1] - xb[i]) * (double)q / (double)k;
  }
  fe->nnode = nn;
  return FB_OK;
}

/* Element stiffness and consistent mass (DOFs w0, theta0, w1, theta1) added at node e. */
static void fb_fe_add_element(fbBeamFE *fe, size_t e, double EI, double mu) {
  double h = fe->x[e + 1] - fe->x[e], k = EI / (h * h * h), q = mu * h / 420.0;
  double Ke[4][4] = {{12, 6 * h, -12, 6 * h},
                     {6 * h, 4 * h * h, -6 * h, 2 * h * h},
                     {-12, -6 * h, 12, -6 * h},
                     {6 * h, 2 * h * h, -6 * h, 4 * h * h}};
  double Me[4][4] = {{156, 22 * h, 54, -13 * h},
                     {22 * h, 4 * h * h, 13 * h, -3 * h * h},
                     {54, 13 * h, 156, -22 * h},
                     {-13 * h, -3 * h * h, -22 * h, 4 * h * h}};
  size_t n = fe->ndof;
  for (int a = 0; a < 4; a++)
    for (int b = 0; b < 4; b++) {
      fe->K[(2 * e + a) * n + 2 * e + b] += k * Ke[a][b];
      fe->M[(2 * e + a) * n + 2 * e + b] += q * Me[a][b];
    }
}

static size_t fb_fe_nearest_node(const fbBeamFE *fe, double x) {
  size_t best = 0;
  for (size_t k = 1; k < fe->nnode; k++)
    if (fabs(fe->x[k] - x) < fabs(fe->x[best] - x)) best = k;
  return best;
}

/* Suspension spring/damper between the beam node and the unsprung DOF, tire to ground. */
static void fb_fe_add_supports(const fbBeamModel *m, fbBeamFE *fe) {
  size_t n = fe->ndof;
  for (size_t s = 0; s < m->nsupport; s++) {
    const fbBeamSupport *p = &m->support[s];
    size_t node = fb_fe_nearest_node(fe, p->x);
    fe->support_node[s] = node;
    if (fe->sys != FB_BEAM_COUPLED) continue;
    size_t w = 2 * node, u = 2 * fe->nnode + s;
    fe->support_dof[s] = u;
    double kv[2][2] = {{p->k_s, -p->k_s}, {-p->k_s, p->k_s + p->k_t}};
    double cv[2][2] = {{p->c_s, -p->c_s}, {-p->c_s, p->c_s + p->c_t}};
    size_t dof[2] = {w, u};
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++) {
        fe->K[dof[a] * n + dof[b]] += kv[a][b];
        fe->C[dof[a] * n + dof[b]] += cv[a][b];
      }
    fe->M[u * n + u] += p->m_u;
  }
}

static fbStatus fb_fe_eigen(fbBeamFE *fe, fbError *err) {
  fb_lapack_deterministic();
  size_t n = fe->ndof;
  double *B = fb_calloc(n * n, sizeof *B, err);
  if (!B) return FB_ERR_NOMEM;
  memcpy(fe->phi, fe->K, n * n * sizeof *B);
  memcpy(B, fe->M, n * n * sizeof *B);
  lapack_int info = LAPACKE_dsygvd(LAPACK_ROW_MAJOR, 1, 'V', 'U', (lapack_int)n, fe->phi,
                                   (lapack_int)n, B, (lapack_int)n, fe->omega);
  free(B);
  if (info != 0)
    return fb_error_set(err, FB_ERR_SOLVER, "beam FE: LAPACKE_dsygvd failed (info %d)", info);
  for (size_t k = 0; k < n; k++) {
    fe->omega[k] = sqrt(fe->omega[k] > 0.0 ? fe->omega[k] : 0.0);
    /* Sign: the first nodal deflection over half the largest is positive (as exact). */
    double dmax = 0.0;
    for (size_t i = 0; i < fe->nnode; i++)
      dmax = fmax(dmax, fabs(fe->phi[2 * i * n + k]));
    size_t imax = 0;
    while (imax + 1 < fe->nnode && fabs(fe->phi[2 * imax * n + k]) <= 0.5 * dmax)
      imax++;
    if (fe->phi[2 * imax * n + k] < 0.0)
      for (size_t i = 0; i < n; i++)
        fe->phi[i * n + k] = -fe->phi[i * n + k];
  }
  return FB_OK;
}

fbStatus fb_beam_fe_solve(const fbBeamModel *m, fbBeamSystem sys, size_t nelem, fbBeamFE *fe,
                          fbError *err) {
  memset(fe, 0, sizeof *fe);
  fbStatus s = fb_beam_validate(m, err);
  if (s) return s;
  if (!nelem) nelem = m->fe_elements ? m->fe_elements : FB_BEAM_DEFAULT_ELEMENTS;
  fe->sys = sys;
  if ((s = fb_fe_mesh(m, nelem, fe, err))) return s;
  size_t n = 2 * fe->nnode + (sys == FB_BEAM_COUPLED ? m->nsupport : 0);
  fe->ndof = n;
  fe->K = fb_calloc(n * n, sizeof(double), err);
  fe->M = fb_calloc(n * n, sizeof(double), err);
  fe->C = fb_calloc(n * n, sizeof(double), err);
  fe->phi = fb_calloc(n * n, sizeof(double), err);
  fe->omega = fb_calloc(n, sizeof(double), err);
  if (!fe->K || !fe->M || !fe->C || !fe->phi || !fe->omega) {
    fb_beam_fe_free(fe);
    return FB_ERR_NOMEM;
  }
  for (size_t e = 0; e + 1 < fe->nnode; e++) {
    double EI, mu;
    fb_beam_section(m, 0.5 * (fe->x[e] + fe->x[e + 1]), &EI, &mu);
    fb_fe_add_element(fe, e, EI, mu);
  }
  fb_fe_add_supports(m, fe);
  if ((s = fb_fe_eigen(fe, err))) {
    fb_beam_fe_free(fe);
    return s;
  }
  return FB_OK;
}

double fb_beam_fe_interp(const fbBeamFE *fe, const double *v, size_t stride, double x) {
  size_t e = 0;
  while (e + 2 < fe->nnode && x >= fe->x[e + 1])
    e++;
  double h = fe->x[e + 1] - fe->x[e], t = (x - fe->x[e]) / h;
  double N1 = 1 - 3 * t * t + 2 * t * t * t, N2 = h * (t - 2 * t * t + t * t * t);
  double N3 = 3 * t * t - 2 * t * t * t, N4 = h * (t * t * t - t * t);
  return N1 * v[2 * e * stride] + N2 * v[(2 * e + 1) * stride] + N3 * v[(2 * e + 2) * stride] +
         N4 * v[(2 * e + 3) * stride];
}
