/* The merge's figures: for a factorial or a Latin hypercube the main effects (per factor, the
 * mean of each output over the finished cases at each of its levels; a hypercube's range cut
 * into five equal bins), effects.csv and one PNG per factor with a panel per output; for
 * listed cases a bar chart of each output per case (cases.png); for flexible cases the
 * mounts' input point inertance per case (ipi.csv, ipi.png). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/output.h"
#include "study_internal.h"

#define FR_PLOT_OUTPUTS 8 /* panels of a figure */

/* The level of case i for factor f (an index), and the number of levels. */
static size_t fr_level(const frStudy *s, size_t f, size_t i, size_t *nlevel) {
  const frStudyFactor *x = &s->factor[f];
  double v = s->cases[i].value[f];
  if (s->design != 1 && x->nvalue) {
    *nlevel = x->nvalue;
    for (size_t k = 0; k < x->nvalue; k++)
      if (x->value[k] == v) return k;
    return 0;
  }
  *nlevel = 5;
  size_t b = x->hi > x->lo ? (size_t)(5.0 * (v - x->lo) / (x->hi - x->lo)) : 0;
  return b > 4 ? 4 : b;
}

static double fr_level_x(const frStudy *s, size_t f, size_t k) {
  const frStudyFactor *x = &s->factor[f];
  if (s->design != 1 && x->nvalue) return x->value[k];
  return x->lo + (x->hi - x->lo) * (0.1 + 0.2 * (double)k);
}

static frStatus fr_plot_file(const frPlot *p, frError *err) {
  frError pe;
  if (fr_plot_png(p, &pe) != FR_OK) fr_log(FR_LOG_WARNING, "sweep-merge: plot: %s", pe.msg);
  (void)err;
  return FR_OK;
}

/* A plot's data file closed: 1, or 0 where a write failed (a full disk): the file removed and
 * the plot skipped with a warning naming the file and the reason. */
static int fr_plot_data_close(FILE *fp, const char *csv) {
  int bad = ferror(fp), e = errno;
  if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
  if (!bad) return 1;
  fr_log(FR_LOG_WARNING, "sweep-merge: plot skipped: %s: write failed: %s", csv, strerror(e));
  unlink(csv);
  return 0;
}

/* The y label of output k's panel: its metric (the path's last component) and unit. */
static void fr_out_ylabel(const frStudy *s, size_t k, char buf[160]) {
  const char *last = strrchr(s->out[k], '.'), *u = fr_study_output_unit(s->out[k]);
  snprintf(buf, 160, u ? "%s [%s]" : "%s", last ? last + 1 : s->out[k], u);
}

/* The header of the outputs' columns after the first columns `first`. */
static void fr_effect_head(const frStudy *s, FILE *fp, const char *first) {
  fputs(first, fp);
  for (size_t k = 0; k < s->nout; k++)
    fputc(',', fp), fr_study_out_head(fp, s->out[k]);
  fputs(",cases\n", fp);
}

/* Factor fa's rows: per level (prefixed by the factor's name with named) its value, the mean of
 * each output over the finished cases there, and their number. */
static void fr_effect_rows(const frStudy *s, const frMergeRow *rows, size_t fa, FILE *fp,
                           int named) {
  char num[FR_FMT_G17_MAX];
  size_t nl = 0;
  (void)fr_level(s, fa, 0, &nl);
  for (size_t l = 0; l < nl; l++) {
    double sum[FR_STUDY_MAX_OUTPUTS] = {0};
    size_t n = 0, lv;
    for (size_t i = 0; i < s->ncase; i++) {
      if (strcmp(rows[i].status, "ok") || fr_level(s, fa, i, &lv) != l) continue;
      for (size_t k = 0; k < s->nout; k++)
        sum[k] += rows[i].out[k];
      n++;
    }
    if (named) fprintf(fp, "%s,", s->factor[fa].name);
    fr_fmt_g17(fr_level_x(s, fa, l), num);
    fputs(num, fp);
    for (size_t k = 0; k < s->nout; k++) {
      fputc(',', fp);
      if (n) fr_fmt_g17(sum[k] / (double)n, num), fputs(num, fp);
    }
    fprintf(fp, ",%zu\n", n);
  }
}

/* Main effects: effects.csv (factor, level, mean of each output, cases) and a PNG a factor. */
static frStatus fr_effects(const frStudy *s, const frMergeRow *rows, const char *dir,
                           frError *err) {
  char path[4200];
  frStatus st = fr_path_join(path, sizeof path, dir, "effects.csv", err);
  frOutFile f;
  if (st == FR_OK) st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  fr_effect_head(s, f.fp, "factor,level");
  for (size_t fa = 0; fa < s->nfactor; fa++)
    fr_effect_rows(s, rows, fa, f.fp, 1);
  if ((st = fr_outfile_commit(&f, err))) return st;
  size_t no = s->nout;
  /* a PNG a factor, from a CSV of its rows */
  for (size_t fa = 0; fa < s->nfactor; fa++) {
    char csv[4200], png[4200], title[256];
    const char *name = s->factor[fa].name;
    if ((st = fr_path_join_name(csv, sizeof csv, dir, ".effect_", name, ".csv", err))) return st;
    if ((st = fr_path_join_name(png, sizeof png, dir, "effect_", name, ".png", err))) return st;
    FILE *out = fopen(csv, "w");
    if (!out) continue;
    fr_effect_head(s, out, "level");
    fr_effect_rows(s, rows, fa, out, 0);
    if (!fr_plot_data_close(out, csv)) continue;
    size_t nrow = 0;
    (void)fr_level(s, fa, 0, &nrow);
    snprintf(title, sizeof title, "study %s: main effect of %s (mean over the cases)", s->name,
             s->factor[fa].name);
    frPlot p = {0};
    p.png = png, p.title = title, p.xlabel = s->factor[fa].name, p.ylabel = "", p.points = 1;
    size_t np = no < FR_PLOT_OUTPUTS ? no : FR_PLOT_OUTPUTS;
    p.npanels = (int)np, p.nseries = np, p.width_px = 1000, p.height_px = 250 + 200 * (int)np;
    char ylab[FR_PLOT_OUTPUTS][160];
    for (size_t k = 0; k < np; k++) {
      p.series[k] = (frPlotSeries){csv, 0, 1 + (int)k, s->out[k], 0, 0};
      p.panel[k] = (int)k;
      fr_out_ylabel(s, k, ylab[k]);
      p.panel_ylabel[k] = ylab[k];
      p.panel_xlabel[k] = k + 1 < np ? "" : p.xlabel;
    }
    if (nrow >= 2) fr_plot_file(&p, err);
    unlink(csv);
  }
  return FR_OK;
}

/* Listed cases: each output per case as bars (cases.png), x the case's row in sweep.csv. */
static frStatus fr_cases_plot(const frStudy *s, const frMergeRow *rows, const char *dir,
                              frError *err) {
  char csv[4200], png[4200], title[256];
  frStatus st = fr_path_join(csv, sizeof csv, dir, ".cases_plot.csv", err);
  if (st == FR_OK) st = fr_path_join(png, sizeof png, dir, "cases.png", err);
  if (st != FR_OK) return st;
  FILE *out = fopen(csv, "w");
  if (!out) return FR_OK;
  fputs("case", out);
  for (size_t k = 0; k < s->nout; k++)
    fprintf(out, ",%s", s->out[k]);
  fputc('\n', out);
  for (size_t i = 0; i < s->ncase; i++) {
    fprintf(out, "%zu", i + 1);
    for (size_t k = 0; k < s->nout; k++)
      fprintf(out, ",%.17g", strcmp(rows[i].status, "ok") ? NAN : rows[i].out[k]);
    fputc('\n', out);
  }
  if (!fr_plot_data_close(out, csv)) return FR_OK;
  const char **names = calloc(s->ncase + 1, sizeof *names);
  for (size_t i = 0; names && i < s->ncase; i++)
    names[i] = s->cases[i].name;
  const char *xl = "case (its row in sweep.csv)";
  snprintf(title, sizeof title, "study %s: outputs per case", s->name);
  frPlot p = {0};
  size_t np = s->nout < FR_PLOT_OUTPUTS ? s->nout : FR_PLOT_OUTPUTS;
  /* points on an axis spanning the values, not bars from 0: a 2 % difference stays visible */
  p.png = png, p.title = title, p.xlabel = xl, p.ylabel = "", p.points = 1;
  p.npanels = (int)np, p.nseries = np, p.width_px = 1200, p.height_px = 250 + 200 * (int)np;
  p.xmin = 0.5, p.xmax = (double)s->ncase + 0.5;
  char ylab[FR_PLOT_OUTPUTS][160];
  for (size_t k = 0; k < np; k++) {
    p.series[k] = (frPlotSeries){csv, 0, 1 + (int)k, s->out[k], 0, 0};
    p.panel[k] = (int)k;
    fr_out_ylabel(s, k, ylab[k]);
    p.panel_ylabel[k] = ylab[k];
    p.panel_xlabel[k] = k + 1 < np ? "" : xl; /* the cases named once, at the bottom */
  }
  p.xtic_label = names, p.nxtic = names ? s->ncase : 0;
  fr_plot_file(&p, err);
  free(names);
  unlink(csv);
  return FR_OK;
}

frStatus fr_study_ipi(const frStudy *s, const char *dir, frError *err);

frStatus fr_study_plots(const frStudy *s, const frMergeRow *rows, const char *dir, frError *err) {
  frStatus st = s->design == 2 ? fr_cases_plot(s, rows, dir, err) : fr_effects(s, rows, dir, err);
  return st == FR_OK ? fr_study_ipi(s, dir, err) : st;
}

/* The mounts' input point inertance per case, where the cases are flexible runs (their
 * summary.json body.ipi_z_m_s2_per_N): ipi.csv (frequency, then per case the four mounts)
 * and ipi.png, a panel per mount with a curve per case. */
#define FR_IPI_CASES 11 /* curves a panel: 4 x 11 < FR_PLOT_MAX_SERIES */
frStatus fr_study_ipi(const frStudy *s, const char *dir, frError *err) {
  json_t *ipi[FR_IPI_CASES];
  size_t which[FR_IPI_CASES], n = 0, nf = 0;
  for (size_t i = 0; i < s->ncase && n < FR_IPI_CASES; i++) {
    char path[4200];
    json_t *j = fr_study_case_path(s, i, dir, "/summary.json", path, sizeof path, NULL) == FR_OK
                    ? json_load_file(path, 0, NULL)
                    : NULL;
    json_t *x = json_object_get(json_object_get(j, "body"), "ipi_z_m_s2_per_N");
    size_t m = json_array_size(json_object_get(x, "freq_hz"));
    if (x && m && (nf == 0 || m == nf)) {
      ipi[n] = json_incref(x), which[n++] = i, nf = m;
    }
    json_decref(j);
  }
  if (n == 0) return FR_OK;
  static const char *const mounts[4] = {"FL", "FR", "RL", "RR"};
  char csv[4200], png[4200], title[256];
  frStatus st = fr_path_join(csv, sizeof csv, dir, "ipi.csv", err);
  if (st == FR_OK) st = fr_path_join(png, sizeof png, dir, "ipi.png", err);
  frOutFile f;
  if (st == FR_OK) st = fr_outfile_open(&f, csv, err);
  if (st == FR_OK) {
    fputs("frequency[Hz]", f.fp);
    for (size_t c = 0; c < n; c++)
      for (int m = 0; m < 4; m++)
        fprintf(f.fp, ",%s_%s[(m/s^2)/N]", s->cases[which[c]].name, mounts[m]);
    fputc('\n', f.fp);
    char num[FR_FMT_G17_MAX];
    for (size_t k = 0; k < nf; k++) {
      fr_fmt_g17(json_number_value(json_array_get(json_object_get(ipi[0], "freq_hz"), k)), num);
      fputs(num, f.fp);
      for (size_t c = 0; c < n; c++)
        for (int m = 0; m < 4; m++) {
          fr_fmt_g17(json_number_value(json_array_get(json_object_get(ipi[c], mounts[m]), k)), num);
          fprintf(f.fp, ",%s", num);
        }
      fputc('\n', f.fp);
    }
    st = fr_outfile_commit(&f, err);
  }
  for (size_t c = 0; c < n; c++)
    json_decref(ipi[c]);
  if (st != FR_OK) return st;
  snprintf(title, sizeof title, "study %s: input point inertance at the strut mounts (z)", s->name);
  frPlot p = {0};
  p.png = png, p.title = title, p.xlabel = "frequency [Hz]", p.ylabel = "|IPI| [(m/s^2)/N]";
  p.logy = 1, p.npanels = 4, p.width_px = 1200, p.height_px = 1300;
  char ylab[4][64];
  for (int m = 0; m < 4; m++)
    snprintf(ylab[m], sizeof ylab[m], "%s mount |H| [(m/s^2)/N]", mounts[m]);
  for (int m = 0; m < 4; m++) {
    p.panel_ylabel[m] = ylab[m];
    p.panel_xlabel[m] = m < 3 ? "" : p.xlabel;
    for (size_t c = 0; c < n; c++) {
      size_t k = p.nseries++;
      p.series[k] = (frPlotSeries){csv, 0, 1 + (int)(4 * c) + m, s->cases[which[c]].name, 0, 0};
      p.panel[k] = m;
    }
  }
  fr_plot_file(&p, err);
  return FR_OK;
}
