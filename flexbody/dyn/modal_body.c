/* The modal body: options, checks of the modal model and the attachments, the choice of
 * coordinates and the assembly of the coupled modal stiffness and damping. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "dyn_internal.h"
#include "flexbody/fb_math.h"

fbModalBodyOptions fb_modal_body_options_default(void) {
  fbModalBodyOptions o = {0};
  o.nmodes = SIZE_MAX;
  o.residual = 1;
  o.damping = FB_MODAL_BODY_ZETA_FILE;
  o.stiffness_scale = 1.0;
  o.method = FB_MODAL_BODY_EXACT;
  o.rtol = 1e-8;
  o.atol = 1e-12;
  return o;
}

void fb_modal_body_free(fbModalBody *b) {
  if (!b) return;
  fb_modal_body_cvode_free(b->cv);
  fb_modal_body_blocks_free(b->blk);
  double *arrays[] = {b->freq_hz,     b->phi,   b->Ka,  b->Ca,  b->Kt,  b->Ct,   b->PK,
                      b->PC,          b->Kt_lu, b->W,   b->q,   b->qd,  b->qdd,  b->wrench,
                      b->wrench_mean, b->g0,    b->g1,  b->x0,  b->x1,  b->r1,   b->v1,
                      b->ra,          b->va,    b->tmp, b->G,   b->aug, b->expm, b->expm_work,
                      b->H,           b->xh,    b->q0,  b->qd0, b->r0s, b->v0s};
  for (size_t i = 0; i < sizeof arrays / sizeof *arrays; i++)
    free(arrays[i]);
  free(b->mode);
  free(b->lpt);
  free(b->act);
  free(b->act_of);
  free(b->Kt_piv);
  free(b);
}

/* The modal model's coordinates chosen by opt into b->mode (b->nq set). */
static fbStatus fb_body_select(const fbModal *m, const fbModalBodyOptions *o, fbModalBody *b,
                               fbError *err) {
  if (m->nresidual > m->nmode)
    return fb_error_set(err, FB_ERR_INPUT,
                        "modal model: expected at most %zu residual modes, "
                        "found %zu",
                        m->nmode, m->nresidual);
  size_t nnormal = m->nmode - m->nresidual;
  size_t nn = o->nmodes == SIZE_MAX ? nnormal : o->nmodes;
  if (nn > nnormal)
    return fb_error_set(err, FB_ERR_INPUT,
                        "modes: expected at most %zu (the normal elastic modes of the model), "
                        "found %zu",
                        nnormal, o->nmodes);
  size_t nr = o->rigid ? m->nrigid : 0, nres = o->residual ? m->nresidual : 0;
  b->nq = nr + nn + nres;
  if (b->nq == 0)
    return fb_error_set(err, FB_ERR_INPUT,
                        "modes: expected at least one modal coordinate, "
                        "found none (0 modes, no residual or rigid modes)");
  b->mode = fb_calloc(b->nq, sizeof *b->mode, err);
  if (!b->mode) return FB_ERR_NOMEM;
  size_t k = 0;
  for (size_t i = 0; i < nr; i++)
    b->mode[k++] = i;
  for (size_t i = 0; i < nn; i++)
    b->mode[k++] = m->nrigid + i;
  for (size_t i = 0; i < nres; i++)
    b->mode[k++] = m->nrigid + nnormal + i;
  return FB_OK;
}

/* The points that take loads: each index below npoint, none twice. */
static fbStatus fb_body_load_points(const fbModalBodyOptions *o, fbModalBody *b, fbError *err) {
  if (!o->nload_points) return FB_OK;
  if (!o->load_points)
    return fb_error_set(err, FB_ERR_INPUT, "load points: expected an array, found NULL");
  b->lpt = fb_calloc(o->nload_points, sizeof *b->lpt, err);
  if (!b->lpt) return FB_ERR_NOMEM;
  for (size_t i = 0; i < o->nload_points; i++) {
    size_t p = o->load_points[i];
    if (p >= b->npt)
      return fb_error_set(err, FB_ERR_INPUT,
                          "load point %zu: expected a point index below %zu, found %zu", i + 1,
                          b->npt, p);
    for (size_t j = 0; j < i; j++)
      if (b->lpt[j] == p)
        return fb_error_set(err, FB_ERR_INPUT, "load point %zu: point %zu named twice", i + 1, p);
    b->lpt[i] = p;
  }
  b->nlpt = o->nload_points;
  return FB_OK;
}

/* Each coordinate's frequency and damping finite and in range. */
static fbStatus fb_body_check_modes(const fbModal *m, const fbModalBodyOptions *o,
                                    const fbModalBody *b, fbError *err) {
  if (!(isfinite(o->stiffness_scale) && o->stiffness_scale > 0.0))
    return fb_error_set(err, FB_ERR_INPUT, "stiffness_scale: expected a number > 0, found %g",
                        o->stiffness_scale);
  for (size_t k = 0; k < b->nq; k++) {
    size_t j = b->mode[k];
    double f = m->freq_hz[j], z = m->zeta[j];
    int rigid = j < m->nrigid;
    if (!isfinite(f) || (!rigid && !(f > 0.0)))
      return fb_error_set(err, FB_ERR_INPUT, "mode %zu: expected a frequency > 0 Hz, found %g",
                          j + 1, f);
    if (o->damping == FB_MODAL_BODY_ZETA_FILE && !(isfinite(z) && z >= 0.0))
      return fb_error_set(err, FB_ERR_INPUT, "mode %zu: expected zeta >= 0, found %g", j + 1, z);
  }
  return FB_OK;
}

/* A 6 x 6 matrix finite, symmetric (to 1e-9 of its largest entry), diagonal >= 0. */
static const char *fb_body_matrix_check(const double A[6][6]) {
  double amax = 0.0;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) {
      if (!isfinite(A[i][j])) return "finite values";
      amax = fmax(amax, fabs(A[i][j]));
    }
  for (int i = 0; i < 6; i++) {
    if (A[i][i] < 0.0) return "a diagonal >= 0";
    for (int j = 0; j < i; j++)
      if (fabs(A[i][j] - A[j][i]) > 1e-9 * amax) return "a symmetric matrix";
  }
  return NULL;
}

/* The shapes at the points (attachments, then outputs) into b->phi; every id checked. */
static fbStatus fb_body_points(const fbModal *m, const fbModalBodyOptions *o, fbModalBody *b,
                               fbError *err) {
  for (size_t p = 0; p < b->npt; p++) {
    int att = p < b->natt;
    int id = att ? o->attach[p].node : o->output_ids[p - b->natt];
    long i = fb_modal_node_index(m, id);
    if (i < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s %zu: expected a node with mode shapes in the modal model, found "
                          "node %d",
                          att ? "attachment" : "output", att ? p + 1 : p - b->natt + 1, id);
    for (size_t k = 0; k < b->nq; k++)
      for (int d = 0; d < 6; d++) {
        double v = fb_modal_phi(m, b->mode[k], (size_t)i, d);
        if (!isfinite(v))
          return fb_error_set(err, FB_ERR_INPUT, "mode %zu at node %d: expected finite shapes",
                              b->mode[k] + 1, id);
        b->phi[(p * 6 + (size_t)d) * b->nq + k] = v;
      }
  }
  for (size_t a = 0; a < b->natt; a++) {
    const char *bad = fb_body_matrix_check(o->attach[a].K);
    const char *what = "K";
    if (!bad) bad = fb_body_matrix_check(o->attach[a].C), what = "C";
    if (bad)
      return fb_error_set(err, FB_ERR_INPUT, "attachment %zu (node %d): %s: expected %s", a + 1,
                          o->attach[a].node, what, bad);
    memcpy(&b->Ka[a * 36], o->attach[a].K, 36 * sizeof(double));
    memcpy(&b->Ca[a * 36], o->attach[a].C, 36 * sizeof(double));
  }
  return FB_OK;
}

/* Kt, Ct, PK = Phi_a^T K_a, PC = Phi_a^T C_a. */
static void fb_body_assemble(const fbModal *m, const fbModalBodyOptions *o, fbModalBody *b) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  double rs = sqrt(o->stiffness_scale);
  for (size_t k = 0; k < nq; k++) {
    size_t j = b->mode[k];
    double f = j < m->nrigid ? 0.0 : m->freq_hz[j], w = FB_TWO_PI * f * rs;
    double z = o->damping == FB_MODAL_BODY_ZETA_DEFAULT ? fb_modal_default_zeta(f) : m->zeta[j];
    b->freq_hz[k] = f * rs;
    b->Kt[k * nq + k] = w * w;
    b->Ct[k * nq + k] = 2.0 * z * w;
  }
  for (size_t k = 0; k < nq; k++)
    for (size_t c = 0; c < na6; c++) {
      size_t a = c / 6, e = c % 6;
      double sk = 0.0, sc = 0.0;
      for (int d = 0; d < 6; d++) {
        double ph = b->phi[(a * 6 + (size_t)d) * nq + k];
        sk += ph * b->Ka[a * 36 + (size_t)d * 6 + e];
        sc += ph * b->Ca[a * 36 + (size_t)d * 6 + e];
      }
      b->PK[k * na6 + c] = sk;
      b->PC[k * na6 + c] = sc;
    }
  for (size_t k = 0; k < nq; k++)
    for (size_t l = 0; l < nq; l++) {
      double sk = 0.0, sc = 0.0;
      for (size_t c = 0; c < na6; c++) {
        double ph = b->phi[c * nq + l];
        sk += b->PK[k * na6 + c] * ph;
        sc += b->PC[k * na6 + c] * ph;
      }
      b->Kt[k * nq + l] += sk;
      b->Ct[k * nq + l] += sc;
    }
}

/* LU of Kt (regular unless rigid modes are free) and W = Phi_a Kt^-1. Kt is symmetric, so
 * its row-major array is its column-major one: LAPACK runs column-major (no copies), and the
 * column-major solution Kt^-1 Phi_a^T (nq x 6 natt) is W row-major. */
static void fb_body_factor(fbModalBody *b) {
  size_t nq = b->nq, na6 = 6 * b->natt;
  fb_lapack_deterministic();
  memcpy(b->Kt_lu, b->Kt, nq * nq * sizeof(double));
  double anorm = 0.0, rcond = 0.0;
  for (size_t j = 0; j < nq; j++) {
    double s = 0.0;
    for (size_t i = 0; i < nq; i++)
      s += fabs(b->Kt[i * nq + j]);
    anorm = fmax(anorm, s);
  }
  lapack_int n = (lapack_int)nq;
  b->Kt_ok = LAPACKE_dgetrf(LAPACK_COL_MAJOR, n, n, b->Kt_lu, n, b->Kt_piv) == 0 &&
             LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', n, b->Kt_lu, n, anorm, &rcond) == 0 &&
             rcond > 1e-14;
  if (!b->Kt_ok || !na6) return;
  memcpy(b->W, b->phi, na6 * nq * sizeof(double));
  if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', n, (lapack_int)na6, b->Kt_lu, n, b->Kt_piv, b->W, n))
    b->Kt_ok = 0;
}

static fbStatus fb_body_alloc(fbModalBody *b, fbError *err) {
  size_t nq = b->nq, na6 = 6 * b->natt, np6 = 6 * b->npt, n4 = 4 * nq;
  struct {
    double **p;
    size_t n;
  } a[] = {{&b->freq_hz, nq},
           {&b->phi, np6 * nq},
           {&b->Ka, 36 * b->natt},
           {&b->Ca, 36 * b->natt},
           {&b->Kt, nq * nq},
           {&b->Ct, nq * nq},
           {&b->PK, nq * na6},
           {&b->PC, nq * na6},
           {&b->Kt_lu, nq * nq},
           {&b->W, nq * na6},
           {&b->q, nq},
           {&b->qd, nq},
           {&b->qdd, nq},
           {&b->wrench, na6},
           {&b->wrench_mean, na6},
           {&b->g0, nq},
           {&b->g1, nq},
           {&b->x0, n4},
           {&b->x1, 2 * nq},
           {&b->r1, na6},
           {&b->v1, na6},
           {&b->ra, na6},
           {&b->va, na6},
           {&b->tmp, 2 * np6 + 2 * nq},
           {&b->G, 2 * nq * n4},
           {&b->aug, n4 * n4},
           {&b->expm, n4 * n4},
           {&b->expm_work, fb_expm_work_size(n4)},
           {&b->H, b->on_demand ? 2 * nq * (2 * nq + 4 * na6) : 0},
           {&b->xh, b->on_demand ? 2 * nq + 4 * na6 : 0},
           {&b->q0, nq},
           {&b->qd0, nq},
           {&b->r0s, na6},
           {&b->v0s, na6}};
  for (size_t i = 0; i < sizeof a / sizeof *a; i++)
    if (!(*a[i].p = fb_calloc(a[i].n + 1, sizeof(double), err))) return FB_ERR_NOMEM;
  b->Kt_piv = fb_calloc(nq + 1, sizeof *b->Kt_piv, err);
  return b->Kt_piv ? FB_OK : FB_ERR_NOMEM;
}

/* The attachment DOFs that are inputs and outputs into b->act (b->nact), their places into
 * b->act_of: every DOF, or (held) those with a non-zero entry in their row or column of K or
 * C. */
static fbStatus fb_body_active(fbModalBody *b, int held, fbError *err) {
  size_t na6 = 6 * b->natt;
  b->act = fb_calloc(na6 + 1, sizeof *b->act, err);
  b->act_of = fb_calloc(na6 + 1, sizeof *b->act_of, err);
  if (!b->act || !b->act_of) return FB_ERR_NOMEM;
  b->nact = 0;
  for (size_t c = 0; c < na6; c++) {
    const double *K = b->Ka + 36 * (c / 6), *C = b->Ca + 36 * (c / 6);
    size_t d = c % 6;
    int on = !held;
    for (size_t e = 0; e < 6 && !on; e++)
      on = K[d * 6 + e] != 0.0 || K[e * 6 + d] != 0.0 || C[d * 6 + e] != 0.0 || C[e * 6 + d] != 0.0;
    b->act_of[c] = on ? b->nact : SIZE_MAX;
    if (on) b->act[b->nact++] = c;
  }
  return FB_OK;
}

fbStatus fb_modal_body_make(const fbModal *m, const fbModalBodyOptions *opt, fbModalBody **out,
                            fbError *err) {
  *out = NULL;
  fbModalBodyOptions o = opt ? *opt : fb_modal_body_options_default();
  if ((o.nattach && !o.attach) || (o.noutput && !o.output_ids))
    return fb_error_set(err, FB_ERR_INPUT, "attachments or outputs: expected arrays, found NULL");
  if (o.method != FB_MODAL_BODY_EXACT && o.method != FB_MODAL_BODY_CVODE)
    return fb_error_set(err, FB_ERR_INPUT, "method: expected exact or cvode, found %d",
                        (int)o.method);
  if (o.method == FB_MODAL_BODY_CVODE &&
      !(isfinite(o.rtol) && o.rtol > 0.0 && isfinite(o.atol) && o.atol > 0.0))
    return fb_error_set(err, FB_ERR_INPUT,
                        "tolerances: expected rtol > 0 and atol > 0, found "
                        "%g and %g",
                        o.rtol, o.atol);
  if (!(isfinite(o.step_cutoff_hz) && o.step_cutoff_hz >= 0.0))
    return fb_error_set(err, FB_ERR_INPUT, "step_cutoff_hz: expected a frequency >= 0, found %g",
                        o.step_cutoff_hz);
  fbModalBody *b = fb_calloc(1, sizeof *b, err);
  if (!b) return FB_ERR_NOMEM;
  b->natt = o.nattach;
  b->nout = o.noutput;
  b->npt = b->natt + b->nout;
  b->method = o.method;
  b->on_demand = o.on_demand && o.method == FB_MODAL_BODY_EXACT && o.nattach > 0;
  b->rtol = o.rtol;
  b->atol = o.atol;
  b->restart = 1;
  fbStatus s = fb_body_select(m, &o, b, err);
  if (!s) s = fb_body_load_points(&o, b, err);
  if (!s) s = fb_body_check_modes(m, &o, b, err);
  if (!s) s = fb_body_alloc(b, err);
  if (!s) s = fb_body_points(m, &o, b, err);
  if (!s) {
    fb_body_assemble(m, &o, b);
    fb_body_factor(b);
    s = fb_body_active(b, o.held_dofs_only, err);
  }
  if (!s && b->method == FB_MODAL_BODY_CVODE) s = fb_modal_body_cvode_make(b, err);
  if (!s && b->on_demand && !o.dense_step)
    s = fb_modal_body_blocks_make(b, o.step_cond_max > 0.0 ? o.step_cond_max : 1e8,
                                  o.step_cutoff_hz, o.single_step, err);
  if (s) {
    fb_modal_body_free(b);
    return s;
  }
  *out = b;
  return FB_OK;
}

size_t fb_modal_body_nq(const fbModalBody *b) { return b->nq; }
size_t fb_modal_body_npoint(const fbModalBody *b) { return b->npt; }
size_t fb_modal_body_nattach(const fbModalBody *b) { return b->natt; }
size_t fb_modal_body_mode(const fbModalBody *b, size_t k) { return b->mode[k]; }
double fb_modal_body_freq_hz(const fbModalBody *b, size_t k) { return b->freq_hz[k]; }
const double *fb_modal_body_q(const fbModalBody *b) {
  fb_modal_body_fresh(b, FB_STALE_X);
  return b->q;
}
const double *fb_modal_body_qdot(const fbModalBody *b) {
  fb_modal_body_fresh(b, FB_STALE_X);
  return b->qd;
}
const double *fb_modal_body_qddot(const fbModalBody *b) {
  fb_modal_body_fresh(b, FB_STALE_QDD);
  return b->qdd;
}
double fb_modal_body_time(const fbModalBody *b) { return b->t; }
const double *fb_modal_body_wrench(const fbModalBody *b) {
  fb_modal_body_fresh(b, FB_STALE_END);
  return b->wrench;
}
const double *fb_modal_body_wrench_mean(const fbModalBody *b) {
  fb_modal_body_fresh(b, FB_STALE_MEAN);
  return b->wrench_mean;
}
long fb_modal_body_cvode_steps(const fbModalBody *b) {
  return b->cv ? fb_modal_body_cvode_nsteps(b->cv) : 0;
}

/* R^T diag(k) R per 3 x 3 block of a 6 x 6 matrix. */
static void fb_axes_matrix(const double R[3][3], const double *k, double out[6][6]) {
  memset(out, 0, 36 * sizeof(double));
  for (int b = 0; b < 2; b++)
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) {
        double s = 0.0;
        for (int m = 0; m < 3; m++)
          s += R[m][i] * k[3 * b + m] * R[m][j];
        out[3 * b + i][3 * b + j] = s;
      }
}

void fb_modal_attach_axes(fbModalAttach *a, const double R[3][3], const double k[6],
                          const double c[6]) {
  fb_axes_matrix(R, k, a->K);
  fb_axes_matrix(R, c, a->C);
}
