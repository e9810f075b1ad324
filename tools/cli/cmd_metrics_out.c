/* flexride metrics, outputs: weighted signals, spectra and PSD as CSV, PNG plots,
 * summary.json, and the result table on stdout. */
#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_metrics.h"

/* A column name "<name><suffix>[<unit>]" into a fresh string. */
static char *fr_mx_colname(const char *name, const char *suffix, const char *unit) {
  size_t l = strlen(name) + strlen(suffix) + strlen(unit) + 3;
  char *s = malloc(l);
  if (s) snprintf(s, l, "%s%s[%s]", name, suffix, unit);
  return s;
}

/* Write a CSV whose column 0 is x[] and then k columns per channel from get(). */
typedef double (*frMxGet)(const frMxChannel *c, int k, size_t i, const void *aux);

/* Rows [row0, row1) of such a CSV formatted into buf, as fr_csv_write formats them. */
typedef struct frMxRows {
  const frMxRun *r;
  const double *x;
  int k;
  frMxGet get;
  const void *aux;
  size_t row0, row1, len;
  char *buf;
} frMxRows;

static void fr_mx_format_rows(frMxRows *f) {
  const frMxRun *r = f->r;
  size_t n = 0;
  for (size_t i = f->row0; i < f->row1; i++) {
    n += fr_fmt_g17(f->x[i], f->buf + n);
    for (int c = 0; c < r->nch; c++)
      for (int j = 0; j < f->k; j++) {
        f->buf[n++] = ',';
        n += fr_fmt_g17(f->get(&r->ch[c], j, i, f->aux), f->buf + n);
      }
    f->buf[n++] = '\n';
  }
  f->len = n;
}

/* Rows formatted per block written. */
#define FR_MX_ROWS 256

/* The rows in blocks straight from the channels' arrays (no table of them in memory): the
 * bytes of fr_csv_write. */
static frStatus fr_mx_write_rows(frMxRun *r, const char *path, char **names, size_t ncol,
                                 const double *x, size_t nrow, int k, frMxGet get, const void *aux,
                                 frError *err) {
  char *buf = malloc(FR_MX_ROWS * (ncol * (FR_FMT_G17_MAX + 1) + 1));
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  frOutFile out;
  frStatus st = fr_outfile_open(&out, path, err);
  if (st != FR_OK) {
    free(buf);
    return st;
  }
  for (size_t c = 0; c < ncol; c++)
    fprintf(out.fp, "%s%s", c ? "," : "", names[c]);
  fputc('\n', out.fp);
  for (size_t i0 = 0; i0 < nrow; i0 += FR_MX_ROWS) {
    frMxRows f = {r, x, k, get, aux, i0, i0 + FR_MX_ROWS < nrow ? i0 + FR_MX_ROWS : nrow, 0, buf};
    fr_mx_format_rows(&f);
    fwrite(buf, 1, f.len, out.fp);
  }
  free(buf);
  return fr_outfile_commit(&out, err);
}

static frStatus fr_mx_write_table(frMxRun *r, const char *file, const char *xname, const double *x,
                                  size_t nrow, int k, const char *const *suffix,
                                  const char *const *units, frMxGet get, const void *aux,
                                  frError *err) {
  size_t ncol = 1 + (size_t)k * (size_t)r->nch;
  char **names = calloc(ncol, sizeof *names), path[4200];
  frStatus st = names ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", file);
  if (st == FR_OK && !(names[0] = strdup(xname)))
    st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", file);
  for (int c = 0; st == FR_OK && c < r->nch; c++)
    for (int j = 0; j < k; j++) {
      char unit[64];
      snprintf(unit, sizeof unit, units[j], r->ch[c].unit);
      if (!(names[1 + c * k + j] = fr_mx_colname(r->ch[c].name, suffix[j], unit)))
        st = fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", file);
    }
  if (st == FR_OK) st = fr_path_join(path, sizeof path, r->outdir, file, err);
  if (st == FR_OK) st = fr_mx_write_rows(r, path, names, ncol, x, nrow, k, get, aux, err);
  for (size_t c = 0; names && c < ncol; c++)
    free(names[c]);
  free(names);
  return st;
}

static double fr_mx_get_weighted(const frMxChannel *c, int k, size_t i, const void *aux) {
  (void)aux;
  const double *v[4] = {c->aw, c->rlin, c->rexp, c->rmsi};
  return v[k][i];
}

/* weighted.csv: per channel the weighted signal, both running RMS and RMSI. */
static frStatus fr_mx_write_weighted(frMxRun *r, frError *err) {
  double *t = malloc(r->n * sizeof *t);
  if (!t) return fr_error_set(err, FR_ERR_NOMEM, "weighted.csv: out of memory");
  for (size_t i = 0; i < r->n; i++)
    t[i] = r->t.data[i * r->t.ncol + (size_t)r->tcol];
  static const char *const suf[4] = {"_w", "_rms_lin", "_rms_exp", "_rmsi"};
  static const char *const un[4] = {"%s", "%s", "%s", "%s"};
  frStatus st = fr_mx_write_table(r, "weighted.csv", "time[s]", t, r->n, 4, suf, un,
                                  fr_mx_get_weighted, NULL, err);
  free(t);
  return st;
}

/* Spectra of every channel: amp (ncol = n/2+1 per channel) or PSD, stored in aux. */
typedef struct frMxSpec {
  size_t nb;               /* bins */
  double *v;               /* values, (channel, kind) major: v[(c * kinds + k) * nb + i] */
  int kinds;               /* values per channel */
  const frMxChannel *base; /* r->ch, to index channels */
} frMxSpec;

static double fr_mx_get_spec(const frMxChannel *c, int k, size_t i, const void *aux) {
  const frMxSpec *s = aux;
  size_t ci = (size_t)(c - s->base);
  return s->v[(ci * (size_t)s->kinds + (size_t)k) * s->nb + i];
}

/* The amplitude spectra of channel c, unweighted and weighted, into s->v. */
static frStatus fr_mx_spectrum_task(frMxRun *r, int c, void *arg, frMxScratch *t, frError *err) {
  (void)err;
  frMxSpec *s = arg;
  size_t n = r->n, nb = s->nb;
  fr_fft_real_pair_run(t->plan, r->ch[c].a, r->ch[c].aw, t->re, t->im, t->re2, t->im2);
  for (int k = 0; k < 2; k++) {
    const double *re = k ? t->re2 : t->re, *im = k ? t->im2 : t->im;
    double *v = s->v + ((size_t)c * 2 + (size_t)k) * nb;
    for (size_t i = 0; i < nb; i++) {
      int single = i == 0 || (n % 2 == 0 && i == n / 2);
      v[i] = hypot(re[i], im[i]) * (single ? 1.0 : 2.0) / (double)n;
    }
  }
  return FR_OK;
}

/* spectrum.csv: one-sided amplitude spectrum |X_k| 2/n (DC and Nyquist 1/n) of the
 * unweighted and the weighted signal, from the FFT of the whole record. */
static frStatus fr_mx_write_spectrum(frMxRun *r, frError *err) {
  size_t n = r->n, nb = n / 2 + 1;
  frMxSpec s = {nb, malloc(2 * (size_t)r->nch * nb * sizeof(double)), 2, r->ch};
  double *f = malloc(nb * sizeof *f);
  frStatus st = s.v && f ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "spectrum.csv: out of memory");
  for (size_t i = 0; st == FR_OK && i < nb; i++)
    f[i] = (double)i * r->fs / (double)n;
  if (st == FR_OK) st = fr_mx_parallel(r, fr_mx_spectrum_task, &s, n, err);
  static const char *const suf[2] = {"_amp", "_w_amp"};
  static const char *const un[2] = {"%s", "%s"};
  if (st == FR_OK)
    st = fr_mx_write_table(r, "spectrum.csv", "frequency[Hz]", f, nb, 2, suf, un, fr_mx_get_spec,
                           &s, err);
  free(s.v);
  free(f);
  return st;
}

/* Welch segment: --psd-segment, else the library's default (fr_psd_segment). */
static size_t fr_mx_psd_segment(const frMxRun *r) {
  return fr_psd_segment(r->n, r->fs, r->args.psd_seg_s);
}

/* The Welch PSD of channel c, unweighted and weighted, into q->s->v (frequencies into q->f). */
typedef struct frMxPsd {
  frMxSpec *s;
  size_t seg;
  double *f;
} frMxPsd;
static frStatus fr_mx_psd_task(frMxRun *r, int c, void *arg, frMxScratch *t, frError *err) {
  (void)t;
  frMxPsd *q = arg;
  size_t nb = q->s->nb;
  double *f = c == 0 ? q->f : malloc(nb * sizeof *f); /* the same frequencies for all */
  if (!f) return fr_error_set(err, FR_ERR_NOMEM, "psd.csv: out of memory");
  frStatus st = FR_OK;
  for (int k = 0; st == FR_OK && k < 2; k++)
    st = fr_psd_welch(k ? r->ch[c].aw : r->ch[c].a, r->n, r->fs, q->seg, f,
                      q->s->v + ((size_t)c * 2 + (size_t)k) * nb, err);
  if (c != 0) free(f);
  return st;
}

/* The hidden file of channel c's weighted PSD curve for psd.png (.psd_plot_K.csv, K = c + 1),
 * in the output folder: written by fr_mx_write_psd, read by fr_mx_plot_psd. */
static frStatus fr_mx_psd_plot_path(const frMxRun *r, int c, char path[4200], frError *err) {
  char name[64];
  snprintf(name, sizeof name, ".psd_plot_%d.csv", c + 1);
  return fr_path_join(path, 4200, r->outdir, name, err);
}

/* psd.csv: Welch PSD (Hann, 50 % overlap, one-sided) of the unweighted and weighted signal. */
static frStatus fr_mx_write_psd(frMxRun *r, frError *err) {
  size_t seg = fr_mx_psd_segment(r), nb = seg / 2 + 1;
  frMxSpec s = {nb, malloc(2 * (size_t)r->nch * nb * sizeof(double)), 2, r->ch};
  double *f = malloc(nb * sizeof *f);
  frStatus st = s.v && f ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "psd.csv: out of memory");
  frMxPsd q = {&s, seg, f};
  if (st == FR_OK) st = fr_mx_parallel(r, fr_mx_psd_task, &q, 0, err);
  static const char *const suf[2] = {"_psd", "_w_psd"};
  static const char *const un[2] = {"(%s)^2/Hz", "(%s)^2/Hz"};
  if (st == FR_OK)
    st = fr_mx_write_table(r, "psd.csv", "frequency[Hz]", f, nb, 2, suf, un, fr_mx_get_spec, &s,
                           err);
  /* the plotted curves alone for psd.png, a hidden file per curve (gnuplot reads a curve's
     file for it: two columns, not every curve's) */
  int ny = r->nch < FR_PLOT_MAX_SERIES ? r->nch : FR_PLOT_MAX_SERIES;
  for (int c = 0; st == FR_OK && r->args.plots && c < ny; c++) {
    char path[4200];
    const double *y[1] = {s.v + ((size_t)c * 2 + 1) * nb};
    if (fr_mx_psd_plot_path(r, c, path, err) != FR_OK ||
        fr_plot_envelope_write(path, f, 1, y, 1, 1, nb, nb, err) != FR_OK) {
      fr_mx_warn(r, "psd.png skipped: %s", err->msg);
      break;
    }
  }
  free(s.v);
  free(f);
  return st;
}

/* A plot's warnings, kept until the plots are done (a plot may be drawn in a thread of its
 * own) and then logged and listed in the fixed order of the plots. */
typedef struct frMxPlotWarn {
  int n;
  char msg[4][1100];
} frMxPlotWarn;

static void fr_mx_plot_warn(frMxPlotWarn *w, const char *fmt, const char *a) {
  if (w->n < 4) snprintf(w->msg[w->n++], sizeof w->msg[0], fmt, a);
}

/* The plots' panels: one per measurement point (its x, y and z channels together), one per
 * channel without an axis; panel[c] for channel c, the count returned. ylab[k] gets the
 * panel's y label, its point or channel and unit. */
static int fr_mx_panels(const frMxRun *r, int *panel, char (*ylab)[200], const char *what) {
  int np = 0;
  for (int c = 0; c < r->nch; c++) {
    const frMxChannel *ch = &r->ch[c];
    panel[c] = -1;
    for (int j = 0; j < c && ch->axis >= 0; j++)
      if (r->ch[j].axis >= 0 && !strcmp(r->ch[j].point, ch->point)) panel[c] = panel[j];
    if (panel[c] >= 0) continue;
    panel[c] = np;
    snprintf(ylab[np++], 200, what, ch->axis >= 0 ? ch->point : ch->name, ch->unit);
  }
  return np;
}

/* The channels that fit a plot of FR_PLOT_MAX_SERIES curves, per_channel curves each; a
 * warning names the rest. */
static int fr_mx_fit(const frMxRun *r, int per_channel, const char *png, frMxPlotWarn *wn) {
  int n = r->nch * per_channel <= FR_PLOT_MAX_SERIES ? r->nch : FR_PLOT_MAX_SERIES / per_channel;
  if (n < r->nch) {
    char msg[200];
    snprintf(msg, sizeof msg, "%s shows the first %d of %d channels (%d curves at most)", png, n,
             r->nch, FR_PLOT_MAX_SERIES);
    fr_mx_plot_warn(wn, "%s", msg);
  }
  return n;
}

/* weighted.png's curves: per channel its weighted signal (solid) and running RMS (dashed) in
 * its point's panel, a colour per axis; the panels' y labels. */
static void fr_mx_weighted_series(const frMxRun *r, int np, char (*env)[4200], int *panel,
                                  char (*ylab)[200], char (*lab)[256], frPlot *p) {
  fr_mx_panels(r, panel, ylab, "%s [%s]");
  for (int c = 0; c < np; c++) {
    const frMxChannel *ch = &r->ch[c];
    int k = panel[c];
    if (k + 1 > p->npanels) p->npanels = k + 1;
    snprintf(lab[2 * c], sizeof lab[0], "%s weighted (%s)", ch->name, fr_weighting_name(ch->w));
    snprintf(lab[2 * c + 1], sizeof lab[0], "%s running RMS", ch->name);
    p->panel_ylabel[k] = ylab[k];
    static const int axis_colour[3] = {6, 4, 7}; /* x blue, y orange, z red, as psd.png */
    int colour = ch->axis >= 0 ? axis_colour[ch->axis] : 1;
    p->series[p->nseries] = (frPlotSeries){env[c], 0, 1, lab[2 * c], 1, colour};
    p->panel[p->nseries++] = k;
    p->series[p->nseries] = (frPlotSeries){env[c], 0, 2, lab[2 * c + 1], 2, colour};
    p->panel[p->nseries++] = k;
  }
  p->height_px = p->npanels > 2 ? 260 * p->npanels : 800; /* 4160 px for 16 points */
  for (int k = 0; k + 1 < p->npanels; k++)
    p->panel_xlabel[k] = ""; /* the time axis named once, at the bottom */
}

/* weighted.png: weighted signal and running RMS per channel, each panel's curves from a min/max
 * envelope in a hidden file of its own (gnuplot reads a panel's file for each curve and its
 * range: three columns, not the whole table). A missing gnuplot is a warning, not a failure. */
typedef struct frMxPlotJob {
  frMxRun *r;
  frMxPlotWarn warn;
} frMxPlotJob;

static void *fr_mx_plot_weighted(void *arg) {
  frMxPlotJob *job = arg;
  frMxRun *r = job->r;
  frMxPlotWarn *wn = &job->warn;
  char wpng[4200];
  frError err;
  if (fr_path_join(wpng, sizeof wpng, r->outdir, "weighted.png", &err) != FR_OK) {
    fr_mx_plot_warn(wn, "plots skipped: %s", err.msg);
    return NULL;
  }
  int np = fr_mx_fit(r, 2, "weighted.png", wn);
  char(*env)[4200] = calloc((size_t)(np > 0 ? np : 1), sizeof *env);
  if (!env) {
    fr_mx_plot_warn(wn, "plots skipped: %s", "out of memory");
    return NULL;
  }
  int nenv = 0;
  for (; nenv < np; nenv++) {
    const double *y[2] = {r->ch[nenv].aw, r->ch[nenv].rlin};
    char name[64];
    snprintf(name, sizeof name, ".weighted_plot_%d.csv", nenv + 1);
    if (fr_path_join(env[nenv], sizeof env[nenv], r->outdir, name, &err) != FR_OK ||
        fr_plot_envelope_write(env[nenv], r->t.data + r->tcol, r->t.ncol, y, 1, 2, r->n,
                               FR_PLOT_ENVELOPE_BINS, &err) != FR_OK)
      break;
  }
  if (nenv == np) {
    char(*ylab)[200] = calloc((size_t)r->nch + 1, sizeof *ylab);
    char(*lab)[256] = calloc(FR_PLOT_MAX_SERIES, sizeof *lab);
    int *panel = calloc((size_t)r->nch + 1, sizeof *panel);
    frPlot p = {0};
    p.png = wpng;
    int axes = 0;
    for (int c = 0; c < r->nch; c++)
      axes |= r->ch[c].axis >= 0;
    p.title = axes ? "Weighted acceleration (solid) and running RMS, tau = 1 s (dashed, same "
                     "colour): x blue, y orange, z red"
                   : "Weighted acceleration (solid) and running RMS, tau = 1 s (dashed)";
    p.xlabel = "time [s]";
    p.ylabel = "";
    if (ylab && lab && panel) fr_mx_weighted_series(r, np, env, panel, ylab, lab, &p);
    if (!panel) free(lab), lab = NULL;
    free(panel);
    if (!ylab || !lab)
      fr_mx_plot_warn(wn, "plots skipped: %s", "out of memory");
    else if (fr_plot_png(&p, &err) != FR_OK)
      fr_mx_plot_warn(wn, "%s", err.msg);
    free(ylab);
    free(lab);
  } else {
    fr_mx_plot_warn(wn, "plots skipped: %s", err.msg);
  }
  for (int c = 0; c <= nenv && c < np; c++)
    remove(env[c]);
  free(env);
  return NULL;
}

/* psd.png: the weighted PSD of all channels (from the hidden .psd_plot_K.csv files of
 * fr_mx_write_psd). */
static void fr_mx_plot_psd(frMxRun *r, frMxPlotWarn *wn) {
  char ppng[4200];
  frError err;
  int ny = fr_mx_fit(r, 1, "psd.png", wn);
  char(*pcsv)[4200] = calloc((size_t)(ny > 0 ? ny : 1), sizeof *pcsv);
  int ok = pcsv && fr_path_join(ppng, sizeof ppng, r->outdir, "psd.png", &err) == FR_OK;
  for (int c = 0; ok && c < ny; c++)
    ok = fr_mx_psd_plot_path(r, c, pcsv[c], &err) == FR_OK;
  if (!ok) {
    fr_mx_plot_warn(wn, "plots skipped: %s", pcsv ? err.msg : "out of memory");
    free(pcsv);
    return;
  }
  char(*lab)[256] = calloc(FR_PLOT_MAX_SERIES, sizeof *lab);
  char(*ylab)[200] = calloc((size_t)r->nch + 1, sizeof *ylab);
  int *panel = calloc((size_t)r->nch + 1, sizeof *panel);
  if (!panel || !lab || !ylab) {
    fr_mx_plot_warn(wn, "plots skipped: %s", "out of memory");
    free(pcsv), free(lab), free(ylab), free(panel);
    return;
  }
  frPlot q = {0};
  q.png = ppng;
  char title[200];
  int axes = 0;
  for (int c = 0; c < r->nch; c++)
    axes |= r->ch[c].axis >= 0;
  snprintf(title, sizeof title,
           "Welch PSD of the weighted signals [(%s)^2/Hz] (Hann, 50 %% overlap)%s",
           r->nch ? r->ch[0].unit : "m/s^2",
           axes ? ": x blue dashed, y orange dotted, z red solid" : "");
  q.title = title;
  q.xlabel = "frequency [Hz]";
  q.ylabel = "PSD";
  q.logx = q.logy = 1;
  q.ydecades = 8; /* a numerically zero channel (1e-30) does not squash the others */
  fr_mx_panels(r, panel, ylab, "%s%.0s"); /* the point; the unit is in the title */
  for (int c = 0; c < ny; c++) {
    int k = panel[c], ax = r->ch[c].axis;
    if (k + 1 > q.npanels) q.npanels = k + 1;
    q.panel_ylabel[k] = ylab[k];
    snprintf(lab[c], sizeof lab[c], "%s (%s)", r->ch[c].name, fr_weighting_name(r->ch[c].w));
    static const int dash[3] = {2, 3, 1}, colour[3] = {6, 4, 7};
    q.series[q.nseries] =
        (frPlotSeries){pcsv[c], 0, 1, lab[c], ax >= 0 ? dash[ax] : 0, ax >= 0 ? colour[ax] : 0};
    q.panel[q.nseries++] = k;
  }
  free(panel);
  for (int k = 0; k + 1 < q.npanels; k++)
    q.panel_xlabel[k] = ""; /* the frequency axis named once, at the bottom */
  q.height_px = q.npanels > 2 ? 260 * q.npanels : 800;
  if (fr_plot_png(&q, &err) != FR_OK) fr_mx_plot_warn(wn, "%s", err.msg);
  free(lab), free(ylab);
  for (int c = 0; c < ny; c++)
    remove(pcsv[c]);
  free(pcsv);
}

/* The channels of point P on axes x, y, z (indices into r->ch), if all three are there. */
static int fr_mx_point_axes(const frMxRun *r, int first, int idx[3]) {
  idx[0] = idx[1] = idx[2] = -1;
  for (int c = 0; c < r->nch; c++)
    if (r->ch[c].axis >= 0 && !strcmp(r->ch[c].point, r->ch[first].point)) idx[r->ch[c].axis] = c;
  return idx[0] >= 0 && idx[1] >= 0 && idx[2] >= 0;
}

/* 1 if channel c is the first of its point to be listed (so each point is reported once). */
static int fr_mx_first_of_point(const frMxRun *r, int c) {
  if (r->ch[c].axis < 0) return 0;
  for (int j = 0; j < c; j++)
    if (r->ch[j].axis >= 0 && !strcmp(r->ch[j].point, r->ch[c].point)) return 0;
  return 1;
}

/* Total value a_v (ISO 2631-1 Eq. 9; default comfort k = 1, 1, 1 at the seat surface). */
static double fr_mx_total(const frMxRun *r, const int idx[3]) {
  double aw[3] = {r->ch[idx[0]].m.a_w, r->ch[idx[1]].m.a_w, r->ch[idx[2]].m.a_w};
  return fr_total_value(aw, r->args.k);
}

static json_t *fr_mx_channel_json(const frMxRun *r, const frMxChannel *c) {
  const frChannelMetrics *m = &c->m;
  json_t *o = json_object();
  json_object_set_new(o, "a_w", json_real(m->a_w));
  json_object_set_new(o, "vdv", json_real(m->vdv));
  json_object_set_new(o, "mtvv", json_real(m->mtvv));
  json_object_set_new(o, "mtvv_exp", json_real(m->mtvv_exp));
  json_object_set_new(o, "crest_factor", json_real(m->crest_factor));
  json_object_set_new(o, "rmsi_peak", json_real(m->rmsi_peak));
  json_object_set_new(o, "rmsi_mean", json_real(m->rmsi_mean));
  json_object_set_new(o, "peak", json_real(m->peak));
  json_object_set_new(o, "comfort", json_string(m->comfort));
  json_object_set_new(o, "weighting", json_string(fr_weighting_name(c->w)));
  json_object_set_new(o, "unit", json_string(c->unit));
  json_object_set_new(o, "mean", json_real(c->mean));
  if (c->w == FR_W_F) /* motion sickness dose value, ISO 2631-1 Annex D: a_w sqrt(T) */
    json_object_set_new(o, "msdv", json_real(m->a_w * sqrt((double)(r->i1 - r->i0) / r->fs)));
  return o;
}

/* summary.json: settings, per-channel metrics, total values, versions, warnings. */
static frStatus fr_mx_write_summary(frMxRun *r, frError *err) {
  json_t *root = json_object(), *chans = json_object(), *tot = json_object();
  char libs[512], path[4200];
  fr_library_versions(libs, sizeof libs);
  json_object_set_new(root, "program", json_string("flexride metrics"));
  json_object_set_new(root, "version", json_string(fr_version()));
  json_object_set_new(root, "libraries", json_string(libs));
  json_object_set_new(root, "input", json_string(r->args.csv));
  json_object_set_new(root, "fs_hz", json_real(r->fs));
  json_object_set_new(root, "samples", json_integer((json_int_t)r->n));
  json_object_set_new(root, "duration_s", json_real((double)r->n / r->fs));
  json_object_set_new(root, "start_s", json_real(r->t0 + (double)r->i0 / r->fs));
  json_object_set_new(root, "end_s", json_real(r->t0 + (double)(r->i1 - 1) / r->fs));
  json_object_set_new(root, "evaluated_samples", json_integer((json_int_t)(r->i1 - r->i0)));
  json_object_set_new(root, "rmsi_window_s", json_real(r->args.rmsi_s));
  json_object_set_new(root, "running_rms_tau_s", json_real(FR_MX_TAU_S));
  json_object_set_new(root, "mean_removed", json_boolean(r->args.remove_mean));
  json_object_set_new(root, "psd_segment_s", json_real((double)fr_mx_psd_segment(r) / r->fs));
  json_object_set_new(root, "k_factors",
                      json_pack("[f,f,f]", r->args.k[0], r->args.k[1], r->args.k[2]));
  json_object_set_new(root, "plots", json_boolean(r->args.plots));
  json_object_set_new(root, "weighted_csv", json_boolean(r->args.weighted));
  for (int c = 0; c < r->nch; c++)
    json_object_set_new(chans, r->ch[c].name, fr_mx_channel_json(r, &r->ch[c]));
  for (int c = 0; c < r->nch; c++) {
    int idx[3];
    if (!fr_mx_first_of_point(r, c) || !fr_mx_point_axes(r, c, idx)) continue;
    json_t *o = json_object();
    double av = fr_mx_total(r, idx);
    json_object_set_new(o, "a_v", json_real(av));
    json_object_set_new(o, "k", json_pack("[f,f,f]", r->args.k[0], r->args.k[1], r->args.k[2]));
    json_object_set_new(o, "comfort", json_string(fr_comfort_band(av)));
    json_object_set_new(
        o, "channels",
        json_pack("[s,s,s]", r->ch[idx[0]].name, r->ch[idx[1]].name, r->ch[idx[2]].name));
    json_object_set_new(tot, r->ch[c].point, o);
  }
  json_object_set_new(root, "channels", chans);
  json_object_set_new(root, "total", tot);
  json_object_set_new(root, "warnings", json_incref(r->warnings));
  frStatus st = fr_path_join(path, sizeof path, r->outdir, "summary.json", err);
  if (st == FR_OK) st = fr_json_write(path, root, err);
  json_decref(root);
  return st;
}

void fr_mx_print(const frMxRun *r) {
  printf("%s: %zu samples at %.6g Hz (%.6g s)", r->args.csv, r->n, r->fs, (double)r->n / r->fs);
  if (r->i1 - r->i0 != r->n)
    printf(", evaluated %.6g .. %.6g s", r->t0 + (double)r->i0 / r->fs,
           r->t0 + (double)(r->i1 - 1) / r->fs);
  putchar('\n');
  printf("%-20s %-5s %10s %10s %10s %10s %8s %10s %10s  %s\n", "channel", "W", "a_w", "VDV", "MTVV",
         "MTVV_exp", "crest", "RMSI_peak", "RMSI_mean", "comfort (a_w)");
  printf("%-20s %-5s %10s %10s %10s %10s %8s %10s %10s\n", "", "", "[m/s^2]", "[m/s^1.75]",
         "[m/s^2]", "[m/s^2]", "[-]", "[m/s^2]", "[m/s^2]");
  for (int c = 0; c < r->nch; c++) {
    const frChannelMetrics *m = &r->ch[c].m;
    printf("%-20s %-5s %10.5g %10.5g %10.5g %10.5g %8.4g %10.5g %10.5g  %s\n", r->ch[c].name,
           fr_weighting_name(r->ch[c].w), m->a_w, m->vdv, m->mtvv, m->mtvv_exp, m->crest_factor,
           m->rmsi_peak, m->rmsi_mean, m->comfort);
  }
  for (int c = 0; c < r->nch; c++) {
    int idx[3];
    if (!fr_mx_first_of_point(r, c) || !fr_mx_point_axes(r, c, idx)) continue;
    double av = fr_mx_total(r, idx);
    printf("total value %s (k = %g, %g, %g): a_v = %.5g %s  %s\n", r->ch[c].point, r->args.k[0],
           r->args.k[1], r->args.k[2], av, r->ch[idx[2]].unit, fr_comfort_band(av));
  }
  printf("units: a_w, MTVV, RMSI in the channel unit (m/s^2); VDV in m/s^1.75\n");
}

/* The files; weighted.png is drawn in a thread of its own while spectrum.csv and psd.csv are
 * written (gnuplot is a process of its own: the plot and the files share the cores). */
frStatus fr_mx_write(frMxRun *r, frError *err) {
  frStatus st = r->args.weighted ? fr_mx_write_weighted(r, err) : FR_OK;
  frMxPlotJob wjob = {r, {0}};
  frMxPlotWarn pwarn = {0};
  pthread_t th;
  int plots = st == FR_OK && r->args.plots, threaded = 0;
  if (plots) threaded = pthread_create(&th, NULL, fr_mx_plot_weighted, &wjob) == 0;
  if (plots && !threaded) fr_mx_plot_weighted(&wjob);
  if (st == FR_OK) st = fr_mx_write_spectrum(r, err);
  if (st == FR_OK) st = fr_mx_write_psd(r, err);
  if (st == FR_OK && plots) fr_mx_plot_psd(r, &pwarn);
  if (threaded) pthread_join(th, NULL);
  for (int i = 0; st == FR_OK && i < wjob.warn.n; i++)
    fr_mx_warn(r, "%s", wjob.warn.msg[i]);
  for (int i = 0; st == FR_OK && i < pwarn.n; i++)
    fr_mx_warn(r, "%s", pwarn.msg[i]);
  if (st == FR_OK) st = fr_mx_write_summary(r, err);
  return st;
}
