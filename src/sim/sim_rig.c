/* The four-poster rig run (flexride/rig.h): the run of a case with a rig: section, each step
 * with the posts' plates at their drive (the vehicle's post inputs, which the contact and tire
 * stages add to the road), and the H1 transmissibility of its record from each post to each
 * measurement point's vertical acceleration. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/metrics.h"
#include "flexride/output.h"
#include "sim_rig.h"
#include "sim_run_internal.h"

static const char *const fr_rig_post_names[FR_RIG_POSTS] = {"FL", "FR", "RL", "RR"};

int fr_case_rig(const frCase *c) { return c->s.rig != NULL; }

/* The posts at time t for the step that starts there. */
static void fr_rig_posts_set(frVehicle *v, const frRigSpec *rig, double t) {
  for (int c = 0; c < FR_RIG_POSTS; c++)
    fr_rig_post(&rig->drive, c, t, &v->d.post_z[c], &v->d.post_vz[c]);
}

frStatus fr_rig_go(frRun *r, frRunProgress progress, void *user, frError *err) {
  const frRigSpec *rig = r->c->s.rig;
  if (!rig) return fr_error_set(err, FR_ERR_USAGE, "rig: the scenario has no rig: section");
  frStatus st = r->phase == FR_RUN_BUILT ? fr_run_settle(r, err) : FR_OK;
  while (st == FR_OK && r->phase != FR_RUN_DONE) {
    fr_rig_posts_set(r->veh, rig, fr_run_time(r));
    st = fr_run_step(r, err);
    if (progress && r->k > 0 && r->k % 2000 == 0) progress((double)r->k / (double)r->n_run, user);
  }
  if (st != FR_OK) return st;
  if (r->st != FR_OK) {
    *err = r->err;
    return r->st;
  }
  return FR_OK;
}

/* The band of the estimate's rows: the input's (a dwell's octave either side; a drive
 * file's up to the Nyquist rate). */
static void fr_rig_band(const frRigSpec *rig, double fs, double *lo, double *hi) {
  *lo = 0.0, *hi = 0.5 * fs;
  if (rig->input == FR_RIG_SWEEP || rig->input == FR_RIG_RANDOM) *lo = rig->f0, *hi = rig->f1;
  if (rig->input == FR_RIG_DWELL) *lo = 0.5 * rig->freq, *hi = 2.0 * rig->freq;
}

typedef struct frRigH1 {
  size_t n, nb, np, nseg, step; /* samples, bins, points, segment, step */
  double fs;
  double *x;                 /* a post's acceleration (n) */
  const double **y;          /* the points' vertical accelerations (np) */
  double *ybuf;              /* their samples (np x n) */
  double *f, *re, *im, *coh; /* per post: (nb), (np x nb) each */
} frRigH1;

/* The record from t = 0: each point's vertical acceleration, and post c's acceleration the
 * way the recorder derives the points' (the rate's change over a sample, so that the
 * estimate's ratio carries no difference error). */
static frStatus fr_rig_h1_inputs(const frRun *r, frRigH1 *h, frError *err) {
  const frRecorder *rec = &r->rec;
  size_t k0 = 0;
  while (k0 < rec->nrow && rec->data[k0 * rec->ncol] < -1e-9)
    k0++;
  h->fs = r->c->s.rate, h->n = rec->nrow - k0;
  h->np = fr_vehicle_point_count(r->veh);
  const frRigSpec *rig = r->c->s.rig;
  h->nseg = (size_t)llround(rig->segment * h->fs);
  h->step = (size_t)llround((double)h->nseg * (1.0 - rig->overlap));
  if (h->step < 1) h->step = 1;
  if (h->nseg < 2 || h->nseg > h->n)
    return fr_error_set(err, FR_ERR_NUMERIC,
                        "rig: the record of %zu samples is shorter than the H1 segment of %zu",
                        h->n, h->nseg);
  h->nb = h->nseg / 2 + 1;
  h->x = malloc(h->n * sizeof *h->x);
  h->ybuf = malloc(h->np * h->n * sizeof *h->ybuf);
  h->y = malloc(h->np * sizeof *h->y);
  h->f = malloc(h->nb * sizeof *h->f);
  h->re = malloc(3 * FR_RIG_POSTS * h->np * h->nb * sizeof *h->re);
  if (!h->x || !h->ybuf || !h->y || !h->f || !h->re)
    return fr_error_set(err, FR_ERR_NOMEM, "rig: out of memory");
  h->im = h->re + FR_RIG_POSTS * h->np * h->nb, h->coh = h->im + FR_RIG_POSTS * h->np * h->nb;
  for (size_t p = 0; p < h->np; p++) {
    size_t col = rec->sum.point_acc[p][2];
    for (size_t k = 0; k < h->n; k++)
      h->ybuf[p * h->n + k] = rec->data[(k0 + k) * rec->ncol + col];
    h->y[p] = h->ybuf + p * h->n;
  }
  for (int c = 0; c < FR_RIG_POSTS; c++) {
    size_t off = (size_t)c * h->np * h->nb;
    for (size_t k = 0; k < h->n; k++) {
      double t = rec->data[(k0 + k) * rec->ncol], z, v1, v0;
      fr_rig_post(&rig->drive, c, t, &z, &v1);
      fr_rig_post(&rig->drive, c, t - 1.0 / h->fs, &z, &v0);
      h->x[k] = (v1 - v0) * h->fs;
    }
    frStatus st = fr_h1_welch(h->x, h->y, h->np, h->n, h->fs, h->nseg, h->step, h->f, h->re + off,
                              h->im + off, h->coh + off, err);
    if (st != FR_OK) return st;
  }
  return FR_OK;
}

static void fr_rig_h1_free(frRigH1 *h) {
  free(h->x), free(h->ybuf), free(h->y), free(h->f), free(h->re);
}

/* transmissibility.csv: f, then per point and post |H|, phase [deg], coherence. */
static frStatus fr_rig_h1_csv(const frRun *r, const frRigH1 *h, const char *path, frError *err) {
  size_t ncol = 1 + 3 * FR_RIG_POSTS * h->np, nrow = 0;
  double lo, hi, df = h->fs / (double)h->nseg;
  fr_rig_band(r->c->s.rig, h->fs, &lo, &hi);
  char **names = calloc(ncol, sizeof *names);
  double *data = malloc(h->nb * ncol * sizeof *data);
  frStatus st = names && data ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "rig: out of memory");
  static const char *const what[3] = {"mag[-]", "phase[deg]", "coh[-]"};
  for (size_t j = 0; j < ncol && st == FR_OK; j++) {
    names[j] = malloc(128);
    if (!names[j]) {
      st = fr_error_set(err, FR_ERR_NOMEM, "rig: out of memory");
      break;
    }
    if (j == 0) {
      snprintf(names[j], 128, "f[Hz]");
      continue;
    }
    size_t q = (j - 1) / 3, p = q / FR_RIG_POSTS, c = q % FR_RIG_POSTS;
    snprintf(names[j], 128, "%s_az_%s_%s", fr_vehicle_point_name(r->veh, p), fr_rig_post_names[c],
             what[(j - 1) % 3]);
  }
  for (size_t k = 1; k < h->nb && st == FR_OK; k++) {
    if (h->f[k] < lo - df || h->f[k] > hi + df) continue;
    double *row = data + nrow++ * ncol;
    row[0] = h->f[k];
    for (size_t p = 0; p < h->np; p++)
      for (int c = 0; c < FR_RIG_POSTS; c++) {
        size_t i = ((size_t)c * h->np + p) * h->nb + k, j = 1 + 3 * (p * FR_RIG_POSTS + (size_t)c);
        row[j] = hypot(h->re[i], h->im[i]);
        row[j + 1] = atan2(h->im[i], h->re[i]) * 180.0 / FB_PI;
        row[j + 2] = h->coh[i];
      }
  }
  if (st == FR_OK) st = fr_csv_write(path, (const char *const *)names, ncol, data, nrow, err);
  for (size_t j = 0; names && j < ncol; j++)
    free(names[j]);
  free(names), free(data);
  return st;
}

frStatus fr_rig_write(const frRun *r, const char *out_dir, frError *err) {
  if (!r->c->s.rig) return fr_error_set(err, FR_ERR_USAGE, "rig: the scenario has no rig: section");
  char path[4096];
  frRigH1 h;
  memset(&h, 0, sizeof h);
  frStatus st = fr_path_join(path, sizeof path, out_dir, "transmissibility.csv", err);
  if (st == FR_OK) st = fr_rig_h1_inputs(r, &h, err);
  if (st == FR_OK) st = fr_rig_h1_csv(r, &h, path, err);
  fr_rig_h1_free(&h);
  return st;
}
