/* The linear model's response to the scenario's ISO 8608 road: the road's own bands (the
 * sinusoids the time domain sums, band i at n_i [cycles/m] with amplitude A_i, so at speed V a
 * line at f_i = V n_i of power A_i^2 / 2 per track), the rear wheels the front ones' profile
 * delayed by the wheelbase over V, the two tracks independent (the road model's own
 * independent phases: coherence 0) or identical (coherence 1); the output power per band
 * |sum over a track's wheels of H e^(-i w tau)|^2 A_i^2 / 2 summed over the tracks. psd.csv
 * (each band's power over its width), summary.json (ISO 2631-1 weighted rms a_w per point and
 * direction with the analog Wd (x, y) and Wk (z) over 0.5-80 Hz, octave band powers, tire load
 * rms). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"
#include "flexride/output.h"
#include "linear_internal.h"
#include "road_internal.h"
#include "sim_internal.h"
/* last: complex.h's I would clash with ODE's dMass field */
#include <complex.h>
#undef I

#define FR_PSD_LO 0.5 /* ISO 2631-1 weighting band [Hz] */
#define FR_PSD_HI 80.0

void fr_linear_road_take(frLinear *l, const frCase *c) {
  const frScenario *s = &c->s;
  l->road_bands = 0;
  for (size_t k = 0; k < s->nfeat && !l->road_bands; k++) {
    const frRoadFeatureSpec *f = &s->feat[k];
    if (f->ops != &fr_road_iso8608_ops) continue;
    double n, a;
    size_t nb = fr_iso8608_band(f, 0, &n, &a);
    l->road_n = malloc(2 * nb * sizeof *l->road_n);
    if (!l->road_n) return;
    for (size_t i = 0; i < nb; i++)
      (void)fr_iso8608_band(f, i, &l->road_n[2 * i], &l->road_n[2 * i + 1]);
    l->road_bands = nb;
    /* the tracks identical where the road model gives them the same heights */
    l->road_identical = 1;
    for (int j = 1; j < 50; j++) {
      double x = 1e3 * j / 50.0;
      if (f->ops->height(f, x, 0.0, FR_TRACK_LEFT) != f->ops->height(f, x, 0.0, FR_TRACK_RIGHT))
        l->road_identical = 0;
    }
  }
}

/* Output power (3 npoint accelerations, then nin tire loads) of band i into pw. */
static frStatus fr_psd_band(const frLinear *l, double complex *X, double complex *Y,
                            double complex *Z, size_t i, double *pw, frError *err) {
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin;
  double n = l->road_n[2 * i], a = l->road_n[2 * i + 1], w = 2 * M_PI * l->speed * n;
  frStatus st = fr_linear_receptance(l, w, (double *)X, (double *)Z, err);
  if (st != FR_OK) return st;
  fr_linear_outputs(l, w, X, Y);
  double tau_rear = l->wheelbase / l->speed;
  for (size_t r = 0; r < ny; r++) {
    double complex tr[2] = {0.0, 0.0}; /* per track */
    for (size_t c = 0; c < nin; c++) {
      int corner = l->in_corner[c];
      double tau = corner >= 2 ? tau_rear : 0.0;
      tr[l->road_identical ? 0 : corner % 2] += Y[r * nin + c] * cexp(-_Complex_I * w * tau);
    }
    pw[r] = 0.5 * a * a * (creal(tr[0] * conj(tr[0])) + creal(tr[1] * conj(tr[1])));
  }
  return FR_OK;
}

/* The bands' powers (bands x outputs) into P, their frequencies and widths [Hz] into f, df. */
static frStatus fr_psd_powers(const frLinear *l, double *P, double *f, double *df, frError *err) {
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin, nb = l->road_bands;
  double complex *X = malloc(l->n * nin * sizeof *X), *Y = malloc(ny * nin * sizeof *Y);
  double complex *Z = malloc(l->ns * nin * sizeof *Z);
  frStatus st = X && Y && Z ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  for (size_t i = 0; st == FR_OK && i < nb; i++) {
    st = fr_psd_band(l, X, Y, Z, i, P + i * ny, err);
    /* the synthesis's log bands: n_i the middle of [n_a, r n_a], width 2 n_i (r - 1) / (r + 1) */
    double r = nb > 1 ? l->road_n[2] / l->road_n[0] : 1.2;
    f[i] = l->speed * l->road_n[2 * i];
    df[i] = f[i] * 2.0 * (r - 1.0) / (r + 1.0);
  }
  free(X), free(Y), free(Z);
  return st;
}

static frStatus fr_psd_csv(const frLinear *l, const double *P, const double *f, const double *df,
                           const char *dir, frError *err) {
  static const char *const ax[3] = {"ax", "ay", "az"};
  char path[4096];
  frOutFile o;
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin;
  frStatus st = fr_path_join(path, sizeof path, dir, "psd.csv", err);
  if (st == FR_OK) st = fr_outfile_open(&o, path, err);
  if (st != FR_OK) return st;
  fprintf(o.fp, "freq[Hz],road[m^2/Hz]");
  for (size_t r = 0; r < 3 * l->npoint; r++)
    fprintf(o.fp, ",%s_%s[(m/s^2)^2/Hz]", l->point_name[r / 3], ax[r % 3]);
  for (size_t c = 0; c < nin; c++)
    fprintf(o.fp, ",tire_fz_%s[N^2/Hz]", fr_corner_name(l->in_corner[c]));
  fprintf(o.fp, "\n");
  for (size_t i = 0; i < l->road_bands; i++) {
    double a = l->road_n[2 * i + 1];
    fprintf(o.fp, "%.6g,%.6g", f[i], 0.5 * a * a / df[i]);
    for (size_t r = 0; r < ny; r++)
      fprintf(o.fp, ",%.6g", P[i * ny + r] / df[i]);
    fprintf(o.fp, "\n");
  }
  return fr_outfile_commit(&o, err);
}

/* a_w, rms and octave band powers per point and direction; tire load rms. */
static json_t *fr_psd_points(const frLinear *l, const double *P, const double *f) {
  static const char *const ax[3] = {"x", "y", "z"};
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin;
  json_t *pts = json_object();
  for (size_t p = 0; p < l->npoint; p++) {
    json_t *pt = json_object();
    for (int k = 0; k < 3; k++) {
      frWeighting wt = k < 2 ? FR_W_D : FR_W_K;
      double aw = 0.0, rms = 0.0, oct[8] = {0};
      for (size_t i = 0; i < l->road_bands; i++) {
        double pw = P[i * ny + 3 * p + (size_t)k];
        rms += pw;
        if (f[i] < FR_PSD_LO || f[i] > FR_PSD_HI) continue;
        double g = fr_weighting_analog(wt, f[i]);
        aw += g * g * pw;
        int o = (int)floor(log2(f[i] / FR_PSD_LO));
        oct[o < 0 ? 0 : o > 7 ? 7 : o] += g * g * pw;
      }
      json_t *d = json_object(), *bands = json_array();
      json_object_set_new(d, "weighting", json_string(fr_weighting_name(wt)));
      json_object_set_new(d, "a_w", json_real(sqrt(aw)));
      json_object_set_new(d, "rms", json_real(sqrt(rms)));
      for (int o = 0; o < 8; o++)
        json_array_append_new(bands, json_real(oct[o]));
      json_object_set_new(d, "weighted_band_power", bands);
      json_object_set_new(pt, ax[k], d);
    }
    json_object_set_new(pts, l->point_name[p], pt);
  }
  return pts;
}

static json_t *fr_psd_summary(const frLinear *l, const double *P, const double *f,
                              const double *df) {
  size_t nin = (size_t)l->nin, ny = 3 * l->npoint + nin, nb = l->road_bands;
  json_t *root = json_object(), *road = json_object(), *tires = json_object();
  double a0 = l->road_n[1], n0 = l->road_n[0];
  json_object_set_new(road, "type", json_string("iso8608"));
  json_object_set_new(road, "gd_n0_m3",
                      json_real(0.5 * a0 * a0 / (df[0] / l->speed) * (n0 / 0.1) * (n0 / 0.1)));
  json_object_set_new(road, "bands", json_integer((json_int_t)nb));
  json_object_set_new(road, "freq_hz", json_pack("[f, f]", f[0], f[nb - 1]));
  json_object_set_new(road, "speed_m_per_s", json_real(l->speed));
  json_object_set_new(road, "wheelbase_delay_s", json_real(l->wheelbase / l->speed));
  json_object_set_new(road, "track_coherence", json_real(l->road_identical ? 1.0 : 0.0));
  json_object_set_new(
      road, "tracks",
      json_string(l->road_identical
                      ? "identical (the road model's identical_tracks: coherence 1)"
                      : "independent (the road model's own independent phases per track: "
                        "coherence 0 in expectation)"));
  for (size_t c = 0; c < nin; c++) {
    double v = 0.0;
    for (size_t i = 0; i < nb; i++)
      v += P[i * ny + 3 * l->npoint + c];
    json_object_set_new(tires, fr_corner_name(l->in_corner[c]), json_real(sqrt(v)));
  }
  json_object_set_new(root, "road", road);
  json_object_set_new(root, "points", fr_psd_points(l, P, f));
  json_object_set_new(root, "tire_load_rms_N", tires);
  json_object_set_new(
      root, "method",
      json_string("the linear model's FRFs at the road's own bands (f = V n), the rear wheels "
                  "delayed by wheelbase / V, the power per band summed over the tracks; a_w "
                  "with the analog ISO 2631-1 weightings (Wd x y, Wk z) over 0.5-80 Hz; octave "
                  "band powers of the weighted acceleration from 0.5 Hz [(m/s^2)^2]"));
  return root;
}

frStatus fr_linear_psd_write(const frLinear *l, const char *dir, frError *err) {
  if (!l->road_bands || !(l->speed > 0.0)) return FR_OK;
  size_t ny = 3 * l->npoint + (size_t)l->nin, nb = l->road_bands;
  double *P = malloc(nb * ny * sizeof *P), *f = malloc(nb * sizeof *f),
         *df = malloc(nb * sizeof *df);
  frStatus st = P && f && df ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "linear: out of memory");
  if (st == FR_OK) st = fr_psd_powers(l, P, f, df, err);
  if (st == FR_OK) st = fr_psd_csv(l, P, f, df, dir, err);
  char path[4096];
  if (st == FR_OK) st = fr_path_join(path, sizeof path, dir, "summary.json", err);
  if (st == FR_OK) {
    json_t *root = fr_psd_summary(l, P, f, df);
    st = fr_json_write(path, root, err);
    json_decref(root);
  }
  free(P), free(f), free(df);
  return st;
}
