/* The four-poster rig's drive: each post's displacement and rate on a uniform grid from the
 * rig's input (sine sweep, sine dwell, random as a sum of seeded sinusoids, a drive file),
 * phased over the posts, and read between the samples by cubic Hermite interpolation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "io_internal.h"
#include "sim_rig.h"

#define FR_ISO_N0 0.1 /* ISO 8608 reference spatial frequency [cycles/m] */

/* The posts' signs on the one signal, FL FR RL RR (frRigPhasing). */
static const double fr_rig_sign[4][FR_RIG_POSTS] = {
    {1, 1, 1, 1}, {1, -1, 1, -1}, {1, 1, -1, -1}, {1, -1, -1, 1}};

static frStatus fr_rig_drive_alloc(frRigDrive *d, size_t n, double dt, frError *err) {
  d->n = n, d->dt = dt;
  for (int c = 0; c < FR_RIG_POSTS; c++) {
    d->z[c] = calloc(n, sizeof *d->z[c]);
    d->vz[c] = calloc(n, sizeof *d->vz[c]);
    if (!d->z[c] || !d->vz[c]) return fr_error_set(err, FR_ERR_NOMEM, "rig: out of memory");
  }
  return FR_OK;
}

/* Sine sweep at time t: phase phi = 2 pi int f dt, f(t) log (f0 e^{kt}) or linear. */
static void fr_rig_sweep_at(const frRigSpec *r, double t, double *z, double *vz) {
  double f, phi, T = r->duration;
  if (r->log) {
    double k = log(r->f1 / r->f0) / T;
    f = r->f0 * exp(k * t);
    phi = FB_TWO_PI * r->f0 * expm1(k * t) / k;
  } else {
    f = r->f0 + (r->f1 - r->f0) * t / T;
    phi = FB_TWO_PI * (r->f0 * t + 0.5 * (r->f1 - r->f0) * t * t / T);
  }
  *z = r->amplitude * sin(phi);
  *vz = r->amplitude * FB_TWO_PI * f * cos(phi);
}

/* Sine dwell at time t, its amplitude ramped in over r->ramp cycles by a raised cosine. */
static void fr_rig_dwell_at(const frRigSpec *r, double t, double *z, double *vz) {
  double w = FB_TWO_PI * r->freq, tr = r->ramp / r->freq, e = 1.0, de = 0.0;
  if (t < tr) {
    e = 0.5 * (1.0 - cos(FB_PI * t / tr));
    de = 0.5 * FB_PI / tr * sin(FB_PI * t / tr);
  }
  *z = r->amplitude * e * sin(w * t);
  *vz = r->amplitude * (de * sin(w * t) + e * w * cos(w * t));
}

/* splitmix64 (as the ISO 8608 road's): the same phases on every platform. */
static double fr_rig_uniform(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return (double)((z ^ (z >> 31)) >> 11) / 9007199254740992.0;
}

/* Random: lines every df = 1 / duration over the band, seeded phases; white: equal
 * amplitudes giving the rms; ISO 8608: G(f) = G_d(f / V) / V with G_d(n) = G_d(n0) (n /
 * n0)^-2 (ISO 8608 Table 1, the class's geometric mean), amplitude sqrt(2 G df). Each line
 * is advanced by its rotation over a sample. */
static void fr_rig_random_fill(const frRigSpec *r, double *z, double *vz, size_t n, double dt) {
  double df = 1.0 / r->duration;
  size_t nl = (size_t)ceil((r->f1 - r->f0) / df);
  if (nl < 1) nl = 1;
  unsigned long long s = (unsigned long long)r->seed * 2654435761ULL + 12345ULL;
  double gd0 = 16e-6 * pow(4.0, r->iso_class), V = r->iso_speed;
  for (size_t l = 0; l < nl; l++) {
    double f = r->f0 + ((double)l + 0.5) * (r->f1 - r->f0) / (double)nl, a;
    if (r->iso_class < 0) {
      a = r->rms * sqrt(2.0 / (double)nl);
    } else {
      double nsp = f / V, g = gd0 * pow(nsp / FR_ISO_N0, -2.0) / V;
      a = sqrt(2.0 * g * (r->f1 - r->f0) / (double)nl);
    }
    double ph = FB_TWO_PI * fr_rig_uniform(&s), w = FB_TWO_PI * f;
    double c = cos(ph), si = sin(ph), cr = cos(w * dt), sr = sin(w * dt);
    for (size_t k = 0; k < n; k++) {
      z[k] += a * si, vz[k] += a * w * c;
      double c2 = c * cr - si * sr;
      si = si * cr + c * sr, c = c2;
    }
  }
}

frStatus fr_rig_drive_make(frRigSpec *r, double rate, frError *err) {
  if (r->input == FR_RIG_FILE) return FR_OK; /* read with the file */
  double dt = 1.0 / rate;
  size_t n = (size_t)llround((r->lead + r->duration) * rate) + 1,
         k0 = (size_t)llround(r->lead * rate);
  frRigDrive *d = &r->drive;
  frStatus st = fr_rig_drive_alloc(d, n, dt, err);
  if (st != FR_OK) return st;
  double *z = d->z[0], *vz = d->vz[0];
  if (r->input == FR_RIG_RANDOM) fr_rig_random_fill(r, z + k0, vz + k0, n - k0, dt);
  for (size_t k = k0; k < n && r->input != FR_RIG_RANDOM; k++) {
    double t = (double)(k - k0) * dt;
    if (r->input == FR_RIG_SWEEP)
      fr_rig_sweep_at(r, t, &z[k], &vz[k]);
    else
      fr_rig_dwell_at(r, t, &z[k], &vz[k]);
  }
  for (int c = 1; c < FR_RIG_POSTS; c++)
    for (size_t k = 0; k < n; k++) {
      d->z[c][k] = fr_rig_sign[r->phasing][c] * z[k];
      d->vz[c][k] = fr_rig_sign[r->phasing][c] * vz[k];
    }
  return FR_OK;
}

void fr_rig_post(const frRigDrive *d, int c, double t, double *z, double *vz) {
  if (t <= 0.0 || d->n < 2) {
    *z = *vz = 0.0;
    return;
  }
  double u = t / d->dt;
  size_t k = (size_t)u;
  if (k >= d->n - 1) { /* after the end: held at the last sample */
    *z = d->z[c][d->n - 1], *vz = 0.0;
    return;
  }
  /* cubic Hermite on [k, k + 1] from the samples' values and rates */
  double s = u - (double)k, h = d->dt;
  double z0 = d->z[c][k], z1 = d->z[c][k + 1], v0 = d->vz[c][k] * h, v1 = d->vz[c][k + 1] * h;
  double s2 = s * s, s3 = s2 * s;
  *z = (2 * s3 - 3 * s2 + 1) * z0 + (s3 - 2 * s2 + s) * v0 + (-2 * s3 + 3 * s2) * z1 +
       (s3 - s2) * v1;
  *vz = ((6 * s2 - 6 * s) * z0 + (3 * s2 - 4 * s + 1) * v0 + (-6 * s2 + 6 * s) * z1 +
         (3 * s2 - 2 * s) * v1) /
        h;
}

/* ---- the drive file ---- */

static const char *const fr_rig_cols[5] = {"time", "fl", "fr", "rl", "rr"};

/* The header: time, fl, fr, rl, rr in this order (units in [..] allowed). */
static frStatus fr_rig_file_header(const frTable *t, const char *path, frError *err) {
  for (size_t c = 0; c < t->ncol || c < 5; c++) {
    char name[80];
    size_t col = t->name_col && c < t->ncol ? t->name_col[c] : 1;
    if (c < t->ncol) {
      snprintf(name, sizeof name, "%s", t->names[c]);
      char *b = strchr(name, '[');
      if (b) *b = '\0';
    }
    if (c >= 5)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: expected the columns time, fl, fr, rl, rr (one per "
                          "post), found a column '%s' after them",
                          path, t->header_line, col, name);
    if (c >= t->ncol)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: expected the columns time, fl, fr, rl, rr (one per post), "
                          "found %zu column(s): no column '%s'",
                          path, t->header_line, t->ncol, fr_rig_cols[c]);
    int same = strlen(name) == strlen(fr_rig_cols[c]);
    for (size_t j = 0; same && name[j]; j++)
      same = (name[j] | 0x20) == fr_rig_cols[c][j];
    if (!same)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: expected column %zu to be '%s' (the columns time, fl, fr, "
                          "rl, rr: one per post), found '%s'",
                          path, t->header_line, col, c + 1, fr_rig_cols[c], name);
  }
  return FR_OK;
}

/* Time from 0 in uniform steps: each step within 1e-6 of the first. */
static frStatus fr_rig_file_time(const frTable *t, const char *path, double *dt, frError *err) {
  size_t ln0 = t->line ? t->line[0] : 0;
  if (t->nrow < 2)
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: time: expected at least two rows, found %zu",
                        path, t->header_line, t->nrow);
  if (fabs(t->data[0]) > 1e-9)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: time: expected the first row at 0 s, "
                        "found %.9g s",
                        path, ln0, t->data[0]);
  *dt = t->data[t->ncol] - t->data[0];
  if (!(*dt > 0))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: time: expected increasing time, found "
                        "%.9g s after %.9g s",
                        path, t->line ? t->line[1] : 0, t->data[t->ncol], t->data[0]);
  for (size_t k = 1; k < t->nrow; k++) {
    double step = t->data[k * t->ncol] - t->data[(k - 1) * t->ncol];
    if (fabs(step - *dt) > 1e-6 * *dt)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: time: expected uniform steps of %.9g s (the first), found "
                          "%.9g s from the row before",
                          path, t->line ? t->line[k] : 0, *dt, step);
  }
  return FR_OK;
}

frStatus fr_rig_drive_file(frRigSpec *r, const char *at, frError *err) {
  frTable t;
  memset(&t, 0, sizeof t);
  double dt = 0.0;
  frStatus st = fr_csv_load_host(r->file, &t, NULL, err);
  if (st == FR_OK) st = fr_rig_file_header(&t, r->file, err);
  if (st == FR_OK) st = fr_rig_file_time(&t, r->file, &dt, err);
  if (st == FR_OK && (double)(t.nrow - 1) * dt > 3600.0)
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: rig.file: expected a drive of at most 3600 s, "
                      "found %g s",
                      at, (double)(t.nrow - 1) * dt);
  if (st == FR_OK) st = fr_rig_drive_alloc(&r->drive, t.nrow, dt, err);
  /* the rates by central differences (one-sided at the ends) */
  for (int c = 0; st == FR_OK && c < FR_RIG_POSTS; c++)
    for (size_t k = 0; k < t.nrow; k++) {
      size_t a = k ? k - 1 : 0, b = k + 1 < t.nrow ? k + 1 : k;
      r->drive.z[c][k] = t.data[k * 5 + 1 + c];
      r->drive.vz[c][k] = (t.data[b * 5 + 1 + c] - t.data[a * 5 + 1 + c]) / ((double)(b - a) * dt);
    }
  if (st == FR_OK) r->duration = (double)(t.nrow - 1) * dt;
  fr_table_free(&t);
  return st;
}
