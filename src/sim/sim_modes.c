/* The modal participation of a flexible run: per modal coordinate, its peak |q| over the
 * record and its share of the elastic mean-square acceleration at each measurement point,
 * share_kp = sum_t a_kp . a_p / sum_t |a_p|^2 with a_kp = Phi_pk q''_k the coordinate's part of
 * the elastic acceleration a_p = sum_k a_kp (T1 T2 T3, chassis frame), q'' the mean over each
 * sample interval from the change of q' (as the recorder's elastic acceleration channels are
 * the mean over it). The shares of a point sum to 1; a negative share is a mode that cancels
 * part of the others' motion there. A body that steps in eigen-blocks: q'' is linear in the
 * change of its stepping state z (fixed X), so the sums run in z (a_p from its rows of Phi_p
 * q', sum_t a_pd dz / dt per point and direction) and map to q'' once at the end; only the
 * peaks need q per sample, in one product per chunk. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/frf.h"
#include "flexbody/modes.h"
#include "flexride/flex.h"
#include "sim_internal.h"

#define FR_MODES_CHUNK 64 /* samples per product */
#define FR_MODES_GROUP 4  /* coordinates whose peaks are passed over together */
/* xbuf's tail past the chunk's states: q at a chunk's anchor sample (nq), two rows of ne and
   the bound's sums (nq) (fr_modes_may_peak) */
#define FR_MODES_QA(ms) ((ms)->xbuf + FR_MODES_CHUNK * 2 * (ms)->nq)
#define FR_MODES_D(ms) (FR_MODES_QA(ms) + (ms)->nq)

frStatus fr_modes_init(frModeStats *ms, const fbModal *m, const frVehicle *v, frError *err) {
  memset(ms, 0, sizeof *ms);
  const fbModalBody *b = fr_vehicle_flex_body(v);
  if (!b) return FR_OK;
  ms->nq = fb_modal_body_nq(b), ms->np = fr_vehicle_point_count(v);
  ms->phi = calloc(ms->np * ms->nq * 3, sizeof *ms->phi);
  ms->num = calloc(ms->np * ms->nq, sizeof *ms->num);
  ms->q_peak = calloc(ms->nq, sizeof *ms->q_peak);
  ms->qd_prev = calloc(ms->nq, sizeof *ms->qd_prev);
  ms->a = calloc(ms->nq, sizeof *ms->a);
  ms->t_prev = NAN;
  if (!ms->phi || !ms->num || !ms->q_peak || !ms->qd_prev || !ms->a)
    return fr_error_set(err, FR_ERR_NOMEM, "modal participation: out of memory");
  size_t n2 = 2 * ms->nq, ne = fb_modal_body_eigen_size(b), n3 = 3 * ms->np;
  ms->blocks = ne > 0, ms->ne = ne;
  if (ms->blocks) {
    ms->zbuf = malloc(FR_MODES_CHUNK * ne * sizeof *ms->zbuf);
    ms->xbuf = malloc((FR_MODES_CHUNK * n2 + 2 * ms->nq + 2 * ne) * sizeof *ms->xbuf);
    ms->tbuf = malloc(FR_MODES_CHUNK * sizeof *ms->tbuf);
    ms->prow = calloc(n3 * ms->nq + 1, sizeof *ms->prow);
    ms->pv = calloc(n3 * ne + 1, sizeof *ms->pv);
    ms->msum = calloc(n3 * ne + 1, sizeof *ms->msum);
    ms->zprev = calloc(ne, sizeof *ms->zprev);
    ms->pprev = calloc(n3 + 1, sizeof *ms->pprev);
    ms->wv = calloc(FR_MODES_CHUNK * ne, sizeof *ms->wv);
    ms->pbuf = calloc(FR_MODES_CHUNK * n3 + 1, sizeof *ms->pbuf);
    ms->abuf = calloc(FR_MODES_CHUNK * n3 + 1, sizeof *ms->abuf);
    if (!ms->zbuf || !ms->xbuf || !ms->tbuf || !ms->prow || !ms->pv || !ms->msum || !ms->zprev ||
        !ms->pprev || !ms->wv || !ms->pbuf || !ms->abuf)
      return fr_error_set(err, FR_ERR_NOMEM, "modal participation: out of memory");
  }
  const int *ids = v->model->body.point;
  for (size_t p = 0; p < ms->np; p++) {
    long node = fb_modal_node_index(m, ids[p]); /* the case's model has every point */
    for (size_t k = 0; k < ms->nq && node >= 0; k++)
      for (int d = 0; d < 3; d++)
        ms->phi[(p * ms->nq + k) * 3 + (size_t)d] =
            fb_modal_phi(m, fb_modal_body_mode(b, k), (size_t)node, d);
  }
  for (size_t r = 0; ms->blocks && r < n3; r++) /* Phi_p's rows (p, d) */
    for (size_t k = 0; k < ms->nq; k++)
      ms->prow[r * ms->nq + k] = ms->phi[((r / 3) * ms->nq + k) * 3 + r % 3];
  return FR_OK;
}

/* One sample's q (NULL: it raises no peak) and q' at t into the statistics. */
static void fr_modes_take(frModeStats *ms, const double *q, const double *qd, double t) {
  double *qdd = ms->a, dt = t - ms->t_prev;
  int first = isnan(ms->t_prev);
  for (size_t k = 0; k < ms->nq; k++) {
    if (q) ms->q_peak[k] = fmax(ms->q_peak[k], fabs(q[k]));
    qdd[k] = first ? 0.0 : (qd[k] - ms->qd_prev[k]) / dt;
  }
  memcpy(ms->qd_prev, qd, ms->nq * sizeof *qd);
  ms->t_prev = t;
  if (first) return;
  for (size_t p = 0; p < ms->np; p++) {
    const double *phi = ms->phi + p * ms->nq * 3;
    double a[3] = {0, 0, 0};
    for (size_t k = 0; k < ms->nq; k++)
      for (int d = 0; d < 3; d++)
        a[d] += phi[3 * k + (size_t)d] * qdd[k];
    for (size_t k = 0; k < ms->nq; k++)
      ms->num[p * ms->nq + k] +=
          qdd[k] * (phi[3 * k] * a[0] + phi[3 * k + 1] * a[1] + phi[3 * k + 2] * a[2]);
    ms->den[p] += a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
  }
}

/* Kept sample i after another (z, its pv z in pz; its peaks by fr_modes_peaks): |a_p|^2; a_p = pv
 * dz / dt and dz / dt into row i of abuf and wv (their product into msum after the chunk). */
static void fr_modes_take_z(frModeStats *ms, size_t i, const double *z, const double *pz,
                            double t) {
  size_t ne = ms->ne, n3 = 3 * ms->np;
  double dt = t - ms->t_prev, *w = ms->wv + i * ne, *a = ms->abuf + i * n3;
  for (size_t c = 0; c < ne; c++)
    w[c] = (z[c] - ms->zprev[c]) / dt;
  for (size_t r = 0; r < n3; r++) {
    a[r] = (pz[r] - ms->pprev[r]) / dt;
    ms->den[r / 3] += a[r] * a[r];
  }
  ms->t_prev = t;
}

/* |X_q| (q = X_q z, nq x ne) and room for the rows of X_q gathered (the same size), once. */
static void fr_modes_qabs(frModeStats *ms, const fbModalBody *b) {
  size_t n = ms->nq * ms->ne;
  const double *X = fb_modal_body_eigen_x(b);
  ms->qabs = X ? malloc(2 * n * sizeof *ms->qabs) : NULL;
  ms->rows = malloc((ms->nq + 1) * sizeof *ms->rows);
  ms->need = malloc(ms->nq + 1);
  if (!ms->qabs || !ms->rows || !ms->need) { /* no memory: every chunk's q made */
    free(ms->qabs), free(ms->rows), free(ms->need);
    ms->qabs = NULL, ms->rows = NULL, ms->need = NULL;
  }
  for (size_t i = 0; ms->qabs && i < n; i++)
    ms->qabs[i] = fabs(X[i]);
}

/* The groups of FR_MODES_GROUP coordinates in which one of the chunk's samples may raise a peak
 * (need[g] 1, else 0), so that only theirs need q: q_k at an anchor sample a (the chunk's
 * middle) and |q_k(z_i) - q_k(z_a)| <= sum_c |X_kc| D_c with D_c the largest |z_ic - z_ac|
 * over the chunk bound every sample's |q_k| from above. The rounding of the products (the
 * chunk's and the anchor's, each within 2 ne eps sum_c |X_kc| |z_c| of the exact one,
 * whatever their order of sums) and of the bound itself is covered by the margins below, so a
 * coordinate is passed over only where no value a product gives can exceed its peak. Not
 * finite anywhere, or no |X_q|: every group. */
static void fr_modes_may_peak(frModeStats *ms, const fbModalBody *b, unsigned char *need) {
  size_t nq = ms->nq, ne = ms->ne, nb = ms->nbuf, ng = (nq + FR_MODES_GROUP - 1) / FR_MODES_GROUP;
  const double *za = ms->zbuf + (nb / 2) * ne;
  double *qa = FR_MODES_QA(ms), *D = FR_MODES_D(ms), *Z = D + ne;
  memset(need, 1, ng);
  if (!ms->qabs) return;
  double sum = 0.0; /* not finite where any z is */
  for (size_t c = 0; c < ne; c++)
    D[c] = 0.0, sum += za[c];
  for (size_t i = 0; i < nb; i++) {
    const double *z = ms->zbuf + i * ne;
    for (size_t c = 0; c < ne; c++) {
      double d = fabs(z[c] - za[c]);
      D[c] = d > D[c] ? d : D[c];
      sum += d;
    }
  }
  if (!isfinite(sum)) return;
  for (size_t c = 0; c < ne; c++)
    Z[c] = D[c] + 8.0 * (double)ne * DBL_EPSILON * (2.0 * fabs(za[c]) + D[c]);
  double *s = Z + ne; /* |X_q| Z */
  fb_modal_body_eigen_q(b, za, 1, qa);
  fb_modal_body_eigen_dot(b, ms->qabs, nq, Z, 1, s);
  memset(need, 0, ng);
  for (size_t k = 0; k < nq; k++)
    if (!((fabs(qa[k]) + s[k]) * (1.0 + 1e-9) <= ms->q_peak[k])) need[k / FR_MODES_GROUP] = 1;
}

/* The chunk's peaks: q of the groups that may raise one (fr_modes_may_peak), every group's in
 * the one product of fb_modal_body_eigen_q, else the groups' rows of X_q gathered (whole
 * groups: aligned with the product's blocks of rows, so each q the same as in the whole). */
static void fr_modes_peaks(frModeStats *ms, const fbModalBody *b) {
  size_t nq = ms->nq, ne = ms->ne, nb = ms->nbuf, nr = 0, *rows = ms->rows;
  const double *q = ms->xbuf;
  if (!ms->qabs) { /* every q in one product */
    fb_modal_body_eigen_q(b, ms->zbuf, nb, ms->xbuf);
    for (size_t i = 0; i < nb; i++)
      for (size_t k = 0; k < nq; k++)
        ms->q_peak[k] = fmax(ms->q_peak[k], fabs(q[i * nq + k]));
    return;
  }
  fr_modes_may_peak(ms, b, ms->need);
  for (size_t k = 0; k < nq; k++)
    if (ms->need[k / FR_MODES_GROUP]) rows[nr++] = k;
  if (nr == nq) {
    fb_modal_body_eigen_q(b, ms->zbuf, nb, ms->xbuf);
  } else if (nr) {
    double *xs = ms->qabs + nq * ne;
    const double *X = fb_modal_body_eigen_x(b);
    for (size_t r = 0; r < nr; r++)
      memcpy(xs + r * ne, X + rows[r] * ne, ne * sizeof *xs);
    fb_modal_body_eigen_dot(b, xs, nr, ms->zbuf, nb, ms->xbuf);
  }
  for (size_t i = 0; i < nb; i++) /* as fmax: a NaN leaves the peak */
    for (size_t r = 0; r < nr; r++) {
      double a = fabs(q[i * nr + r]), *pk = ms->q_peak + rows[r];
      *pk = a > *pk ? a : *pk;
    }
}

/* The kept samples in their order: their peaks (fr_modes_peaks) and pv z in one product each;
 * each after a kept one from the change of z, else (the first, or after one read from q, q')
 * from its q' (z's product). */
static void fr_modes_flush(frModeStats *ms, const fbModalBody *b) {
  size_t nq = ms->nq, ne = ms->ne, n3 = 3 * ms->np, nb = ms->nbuf;
  if (!nb) return;
  if (!ms->pv_ok) fb_modal_body_eigen_rows(b, ms->prow, n3, 1, ms->pv);
  if (!ms->qabs) fr_modes_qabs(ms, b); /* also after a restored state (pv made there) */
  ms->pv_ok = 1;
  fr_modes_peaks(ms, b);
  fb_modal_body_eigen_dot(b, ms->pv, n3, ms->zbuf, nb, ms->pbuf);
  double *x = ms->xbuf + FR_MODES_CHUNK * nq;
  for (size_t i = 0; i < nb; i++) {
    const double *z = ms->zbuf + i * ne, *pz = ms->pbuf + i * n3;
    if (ms->zprev_ok) {
      fr_modes_take_z(ms, i, z, pz, ms->tbuf[i]);
    } else { /* no sums from this one */
      memset(ms->wv + i * ne, 0, ne * sizeof *x);
      memset(ms->abuf + i * n3, 0, n3 * sizeof *x);
      fb_modal_body_eigen_states(b, z, 1, x);
      fr_modes_take(ms, NULL, x + nq, ms->tbuf[i]);
    }
    memcpy(ms->zprev, z, ne * sizeof *z);
    memcpy(ms->pprev, pz, n3 * sizeof *pz);
    ms->zprev_ok = 1;
  }
  fb_modal_body_eigen_accumulate(b, ms->abuf, n3, ms->wv, nb, ms->msum);
  ms->nbuf = 0;
}

void fr_modes_sample(frModeStats *ms, const frVehicle *v, double t) {
  const fbModalBody *b = fr_vehicle_flex_body(v);
  if (!b || !ms->phi) return;
  if (ms->blocks &&
      fb_modal_body_eigen_coords(b, ms->zbuf + ms->nbuf * fb_modal_body_eigen_size(b))) {
    ms->tbuf[ms->nbuf] = t;
    if (++ms->nbuf == FR_MODES_CHUNK) fr_modes_flush(ms, b);
    return;
  }
  fr_modes_flush(ms, b); /* the samples in their order; this one's state is in q, q' */
  if (ms->zprev_ok) {    /* the last kept sample's q' */
    double *x = ms->xbuf + FR_MODES_CHUNK * ms->nq;
    fb_modal_body_eigen_states(b, ms->zprev, 1, x);
    memcpy(ms->qd_prev, x + ms->nq, ms->nq * sizeof *x);
    ms->zprev_ok = 0;
  }
  fr_modes_take(ms, fb_modal_body_q(b), fb_modal_body_qdot(b), t);
}

frStatus fr_modes_results(frModeStats *ms, const fbModal *m, const frVehicle *v, frRunResults *res,
                          frError *err) {
  const fbModalBody *b = fr_vehicle_flex_body(v);
  if (!b) return FR_OK;
  fr_modes_flush(ms, b);
  if (ms->blocks && ms->pv_ok) { /* the shares' sums: q'' of msum's rows */
    size_t nq = ms->nq, n3 = 3 * ms->np;
    double *x = malloc((n3 ? n3 : 1) * 2 * nq * sizeof *x);
    if (!x) return fr_error_set(err, FR_ERR_NOMEM, "modal participation: out of memory");
    fb_modal_body_eigen_states(b, ms->msum, n3, x);
    for (size_t r = 0; r < n3; r++)
      for (size_t k = 0; k < nq; k++)
        ms->num[(r / 3) * nq + k] +=
            ms->phi[((r / 3) * nq + k) * 3 + r % 3] * x[r * 2 * nq + nq + k];
    free(x);
    memset(ms->msum, 0, n3 * ms->ne * sizeof *ms->msum); /* taken into num */
  }
  res->flexible = 1;
  res->rigid_coupling = m->rigid_coupling / sqrt(m->mass.mass);
  res->mode = calloc(ms->nq ? ms->nq : 1, sizeof *res->mode);
  if (!res->mode) return fr_error_set(err, FR_ERR_NOMEM, "modal participation: out of memory");
  res->nmode = ms->nq;
  size_t first_residual = m->nrigid + m->nmode - m->nresidual;
  for (size_t k = 0; k < ms->nq; k++) {
    frModeResult *r = &res->mode[k];
    size_t idx = fb_modal_body_mode(b, k);
    r->mode = idx + 1, r->freq_hz = fb_modal_body_freq_hz(b, k);
    r->residual = idx >= first_residual, r->q_peak = ms->q_peak[k];
    fb_modal_describe(m, idx, r->desc, sizeof r->desc);
    for (size_t p = 0; p < ms->np && p < FR_RUN_POINT_MAX; p++)
      r->share[p] = ms->den[p] > 0.0 ? ms->num[p * ms->nq + k] / ms->den[p] : 0.0;
  }
  return FR_OK;
}

#define FR_IPI_N 100 /* the mounts' inertance: 2 to 200 Hz */
#define FR_IPI_DF_HZ 2.0

frStatus fr_modes_ipi(const fbModal *m, const frVehicleModel *vm, frRunResults *res, frError *err) {
  res->ipi_freq = malloc(FR_IPI_N * sizeof *res->ipi_freq);
  res->ipi = malloc(FR_IPI_N * FR_CORNER_COUNT * sizeof *res->ipi);
  double *re = malloc(FR_IPI_N * sizeof *re), *im = malloc(FR_IPI_N * sizeof *im);
  frStatus st = res->ipi_freq && res->ipi && re && im
                    ? FR_OK
                    : fr_error_set(err, FR_ERR_NOMEM, "mount inertance: out of memory");
  for (size_t k = 0; st == FR_OK && k < FR_IPI_N; k++)
    res->ipi_freq[k] = FR_IPI_DF_HZ * (double)(k + 1);
  for (int i = 0; st == FR_OK && i < FR_CORNER_COUNT; i++) {
    fbFrfPoint p = {vm->body.mount[i], 2};
    fbError fe;
    fb_error_clear(&fe);
    if (fb_frf_modal(m, p, &p, 1, res->ipi_freq, FR_IPI_N, 1, 0, re, im, &fe) != FB_OK) {
      st = fr_error_from_fb(err, &fe);
      break;
    }
    for (size_t k = 0; k < FR_IPI_N; k++)
      res->ipi[k * FR_CORNER_COUNT + (size_t)i] = hypot(re[k], im[k]);
  }
  free(re), free(im);
  if (st == FR_OK) res->nipi = FR_IPI_N;
  return st;
}

void fr_modes_free(frModeStats *ms) {
  free(ms->phi), free(ms->num), free(ms->q_peak), free(ms->qd_prev), free(ms->a);
  free(ms->zbuf), free(ms->xbuf), free(ms->tbuf);
  free(ms->prow), free(ms->pv), free(ms->msum), free(ms->zprev), free(ms->pprev), free(ms->wv);
  free(ms->pbuf), free(ms->abuf), free(ms->qabs), free(ms->rows), free(ms->need);
  memset(ms, 0, sizeof *ms);
}
