/* After the run: the results (the record, the ride metrics per measurement point and
 * direction: RMSI, a_w, VDV, MTVV with ISO 2631-1 Wd for x, y and Wk for z; peak knuckle
 * accelerations; the knuckle acceleration spectra; the warnings) and their files
 * (channels.csv, spectra.csv, summary.json and the PNG plots). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"
#include "io_internal.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#define FR_SPECTRUM_FMAX 250.0 /* [Hz] */

static void fr_column(const frRunResults *r, size_t c, double *out) { /* channel handle c */
  for (size_t i = 0; i < r->nrow; i++)
    out[i] = r->data[i * r->ncol + c];
}

void fr_chan_info(const frChannel *c, size_t n, frChannelInfo *info) {
  for (size_t i = 0; i < n; i++) {
    snprintf(info[i].name, sizeof info[i].name, "%s", c[i].name);
    info[i].unit = c[i].unit, info[i].group = fr_chan_group_name(c[i].group);
    info[i].element = c[i].element, info[i].axis = c[i].axis;
  }
}

/* The handle of r's channel of group g, element and axis (an error where there is none). */
static frStatus fr_summary_of(const frRecorder *r, frChanGroup g, int element, int axis, size_t *h,
                              frError *err) {
  for (*h = 0; *h < r->ncol; ++*h)
    if (r->chan[*h].group == g && r->chan[*h].element == element && r->chan[*h].axis == axis)
      return FR_OK;
  return fr_error_set(err, FR_ERR_INTERNAL, "outputs: no %s channel %d axis %d",
                      fr_chan_group_name(g), element, axis);
}

frStatus fr_summary_channels(frRecorder *r, const frVehicle *v, frError *err) {
  frSummaryChannels *h = &r->sum;
  size_t np = fr_vehicle_point_count(v);
  frStatus st = FR_OK;
  for (size_t p = 0; p < np && st == FR_OK; p++)
    for (int k = 0; k < 3 && st == FR_OK; k++)
      st = fr_summary_of(r, FR_CHG_POINTS, (int)p, k, &h->point_acc[p][k], err);
  for (int c = 0; c < FR_CORNER_COUNT && st == FR_OK; c++)
    for (int k = 0; k < 3 && st == FR_OK; k++)
      st = fr_summary_of(r, FR_CHG_KNUCKLES, c, k, &h->knuckle_acc[c][k], err);
  /* the seat plot: vertical, then longitudinal, of the first two measurement points */
  size_t ns = np < 2 ? np : 2;
  h->nplot = 2 * ns;
  for (size_t i = 0; i < h->nplot; i++) {
    size_t p = i % ns;
    h->plot_acc[i] = h->point_acc[p][i < ns ? 2 : 0];
  }
  return st;
}

/* Metrics of every measurement point and direction. */
static frStatus fr_point_metrics(const frScenario *s, const frVehicleModel *m,
                                 const frSummaryChannels *h, frRunResults *res, double *buf,
                                 frError *err) {
  res->point = calloc(m->npoint ? m->npoint : 1, sizeof *res->point);
  if (!res->point) return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  res->npoint = m->npoint;
  for (size_t p = 0; p < m->npoint; p++) {
    frPointResult *pr = &res->point[p];
    snprintf(pr->name, sizeof pr->name, "%s", m->point[p].name);
    for (int k = 0; k < 3; k++) {
      fr_column(res, h->point_acc[p][k], buf);
      pr->weighting[k] = k < 2 ? FR_W_D : FR_W_K;
      frStatus st = fr_metrics_channel(buf, res->nrow, s->rate, pr->weighting[k], s->rmsi_window,
                                       &pr->axis[k], err);
      /* the run's own channel out of the metrics' range (FR_METRICS_MAX_ABS): a run that
         failed, not bad input; the channels written stay */
      if (st == FR_ERR_INPUT) {
        char why[sizeof err->msg];
        snprintf(why, sizeof why, "%s", err->msg);
        return fr_error_set(err, FR_ERR_NUMERIC, "%s: %s (the run diverged?)",
                            res->chan[h->point_acc[p][k]].name, why);
      }
      if (st != FR_OK) return st;
    }
  }
  return FR_OK;
}

static void fr_knuckle_peaks(const frSummaryChannels *h, frRunResults *res, double *buf) {
  for (size_t c = 0; c < res->ncorner; c++)
    for (int k = 0; k < 3; k++) {
      fr_column(res, h->knuckle_acc[c][k], buf);
      double pk = 0.0;
      for (size_t i = 0; i < res->nrow; i++)
        pk = fmax(pk, fabs(buf[i]));
      res->knuckle_peak[c][k] = pk;
    }
}

/* Fourier amplitude of the knuckle vertical accelerations: |A(f)| = |X_k| dt [m/s^2/Hz], the
 * magnitude of the Fourier transform of the recorded transient (a bar, an impulse), which
 * does not depend on the record length as 2 |X_k| / n would; up to FR_SPECTRUM_FMAX. */
static frStatus fr_spectra(const frScenario *s, const frSummaryChannels *h, frRunResults *res,
                           double *buf, frError *err) {
  size_t n = res->nrow, nf = n / 2 + 1, nkeep = 0;
  double *re = malloc(nf * sizeof *re), *im = malloc(nf * sizeof *im);
  size_t nc = 1 + res->ncorner; /* the table's columns */
  double *tab = malloc(nf * nc * sizeof *tab);
  frStatus st =
      (!re || !im || !tab) ? fr_error_set(err, FR_ERR_NOMEM, "spectra: out of memory") : FR_OK;
  for (size_t k = 0; k < nf && st == FR_OK; k++) {
    double f = (double)k * s->rate / (double)n;
    if (f > FR_SPECTRUM_FMAX) break;
    tab[nc * k] = f;
    nkeep = k + 1;
  }
  frFftPlan *plan = NULL;
  if (st == FR_OK) st = fr_fft_plan_make(n, &plan, err);
  for (size_t c = 0; c < res->ncorner && st == FR_OK; c++) {
    fr_column(res, h->knuckle_acc[c][2], buf);
    fr_fft_real_run(plan, buf, re, im);
    for (size_t k = 0; k < nkeep; k++)
      tab[nc * k + 1 + c] = hypot(re[k], im[k]) / s->rate;
  }
  fr_fft_plan_free(plan);
  free(re), free(im);
  if (st != FR_OK) {
    free(tab);
    return st;
  }
  res->spectrum = tab, res->nfreq = nkeep;
  return FR_OK;
}

/* spectra.csv: the frequency, then the spectrum of each knuckle's vertical acceleration,
   named by its channel. */
static frStatus fr_spectra_write(const char *path, const frRunResults *res, frError *err) {
  size_t nc = 1 + res->ncorner;
  char(*col)[96] = calloc(nc, sizeof *col);
  const char **names = calloc(nc, sizeof *names);
  frStatus st = col && names ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "spectra: out of memory");
  for (size_t c = 0; c < nc && st == FR_OK; c++) {
    long h = c ? fr_results_channel_of(res, "knuckles", (int)c - 1, 2) : 0;
    snprintf(col[c], sizeof col[c], c ? "%s[m/s^2/Hz]" : "frequency[Hz]",
             h >= 0 ? res->chan[h].name : "?");
    names[c] = col[c];
  }
  if (st == FR_OK) st = fr_csv_write(path, names, nc, res->spectrum, res->nfreq, err);
  free(col), free(names);
  return st;
}

frStatus fr_results_warnings(frRunResults *res, const void *warnings, frError *err) {
  const json_t *w = warnings;
  size_t n = w ? json_array_size(w) : 0;
  res->warning = calloc(n ? n : 1, sizeof *res->warning);
  if (!res->warning) return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  for (size_t i = 0; i < n; i++) {
    const char *m = json_string_value(json_array_get(w, i));
    if (!(res->warning[i] = strdup(m ? m : "")))
      return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
    res->nwarn = i + 1;
  }
  return FR_OK;
}

frStatus fr_results_from_recorder(const frScenario *s, const frVehicleModel *m, frRecorder *r,
                                  frRunResults *res, frError *err) {
  res->nrow = r->nrow, res->ncol = r->ncol;
  res->names = r->names, res->selected = r->write, res->data = r->data;
  r->names = NULL, r->write = NULL, r->data = NULL, r->nrow = r->cap = 0;
  res->chan = malloc((res->ncol ? res->ncol : 1) * sizeof *res->chan);
  if (!res->chan) return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  fr_chan_info(r->chan, res->ncol, res->chan);
  res->nplot = r->sum.nplot, res->ncorner = FR_CORNER_COUNT;
  res->plot_col = malloc((res->nplot ? res->nplot : 1) * sizeof *res->plot_col);
  res->knuckle_peak = calloc(res->ncorner, sizeof *res->knuckle_peak);
  if (!res->plot_col || !res->knuckle_peak)
    return fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  memcpy(res->plot_col, r->sum.plot_acc, res->nplot * sizeof *res->plot_col);
  if (res->status != FR_OK || res->nrow < 16) return FR_OK;
  double *buf = malloc(res->nrow * sizeof *buf);
  frStatus st = buf ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "results: out of memory");
  if (st == FR_OK) st = fr_point_metrics(s, m, &r->sum, res, buf, err);
  if (st == FR_OK) fr_knuckle_peaks(&r->sum, res, buf);
  if (st == FR_OK) st = fr_spectra(s, &r->sum, res, buf, err);
  res->has_metrics = st == FR_OK;
  free(buf);
  return st;
}

void fr_run_results_free(frRunResults *res) {
  if (!res) return;
  if (res->names)
    for (size_t i = 0; i < res->ncol; i++)
      free(res->names[i]);
  free(res->names);
  free(res->selected);
  free(res->data);
  free(res->chan);
  free(res->plot_col);
  free(res->knuckle_peak);
  free(res->point);
  free(res->spectrum);
  free(res->mode);
  free(res->ipi_freq), free(res->ipi);
  for (size_t i = 0; i < res->nwarn; i++)
    free(res->warning[i]);
  free(res->warning);
  free(res);
}

/* ---- channels by handle ---- */

long fr_results_channel_find(const frRunResults *res, const char *name) {
  for (size_t c = 0; res->chan && c < res->ncol; c++)
    if (!strcmp(res->chan[c].name, name)) return (long)c;
  return -1;
}

long fr_results_channel_of(const frRunResults *res, const char *group, int element, int axis) {
  for (size_t c = 0; res->chan && c < res->ncol; c++) {
    const frChannelInfo *ch = &res->chan[c];
    if (ch->element == element && ch->axis == axis && !strcmp(ch->group, group)) return (long)c;
  }
  return -1;
}

double fr_results_value(const frRunResults *res, size_t i, long h) {
  if (h < 0 || (size_t)h >= res->ncol || i >= res->nrow) return NAN;
  return res->data[i * res->ncol + (size_t)h];
}

int fr_channel_name_axis(const char *name, char *point, size_t size) {
  size_t l = strlen(name), sep = strlen(FR_CHAN_ACC_SEP), pl = 0;
  char ax = l ? name[l - 1] : '\0';
  if (size) point[0] = '\0';
  if (ax < 'x' || ax > 'z') return -1;
  if (l > sep + 1 && !strncmp(name + l - 1 - sep, FR_CHAN_ACC_SEP, sep))
    pl = l - 1 - sep; /* the registry's "<point>_a<axis>" */
  else if (l > 2 && name[l - 2] == '.')
    pl = l - 2; /* "<point>.<axis>" */
  if (!pl) return -1;
  snprintf(point, size, "%.*s", (int)pl, name);
  return ax - 'x';
}

/* ---- files ---- */

/* A JSON number, or null where it is not finite. */
static json_t *fr_jreal(double x) { return isfinite(x) ? json_real(x) : json_null(); }

static json_t *fr_static_json(const frRunStatic *st) {
  json_t *loads = json_object(), *rh = json_object(), *travel = json_object();
  for (int i = 0; i < (int)st->ncorner; i++) {
    json_object_set_new(loads, fr_corner_name(i), fr_jreal(st->wheel_load[i]));
    json_object_set_new(travel, fr_corner_name(i), fr_jreal(st->strut_compression[i]));
    json_object_set_new(rh, fr_corner_name(i),
                        json_pack("{s:o,s:o,s:o}", "body_point_height_m",
                                  fr_jreal(st->body_point_height[i]), "body_above_wheel_centre_m",
                                  fr_jreal(st->body_above_wheel_centre[i]), "wheel_centre_height_m",
                                  fr_jreal(st->wheel_centre_height[i])));
  }
  json_t *how =
      st->dynamic
          ? json_pack("{s:s,s:o}", "method", "dynamic", "settle_time_s", fr_jreal(st->settle_time))
          : json_pack("{s:s,s:i,s:o,s:o}", "method", "static", "iterations", st->iterations,
                      "force_residual_N", fr_jreal(st->force_residual), "moment_residual_N_m",
                      fr_jreal(st->moment_residual));
  return json_pack("{s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:o,s:o}", "settle", how, "settle_time_s",
                   fr_jreal(st->settle_time), "weight_N", fr_jreal(st->weight), "wheel_load_sum_N",
                   fr_jreal(st->wheel_load_sum), "wheel_load_sum_error",
                   fr_jreal(st->wheel_load_sum_error), "front_share", fr_jreal(st->front_share),
                   "front_share_from_cg", fr_jreal(st->front_share_from_cg), "wheel_loads_N", loads,
                   "ride_heights", rh, "strut_compression_m", travel);
}

static json_t *fr_points_json(const frRunResults *res) {
  static const char ax[3] = {'x', 'y', 'z'};
  json_t *out = json_object();
  for (size_t p = 0; p < res->npoint; p++) {
    json_t *pj = json_object();
    for (int k = 0; k < 3; k++) {
      const frChannelMetrics *cm = &res->point[p].axis[k];
      json_t *d = json_pack("{s:f,s:f,s:f,s:f,s:f,s:f,s:f,s:s,s:s}", "rmsi_peak", cm->rmsi_peak,
                            "rmsi_mean", cm->rmsi_mean, "a_w", cm->a_w, "vdv", cm->vdv, "mtvv",
                            cm->mtvv, "crest_factor", cm->crest_factor, "peak", cm->peak,
                            "weighting", fr_weighting_name(res->point[p].weighting[k]), "comfort",
                            cm->comfort ? cm->comfort : "");
      char key[2] = {ax[k], 0};
      json_object_set_new(pj, key, d);
    }
    json_object_set_new(out, res->point[p].name, pj);
  }
  return out;
}

static json_t *fr_knuckles_json(const frRunResults *res) {
  static const char ax[3] = {'x', 'y', 'z'};
  json_t *o = json_object();
  for (size_t c = 0; c < res->ncorner; c++) {
    json_t *cj = json_object();
    for (int k = 0; k < 3; k++) {
      char key[16];
      snprintf(key, sizeof key, "peak_a%c", ax[k]);
      json_object_set_new(cj, key, json_real(res->knuckle_peak[c][k]));
    }
    json_object_set_new(o, fr_corner_name((int)c), cj);
  }
  return o;
}

/* A plot that could not be made: a warning on the log and in summary.json. */
static void fr_plot_warn(json_t *warnings, const frError *e) {
  fr_log(FR_LOG_WARNING, "%s", e->msg);
  json_array_append_new(warnings, json_string(e->msg));
}

/* PNG plots by the host's renderer; a plot it cannot make (or no renderer) is a warning. The
 * seat plot reads a min/max envelope of its channels (a hidden file, removed after), not the
 * whole channels.csv; the knuckle spectra are plotted at the same time in a host thread. */
static void fr_plots(const frHostOps *host, const char *dir, const frRunResults *r,
                     json_t *warnings) {
  char env[4096], spec[4096], png[4096], png_k[4096];
  frError e;
  fr_path_join(env, sizeof env, dir, ".seat_accelerations.csv", &e);
  fr_path_join(spec, sizeof spec, dir, "spectra.csv", &e);
  fr_path_join(png, sizeof png, dir, "seat_accelerations.png", &e);
  fr_path_join(png_k, sizeof png_k, dir, "knuckle_spectra.png", &e);
  frPlot k;
  memset(&k, 0, sizeof k);
  k.png = png_k, k.title = "Knuckle vertical acceleration spectra (left solid, right dashed)";
  k.xlabel = "frequency [Hz]", k.ylabel = "Fourier amplitude |X| dt [m/s^2/Hz]";
  k.npanels = 2, k.height_px = 900; /* front and rear apart, the right wheel dashed on the left */
  k.panel_ylabel[0] = "front |X| dt [m/s^2/Hz]", k.panel_ylabel[1] = "rear |X| dt [m/s^2/Hz]";
  k.panel_xlabel[0] = "";
  const char *lab[4] = {"FL knuckle", "FR knuckle", "RL knuckle", "RR knuckle"};
  for (int i = 0; i < 4; i++) {
    k.series[i] = (frPlotSeries){.csv = spec,
                                 .xcol = 0,
                                 .ycol = 1 + i,
                                 .label = lab[i],
                                 .dash = 1 + i % 2,
                                 .colour = 6 + i % 2};
    k.panel[i] = i / 2;
  }
  k.nseries = 4;
  frHostPlotTask kt;
  fr_host_plot_start(&kt, host, &k);
  frPlot p;
  memset(&p, 0, sizeof p);
  p.png = png, p.title = "Seat accelerations", p.xlabel = "time [s]",
  p.ylabel = "acceleration [m/s^2]";
  const double *y[4];
  char label[4][96];
  for (size_t i = 0; i < r->nplot; i++) {
    y[i] = r->data + r->plot_col[i];
    snprintf(label[i], sizeof label[i], "%s", r->names[r->plot_col[i]]);
    char *u = strrchr(label[i], '[');
    if (u) *u = '\0';
    p.series[i] = (frPlotSeries){.csv = env, .xcol = 0, .ycol = 1 + (int)i, .label = label[i]};
    p.panel[i] = i < r->nplot / 2 ? 0 : 1;
  }
  p.nseries = r->nplot, p.npanels = 2;
  p.panel_ylabel[0] = "vertical [m/s^2]", p.panel_ylabel[1] = "longitudinal [m/s^2]";
  frStatus st = fr_plot_envelope_write(env, r->data, r->ncol, y, r->ncol, r->nplot, r->nrow,
                                       FR_PLOT_ENVELOPE_BINS, &e);
  if (st == FR_OK) st = fr_host_plot(host, &p, &e);
  if (st != FR_OK) fr_plot_warn(warnings, &e);
  remove(env);
  if (fr_host_plot_join(&kt) != FR_OK) fr_plot_warn(warnings, &kt.e);
}

/* modes.csv's rows: the numbers of each modal coordinate, then its description (text last, no
 * comma in it). */
static frStatus fr_modes_csv_write(const char *path, const char *const *cols, size_t nc,
                                   const frRunResults *r, size_t np, frError *err) {
  frOutFile f;
  frStatus st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  for (size_t c = 0; c < nc; c++)
    fprintf(f.fp, "%s,", cols[c]);
  fprintf(f.fp, "description\n");
  for (size_t k = 0; k < r->nmode; k++) {
    const frModeResult *o = &r->mode[k];
    double row[4 + FR_RUN_POINT_MAX] = {(double)o->mode, o->freq_hz, o->residual, o->q_peak};
    for (size_t p = 0; p < np; p++)
      row[4 + p] = o->share[p];
    for (size_t c = 0; c < nc; c++) {
      char num[40];
      num[fr_fmt_g17(row[c], num)] = '\0';
      fprintf(f.fp, "%s,", num);
    }
    fprintf(f.fp, "%s\n", o->desc);
  }
  return fr_outfile_commit(&f, err);
}

/* A flexible run's modal participation: modes.csv (per coordinate: mode, frequency, residual,
 * peak |q|, share at each point) and its bar chart, one panel per point, shares against the
 * mode's frequency. */
static frStatus fr_modes_files(const char *dir, const frVehicleModel *m, const frRunResults *r,
                               const frHostOps *plots, json_t *warnings, frError *err) {
  char csv[4096], png[4096];
  size_t np = m->npoint < FR_RUN_POINT_MAX ? m->npoint : FR_RUN_POINT_MAX, nc = 4 + np;
  frStatus st = fr_path_join(csv, sizeof csv, dir, "modes.csv", err);
  if (st == FR_OK) st = fr_path_join(png, sizeof png, dir, "participation.png", err);
  if (st != FR_OK) return st;
  char names[4 + FR_RUN_POINT_MAX][64];
  const char *cols[4 + FR_RUN_POINT_MAX];
  snprintf(names[0], 64, "mode"), snprintf(names[1], 64, "frequency[Hz]");
  snprintf(names[2], 64, "residual[-]"), snprintf(names[3], 64, "q_peak[sqrt(kg) m]");
  for (size_t p = 0; p < np; p++)
    snprintf(names[4 + p], 64, "share_%s[-]", m->point[p].name);
  for (size_t c = 0; c < nc; c++)
    cols[c] = names[c];
  st = fr_modes_csv_write(csv, cols, nc, r, np, err);
  if (st != FR_OK || !plots) return st;
  frPlot p;
  memset(&p, 0, sizeof p);
  p.png = png, p.title = "Modal participation: share of the elastic mean-square acceleration";
  p.xlabel = "mode frequency [Hz]", p.ylabel = "share [-]", p.bars = 1;
  /* the x axis (linear) up to the highest mode that carries a share (|share| >= 1e-3 at some
     point), not to the residual modes' kHz */
  double fhi = 0.0;
  for (size_t k = 0; k < r->nmode; k++)
    for (size_t q = 0; q < np; q++)
      if (fabs(r->mode[k].share[q]) >= 1e-3 && r->mode[k].freq_hz > 0)
        fhi = fmax(fhi, r->mode[k].freq_hz);
  if (fhi > 0) p.xmin = 0.0, p.xmax = 10.0 * ceil(fhi * 1.05 / 10.0);
  p.height_px = (int)(220 * np + 120);
  for (size_t i = 0; i < np; i++) {
    p.series[i] =
        (frPlotSeries){.csv = csv, .xcol = 1, .ycol = 4 + (int)i, .label = m->point[i].name};
    p.panel[i] = (int)i;
    p.panel_xlabel[i] = i + 1 < np ? "" : p.xlabel;
  }
  p.nseries = np, p.npanels = (int)np;
  frError e;
  if (fr_host_plot(plots, &p, &e) != FR_OK) fr_plot_warn(warnings, &e);
  return FR_OK;
}

static json_t *fr_summary_head(const frScenario *s, const frVehicleModel *m,
                               const frRunResults *res) {
  char libs[512];
  fr_library_versions(libs, sizeof libs);
  int failed = res->status != FR_OK;
  json_t *j =
      json_pack("{s:s,s:s,s:s,s:s,s:s}", "flexride", fr_version(), "libraries", libs, "scenario",
                s->path, "vehicle", m->path, "status", failed ? "failed" : "ok");
  if (failed) {
    json_object_set_new(j, "error", json_string(res->error.msg));
    json_object_set_new(j, "error_kind", json_string(fr_status_str(res->error.status)));
  }
  json_t *in = json_object();
  if (s->resolved) json_object_set(in, "scenario", s->resolved);
  if (m->resolved) json_object_set(in, "vehicle", m->resolved);
  json_object_set_new(j, "inputs", in);
  return j;
}

/* The body: rigid or flexible, where the chassis's mass properties come from, the mount
 * and attachment nodes' distances to their hard points; a flexible run's modal coordinates with
 * their participation. */
static json_t *fr_body_json(const frScenario *s, const frVehicleModel *m, const frRunResults *res) {
  const frBodyRef *b = &m->body;
  const frBodyModel *c = &m->chassis;
  json_t *j = json_pack("{s:s,s:s,s:f,s:[f,f,f]}", "type", s->body.flexible ? "flexible" : "rigid",
                        "mass_source", b->on ? b->model : m->path, "mass_kg", c->mass, "cg_m",
                        c->cg[0], c->cg[1], c->cg[2]);
  if (!b->on) return j;
  char sum[32];
  snprintf(sum, sizeof sum, "%016llx", (unsigned long long)b->checksum);
  json_object_set_new(j, "model", json_string(b->model));
  json_object_set_new(j, "modal", b->modal[0] ? json_string(b->modal) : json_null());
  json_object_set_new(j, "checksum", json_string(sum));
  json_t *md = json_object();
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    json_t *mj = json_pack("{s:i,s:f}", "node", b->mount[i], "distance_m", b->mount_dist[i]);
    if (res->has_static && (size_t)i < res->stat.ncorner) { /* the settled load of the top
                                                                mount on the body, chassis frame */
      const double *f = res->stat.mount_force[i], *t = res->stat.mount_torque[i];
      json_object_set_new(mj, "static_force_N",
                          json_pack("[o,o,o]", fr_jreal(f[0]), fr_jreal(f[1]), fr_jreal(f[2])));
      json_object_set_new(mj, "static_torque_N_m",
                          json_pack("[o,o,o]", fr_jreal(t[0]), fr_jreal(t[1]), fr_jreal(t[2])));
    }
    json_object_set_new(md, fr_corner_name(i), mj);
  }
  json_object_set_new(j, "mounts", md);
  if (b->nattach) { /* body.attachments: "FL.lca_front": {node, distance_m} */
    json_t *aj = json_object();
    for (size_t a = 0; a < b->nattach; a++) {
      const frBodyAttach *at = &b->attach[a];
      char key[64];
      snprintf(key, sizeof key, "%s.%s", fr_corner_name(at->corner),
               m->corner[at->corner].ops->hp_names[at->hp]);
      json_object_set_new(aj, key,
                          json_pack("{s:i,s:f}", "node", at->node, "distance_m", at->dist));
    }
    json_object_set_new(j, "attachments", aj);
  }
  if (!res->flexible) return j;
  if (s->body.nscale_E + s->body.nscale_section > 0) { /* a body variant */
    snprintf(sum, sizeof sum, "%016llx", s->body.variant);
    json_object_set_new(
        j, "variant",
        json_pack("{s:s,s:b}", "checksum", sum, "modes_from_cache", s->body.from_cache));
  }
  json_object_set_new(j, "rigid_coupling", fr_jreal(res->rigid_coupling));
  json_object_set_new(j, "rigid_coupling_limit", json_real(FR_RIGID_COUPLING_WARN));
  json_t *modes = json_array();
  for (size_t k = 0; k < res->nmode; k++) {
    const frModeResult *r = &res->mode[k];
    json_t *sh = json_object();
    for (size_t p = 0; p < m->npoint && p < FR_RUN_POINT_MAX; p++)
      json_object_set_new(sh, m->point[p].name, fr_jreal(r->share[p]));
    json_array_append_new(modes,
                          json_pack("{s:i,s:o,s:s,s:b,s:o,s:o}", "mode", (int)r->mode, "freq_hz",
                                    fr_jreal(r->freq_hz), "description", r->desc, "residual",
                                    r->residual, "q_peak", fr_jreal(r->q_peak), "share", sh));
  }
  json_object_set_new(j, "modes", modes);
  if (res->nipi) { /* the mounts' input point inertance */
    json_t *ipi = json_object(), *f = json_array();
    for (size_t k = 0; k < res->nipi; k++)
      json_array_append_new(f, json_real(res->ipi_freq[k]));
    json_object_set_new(ipi, "freq_hz", f);
    for (size_t i = 0; i < res->ncorner; i++) {
      json_t *a = json_array();
      for (size_t k = 0; k < res->nipi; k++)
        json_array_append_new(a, fr_jreal(res->ipi[k * res->ncorner + i]));
      json_object_set_new(ipi, fr_corner_name((int)i), a);
    }
    json_object_set_new(j, "ipi_z_m_s2_per_N", ipi);
  }
  return j;
}

frStatus fr_results_write(const frScenario *s, const frVehicleModel *m, const frRunResults *res,
                          const char *out_dir, frError *err) {
  char path[4096];
  frStatus st = fr_mkdir_p(out_dir, err);
  json_t *sum = fr_summary_head(s, m, res), *warn = json_array();
  for (size_t i = 0; i < res->nwarn; i++)
    json_array_append_new(warn, json_string(res->warning[i]));
  json_object_set_new(sum, "static", res->has_static ? fr_static_json(&res->stat) : json_object());
  json_object_set_new(sum, "body", fr_body_json(s, m, res));
  if (st == FR_OK) st = fr_path_join(path, sizeof path, out_dir, "channels.csv", err);
  if (st == FR_OK && strcmp(path, res->channels_csv) != 0) /* unless streamed there */
    st = fr_csv_write_cols(path, (const char *const *)res->names, res->ncol, res->data, res->nrow,
                           res->selected, err);
  int full = st == FR_OK && res->has_metrics;
  if (full) {
    json_object_set_new(sum, "points", fr_points_json(res));
    json_object_set_new(sum, "knuckles", fr_knuckles_json(res));
    if (res->has_check) json_object_set_new(sum, "check_step", fr_check_json(res));
  }
  if (full) st = fr_path_join(path, sizeof path, out_dir, "spectra.csv", err);
  if (full && st == FR_OK) st = fr_spectra_write(path, res, err);
  if (full && st == FR_OK && s->plots) fr_plots(&s->host, out_dir, res, warn);
  if (full && st == FR_OK && res->flexible)
    st = fr_modes_files(out_dir, m, res, s->plots ? &s->host : NULL, warn, err);
  json_object_set_new(sum, "warnings", warn);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, out_dir, "summary.json", err);
  if (st == FR_OK) st = fr_json_write(path, sum, err);
  json_decref(sum);
  return st;
}
