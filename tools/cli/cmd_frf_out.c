/* flexride frf, the output stage: the modal and direct FRFs, frf.csv, the log-magnitude PNG,
 * the error against the direct solve, and the convergence table (free modes against
 * Craig-Bampton at the input point: the static-correction effect). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd_frf.h"
#include "flexbody/fb_math.h"
#include "flexbody/modes.h"
#include "flexride/output.h"

static const char *const fr_dirs[6] = {"x", "y", "z", "rx", "ry", "rz"};

static double fr_mag(double re, double im) { return hypot(re, im); }

static double fr_rel(const double *re, const double *im, const double *dr, const double *di,
                     size_t i) {
  double d = fr_mag(dr[i], di[i]);
  return d > 0 ? fr_mag(re[i] - dr[i], im[i] - di[i]) / d : 0.0;
}

/* frf.csv: freq_hz, per pair mag, phase, re, im (and direct mag, relative error). */
static frStatus fr_frf_csv(const frFrfCli *r, const double *re, const double *im, const double *dr,
                           const double *di, frError *err) {
  size_t per = dr ? 6 : 4, nc = 1 + per * r->npair;
  char(*names)[96] = calloc(nc, sizeof *names);
  const char **np = calloc(nc, sizeof *np);
  double *data = malloc(r->nf * nc * sizeof *data);
  frStatus st = FR_OK;
  if (!names || !np || !data) st = fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
  for (size_t c = 0; st == FR_OK && c < nc; c++)
    np[c] = names[c];
  if (st == FR_OK) {
    snprintf(names[0], sizeof names[0], "frequency[Hz]");
    static const char *const what[6] = {"mag[(m/s^2)/N]",        "phase[deg]",
                                        "re[(m/s^2)/N]",         "im[(m/s^2)/N]",
                                        "direct_mag[(m/s^2)/N]", "direct_err[-]"};
    for (size_t p = 0; p < r->npair; p++)
      for (size_t q = 0; q < per; q++)
        snprintf(names[1 + per * p + q], sizeof names[0], "in%d%s_out%d%s_%s", r->in[p].node,
                 fr_dirs[r->in[p].dof], r->out[p].node, fr_dirs[r->out[p].dof], what[q]);
    for (size_t k = 0; k < r->nf; k++) {
      double *row = &data[k * nc];
      row[0] = r->f[k];
      for (size_t p = 0; p < r->npair; p++) {
        size_t i = k * r->npair + p;
        double *c = &row[1 + per * p];
        c[0] = fr_mag(re[i], im[i]);
        c[1] = atan2(im[i], re[i]) * 180.0 / FB_PI;
        c[2] = re[i], c[3] = im[i];
        if (dr) c[4] = fr_mag(dr[i], di[i]), c[5] = fr_rel(re, im, dr, di, i);
      }
    }
    char path[4096];
    st = fr_path_join(path, sizeof path, r->outdir, "frf.csv", err);
    if (st == FR_OK) st = fr_csv_write(path, np, nc, data, r->nf, err);
  }
  free(names), free(np), free(data);
  return st;
}

static void fr_frf_png(const frFrfCli *r, int direct) {
  char csv[4096], png[4096], title[256];
  frError e;
  if (fr_path_join(csv, sizeof csv, r->outdir, "frf.csv", &e) ||
      fr_path_join(png, sizeof png, r->outdir, "frf.png", &e))
    return;
  frPlot p;
  memset(&p, 0, sizeof p);
  snprintf(title, sizeof title, "Inertance of %s (%s modes%s)", r->body.path,
           r->cb ? "Craig-Bampton" : "free-free", direct ? " and the direct FE solve" : "");
  p.png = png, p.title = title, p.xlabel = "frequency [Hz]", p.ylabel = "inertance [(m/s^2)/N]";
  p.logy = 1;
  char labels[FR_PLOT_MAX_SERIES][64], ylab[FR_PLOT_MAX_SERIES][64];
  size_t per = direct ? 6 : 4;
  /* one panel per input when an input drives several outputs (the TPI views) */
  int pin[FR_PLOT_MAX_SERIES], npin = 0, panel_of[FR_PLOT_MAX_SERIES];
  for (size_t q = 0; q < r->npair && q < FR_PLOT_MAX_SERIES; q++) {
    int k = 0;
    while (k < npin && !(r->in[pin[k]].node == r->in[q].node && r->in[pin[k]].dof == r->in[q].dof))
      k++;
    if (k == npin) pin[npin++] = (int)q;
    panel_of[q] = k;
  }
  int panels = npin > 1 && (size_t)npin < r->npair;
  int with_direct = direct && r->npair <= FR_PLOT_MAX_SERIES / 2;
  if (panels) {
    p.npanels = npin;
    p.height_px = 260 * npin + 80;
    for (int k = 0; k < npin; k++) {
      snprintf(ylab[k], sizeof ylab[0], "from %d%s [(m/s^2)/N]", r->in[pin[k]].node,
               fr_dirs[r->in[pin[k]].dof]);
      p.panel_ylabel[k] = ylab[k];
    }
  }
  for (size_t q = 0; q < r->npair && p.nseries < FR_PLOT_MAX_SERIES; q++) {
    for (int d = 0; d < 1 + with_direct && p.nseries < FR_PLOT_MAX_SERIES; d++) {
      snprintf(labels[p.nseries], sizeof labels[0], "%d%s -> %d%s %s", r->in[q].node,
               fr_dirs[r->in[q].dof], r->out[q].node, fr_dirs[r->out[q].dof],
               d ? "direct" : "modal");
      p.series[p.nseries] =
          (frPlotSeries){csv, 0, (int)(1 + per * q + (d ? 4 : 0)), labels[p.nseries], 0, 0};
      p.panel[p.nseries] = panels ? panel_of[q] : 0;
      p.nseries++;
    }
  }
  if (fr_plot_png(&p, &e) != FR_OK) fr_log(FR_LOG_WARNING, "frf: no plot: %s", e.msg);
}

/* Median and max relative error of pair 0 up to f_lim. */
static void fr_frf_err_stats(const frFrfCli *r, const double *re, const double *im,
                             const double *dr, const double *di, double f_lim, double *med,
                             double *mx) {
  double *e = malloc((r->nf + 1) * sizeof *e);
  size_t n = 0;
  *med = *mx = NAN;
  if (!e) return;
  for (size_t k = 0; k < r->nf; k++)
    if (r->f[k] <= f_lim) e[n++] = fr_rel(re, im, dr, di, k * r->npair);
  for (size_t i = 1; i < n; i++) /* insertion sort: small n */
    for (size_t j = i; j > 0 && e[j] < e[j - 1]; j--) {
      double t = e[j];
      e[j] = e[j - 1], e[j - 1] = t;
    }
  if (n) *med = e[n / 2], *mx = e[n - 1];
  free(e);
}

/* Free modes alone, free modes with residual modes and Craig-Bampton for several N, input
 * point of pair 0. */
static frStatus fr_frf_convergence(const frFrfCli *r, const frCli *cli, const fbFeModel *fe,
                                   const double *dr, const double *di, frError *err) {
  enum { NROW = 11 };
  static const int basis[NROW] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2};
  static const size_t nparam[NROW] = {10, 20, 40, 80, 10, 20, 40, 80, 10, 20, 40};
  double rows[NROW][7];
  double *re = malloc(r->nf * r->npair * sizeof *re), *im = malloc(r->nf * r->npair * sizeof *im);
  frFrfCli *q = malloc(sizeof *q);
  if (!re || !im || !q) {
    free(re), free(im), free(q);
    return fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
  }
  frStatus st = FR_OK;
  for (int b = 0; b < NROW && st == FR_OK; b++) {
    int cb = basis[b] == 2;
    *q = *r;
    q->residual = basis[b] == 1 ? 2 : 0, q->cb = cb;
    fbModal *m = NULL;
    st = fr_frf_modal_model(q, fe, cb, nparam[b], &m, err);
    if (st == FR_OK) st = fr_frf_eval(q, m, NULL, re, im, err);
    if (st == FR_OK) {
      double ftop = m->freq_hz[m->nrigid + m->nmode - m->nresidual - 1];
      rows[b][0] = basis[b], rows[b][1] = (double)nparam[b];
      rows[b][2] = (double)(m->nmode - m->nresidual), rows[b][3] = ftop;
      fr_frf_err_stats(r, re, im, dr, di, r->f1, &rows[b][4], &rows[b][5]);
      double med07;
      fr_frf_err_stats(r, re, im, dr, di, 0.7 * ftop, &med07, &rows[b][6]);
    }
    fb_modal_free(m);
  }
  free(re), free(im), free(q);
  if (st != FR_OK) return st;
  char path[4096];
  static const char *const names[7] = {
      "basis",         "n_param[-]", "n_elastic[-]",     "f_top[Hz]",
      "median_err[-]", "max_err[-]", "max_err_07ftop[-]"};
  st = fr_path_join(path, sizeof path, r->outdir, "convergence.csv", err);
  if (st == FR_OK) st = fr_csv_write(path, names, 7, &rows[0][0], NROW, err);
  if (st != FR_OK || cli->quiet) return st;
  printf("\ninput point %d%s, %g-%g Hz: modal FRF against the direct FE solve\n", r->in[0].node,
         fr_dirs[r->in[0].dof], r->f0, r->f1);
  printf("%-34s %8s %10s %12s %12s %16s\n", "basis", "elastic", "f_top", "median_err", "max_err",
         "max_err<0.7ftop");
  printf("%-34s %8s %10s %12s %12s %16s\n", "", "[-]", "[Hz]", "[%]", "[%]", "[%]");
  static const char *const fmt[3] = {"free modes, %.0f", "free + residual modes, %.0f",
                                     "Craig-Bampton, %.0f fixed"};
  for (int b = 0; b < NROW; b++) {
    char name[64];
    snprintf(name, sizeof name, fmt[basis[b]], rows[b][1]);
    printf("%-34s %8.0f %10.1f %11.2f%% %11.2f%% %15.2f%%\n", name, rows[b][2], rows[b][3],
           100 * rows[b][4], 100 * rows[b][5], 100 * rows[b][6]);
  }
  printf("(residual modes and Craig-Bampton's constraint modes carry the static flexibility "
         "that truncated free modes lose.)\n");
  return FR_OK;
}

static void fr_frf_print(const frFrfCli *r, const fbModal *m, const double *re, const double *im,
                         const double *dr, const double *di) {
  double ftop = m->freq_hz[m->nrigid + m->nmode - m->nresidual - 1];
  printf("%s modes: %zu elastic, highest %.1f Hz", r->cb ? "Craig-Bampton" : "free-free",
         m->nmode - m->nresidual, ftop);
  if (m->nresidual)
    printf(", and %zu residual modes %.0f-%.0f Hz", m->nresidual,
           m->freq_hz[m->nrigid + m->nmode - m->nresidual], m->freq_hz[m->nrigid + m->nmode - 1]);
  printf("; %zu frequencies %g-%g Hz\n", r->nf, r->f0, r->f1);
  printf("%-22s %14s %10s", "pair", "peak", "at");
  if (dr) printf(" %16s %14s", "max_err<0.7ftop", "median_err");
  printf("\n%-22s %14s %10s", "", "[(m/s^2)/N]", "[Hz]");
  if (dr) printf(" %16s %14s", "[%]", "[%]");
  printf("\n");
  for (size_t p = 0; p < r->npair; p++) {
    double pk = 0, fpk = 0, mx = 0;
    double *e = malloc((r->nf + 1) * sizeof *e);
    size_t ne = 0;
    for (size_t k = 0; k < r->nf; k++) {
      size_t i = k * r->npair + p;
      double a = fr_mag(re[i], im[i]);
      if (a > pk) pk = a, fpk = r->f[k];
      if (dr && e && r->f[k] <= 0.7 * ftop) {
        e[ne] = fr_rel(re, im, dr, di, i);
        mx = fmax(mx, e[ne++]);
      }
    }
    char name[64];
    snprintf(name, sizeof name, "%d%s -> %d%s", r->in[p].node, fr_dirs[r->in[p].dof],
             r->out[p].node, fr_dirs[r->out[p].dof]);
    printf("%-22s %14.4e %10.1f", name, pk, fpk);
    if (dr && e) {
      for (size_t i = 1; i < ne; i++)
        for (size_t j = i; j > 0 && e[j] < e[j - 1]; j--) {
          double t = e[j];
          e[j] = e[j - 1], e[j - 1] = t;
        }
      printf(" %15.2f%% %13.2f%%", 100 * mx, ne ? 100 * e[ne / 2] : 0.0);
    }
    free(e);
    printf("\n");
  }
}

frStatus fr_frf_run(const frFrfCli *r, const frCli *cli, const fbFeModel *fe, frError *err) {
  size_t nv = r->nf * r->npair;
  double *re = malloc(nv * sizeof *re), *im = malloc(nv * sizeof *im);
  double *dr = NULL, *di = NULL;
  fbModal *m = NULL;
  fbFrfDirect d;
  memset(&d, 0, sizeof d);
  frProgress pg;
  fr_progress_start(&pg, cli, "frf");
  frStatus st = (re && im) ? FR_OK : fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
  if (st == FR_OK) st = fr_frf_modal_model(r, fe, r->cb, r->nmodes, &m, err);
  if (st == FR_OK) st = fr_frf_eval(r, m, NULL, re, im, err);
  fr_progress_update(&pg, 0.2);
  if (st == FR_OK && (r->direct || r->convergence)) {
    fbError fe_err;
    dr = malloc(nv * sizeof *dr), di = malloc(nv * sizeof *di);
    if (!dr || !di)
      st = fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
    else if (fb_frf_direct_init(fe, &d, &fe_err) != FB_OK)
      st = fr_error_from_fb(err, &fe_err);
    if (st == FR_OK) st = fr_frf_eval(r, NULL, &d, dr, di, err);
  }
  fr_progress_update(&pg, 0.7);
  if (st == FR_OK) st = fr_frf_csv(r, re, im, r->direct ? dr : NULL, di, err);
  fr_progress_end(&pg);
  if (st == FR_OK) fr_frf_png(r, r->direct);
  if (st == FR_OK && !cli->quiet) fr_frf_print(r, m, re, im, r->direct ? dr : NULL, di);
  if (st == FR_OK && r->convergence) st = fr_frf_convergence(r, cli, fe, dr, di, err);
  fb_frf_direct_free(&d);
  fb_modal_free(m);
  free(re), free(im), free(dr), free(di);
  return st;
}
