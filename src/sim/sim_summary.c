/* After the run: channels.csv, the ride metrics per measurement point and direction (RMSI,
 * a_w, VDV, MTVV with ISO 2631-1 Wd for x, y and Wk for z), peak knuckle accelerations,
 * knuckle acceleration spectra (spectra.csv), summary.json and the PNG plots. */
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"
#include "flexride/output.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#define FR_SPECTRUM_FMAX 250.0 /* [Hz] */

static void fr_column(const frRecorder *r, size_t c, double *out) { /* channel handle c */
  for (size_t i = 0; i < r->nrow; i++)
    out[i] = r->data[i * r->ncol + c];
}

frStatus fr_summary_channels(frRecorder *r, const frVehicle *v, frError *err) {
  static const char ax[3] = {'x', 'y', 'z'};
  frSummaryChannels *h = &r->sum;
  size_t np = fr_vehicle_point_count(v);
  frStatus st = FR_OK;
  char name[96];
  for (size_t p = 0; p < np && st == FR_OK; p++)
    for (int k = 0; k < 3 && st == FR_OK; k++) {
      snprintf(name, sizeof name, "%s_a%c", fr_vehicle_point_name(v, p), ax[k]);
      st = fr_recorder_find(r, name, &h->point_acc[p][k], err);
    }
  for (int c = 0; c < FR_CORNER_COUNT && st == FR_OK; c++)
    for (int k = 0; k < 3 && st == FR_OK; k++) {
      snprintf(name, sizeof name, "%s_knuckle_a%c", fr_corner_name(c), ax[k]);
      st = fr_recorder_find(r, name, &h->knuckle_acc[c][k], err);
    }
  /* the seat plot: vertical, then longitudinal, of the first two measurement points */
  size_t ns = np < 2 ? np : 2;
  h->nplot = 2 * ns;
  for (size_t i = 0; i < h->nplot; i++) {
    size_t p = i % ns;
    h->plot_acc[i] = h->point_acc[p][i < ns ? 2 : 0];
    h->plot_label[i] = r->chan[h->plot_acc[i]].name;
  }
  return st;
}

/* Metrics of every measurement point and direction. */
static frStatus fr_point_metrics(const frScenario *s, const frVehicleModel *m, const frRecorder *r,
                                 double *buf, json_t *out, frError *err) {
  static const char ax[3] = {'x', 'y', 'z'};
  for (size_t p = 0; p < m->npoint; p++) {
    json_t *pj = json_object();
    for (int k = 0; k < 3; k++) {
      fr_column(r, r->sum.point_acc[p][k], buf);
      frChannelMetrics cm;
      frStatus st = fr_metrics_channel(buf, r->nrow, s->rate, k < 2 ? FR_W_D : FR_W_K,
                                       s->rmsi_window, &cm, err);
      if (st != FR_OK) {
        json_decref(pj);
        return st;
      }
      json_t *d = json_pack("{s:f,s:f,s:f,s:f,s:f,s:f,s:f,s:s,s:s}", "rmsi_peak", cm.rmsi_peak,
                            "rmsi_mean", cm.rmsi_mean, "a_w", cm.a_w, "vdv", cm.vdv, "mtvv",
                            cm.mtvv, "crest_factor", cm.crest_factor, "peak", cm.peak, "weighting",
                            fr_weighting_name(k < 2 ? FR_W_D : FR_W_K), "comfort",
                            cm.comfort ? cm.comfort : "");
      char key[2] = {ax[k], 0};
      json_object_set_new(pj, key, d);
    }
    json_object_set_new(out, m->point[p].name, pj);
  }
  return FR_OK;
}

static json_t *fr_knuckle_peaks(const frRecorder *r, double *buf) {
  json_t *o = json_object();
  static const char ax[3] = {'x', 'y', 'z'};
  for (int c = 0; c < FR_CORNER_COUNT; c++) {
    json_t *cj = json_object();
    for (int k = 0; k < 3; k++) {
      char key[16];
      fr_column(r, r->sum.knuckle_acc[c][k], buf);
      double pk = 0.0;
      for (size_t i = 0; i < r->nrow; i++)
        pk = fmax(pk, fabs(buf[i]));
      snprintf(key, sizeof key, "peak_a%c", ax[k]);
      json_object_set_new(cj, key, json_real(pk));
    }
    json_object_set_new(o, fr_corner_name(c), cj);
  }
  return o;
}

/* Fourier amplitude of the knuckle vertical accelerations into spectra.csv: |A(f)| = |X_k| dt
 * [m/s^2/Hz], the magnitude of the Fourier transform of the recorded transient (a bar, an
 * impulse), which does not depend on the record length as 2 |X_k| / n would. */
static frStatus fr_spectra(const frScenario *s, const frRecorder *r, const char *path, double *buf,
                           frError *err) {
  size_t n = r->nrow, nf = n / 2 + 1, nkeep = 0;
  double *re = malloc(nf * sizeof *re), *im = malloc(nf * sizeof *im);
  double *tab = malloc(nf * 5 * sizeof *tab);
  frStatus st =
      (!re || !im || !tab) ? fr_error_set(err, FR_ERR_NOMEM, "spectra: out of memory") : FR_OK;
  for (size_t k = 0; k < nf && st == FR_OK; k++) {
    double f = (double)k * s->rate / (double)n;
    if (f > FR_SPECTRUM_FMAX) break;
    tab[5 * k] = f;
    nkeep = k + 1;
  }
  frFftPlan *plan = NULL;
  if (st == FR_OK) st = fr_fft_plan_make(n, &plan, err);
  for (int c = 0; c < FR_CORNER_COUNT && st == FR_OK; c++) {
    fr_column(r, r->sum.knuckle_acc[c][2], buf);
    fr_fft_real_run(plan, buf, re, im);
    for (size_t k = 0; k < nkeep; k++)
      tab[5 * k + 1 + (size_t)c] = hypot(re[k], im[k]) / s->rate;
  }
  fr_fft_plan_free(plan);
  const char *names[5] = {"frequency[Hz]", "FL_knuckle_az[m/s^2/Hz]", "FR_knuckle_az[m/s^2/Hz]",
                          "RL_knuckle_az[m/s^2/Hz]", "RR_knuckle_az[m/s^2/Hz]"};
  if (st == FR_OK) st = fr_csv_write(path, names, 5, tab, nkeep, err);
  free(re), free(im), free(tab);
  return st;
}

/* A plot that could not be made: a warning on the log and in summary.json. */
static void fr_plot_warn(json_t *warnings, const frError *e) {
  fr_log(FR_LOG_WARNING, "%s", e->msg);
  json_array_append_new(warnings, json_string(e->msg));
}

/* PNG plots; a missing gnuplot is a warning. The seat plot reads a min/max envelope of its
 * channels (a hidden file, removed after), not the whole channels.csv. */
static void fr_plots(const char *dir, const frRecorder *r, json_t *warnings) {
  char env[4096], spec[4096], png[4096];
  frError e;
  const frSummaryChannels *h = &r->sum;
  fr_path_join(env, sizeof env, dir, ".seat_accelerations.csv", &e);
  fr_path_join(spec, sizeof spec, dir, "spectra.csv", &e);
  fr_path_join(png, sizeof png, dir, "seat_accelerations.png", &e);
  frPlot p;
  memset(&p, 0, sizeof p);
  p.png = png, p.title = "Seat accelerations", p.xlabel = "time [s]",
  p.ylabel = "acceleration [m/s^2]";
  const double *y[4];
  for (size_t i = 0; i < h->nplot; i++) {
    y[i] = r->data + h->plot_acc[i];
    p.series[i] =
        (frPlotSeries){.csv = env, .xcol = 0, .ycol = 1 + (int)i, .label = h->plot_label[i]};
    p.panel[i] = i < h->nplot / 2 ? 0 : 1;
  }
  p.nseries = h->nplot, p.npanels = 2;
  p.panel_ylabel[0] = "vertical [m/s^2]", p.panel_ylabel[1] = "longitudinal [m/s^2]";
  frStatus st = fr_plot_envelope_write(env, r->data, r->ncol, y, r->ncol, h->nplot, r->nrow,
                                       FR_PLOT_ENVELOPE_BINS, &e);
  if (st == FR_OK) st = fr_plot_png(&p, &e);
  if (st != FR_OK) fr_plot_warn(warnings, &e);
  remove(env);
  fr_path_join(png, sizeof png, dir, "knuckle_spectra.png", &e);
  memset(&p, 0, sizeof p);
  p.png = png, p.title = "Knuckle vertical acceleration spectra", p.xlabel = "frequency [Hz]";
  p.ylabel = "Fourier amplitude |X| dt [m/s^2/Hz]";
  const char *lab[4] = {"FL knuckle", "FR knuckle", "RL knuckle", "RR knuckle"};
  for (int i = 0; i < 4; i++)
    p.series[i] = (frPlotSeries){.csv = spec, .xcol = 0, .ycol = 1 + i, .label = lab[i]};
  p.nseries = 4;
  if (fr_plot_png(&p, &e) != FR_OK) fr_plot_warn(warnings, &e);
}

static json_t *fr_summary_head(const frScenario *s, const frVehicleModel *m,
                               const frError *run_err) {
  char libs[512];
  fr_library_versions(libs, sizeof libs);
  int failed = run_err && run_err->status != FR_OK;
  json_t *j =
      json_pack("{s:s,s:s,s:s,s:s,s:s}", "flexride", fr_version(), "libraries", libs, "scenario",
                s->path, "vehicle", m->path, "status", failed ? "failed" : "ok");
  if (failed) {
    json_object_set_new(j, "error", json_string(run_err->msg));
    json_object_set_new(j, "error_kind", json_string(fr_status_str(run_err->status)));
  }
  json_t *in = json_object();
  if (s->resolved) json_object_set(in, "scenario", s->resolved);
  if (m->resolved) json_object_set(in, "vehicle", m->resolved);
  json_object_set_new(j, "inputs", in);
  return j;
}

frStatus fr_run_write(const frScenario *s, const frVehicleModel *m, const frRecorder *r,
                      void *static_info, const char *out_dir, const frError *run_err,
                      frError *err) {
  char path[4096];
  frStatus st = fr_mkdir_p(out_dir, err);
  json_t *sum = fr_summary_head(s, m, run_err), *warn = json_array();
  if (s->warnings) json_array_extend(warn, s->warnings);
  json_object_set_new(sum, "static", static_info ? (json_t *)static_info : json_object());
  double *buf = malloc((r->nrow ? r->nrow : 1) * sizeof *buf);
  if (!buf && st == FR_OK) st = fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
  if (st == FR_OK) st = fr_path_join(path, sizeof path, out_dir, "channels.csv", err);
  if (st == FR_OK)
    st = fr_csv_write_cols(path, (const char *const *)r->names, r->ncol, r->data, r->nrow, r->write,
                           err);
  int full = st == FR_OK && r->nrow >= 16 && (!run_err || run_err->status == FR_OK);
  if (full) {
    json_t *pts = json_object();
    st = fr_point_metrics(s, m, r, buf, pts, err);
    json_object_set_new(sum, "points", pts);
    json_object_set_new(sum, "knuckles", fr_knuckle_peaks(r, buf));
  }
  if (full && st == FR_OK) st = fr_path_join(path, sizeof path, out_dir, "spectra.csv", err);
  if (full && st == FR_OK) st = fr_spectra(s, r, path, buf, err);
  if (full && st == FR_OK && s->plots) fr_plots(out_dir, r, warn);
  json_object_set_new(sum, "warnings", warn);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, out_dir, "summary.json", err);
  if (st == FR_OK) st = fr_json_write(path, sum, err);
  json_decref(sum);
  free(buf);
  return st;
}
