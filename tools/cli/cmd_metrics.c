/* flexride metrics: ride-comfort metrics of any time history in a CSV file (ISO 2631-1
 * weighted RMS, running RMS, MTVV, VDV, crest factor, the paper's RMSI, total value and
 * comfort band), its spectra, and summary.json. Arguments -> library calls. */
#include <jansson.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd_metrics.h"
#include "flexbody/fb_signal.h"
#include "flexride/metrics.h"
#include "flexride/output.h"

static const char fr_mx_help[] =
    "FILE.csv [--channel NAME]... [--all-channels] [--weighting Wk|Wd|Wc|We|Wj|Wf|Wb|none]\n"
    "       [--rmsi-window SECONDS] [--psd-segment SECONDS] [--start T] [--end T]\n"
    "       [--remove-mean] [--k-factors KX,KY,KZ] [--out DIR] [--no-plots] [--weighted]\n\n"
    "Ride-comfort metrics of the time histories in FILE.csv (a time column 'time' or 't' in s,\n"
    "else the first column; uniform steps). The channels: those named with --channel, else\n"
    "the acceleration columns (unit [m/s^2] in the header, or no unit), or every column but\n"
    "time with --all-channels (or when none is an acceleration); no limit on their number.\n"
    "Per channel: ISO 2631-1 weighted RMS a_w, running RMS (tau = 1 s, linear and\n"
    "exponential), MTVV, VDV, crest factor, RMSI peak and mean (paper Eq. 10, centred window,\n"
    "default 0.04 s, on the unweighted signal), comfort band;\n"
    "the total value a_v when channels P_ax, P_ay, P_az (or P.x, P.y, P.z) of one point P are\n"
    "analysed (--k-factors: default 1,1,1 for comfort; 1.4,1.4,1 for health). Default\n"
    "weighting: Wd for x and y channels, Wk otherwise. --start/--end [s] evaluate the\n"
    "metrics over part of the record (the filters still run from its start);\n"
    "--remove-mean subtracts each channel's mean (e.g. gravity) before anything else.\n"
    "Writes spectrum.csv, psd.csv, summary.json and PNG plots to DIR (default\n"
    "out/<FILE basename>/); with --weighted also weighted.csv (per channel the weighted\n"
    "signal, both running RMS and the RMSI at every sample: about twice the input's size).\n";

/* Value of option argv[*i] (advancing *i), or NULL with a usage message. */
static const char *fr_mx_value(int argc, char **argv, int *i) {
  if (*i + 1 >= argc) {
    fr_cli_usage("metrics", "%s: expected a value", argv[*i]);
    return NULL;
  }
  return argv[++*i];
}

/* A positive number from option text, or -1 with a usage message. */
static double fr_mx_seconds(const char *opt, const char *s) {
  char *end;
  double v = strtod(s, &end);
  if (end == s || *end || !(v > 0) || !isfinite(v)) {
    fr_cli_usage("metrics", "%s: expected a time > 0 in seconds, found '%s'", opt, s);
    return -1;
  }
  return v;
}

/* "KX,KY,KZ" into k[3]; 0 if valid, else -1 with a usage message. */
static int fr_mx_kfactors(const char *v, double k[3]) {
  const char *p = v;
  for (int i = 0; i < 3; i++) {
    char *end;
    k[i] = strtod(p, &end);
    if (end == p || !(k[i] >= 0) || !isfinite(k[i]) || *end != (i < 2 ? ',' : '\0')) {
      fr_cli_usage("metrics", "--k-factors: expected KX,KY,KZ (numbers >= 0), found '%s'", v);
      return -1;
    }
    p = end + 1;
  }
  return 0;
}

/* Parse the command line; returns -1 to go on, else the exit code. */
static int fr_mx_parse(int argc, char **argv, frMxArgs *a) {
  memset(a, 0, sizeof *a);
  a->rmsi_s = 0.04;
  a->start_s = a->end_s = NAN;
  a->k[0] = a->k[1] = a->k[2] = 1.0;
  a->plots = 1;
  a->chan = calloc((size_t)argc, sizeof *a->chan);
  if (!a->chan) {
    fprintf(stderr, "flexride: out of memory\n");
    return 1;
  }
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i], *v;
    if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (!strcmp(o, "--no-plots")) {
      a->plots = 0;
    } else if (!strcmp(o, "--weighted")) {
      a->weighted = 1;
    } else if (!strcmp(o, "--all-channels")) {
      a->all = 1;
    } else if (!strcmp(o, "--remove-mean")) {
      a->remove_mean = 1;
    } else if (!strcmp(o, "--channel") || !strcmp(o, "--weighting") || !strcmp(o, "--out") ||
               !strcmp(o, "--rmsi-window") || !strcmp(o, "--psd-segment") ||
               !strcmp(o, "--start") || !strcmp(o, "--end") || !strcmp(o, "--k-factors")) {
      if (!(v = fr_mx_value(argc, argv, &i))) return 2;
      if (!strcmp(o, "--channel")) {
        a->chan[a->nchan++] = v;
      } else if (!strcmp(o, "--weighting")) {
        frWeighting w;
        if (fr_weighting_parse(v, &w) != FR_OK)
          return fr_cli_usage(
              "metrics",
              "--weighting: expected one of Wk, Wd, Wc, We, Wj, Wf, Wb, none, found '%s'", v);
        a->weighting = v;
      } else if (!strcmp(o, "--out")) {
        a->out = v;
      } else if (!strcmp(o, "--k-factors")) {
        if (fr_mx_kfactors(v, a->k) != 0) return 2;
      } else if (!strcmp(o, "--start") || !strcmp(o, "--end")) {
        char *end;
        double x = strtod(v, &end);
        if (end == v || *end || !isfinite(x))
          return fr_cli_usage("metrics", "%s: expected a time in seconds, found '%s'", o, v);
        *(!strcmp(o, "--start") ? &a->start_s : &a->end_s) = x;
      } else {
        double s = fr_mx_seconds(o, v);
        if (s < 0) return 2;
        *(!strcmp(o, "--rmsi-window") ? &a->rmsi_s : &a->psd_seg_s) = s;
      }
    } else if (o[0] == '-' && o[1]) {
      return fr_cli_usage("metrics", "unknown option '%s'", o);
    } else if (a->csv) {
      return fr_cli_usage("metrics", "expected one CSV file, found a second one '%s'", o);
    } else {
      a->csv = o;
    }
  }
  if (!a->csv) return fr_cli_usage("metrics", "expected a CSV file");
  if (a->all && a->nchan)
    return fr_cli_usage("metrics", "--all-channels: expected no --channel with it");
  return -1;
}

/* Split "name[unit]" into name and unit. */
static void fr_mx_split_name(const char *col, char *name, size_t nsz, char *unit, size_t usz) {
  const char *br = strchr(col, '[');
  size_t l = br ? (size_t)(br - col) : strlen(col);
  while (l && col[l - 1] == ' ')
    l--;
  snprintf(name, nsz, "%.*s", (int)l, col);
  const char *end = br ? strchr(br, ']') : NULL;
  if (br && end)
    snprintf(unit, usz, "%.*s", (int)(end - br - 1), br + 1);
  else
    snprintf(unit, usz, "%s", "m/s^2");
}

/* The total value's point and axis, by the channel registry's naming rule (P_ax, P_ay, P_az;
   or P.x, P.y, P.z). */
static void fr_mx_axis(frMxChannel *c) {
  c->axis = fr_channel_name_axis(c->name, c->point, sizeof c->point);
}

static int fr_mx_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* Median time step of column tc (NaN if out of memory): the reference the steps are checked
 * against, so one odd step is the one reported. */
static double fr_mx_median_step(const frTable *t, size_t tc) {
  size_t m = t->nrow - 1;
  double *d = malloc(m * sizeof *d);
  if (!d) return NAN;
  for (size_t i = 0; i < m; i++)
    d[i] = t->data[(i + 1) * t->ncol + tc] - t->data[i * t->ncol + tc];
  qsort(d, m, sizeof *d, fr_mx_cmp);
  double med = d[m / 2];
  free(d);
  return med;
}

/* Evaluated samples from --start/--end (times on the CSV's time axis, t1 its last time). */
static frStatus fr_mx_window(frMxRun *r, double t1, frError *err) {
  double a = isnan(r->args.start_s) ? r->t0 : r->args.start_s;
  double b = isnan(r->args.end_s) ? t1 : r->args.end_s;
  double tol = 1e-6 / r->fs;
  if (a < r->t0 - tol || b > t1 + tol || !(a < b))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: --start/--end: expected %.9g <= start < end <= %.9g s (the record), "
                        "found %.9g .. %.9g s",
                        r->args.csv, r->t0, t1, a, b);
  double fa = ceil((a - r->t0) * r->fs - 1e-6), fb = floor((b - r->t0) * r->fs + 1e-6);
  r->i0 = fa > 0 ? (size_t)fa : 0;
  r->i1 = (size_t)fb + 1 < r->n ? (size_t)fb + 1 : r->n;
  return FR_OK;
}

/* Time column, sampling rate, uniform steps, record length. */
static frStatus fr_mx_time(frMxRun *r, frError *err) {
  const frTable *t = &r->t;
  const char *path = r->args.csv;
  r->tcol = fr_table_column(t, "time");
  if (r->tcol < 0) r->tcol = fr_table_column(t, "t");
  if (r->tcol < 0) r->tcol = 0;
  char name[128], unit[48];
  fr_mx_split_name(t->names[r->tcol], name, sizeof name, unit, sizeof unit);
  if (strchr(t->names[r->tcol], '[') && strcmp(unit, "s"))
    return fr_error_set(err, FR_ERR_INPUT, "%s:1: %s: expected the time in [s], found [%s]", path,
                        t->names[r->tcol], unit);
  r->n = t->nrow;
  if (r->n < 2)
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected at least 2 samples, found %zu", path,
                        r->n);
  size_t nc = t->ncol, tc = (size_t)r->tcol;
  double t0 = t->data[tc], t1 = t->data[(r->n - 1) * nc + tc];
  double dt = fr_mx_median_step(t, tc), dt_mean = (t1 - t0) / (double)(r->n - 1);
  if (!isfinite(dt)) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  for (size_t i = 0; i + 1 < r->n; i++) {
    double d = t->data[(i + 1) * nc + tc] - t->data[i * nc + tc];
    if (!(dt > 0) || fabs(d - dt) > FR_MX_DT_RTOL * dt)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: %s: expected uniform increasing time steps of %.9g s "
                          "(relative tolerance %g), found a step of %.9g s from line %zu",
                          path, t->line[i + 1], t->names[r->tcol], dt, FR_MX_DT_RTOL, d,
                          t->line[i]);
  }
  dt = dt_mean;
  r->fs = 1.0 / dt;
  r->t0 = t0;
  frStatus st = fr_mx_window(r, t1, err);
  if (st != FR_OK) return st;
  double dur = (double)(r->i1 - r->i0) * dt;
  if (dur < FR_MX_TAU_S * (1 - 1e-9))
    return fr_error_set(
        err, FR_ERR_INPUT,
        "%s: %s of %.6g s (%zu samples) is shorter than the %g s running RMS window", path,
        r->i1 - r->i0 == r->n ? "record" : "evaluated interval", dur, r->i1 - r->i0, FR_MX_TAU_S);
  return FR_OK;
}

/* The header's columns as a comma-separated list (for messages). */
static void fr_mx_columns(const frTable *t, char *buf, size_t size) {
  size_t k = 0;
  buf[0] = '\0';
  for (size_t c = 0; c < t->ncol && k + 1 < size; c++) {
    int m = snprintf(buf + k, size - k, "%s%s", c ? ", " : "", t->names[c]);
    if (m < 0) break;
    k += (size_t)m;
  }
}

/* 1 if column c of t is an acceleration: unit m/s^2 (or m/s2), or no unit. */
static int fr_mx_is_acc(const frTable *t, size_t c) {
  char unit[48];
  fr_table_unit(t, c, unit, sizeof unit);
  return !strchr(t->names[c], '[') || !strcmp(unit, "m/s^2") || !strcmp(unit, "m/s2");
}

/* The columns named with --channel into cols (n of them); each once, none the time. */
static frStatus fr_mx_named(frMxRun *r, int *cols, int *n, frError *err) {
  const frTable *t = &r->t;
  for (int i = 0; i < r->args.nchan; i++) {
    int c = fr_table_column(t, r->args.chan[i]);
    if (c < 0 || c == r->tcol) {
      char list[1024];
      fr_mx_columns(t, list, sizeof list);
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:1: --channel: expected a column of the header (%s), found '%s'",
                          r->args.csv, list, r->args.chan[i]);
    }
    for (int j = 0; j < *n; j++)
      if (cols[j] == c)
        return fr_error_set(err, FR_ERR_INPUT,
                            "%s:1: --channel: expected each column once, found '%s' twice",
                            r->args.csv, r->args.chan[i]);
    cols[(*n)++] = c;
  }
  return FR_OK;
}

/* Choose the channels (--channel; else the accelerations, or every column but time) and
 * their weightings. */
static frStatus fr_mx_select(frMxRun *r, frError *err) {
  const frTable *t = &r->t;
  int *cols = malloc((t->ncol + 1) * sizeof *cols), n = 0;
  r->ch = calloc(t->ncol + 1, sizeof *r->ch);
  if (!cols || !r->ch) {
    free(cols);
    return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", r->args.csv);
  }
  frStatus st = FR_OK;
  if (r->args.nchan) {
    st = fr_mx_named(r, cols, &n, err);
  } else {
    for (size_t c = 0; c < t->ncol && !r->args.all; c++)
      if ((int)c != r->tcol && fr_mx_is_acc(t, c)) cols[n++] = (int)c;
    if (n == 0)
      for (size_t c = 0; c < t->ncol; c++)
        if ((int)c != r->tcol) cols[n++] = (int)c;
  }
  if (st != FR_OK) {
    free(cols);
    return st;
  }
  if (n == 0) {
    free(cols);
    return fr_error_set(err, FR_ERR_INPUT, "%s:1: expected at least one channel besides time",
                        r->args.csv);
  }
  for (int i = 0; i < n; i++) {
    frMxChannel *c = &r->ch[i];
    c->col = cols[i];
    fr_mx_split_name(t->names[cols[i]], c->name, sizeof c->name, c->unit, sizeof c->unit);
    fr_mx_axis(c);
    if (r->args.weighting)
      fr_weighting_parse(r->args.weighting, &c->w);
    else
      c->w = c->axis == 0 || c->axis == 1 ? FR_W_D : FR_W_K;
  }
  r->nch = n;
  free(cols);
  return FR_OK;
}

/* 1-based character column of cell c on line ln of path (1 where the file cannot say). */
static size_t fr_mx_cell_col(const char *path, size_t ln, size_t c) {
  FILE *fp = fopen(path, "rb");
  if (!fp) return 1;
  size_t line = 1, col = 1, cell = 0;
  int ch;
  while (line < ln && (ch = getc(fp)) != EOF)
    line += ch == '\n';
  while (cell < c && (ch = getc(fp)) != EOF && ch != '\n') {
    col++;
    cell += ch == ',';
  }
  fclose(fp);
  return col;
}

/* Every value of the analysed channels below FR_METRICS_MAX_ABS: a larger one would overflow
 * the fourth powers of VDV and the squares of the spectra (inf or 0 written as results). */
static frStatus fr_mx_range(const frMxRun *r, frError *err) {
  const frTable *t = &r->t;
  for (size_t i = 0; i < t->nrow; i++)
    for (int k = 0; k < r->nch; k++) {
      size_t c = (size_t)r->ch[k].col;
      double v = t->data[i * t->ncol + c];
      if (fabs(v) < FR_METRICS_MAX_ABS) continue;
      size_t ln = t->line ? t->line[i] : i + 2;
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: %s: expected |value| < %g (its fourth power, summed for "
                          "VDV, must stay finite), found %.6g",
                          r->args.csv, ln, fr_mx_cell_col(r->args.csv, ln, c), t->names[c],
                          FR_METRICS_MAX_ABS, v);
    }
  return FR_OK;
}

/* Signals and metrics of one channel. */
static frStatus fr_mx_channel(frMxRun *r, frMxChannel *c, frError *err) {
  size_t n = r->n;
  double *buf = malloc(5 * n * sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory for %zu samples", c->name, n);
  c->a = buf;
  c->aw = buf + n;
  c->rlin = buf + 2 * n;
  c->rexp = buf + 3 * n;
  c->rmsi = buf + 4 * n;
  c->mean = 0;
  for (size_t i = 0; i < n; i++) {
    c->a[i] = r->t.data[i * r->t.ncol + (size_t)c->col];
    c->mean += c->a[i] / (double)n;
  }
  if (r->args.remove_mean)
    for (size_t i = 0; i < n; i++)
      c->a[i] -= c->mean;
  frStatus st = fr_weighting_apply(c->w, c->a, n, r->fs, c->aw, err);
  if (st == FR_OK) st = fr_running_rms_linear(c->aw, n, r->fs, FR_MX_TAU_S, c->rlin, err);
  if (st == FR_OK) st = fr_running_rms_exp(c->aw, n, r->fs, FR_MX_TAU_S, c->rexp, err);
  if (st == FR_OK) st = fr_rmsi(c->a, n, r->fs, r->args.rmsi_s, c->rmsi, err);
  /* over part of the record, the running values carry the history before it */
  const frMetricsHistory h = {c->rlin, c->rexp, c->rmsi};
  if (st == FR_OK)
    st = fr_metrics_window(c->a, c->aw, n, r->fs, r->i0, r->i1, r->args.rmsi_s, &h, &c->m, err);
  return st;
}

static frStatus fr_mx_channel_task(frMxRun *r, int c, void *arg, frMxScratch *s, frError *err) {
  (void)arg, (void)s;
  return fr_mx_channel(r, &r->ch[c], err);
}

void fr_mx_warn(frMxRun *r, const char *fmt, ...) {
  char msg[512];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fr_log(FR_LOG_WARNING, "%s", msg);
  json_array_append_new(r->warnings, json_string(msg));
}

/* ISO 2631-1 6.3: when the basic method may underestimate, say which values to report too. */
static void fr_mx_iso_checks(frMxRun *r, const frMxChannel *c) {
  const frChannelMetrics *m = &c->m;
  double T = (double)(r->i1 - r->i0) / r->fs;
  if (strcmp(c->unit, "m/s^2") && strcmp(c->unit, "m/s2"))
    fr_mx_warn(r, "%s: unit [%s]: the comfort bands and total value are defined for m/s^2", c->name,
               c->unit);
  double var = 0;
  for (size_t i = 0; !r->args.remove_mean && i < r->n; i++)
    var += (c->a[i] - c->mean) * (c->a[i] - c->mean) / (double)r->n;
  if (!r->args.remove_mean && fabs(c->mean) > sqrt(var))
    fr_mx_warn(r,
               "%s: mean %.4g exceeds the standard deviation %.4g (gravity or an offset?): "
               "the filters' response to it inflates the metrics; see --remove-mean, --start",
               c->name, c->mean, sqrt(var));
  frIsoCheck iso = fr_metrics_iso_check(m, T);
  if (iso.report_mtvv)
    fr_mx_warn(r, "%s: MTVV/a_w = %.3g > 1.5: report MTVV as well as a_w (ISO 2631-1 6.3.3)",
               c->name, iso.mtvv_ratio);
  if (iso.report_vdv)
    fr_mx_warn(r, "%s: VDV/(a_w T^1/4) = %.3g > 1.75: report VDV as well as a_w (ISO 2631-1 6.3.3)",
               c->name, iso.vdv_ratio);
  if (iso.crest_high)
    fr_mx_warn(r,
               "%s: crest factor %.3g > 9: the basic evaluation method may underestimate (ISO "
               "2631-1 6.2.1)",
               c->name, m->crest_factor);
}

/* A --psd-segment the record holds, of at least 8 samples: never clipped silently. */
static frStatus fr_mx_psd_check(const frMxRun *r, frError *err) {
  double seg = r->args.psd_seg_s, T = (double)r->n / r->fs;
  if (!(seg > 0)) return FR_OK;
  if ((double)llround(seg * r->fs) > (double)r->n)
    return fr_error_set(err, FR_ERR_USAGE,
                        "--psd-segment: expected at most the record length %.6g s (%zu samples), "
                        "found %g s",
                        T, r->n, seg);
  if (llround(seg * r->fs) < 8)
    return fr_error_set(err, FR_ERR_USAGE,
                        "--psd-segment: expected at least 8 samples (%.6g s), found %g s",
                        8.0 / r->fs, seg);
  return FR_OK;
}

/* Default output folder out/<basename of the CSV without its extension>. */
static frStatus fr_mx_outdir(frMxRun *r, frError *err) {
  if (r->args.out) {
    int m = snprintf(r->outdir, sizeof r->outdir, "%s", r->args.out);
    return m > 0 && (size_t)m < sizeof r->outdir
               ? FR_OK
               : fr_error_set(err, FR_ERR_USAGE, "--out: path too long");
  }
  return fr_cli_default_dir(r->args.csv, "", r->outdir, sizeof r->outdir, err);
}

/* Load, check and compute everything; nothing is written here. */
static frStatus fr_mx_compute(frMxRun *r, const frCli *cli, frError *err) {
  frStatus st = fr_csv_load(r->args.csv, &r->t, err);
  if (st == FR_OK) st = fr_mx_time(r, err);
  if (st == FR_OK) st = fr_mx_select(r, err);
  if (st == FR_OK) st = fr_mx_range(r, err);
  if (st == FR_OK) st = fr_mx_psd_check(r, err);
  if (st == FR_OK) st = fr_mx_outdir(r, err);
  /* the output folder is made and tested before the work; the files go to its staging folder */
  if (st == FR_OK) st = fr_cli_stage_begin(&r->stage, r->outdir, err);
  if (st != FR_OK) return st;
  snprintf(r->outdir, sizeof r->outdir, "%s", r->stage.stage);
  if (r->fs < fr_weighting_rate_min(FR_W_K))
    fr_mx_warn(r,
               "sampling rate %.6g Hz < %g Hz: the weightings are accurate to 0.01 dB only up to "
               "%g fs = %.3g Hz, below their band's upper edge %g Hz",
               r->fs, fr_weighting_rate_min(FR_W_K), FR_W_BAND_FS, FR_W_BAND_FS * r->fs,
               fr_weighting_band_hi(FR_W_K));
  frProgress pr;
  fr_progress_start(&pr, cli, "metrics");
  st = fr_mx_parallel(r, fr_mx_channel_task, NULL, 0, err);
  for (int c = 0; st == FR_OK && c < r->nch; c++) /* the warnings in channel order */
    fr_mx_iso_checks(r, &r->ch[c]);
  fr_progress_update(&pr, 1.0);
  fr_progress_end(&pr);
  return st;
}

/* The files flexride metrics writes: a rerun removes those it does not write again. */
static const char *const fr_mx_outputs[] = {
    "summary.json", "weighted.csv", "spectrum.csv", "psd.csv", "weighted.png", "psd.png", NULL};

static int fr_mx_main(int argc, char **argv, const frCli *cli) {
  frMxRun *r = calloc(1, sizeof *r);
  if (!r) {
    fprintf(stderr, "flexride: out of memory\n");
    return 1;
  }
  int rc = fr_mx_parse(argc, argv, &r->args);
  if (rc < 0) {
    frError err;
    fr_error_clear(&err);
    r->warnings = json_array();
    frStatus st = fr_mx_compute(r, cli, &err);
    if (st == FR_OK) st = fr_mx_write(r, &err);
    if (st == FR_OK)
      st = fr_cli_stage_publish(&r->stage, fr_mx_outputs, &err);
    else
      fr_cli_stage_abort(&r->stage);
    if (st == FR_OK && !cli->quiet) fr_mx_print(r);
    rc = st == FR_OK ? 0 : fr_cli_fail(&err);
    if (st == FR_OK && !cli->quiet) printf("wrote %s/\n", r->stage.dir);
    json_decref(r->warnings);
  }
  for (int c = 0; r->ch && c < r->nch; c++)
    free(r->ch[c].a);
  free(r->ch);
  free(r->args.chan);
  fr_table_free(&r->t);
  free(r);
  return rc;
}

const frCommand fr_cmd_metrics = {
    "metrics",
    "ride-comfort metrics (ISO 2631-1, RMSI) and spectra of a CSV time history",
    fr_mx_help,
    fr_mx_main,
};
