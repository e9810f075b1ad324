/* flexride compare, outputs: the rigid and flexible metrics side by side with their
 * difference in % (terminal table, compare.csv, summary.json) and the overlay plots per seat
 * (acceleration in time, ISO 2631-1 weighted PSD), rigid and flexible on one plot. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd_compare.h"
#include "flexride/metrics.h"

/* The value columns of compare.csv: vdv in m/s^1.75, every other metric in m/s^2. */
#define FR_CMP_VALUE_COLS "rigid[m/s^2; vdv m/s^1.75],flexible[m/s^2; vdv m/s^1.75],diff[%]"

static const char *const fr_cmp_axes[3] = {"x", "y", "z"};

double fr_cmp_diff_pct(double r, double f) {
  if (r == 0.0 || !isfinite(r) || !isfinite(f)) return NAN;
  return 100.0 * (f - r) / r;
}

size_t fr_cmp_rows_max(const frRunResults *res) { return 12 * res->npoint + 3 * res->ncorner; }

static void fr_cmp_row_set(frCmpRow *row, const char *point, int k, const char *metric, double v) {
  snprintf(row->point, sizeof row->point, "%s", point);
  snprintf(row->dir, sizeof row->dir, "%s", fr_cmp_axes[k]);
  row->metric = metric;
  row->rigid = row->flexible = v;
  row->diff_pct = NAN;
}

size_t fr_cmp_values(const frRunResults *res, frCmpRow *rows, size_t max) {
  static const char *const metric[4] = {"rmsi_peak", "rmsi_mean", "a_w", "vdv"};
  size_t n = 0;
  for (size_t p = 0; p < res->npoint; p++)
    for (int k = 0; k < 3; k++) {
      const frChannelMetrics *m = &res->point[p].axis[k];
      const double v[4] = {m->rmsi_peak, m->rmsi_mean, m->a_w, m->vdv};
      for (int j = 0; j < 4 && n < max; j++)
        fr_cmp_row_set(&rows[n++], res->point[p].name, k, metric[j], v[j]);
    }
  for (size_t c = 0; c < res->ncorner; c++) { /* the knuckle named as its channels name it */
    char name[40];
    long h = fr_results_channel_of(res, "knuckles", (int)c, 0);
    if (h < 0 || fr_channel_name_axis(res->chan[h].name, name, sizeof name) < 0) continue;
    for (int k = 0; k < 3 && n < max; k++)
      fr_cmp_row_set(&rows[n++], name, k, "peak", res->knuckle_peak[c][k]);
  }
  return n;
}

static int fr_cmp_same_key(const frCmpRow *a, const frCmpRow *b) {
  return !strcmp(a->point, b->point) && !strcmp(a->dir, b->dir) && !strcmp(a->metric, b->metric);
}

size_t fr_cmp_rows(const frRunResults *rg, const frRunResults *fx, frCmpRow *rows, size_t max) {
  size_t nf = fr_cmp_rows_max(fx);
  frCmpRow *f = malloc(nf * sizeof *f);
  if (!f) return 0;
  nf = fr_cmp_values(fx, f, nf);
  size_t nr = fr_cmp_values(rg, rows, max), n = 0;
  /* the same vehicle gives the same rows in the same order; matched by key all the same */
  for (size_t i = 0; i < nr; i++) {
    size_t j = i < nf && fr_cmp_same_key(&rows[i], &f[i]) ? i : nf;
    for (size_t q = 0; j == nf && q < nf; q++)
      if (fr_cmp_same_key(&rows[i], &f[q])) j = q;
    if (j == nf) continue;
    rows[n] = rows[i];
    rows[n].flexible = f[j].flexible;
    rows[n].diff_pct = fr_cmp_diff_pct(rows[n].rigid, rows[n].flexible);
    n++;
  }
  free(f);
  fr_cmp_noise_floor(rows, n);
  return n;
}

void fr_cmp_noise_floor(frCmpRow *rows, size_t n) {
  for (size_t i = 0; i < n; i++) {
    double top = 0;
    for (size_t j = 0; j < n; j++)
      if (!strcmp(rows[j].metric, rows[i].metric))
        top = fmax(top, fmax(fabs(rows[j].rigid), fabs(rows[j].flexible)));
    rows[i].floor = FR_CMP_NOISE_FLOOR * top;
    rows[i].significant = isfinite(rows[i].diff_pct) && fabs(rows[i].rigid) >= rows[i].floor;
    if (!rows[i].significant) rows[i].diff_pct = NAN;
  }
}

void fr_cmp_print(const frCmpRow *rows, size_t n) {
  printf("%-16s %-3s %-10s %12s %12s %10s\n", "point", "dir", "metric", "rigid", "flexible",
         "diff");
  printf("%-16s %-3s %-10s %12s %12s %10s\n", "", "", "", "[m/s^2]*", "[m/s^2]*", "[%]");
  for (size_t i = 0; i < n; i++) {
    const frCmpRow *r = &rows[i];
    char d[32] = "-";
    if (isfinite(r->diff_pct)) snprintf(d, sizeof d, "%+.2f", r->diff_pct);
    printf("%-16s %-3s %-10s %12.5f %12.5f %10s\n", r->point, r->dir, r->metric, r->rigid,
           r->flexible, d);
  }
  printf("* vdv in m/s^1.75\n");
  printf("diff: - where the rigid value is below the noise floor, %g %% of the largest value "
         "of its metric (the values stand, their ratio does not)\n",
         100 * FR_CMP_NOISE_FLOOR);
}

frStatus fr_cmp_write_csv(const char *dir, const frCmpRow *rows, size_t n, frError *err) {
  char path[4400], a[FR_FMT_G17_MAX], b[FR_FMT_G17_MAX], d[FR_FMT_G17_MAX];
  frOutFile f;
  frStatus st = fr_path_join(path, sizeof path, dir, "compare.csv", err);
  if (st == FR_OK) st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  fputs("point,dir,metric," FR_CMP_VALUE_COLS ",significant[-]\n", f.fp);
  for (size_t i = 0; i < n; i++) {
    const frCmpRow *r = &rows[i];
    fr_fmt_g17(r->rigid, a), fr_fmt_g17(r->flexible, b);
    d[0] = '\0'; /* empty where the difference has no value (rigid 0 or below the floor) */
    int sig = r->significant && isfinite(r->diff_pct);
    if (sig) fr_fmt_g17(r->diff_pct, d);
    fprintf(f.fp, "%s,%s,%s,%s,%s,%s,%d\n", r->point, r->dir, r->metric, a, b, d, sig);
  }
  return fr_outfile_commit(&f, err);
}

/* ---- plots ---- */

size_t fr_cmp_seats(const frRunResults *res, size_t seat[2]) {
  static const char *const want[2] = {"driver_seat", "rear_seat"};
  size_t found = 0;
  for (int w = 0; w < 2; w++)
    for (size_t p = 0; p < res->npoint; p++)
      if (!strcmp(res->point[p].name, want[w])) seat[found++] = p;
  if (found == 2) return 2;
  size_t n = res->npoint < 2 ? res->npoint : 2;
  for (size_t p = 0; p < n; p++)
    seat[p] = p;
  return n;
}

void fr_cmp_plot_names(const char *point, char acc[64], char psd[64]) {
  snprintf(acc, 64, "%.40s_acceleration.png", point);
  snprintf(psd, 64, "%.40s_psd.png", point);
}

/* A plot that cannot be made: a warning on the log and in the summary. */
static void fr_cmp_warn(json_t *warnings, const char *fmt, const char *a, const char *b) {
  char msg[1200];
  snprintf(msg, sizeof msg, fmt, a, b);
  fr_log(FR_LOG_WARNING, "%s", msg);
  json_array_append_new(warnings, json_string(msg));
}

/* A plot, its files and labels, rendered by a task of its own. */
typedef struct frCmpPlotJob {
  frPlot p;
  char png[4400], csv[4400], title[160], ylab[2][96];
  int ready; /* its data file is written */
  frPlotTask task;
} frCmpPlotJob;

/* Four series on two panels, z (panel 0) and x (panel 1): the data file's columns are rigid
 * and flexible of each; the flexible curve is drawn first, so the smoother rigid one stays
 * visible over it. */
static void fr_cmp_plot_series(frCmpPlotJob *j) {
  static const char *const lab[2] = {"rigid", "flexible"};
  for (int i = 0; i < 4; i++) {
    int col = 1 + (i ^ 1); /* 2 1 4 3 */
    j->p.series[i] =
        (frPlotSeries){.csv = j->csv, .xcol = 0, .ycol = col, .label = lab[(col - 1) % 2]};
    j->p.panel[i] = i / 2;
  }
  j->p.nseries = 4, j->p.npanels = 2;
  j->p.png = j->png, j->p.title = j->title;
  j->p.panel_ylabel[0] = j->ylab[0], j->p.panel_ylabel[1] = j->ylab[1];
}

/* Columns z then x of point p, rigid then flexible (the layout of fr_cmp_plot_series), each
 * nrow samples, into buf (4 nrow); FR_ERR_INTERNAL where a run lacks the channel. */
static frStatus fr_cmp_columns(const frRunResults *const r[2], size_t p, double *buf,
                               frError *err) {
  const char *name = r[0]->point[p].name;
  for (int i = 0; i < 4; i++) {
    const frRunResults *ri = r[i % 2];
    long c = -1; /* the point of the same name in run i % 2: its z, then its x acceleration */
    for (size_t q = 0; q < ri->npoint && c < 0; q++)
      if (!strcmp(ri->point[q].name, name))
        c = fr_results_channel_of(ri, "points", (int)q, i < 2 ? 2 : 0);
    if (c < 0) return fr_error_set(err, FR_ERR_INTERNAL, "no acceleration channel of %s", name);
    for (size_t k = 0; k < ri->nrow; k++)
      buf[(size_t)i * ri->nrow + k] = fr_results_value(ri, k, c);
  }
  return FR_OK;
}

/* The acceleration in time: z and x, rigid and flexible (a min/max envelope of the record, a
 * hidden file). */
static frStatus fr_cmp_acc_job(frCmpPlotJob *j, const char *dir, const frRunResults *const r[2],
                               size_t p, const double *buf, frError *err) {
  const char *name = r[0]->point[p].name;
  char an[64], pn[64], csv[96];
  fr_cmp_plot_names(name, an, pn);
  long tc = fr_results_channel_find(r[0], "time");
  size_t n = r[0]->nrow;
  if (tc < 0) return fr_error_set(err, FR_ERR_INTERNAL, "no time channel");
  snprintf(j->title, sizeof j->title, "%s acceleration, rigid and flexible body", name);
  snprintf(j->ylab[0], sizeof j->ylab[0], "vertical z [m/s^2]");
  snprintf(j->ylab[1], sizeof j->ylab[1], "longitudinal x [m/s^2]");
  fr_cmp_plot_series(j);
  j->p.xlabel = "time [s]", j->p.ylabel = "acceleration [m/s^2]";
  const double *y[4] = {buf, buf + n, buf + 2 * n, buf + 3 * n};
  snprintf(csv, sizeof csv, "%.40s_acceleration.csv", name);
  frStatus st = fr_path_join_name(j->png, sizeof j->png, dir, "", an, "", err);
  if (st == FR_OK) st = fr_path_join_name(j->csv, sizeof j->csv, dir, ".", csv, "", err);
  if (st == FR_OK)
    st = fr_plot_envelope_write(j->csv, r[0]->data + tc, r[0]->ncol, y, 1, 4, n,
                                FR_PLOT_ENVELOPE_BINS, err);
  return st;
}

#define FR_CMP_PSD_FMIN 0.5   /* plotted band [Hz] */
#define FR_CMP_PSD_FMAX 100.0 /* [Hz] */

/* The ISO 2631-1 weighted PSD (Wk for z, Wd for x, as the metrics weight them), rigid and
 * flexible, from FR_CMP_PSD_FMIN to FR_CMP_PSD_FMAX (a hidden file). */
static frStatus fr_cmp_psd_job(frCmpPlotJob *j, const char *dir, const frRunResults *const r[2],
                               size_t p, double fs, double *buf, frError *err) {
  const char *name = r[0]->point[p].name;
  const frWeighting w[2] = {r[0]->point[p].weighting[2], r[0]->point[p].weighting[0]};
  size_t n = r[0]->nrow, seg = fr_psd_segment(n, fs, 0), nb = seg / 2 + 1;
  double *f = malloc(nb * sizeof *f), *psd = malloc(4 * nb * sizeof *psd);
  frStatus st = f && psd ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  for (int i = 0; i < 4 && st == FR_OK; i++) /* the segment flexride metrics takes */
    st = fr_psd_weighted(buf + (size_t)i * n, n, fs, w[i / 2], seg, f, psd + i * nb, err);
  size_t k0 = 1, k1 = 1; /* the rows in the band (never the 0 Hz row on a log axis) */
  while (st == FR_OK && k0 < nb && f[k0] < FR_CMP_PSD_FMIN)
    k0++;
  for (k1 = k0; st == FR_OK && k1 < nb && f[k1] <= FR_CMP_PSD_FMAX;)
    k1++;
  char an[64], pn[64], csv[96];
  fr_cmp_plot_names(name, an, pn);
  snprintf(csv, sizeof csv, "%.40s_psd.csv", name);
  if (st == FR_OK) st = fr_path_join_name(j->png, sizeof j->png, dir, "", pn, "", err);
  if (st == FR_OK) st = fr_path_join_name(j->csv, sizeof j->csv, dir, ".", csv, "", err);
  const double *y[4] = {psd + k0, psd + nb + k0, psd + 2 * nb + k0, psd + 3 * nb + k0};
  if (st == FR_OK && k1 > k0)
    st = fr_plot_envelope_write(j->csv, f + k0, 1, y, 1, 4, k1 - k0, k1 - k0, err);
  free(f), free(psd);
  snprintf(j->title, sizeof j->title,
           "%s weighted PSD (Welch, Hann, %.3g s segments), rigid and flexible body", name,
           (double)seg / fs);
  snprintf(j->ylab[0], sizeof j->ylab[0], "z %s [(m/s^2)^2/Hz]", fr_weighting_name(w[0]));
  snprintf(j->ylab[1], sizeof j->ylab[1], "x %s [(m/s^2)^2/Hz]", fr_weighting_name(w[1]));
  fr_cmp_plot_series(j);
  j->p.xlabel = "frequency [Hz]", j->p.ylabel = "PSD [(m/s^2)^2/Hz]";
  j->p.logx = j->p.logy = 1, j->p.xmin = FR_CMP_PSD_FMIN, j->p.xmax = FR_CMP_PSD_FMAX;
  if (st == FR_OK && k1 <= k0)
    st = fr_error_set(err, FR_ERR_INPUT, "the record is too short for a PSD");
  return st;
}

/* The data files of seat p's two plots (jobs j[0], j[1]); a failure is a warning. */
static void fr_cmp_seat_jobs(frCmpPlotJob j[2], const char *dir, const frRunResults *const r[2],
                             size_t p, double fs, json_t *warnings) {
  size_t n = r[0]->nrow;
  char name[2][64];
  fr_cmp_plot_names(r[0]->point[p].name, name[0], name[1]);
  double *buf = malloc(4 * n * sizeof *buf);
  frError e;
  fr_error_clear(&e);
  frStatus st = buf ? fr_cmp_columns(r, p, buf, &e) : fr_error_set(&e, FR_ERR_NOMEM, "no memory");
  for (int i = 0; i < 2; i++) {
    j[i].ready = st == FR_OK && (i ? fr_cmp_psd_job(&j[i], dir, r, p, fs, buf, &e)
                                   : fr_cmp_acc_job(&j[i], dir, r, p, buf, &e)) == FR_OK;
    if (!j[i].ready) fr_cmp_warn(warnings, "%s: plot skipped: %s", name[i], e.msg);
  }
  free(buf);
}

void fr_cmp_plots(const char *dir, const frRunResults *rg, const frRunResults *fx,
                  const size_t *seat, size_t nseat, double fs, void *warnings) {
  const frRunResults *const r[2] = {rg, fx};
  if (rg->nrow != fx->nrow || rg->nrow < 16) {
    fr_cmp_warn(warnings, "%s%s",
                "overlay plots skipped: ", "the rigid and flexible records differ in length");
    return;
  }
  frCmpPlotJob *j = calloc(2 * nseat + 1, sizeof *j);
  if (!j) return;
  for (size_t s = 0; s < nseat; s++)
    fr_cmp_seat_jobs(&j[2 * s], dir, r, seat[s], fs, warnings);
  for (size_t i = 0; i < 2 * nseat; i++)
    if (j[i].ready) fr_plot_task_start(&j[i].task, &j[i].p);
  for (size_t i = 0; i < 2 * nseat; i++)
    if (j[i].ready && fr_plot_task_join(&j[i].task) != FR_OK)
      fr_cmp_warn(warnings, "%s%s", j[i].task.e.msg, "");
  for (size_t i = 0; i < 2 * nseat; i++)
    if (j[i].csv[0]) remove(j[i].csv);
  free(j);
}

/* ---- summary.json ---- */

static json_t *fr_cmp_jnum(double v) { return isfinite(v) ? json_real(v) : json_null(); }

/* point -> dir -> metric of rows: the rigid (which 0), flexible (1) values or the
 * differences (2). */
static json_t *fr_cmp_nested(const frCmpRow *rows, size_t n, int which) {
  json_t *o = json_object();
  for (size_t i = 0; i < n; i++) {
    const frCmpRow *r = &rows[i];
    json_t *pj = json_object_get(o, r->point), *dj;
    if (!pj) json_object_set_new(o, r->point, pj = json_object());
    if (!(dj = json_object_get(pj, r->dir))) json_object_set_new(pj, r->dir, dj = json_object());
    double v = which == 0 ? r->rigid : which == 1 ? r->flexible : r->diff_pct;
    json_object_set_new(dj, r->metric, fr_cmp_jnum(v));
  }
  return o;
}

/* The metrics of one run on its own (an empty object where it has none). */
static json_t *fr_cmp_run_metrics(const frRunResults *res) {
  if (!res || !res->has_metrics) return json_object();
  size_t n = fr_cmp_rows_max(res);
  frCmpRow *rows = malloc(n * sizeof *rows);
  if (!rows) return json_object();
  n = fr_cmp_values(res, rows, n);
  json_t *o = fr_cmp_nested(rows, n, 0);
  free(rows);
  return o;
}

/* A run's settings: its folder, and from its own summary.json the versions, status (and
 * error), scenario, vehicle, resolved inputs and body; its warnings prefixed into warnings. */
static json_t *fr_cmp_run_settings(const frCmpRun *u, json_t *warnings) {
  static const char *const keys[] = {"flexride", "libraries",  "scenario", "vehicle", "status",
                                     "error",    "error_kind", "inputs",   "body"};
  char path[4400], ref[64];
  snprintf(ref, sizeof ref, "%s/summary.json", u->label);
  json_t *o = json_pack("{s:s,s:s}", "folder", u->label, "summary", ref);
  json_t *run = NULL;
  if (fr_path_join(path, sizeof path, u->stage.stage, "summary.json", NULL) == FR_OK)
    run = json_load_file(path, 0, NULL);
  for (size_t i = 0; run && i < sizeof keys / sizeof keys[0]; i++) {
    json_t *v = json_object_get(run, keys[i]);
    if (v) json_object_set(o, keys[i], v);
  }
  if (!json_object_get(o, "status")) { /* the run wrote no summary */
    json_object_set_new(o, "status", json_string(u->st == FR_OK ? "ok" : "failed"));
    if (u->st != FR_OK) json_object_set_new(o, "error", json_string(u->err.msg));
  }
  json_t *w = json_object_get(run, "warnings");
  for (size_t i = 0; i < json_array_size(w); i++) {
    char msg[1200];
    snprintf(msg, sizeof msg, "%s: %s", u->label, json_string_value(json_array_get(w, i)));
    json_array_append_new(warnings, json_string(msg));
  }
  json_decref(run);
  return o;
}

frStatus fr_cmp_write_summary(const frCmpSummary *s, frError *err) {
  char libs[512], path[4400];
  fr_library_versions(libs, sizeof libs);
  json_t *sets = json_array(), *warn = json_array(), *plots = json_array();
  for (size_t i = 0; s->user_sets && s->user_sets[i]; i++)
    json_array_append_new(sets, json_string(s->user_sets[i]));
  json_t *j =
      json_pack("{s:s,s:s,s:s,s:o,s:s}", "flexride", fr_version(), "libraries", libs, "scenario",
                s->scenario, "overrides", sets, "status", s->st == FR_OK ? "ok" : "failed");
  if (s->st != FR_OK) {
    json_object_set_new(j, "error", json_string(s->error ? s->error : fr_status_str(s->st)));
    json_object_set_new(j, "error_kind", json_string(fr_status_str(s->st)));
  }
  json_object_set_new(j, "rigid", fr_cmp_run_metrics(s->run[0]->res));
  json_object_set_new(j, "flexible", fr_cmp_run_metrics(s->run[1]->res));
  json_object_set_new(j, "diff_pct", fr_cmp_nested(s->rows, s->nrow, 2));
  json_t *fl = json_object(); /* metric -> its noise floor: diff_pct null below it */
  for (size_t i = 0; i < s->nrow; i++)
    json_object_set_new(fl, s->rows[i].metric, fr_cmp_jnum(s->rows[i].floor));
  json_object_set_new(j, "diff_noise_floor", fl);
  json_object_set_new(j, "diff_noise_floor_fraction", json_real(FR_CMP_NOISE_FLOOR));
  json_t *runs = json_object();
  for (int i = 0; i < 2; i++)
    json_object_set_new(runs, s->run[i]->label, fr_cmp_run_settings(s->run[i], warn));
  json_object_set_new(j, "runs", runs);
  for (size_t i = 0; i < s->nseat && s->nrow > 0; i++) {
    char acc[64], psd[64];
    fr_cmp_plot_names(s->run[0]->res->point[s->seat[i]].name, acc, psd);
    for (int k = 0; k < 2; k++) /* those made */
      if (fr_path_join(path, sizeof path, s->dir, k ? psd : acc, NULL) == FR_OK &&
          access(path, F_OK) == 0)
        json_array_append_new(plots, json_string(k ? psd : acc));
  }
  json_object_set_new(j, "plots", plots);
  json_array_extend(warn, s->warnings);
  json_object_set_new(j, "warnings", warn);
  frStatus st = fr_path_join(path, sizeof path, s->dir, "summary.json", err);
  if (st == FR_OK) st = fr_json_write(path, j, err);
  json_decref(j);
  return st;
}
