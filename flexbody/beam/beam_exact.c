/* Exact free vibration of the stepped beam: dynamic stiffness matrices of uniform
 * Euler-Bernoulli members (Krylov-Duncan form), unsprung masses on springs as extra DOFs,
 * the Wittrick-Williams count of natural frequencies below omega, bisection to 1e-13
 * relative, and exact mass-normalised mode shapes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "beam_internal.h"

#define FB_EX_MAX_NODES (2 + 2 * FB_BEAM_MAX_REGIONS + FB_BEAM_MAX_SUPPORTS)

void fb_beam_krylov(double z, double *S, double *T, double *U, double *V) {
  if (fabs(z) < 0.5) {
    /* Series: S = sum z^4k/(4k)!, T = z^(4k+1)/(4k+1)!, U = z^(4k+2)/..., V = z^(4k+3)/... */
    double s = 0, t = 0, u = 0, v = 0, term = 1.0;
    for (int k = 0; k < 16; k++) {
      int r = k % 4;
      if (r == 0)
        s += term;
      else if (r == 1)
        t += term;
      else if (r == 2)
        u += term;
      else
        v += term;
      term *= z / (double)(k + 1);
    }
    *S = s, *T = t, *U = u, *V = v;
    return;
  }
  double c = cos(z), sn = sin(z), ch = cosh(z), sh = sinh(z);
  *S = 0.5 * (ch + c);
  *T = 0.5 * (sh + sn);
  *U = 0.5 * (ch - c);
  *V = 0.5 * (sh - sn);
}

size_t fb_beam_members(const fbBeamModel *m, fbBeamSystem sys, fbBeamMember *mem, size_t max) {
  double xb[FB_EX_MAX_NODES];
  size_t nb = fb_beam_breaks(m, sys == FB_BEAM_COUPLED, 0, xb, FB_EX_MAX_NODES);
  size_t n = 0;
  for (size_t i = 0; i + 1 < nb && n < max; i++, n++) {
    mem[n].x0 = xb[i];
    mem[n].l = xb[i + 1] - xb[i];
    fb_beam_section(m, 0.5 * (xb[i] + xb[i + 1]), &mem[n].EI, &mem[n].mu);
  }
  return n;
}

/* Dynamic stiffness D (4x4, DOFs w0, theta0, w1, theta1) of a member at omega > 0, and its
 * clamped-clamped count J0 (Wittrick-Williams). Built column by column from the
 * initial-value solution w = w0 S + (theta0/b) T + a U + c V of EI w'''' = mu omega^2 w. */
static void fb_member_dyn(const fbBeamMember *e, double omega, double D[4][4], long *j0) {
  double beta = pow(e->mu * omega * omega / e->EI, 0.25), nu = beta * e->l;
  double S, T, U, V;
  fb_beam_krylov(nu, &S, &T, &U, &V);
  double det = U * U - T * V; /* = (1 - cos nu cosh nu) / 2 */
  for (int j = 0; j < 4; j++) {
    double d[4] = {0, 0, 0, 0};
    d[j] = 1.0;
    double w0 = d[0], t0 = d[1] / beta, w1 = d[2], t1 = d[3] / beta;
    double r1 = w1 - w0 * S - t0 * T, r2 = t1 - w0 * V - t0 * S;
    double a = (U * r1 - V * r2) / det, c = (U * r2 - T * r1) / det;
    double w2l = w0 * U + t0 * V + a * S + c * T; /* w''(l) / beta^2 */
    double w3l = w0 * T + t0 * U + a * V + c * S; /* w'''(l) / beta^3 */
    double b2 = e->EI * beta * beta, b3 = b2 * beta;
    D[0][j] = b3 * c;
    D[1][j] = -b2 * a;
    D[2][j] = -b3 * w3l;
    D[3][j] = b2 * w2l;
  }
  /* J0 = i - (1 - (-1)^i sgn(1 - cos nu cosh nu)) / 2, i = floor(nu / pi); zero for the
   * pieces of fb_ex_layout (nu <= 2 < 4.730, the first clamped-clamped root). */
  long i = (long)floor(nu / FB_PI);
  int s = det > 0 ? 1 : -1;
  *j0 = i - (1 - ((i % 2) ? -1 : 1) * s) / 2;
}

/* The DOF layout at omega: each member cut into pieces with nu = beta l <= 2 (exact, and
 * keeps the Krylov-Duncan formulas well conditioned); node k has DOFs w, theta; the
 * unsprung DOFs follow the node they hang from, so the matrix is banded. */
#define FB_EX_MAX_PIECES 1024
typedef struct fbExLayout {
  size_t npiece;                        /* pieces (uniform sub-members) */
  fbBeamMember piece[FB_EX_MAX_PIECES]; /* the pieces */
  size_t wdof[FB_EX_MAX_PIECES + 1];    /* DOF of w at each node (theta: +1) */
  size_t udof[FB_BEAM_MAX_SUPPORTS];    /* DOF of each unsprung mass */
  size_t unode[FB_BEAM_MAX_SUPPORTS];   /* node of each support */
  size_t nu;                            /* unsprung DOFs (0 for FB_BEAM_FREE) */
  size_t ndof, bw;                      /* DOFs, half bandwidth */
} fbExLayout;

static fbStatus fb_ex_layout(const fbBeamModel *m, fbBeamSystem sys, const fbBeamMember *mem,
                             size_t nmem, double omega, fbExLayout *L, fbError *err) {
  size_t np = 0;
  for (size_t e = 0; e < nmem; e++) {
    double nu = pow(mem[e].mu * omega * omega / mem[e].EI, 0.25) * mem[e].l;
    size_t k = (size_t)ceil(nu / 2.0);
    if (k < 1) k = 1;
    if (np + k > FB_EX_MAX_PIECES)
      return fb_error_set(err, FB_ERR_INPUT, "exact modes: frequency %g rad/s too high", omega);
    for (size_t q = 0; q < k; q++, np++) {
      L->piece[np] = mem[e];
      L->piece[np].l = mem[e].l / (double)k;
      L->piece[np].x0 = mem[e].x0 + (double)q * L->piece[np].l;
    }
  }
  L->npiece = np;
  L->nu = sys == FB_BEAM_COUPLED ? m->nsupport : 0;
  for (size_t s = 0; s < L->nu; s++) {
    double best = 1e300;
    for (size_t k = 0; k <= np; k++) {
      double xk = k < np ? L->piece[k].x0 : m->L;
      if (fabs(xk - m->support[s].x) < best) best = fabs(xk - m->support[s].x), L->unode[s] = k;
    }
  }
  size_t d = 0;
  for (size_t k = 0; k <= np; k++) {
    L->wdof[k] = d;
    d += 2;
    for (size_t s = 0; s < L->nu; s++)
      if (L->unode[s] == k) L->udof[s] = d++;
  }
  L->ndof = d;
  L->bw = 3 + L->nu;
  return FB_OK;
}

/* Band storage: row i holds columns i - bw .. i + bw. */
#define FB_BAND(A, L, i, j) (A)[(i) * (2 * (L)->bw + 1) + (j) + (L)->bw - (i)]

/* Assemble the dynamic stiffness at omega in band storage (zeroed here) and the sum of the
 * pieces' J0. */
static void fb_ex_assemble(const fbBeamModel *m, const fbExLayout *L, double omega, double *A,
                           long *j0sum) {
  memset(A, 0, L->ndof * (2 * L->bw + 1) * sizeof *A);
  *j0sum = 0;
  for (size_t e = 0; e < L->npiece; e++) {
    double D[4][4];
    long j0;
    fb_member_dyn(&L->piece[e], omega, D, &j0);
    *j0sum += j0;
    size_t dof[4] = {L->wdof[e], L->wdof[e] + 1, L->wdof[e + 1], L->wdof[e + 1] + 1};
    for (int a = 0; a < 4; a++)
      for (int b = 0; b < 4; b++)
        FB_BAND(A, L, dof[a], dof[b]) += D[a][b];
  }
  for (size_t s = 0; s < L->nu; s++) {
    const fbBeamSupport *p = &m->support[s];
    size_t w = L->wdof[L->unode[s]], u = L->udof[s];
    FB_BAND(A, L, w, w) += p->k_s;
    FB_BAND(A, L, u, u) += p->k_s + p->k_t - p->m_u * omega * omega;
    FB_BAND(A, L, w, u) -= p->k_s;
    FB_BAND(A, L, u, w) -= p->k_s;
  }
}

/* Number of negative pivots of banded Gaussian elimination without interchanges: the
 * number of negative eigenvalues (Sylvester's law of inertia). */
static long fb_neg_pivots(double *A, const fbExLayout *L) {
  long neg = 0;
  size_t n = L->ndof, bw = L->bw;
  for (size_t k = 0; k < n; k++) {
    double p = FB_BAND(A, L, k, k);
    if (p == 0.0) p = -1e-300;
    if (p < 0.0) neg++;
    size_t iend = k + bw < n - 1 ? k + bw : n - 1;
    for (size_t i = k + 1; i <= iend; i++) {
      double f = FB_BAND(A, L, i, k) / p;
      if (f == 0.0) continue;
      for (size_t j = k + 1; j <= iend; j++)
        FB_BAND(A, L, i, j) -= f * FB_BAND(A, L, k, j);
    }
  }
  return neg;
}

/* J(omega) = sum of J0 + negative pivots; -1 on a layout error. */
static long fb_exact_count_m(const fbBeamModel *m, fbBeamSystem sys, const fbBeamMember *mem,
                             size_t nmem, double omega, fbExLayout *L, double *A) {
  long j0;
  if (fb_ex_layout(m, sys, mem, nmem, omega, L, NULL)) return -1;
  fb_ex_assemble(m, L, omega, A, &j0);
  return j0 + fb_neg_pivots(A, L);
}

/* Workspace of the exact method: the layout and a band matrix. */
#define FB_EX_BAND_MAX                                                                             \
  ((2 * FB_EX_MAX_PIECES + 2 + FB_BEAM_MAX_SUPPORTS) * (7 + 2 * FB_BEAM_MAX_SUPPORTS))
typedef struct fbExWork {
  fbBeamMember mem[FB_EX_MAX_NODES]; /* uniform members between break points */
  size_t nmem;                       /* members */
  fbExLayout L;                      /* layout at the last omega */
  double A[FB_EX_BAND_MAX];          /* band matrix */
} fbExWork;

static fbExWork *fb_ex_work(const fbBeamModel *m, fbBeamSystem sys, fbError *err) {
  if (fb_beam_validate(m, err)) return NULL;
  fbExWork *w = fb_calloc(1, sizeof *w, err);
  if (w) w->nmem = fb_beam_members(m, sys, w->mem, FB_EX_MAX_NODES);
  return w;
}

fbStatus fb_beam_exact_count(const fbBeamModel *m, fbBeamSystem sys, double omega, long *count,
                             fbError *err) {
  if (!(omega > 0.0)) return fb_error_set(err, FB_ERR_INPUT, "omega: expected > 0");
  fbExWork *w = fb_ex_work(m, sys, err);
  if (!w) return err ? err->status : FB_ERR_INPUT;
  *count = fb_exact_count_m(m, sys, w->mem, w->nmem, omega, &w->L, w->A);
  free(w);
  return *count < 0 ? fb_error_set(err, FB_ERR_INPUT, "exact count: frequency too high") : FB_OK;
}

/* The (k+1)-th natural frequency above lo by bisection on the count. */
static fbStatus fb_exact_bisect(const fbBeamModel *m, fbBeamSystem sys, fbExWork *w, size_t k,
                                double lo, double hi, double *omega, fbError *err) {
  int guard = 0;
  long c;
  while ((c = fb_exact_count_m(m, sys, w->mem, w->nmem, hi, &w->L, w->A)) < (long)(k + 1)) {
    if (c < 0 || ++guard > 200)
      return fb_error_set(err, FB_ERR_NUMERIC, "exact modes: no bracket for mode %zu", k + 1);
    lo = hi;
    hi *= 2.0;
  }
  while (hi - lo > 1e-13 * hi) {
    double mid = 0.5 * (lo + hi);
    if (fb_exact_count_m(m, sys, w->mem, w->nmem, mid, &w->L, w->A) >= (long)(k + 1))
      hi = mid;
    else
      lo = mid;
  }
  *omega = 0.5 * (lo + hi);
  return FB_OK;
}

fbStatus fb_beam_exact_modes(const fbBeamModel *m, fbBeamSystem sys, size_t nmode, double *omega,
                             fbError *err) {
  fbExWork *w = fb_ex_work(m, sys, err);
  if (!w) return err ? err->status : FB_ERR_INPUT;
  size_t nrigid = sys == FB_BEAM_FREE ? 2 : 0;
  double scale = sqrt(m->EI / (m->m * pow(m->L, 4))); /* [rad/s] */
  double lo = 0.0;
  fbStatus s = FB_OK;
  for (size_t k = 0; k < nmode && !s; k++) {
    if (k < nrigid) {
      omega[k] = 0.0;
      continue;
    }
    s = fb_exact_bisect(m, sys, w, k, lo, lo > 0.0 ? 1.5 * lo : 0.01 * scale, &omega[k], err);
    lo = omega[k] * (1.0 - 1e-13);
  }
  free(w);
  return s;
}

/* Deflection at local xi of member e from its end DOFs (w0, theta0, w1, theta1). */
static double fb_member_eval(const fbBeamMember *e, double omega, const double d[4], double xi) {
  double beta = pow(e->mu * omega * omega / e->EI, 0.25);
  double S, T, U, V, s, t, u, v;
  fb_beam_krylov(beta * e->l, &S, &T, &U, &V);
  double det = U * U - T * V;
  double w0 = d[0], t0 = d[1] / beta, w1 = d[2], t1 = d[3] / beta;
  double r1 = w1 - w0 * S - t0 * T, r2 = t1 - w0 * V - t0 * S;
  double a = (U * r1 - V * r2) / det, c = (U * r2 - T * r1) / det;
  fb_beam_krylov(beta * xi, &s, &t, &u, &v);
  return w0 * s + t0 * t + a * u + c * v;
}

/* Null vector d of the band matrix (at a natural frequency) by inverse iteration on a
 * dense copy. */
static fbStatus fb_exact_null(const fbExLayout *L, const double *B, double *d, fbError *err) {
  size_t n = L->ndof;
  double *A = fb_calloc(n * n, sizeof *A, err);
  int *piv = fb_calloc(n, sizeof *piv, err);
  fbStatus s = FB_OK;
  if (!A || !piv) s = FB_ERR_NOMEM;
  for (size_t i = 0; !s && i < n; i++)
    for (size_t j = i > L->bw ? i - L->bw : 0; j < n && j <= i + L->bw; j++)
      A[i * n + j] = FB_BAND(B, L, i, j);
  if (!s && fb_lu_factor(n, A, piv) < 0) /* plain C: the same bits on every CPU */
    s = fb_error_set(err, FB_ERR_SOLVER, "exact shape: LU failed (not finite)");
  double amax = 0.0;
  for (size_t i = 0; !s && i < n * n; i++)
    amax = fmax(amax, fabs(A[i]));
  for (size_t i = 0; !s && i < n; i++) {
    if (fabs(A[i * n + i]) < 1e-300 + 1e-17 * amax) A[i * n + i] = 1e-17 * amax + 1e-300;
    d[i] = 1.0 + 0.1 * (double)i / (double)n;
  }
  for (int it = 0; !s && it < 3; it++) {
    fb_lu_solve(n, A, piv, d);
    double nrm = 0.0;
    for (size_t i = 0; i < n; i++)
      nrm = fmax(nrm, fabs(d[i]));
    if (!(nrm > 0.0) || !isfinite(nrm))
      s = fb_error_set(err, FB_ERR_NUMERIC, "exact shape: inverse iteration failed");
    for (size_t i = 0; !s && i < n; i++)
      d[i] /= nrm;
  }
  free(A);
  free(piv);
  return s;
}

/* End DOFs of piece e from the nodal vector d. */
static void fb_piece_dofs(const fbExLayout *L, const double *d, size_t e, double out[4]) {
  out[0] = d[L->wdof[e]];
  out[1] = d[L->wdof[e] + 1];
  out[2] = d[L->wdof[e + 1]];
  out[3] = d[L->wdof[e + 1] + 1];
}

/* Integral of mu Y^2 over the pieces (nu <= 2 each): 2 sub-intervals x 8-point Gauss. */
static double fb_exact_mass_integral(const fbExLayout *L, double omega, const double *d) {
  static const double gx[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                               0.9602898564975363};
  static const double gw[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                               0.1012285362903763};
  double sum = 0.0;
  for (size_t e = 0; e < L->npiece; e++) {
    double h = L->piece[e].l / 2.0, acc = 0.0, de[4];
    fb_piece_dofs(L, d, e, de);
    for (int q = 0; q < 2; q++)
      for (int g = 0; g < 4; g++)
        for (int sg = -1; sg <= 1; sg += 2) {
          double y = fb_member_eval(&L->piece[e], omega, de, (q + 0.5 + sg * gx[g] * 0.5) * h);
          acc += gw[g] * y * y;
        }
    sum += L->piece[e].mu * acc * 0.5 * h;
  }
  return sum;
}

/* Normalise d: mass 1 and the first nodal deflection over half the largest positive. */
static double fb_exact_norm(const fbBeamModel *m, const fbExLayout *L, double omega,
                            const double *d) {
  double dmax = 0.0;
  size_t nn = L->npiece + 1, imax = 0;
  for (size_t k = 0; k < nn; k++)
    dmax = fmax(dmax, fabs(d[L->wdof[k]]));
  while (imax + 1 < nn && fabs(d[L->wdof[imax]]) <= 0.5 * dmax)
    imax++;
  double mass = fb_exact_mass_integral(L, omega, d);
  for (size_t k = 0; k < L->nu; k++)
    mass += m->support[k].m_u * d[L->udof[k]] * d[L->udof[k]];
  return (d[L->wdof[imax]] < 0 ? -1.0 : 1.0) / sqrt(mass);
}

fbStatus fb_beam_exact_shape(const fbBeamModel *m, fbBeamSystem sys, double omega, const double *x,
                             size_t nx, double *y, double *u, fbError *err) {
  if (!(omega > 0.0))
    return fb_error_set(err, FB_ERR_INPUT,
                        "exact shape: omega must be > 0 (rigid modes are "
                        "given by fb_beam_rigid_props)");
  fbExWork *w = fb_ex_work(m, sys, err);
  if (!w) return err ? err->status : FB_ERR_INPUT;
  fbExLayout *L = &w->L;
  long j0;
  fbStatus s = fb_ex_layout(m, sys, w->mem, w->nmem, omega, L, err);
  double *d = s ? NULL : fb_calloc(L->ndof, sizeof *d, err);
  if (!s && !d) s = FB_ERR_NOMEM;
  if (!s) {
    fb_ex_assemble(m, L, omega, w->A, &j0);
    s = fb_exact_null(L, w->A, d, err);
  }
  if (!s) {
    double f = fb_exact_norm(m, L, omega, d);
    for (size_t i = 0; i < nx; i++) {
      size_t e = 0, np = L->npiece;
      while (e + 1 < np && x[i] >= L->piece[e + 1].x0)
        e++;
      double de[4];
      fb_piece_dofs(L, d, e, de);
      y[i] = f * fb_member_eval(&L->piece[e], omega, de, x[i] - L->piece[e].x0);
    }
    if (u)
      for (size_t k = 0; k < L->nu; k++)
        u[k] = f * d[L->udof[k]];
  }
  free(d);
  free(w);
  return s;
}

fbStatus fb_beam_basis_exact(const fbBeamModel *m, size_t nmode, fbBeamBasis *b, fbError *err) {
  if (nmode < 2 || nmode > FB_BEAM_MAX_MODES)
    return fb_error_set(err, FB_ERR_INPUT, "modes: expected 2 .. %d, found %zu", FB_BEAM_MAX_MODES,
                        nmode);
  memset(b, 0, sizeof *b);
  b->nmode = nmode;
  fbStatus s = fb_beam_exact_modes(m, FB_BEAM_FREE, nmode, b->omega, err);
  if (s) return s;
  double xs[FB_BEAM_MAX_SUPPORTS + FB_BEAM_MAX_POINTS],
      ys[FB_BEAM_MAX_SUPPORTS + FB_BEAM_MAX_POINTS];
  size_t ns = m->nsupport, np = m->npoint;
  for (size_t i = 0; i < ns; i++)
    xs[i] = m->support[i].x;
  for (size_t i = 0; i < np; i++)
    xs[ns + i] = m->point_x[i];
  /* Rigid modes (paper Eq. 7 with omega = 0): bounce and pitch about the centre of mass. */
  double M, xc, J;
  fb_beam_rigid_props(m, &M, &xc, &J);
  for (size_t r = 0; r < nmode; r++) {
    if (r < 2) {
      for (size_t i = 0; i < ns + np; i++)
        ys[i] = r == 0 ? 1.0 / sqrt(M) : (xs[i] - xc) / sqrt(J);
    } else if ((s = fb_beam_exact_shape(m, FB_BEAM_FREE, b->omega[r], xs, ns + np, ys, NULL,
                                        err))) {
      return s;
    }
    for (size_t i = 0; i < ns; i++)
      b->y_support[r][i] = ys[i];
    for (size_t i = 0; i < np; i++)
      b->y_point[r][i] = ys[ns + i];
  }
  return FB_OK;
}
