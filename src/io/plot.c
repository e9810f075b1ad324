/* PNG plots through gnuplot: a script written to a temporary file, gnuplot run on it with its
 * output to a temporary PNG that is checked and renamed into place. One panel, or stacked
 * panels (multiplot). No font is named, so the plot renders wherever gnuplot does. Part of
 * flexride_app (the library spawns no program): fr_app_host's plot. */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "flexride/output.h"

extern char **environ;

/* s as a gnuplot single-quoted string (a quote is doubled). */
static void fr_gp_str(FILE *fp, const char *s) {
  fputc('\'', fp);
  for (; s && *s; s++) {
    if (*s == '\'') fputc('\'', fp);
    if (*s != '\n') fputc(*s, fp);
  }
  fputc('\'', fp);
}

/* The plot commands of one panel (series with panel index `panel`, or all if panel < 0). */
static void fr_gp_panel(FILE *fp, const frPlot *p, int panel) {
  int first = 1, k = 0;
  for (size_t i = 0; i < p->nseries; i++) {
    if (panel >= 0 && p->panel[i] != panel) continue;
    const frPlotSeries *s = &p->series[i];
    fputs(first ? "plot " : ", \\\n     ", fp);
    fr_gp_str(fp, s->csv);
    fprintf(fp, " using %d:%d skip 1", s->xcol + 1, s->ycol + 1);
    if (p->every > 1) fprintf(fp, " every %d", p->every);
    int dt = s->dash > 0 ? s->dash : k % 5 + 1;
    if (p->bars)
      fputs(" with impulses lw 6", fp);
    else if (p->points)
      fprintf(fp, " with linespoints lw 1 pt %d ps 1.5 dt %d", 7 + 2 * (k % 4), dt);
    else
      fprintf(fp, " with lines lw %.1f dt %d", dt == 1 ? 2.0 : 1.5, dt);
    if (s->colour > 0) fprintf(fp, " lc %d", s->colour);
    fputs(" title ", fp);
    fr_gp_str(fp, s->label ? s->label : "");
    first = 0, k++;
  }
  if (first) fputs("plot NaN notitle", fp);
  fputc('\n', fp);
}

/* Y tick step of one panel from the range of its series (gnuplot stats): the smallest 1, 2
 * or 5 times a power of ten giving at most ndiv intervals, so short stacked panels do not
 * crowd their labels. */
static void fr_gp_yticks(FILE *fp, const frPlot *p, int panel, int ndiv) {
  fprintf(fp, "fr_lo = 1e300; fr_hi = -1e300; fr_ndiv = %d.0\n", ndiv);
  for (size_t i = 0; i < p->nseries; i++) {
    if (p->panel[i] != panel) continue;
    fputs("stats ", fp);
    fr_gp_str(fp, p->series[i].csv);
    fprintf(fp, " using %d skip 1", p->series[i].ycol + 1);
    if (p->every > 1) fprintf(fp, " every %d", p->every);
    fputs(" nooutput\n"
          "fr_lo = STATS_min < fr_lo ? STATS_min : fr_lo; fr_hi = STATS_max > fr_hi ? STATS_max : "
          "fr_hi\n",
          fp);
  }
  if (p->bars) /* bars stand on 0: the axis spans it */
    fputs("fr_lo = fr_lo > 0 ? 0 : fr_lo; fr_hi = fr_hi < 0 ? 0 : fr_hi\n", fp);
  fputs("fr_r = fr_hi - fr_lo\n"
        "if (fr_r <= 0) { fr_r = abs(fr_hi) > 0 ? abs(fr_hi) : 1 }\n"
        "fr_e = 10**floor(log10(fr_r / fr_ndiv)); fr_m = fr_r / fr_ndiv / fr_e\n"
        "fr_step = fr_m <= 1 ? fr_e : fr_m <= 2 ? 2 * fr_e : fr_m <= 5 ? 5 * fr_e : 10 * fr_e\n"
        "set ytics fr_step\n",
        fp);
}

/* A log y axis spanning at most p->ydecades decades below the largest value of the panel's
 * series (gnuplot stats), the top a little above it. */
static void fr_gp_ydecades(FILE *fp, const frPlot *p, int panel) {
  fputs("set autoscale y\nfr_hi = 0\n", fp); /* stats counts only points inside the y range */
  for (size_t i = 0; i < p->nseries; i++) {
    if (panel >= 0 && p->panel[i] != panel) continue;
    fputs("stats ", fp);
    fr_gp_str(fp, p->series[i].csv);
    fprintf(fp, " using %d skip 1 nooutput\nfr_hi = STATS_max > fr_hi ? STATS_max : fr_hi\n",
            p->series[i].ycol + 1);
  }
  fprintf(
      fp,
      "if (fr_hi > 0) { set yrange [fr_hi * 10**(-%d) : fr_hi * 3] } else { set autoscale y }\n",
      p->ydecades);
  if (p->ydecades > 4) fputs("set ytics 100\nset format y '1e%T'\n", fp); /* every 2nd decade */
}

/* Right margin (screen fraction) of stacked panels that leaves room for the longest legend
 * text outside the plot, at about 8 px a character plus the line sample and a gap. */
static double fr_gp_rmargin(const frPlot *p, int w) {
  size_t len = 0;
  for (size_t i = 0; i < p->nseries; i++)
    if (p->series[i].label && strlen(p->series[i].label) > len) len = strlen(p->series[i].label);
  double f = 1.0 - (8.0 * (double)len + 130.0) / (double)w;
  return f < 0.5 ? 0.5 : f > 0.9 ? 0.9 : f;
}

/* Named x ticks, slanted: label i at x = i + 1. */
static void fr_gp_xtics(FILE *fp, const frPlot *p) {
  for (size_t i = 0; i < p->nxtic && p->xtic_label; i++) {
    fputs(i ? ", " : "set xtics rotate by -25 (", fp);
    fr_gp_str(fp, p->xtic_label[i]);
    fprintf(fp, " %zu", i + 1);
    if (i + 1 == p->nxtic) fputs(")\n", fp);
  }
}

/* The whole gnuplot script writing to png_tmp. */
static void fr_gp_script(FILE *fp, const frPlot *p, const char *png_tmp) {
  int w = p->width_px > 0 ? p->width_px : 1200, h = p->height_px > 0 ? p->height_px : 800;
  fprintf(fp,
          "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
          "  set terminal pngcairo size %d,%d noenhanced\n"
          "} else {\n"
          "  set terminal png size %d,%d noenhanced\n"
          "}\n",
          w, h, w, h);
  fputs("set output ", fp);
  fr_gp_str(fp, png_tmp);
  fputs("\nset datafile separator ','\nset grid\nset key top right noenhanced opaque box width 2\n",
        fp);
  if (p->logx) fputs("set logscale x\n", fp);
  if (p->logy) fputs("set logscale y\nset format y '%g'\n", fp);
  if (p->xmin < p->xmax)
    fprintf(fp, "set xrange [%.9g:%.9g]\n", p->xmin, p->xmax);
  else if (!p->bars) /* the x axis ends at the data, not at the next round tick */
    fputs("set autoscale xfix\n", fp);
  fputs("set xlabel ", fp);
  fr_gp_str(fp, p->xlabel);
  fputc('\n', fp);
  fr_gp_xtics(fp, p);
  int np = p->npanels > 1 ? p->npanels : 1;
  if (np == 1) {
    if (p->nseries > 4) /* a long key beside the plot, not over the curves */
      fprintf(fp, "set key outside right top noopaque nobox\nset rmargin at screen %.3f\n",
              fr_gp_rmargin(p, w));
    fputs("set title ", fp);
    fr_gp_str(fp, p->title);
    fputs("\nset ylabel ", fp);
    fr_gp_str(fp, p->ylabel);
    fputc('\n', fp);
    if (p->logy && p->ydecades > 0) fr_gp_ydecades(fp, p, -1);
    fr_gp_panel(fp, p, -1);
  } else {
    fprintf(
        fp,
        "set key outside right top noopaque nobox\nset lmargin 12\nset rmargin at screen %.3f\n",
        fr_gp_rmargin(p, w));
    int ndiv = (h / np - 70) / 35; /* about 35 px a tick interval */
    ndiv = ndiv < 2 ? 2 : ndiv > 6 ? 6 : ndiv;
    fprintf(fp, "set multiplot layout %d,1 title ", np);
    fr_gp_str(fp, p->title);
    fputc('\n', fp);
    for (int k = 0; k < np; k++) {
      fputs("set ylabel ", fp);
      fr_gp_str(fp, p->panel_ylabel[k] ? p->panel_ylabel[k] : p->ylabel);
      fputs("\nset xlabel ", fp);
      fr_gp_str(fp, p->panel_xlabel[k] ? p->panel_xlabel[k] : p->xlabel);
      fputc('\n', fp);
      if (!p->logy) fr_gp_yticks(fp, p, k, ndiv);
      if (p->logy && p->ydecades > 0) fr_gp_ydecades(fp, p, k);
      fr_gp_panel(fp, p, k);
    }
    fputs("unset multiplot\n", fp);
  }
  fputs("set output\n", fp);
}

/* Run gnuplot on script with stdout and stderr into errfile; FR_OK if it exited 0. */
static frStatus fr_gp_run(const char *script, const char *errfile, const char *png, frError *err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, errfile, O_WRONLY | O_CREAT | O_TRUNC, 0600);
  char *argv[] = {"gnuplot", (char *)script, NULL};
  pid_t pid;
  int rc = posix_spawnp(&pid, "gnuplot", &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0)
    return fr_error_set(
        err, FR_ERR_IO,
        "%s: plot skipped: gnuplot could not be run (%s); install gnuplot for PNG plots", png,
        rc == ENOENT ? "not found on PATH" : strerror(rc));
  int ws;
  while (waitpid(pid, &ws, 0) < 0)
    if (errno != EINTR)
      return fr_error_set(err, FR_ERR_IO, "%s: gnuplot: %s", png, strerror(errno));
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) return FR_OK;
  char msg[300] = "";
  FILE *ef = fopen(errfile, "r");
  if (ef) {
    size_t n = fread(msg, 1, sizeof msg - 1, ef);
    msg[n] = '\0';
    fclose(ef);
    for (char *c = msg; *c; c++)
      if (*c == '\n') *c = ' ';
  }
  if (WIFEXITED(ws) && WEXITSTATUS(ws) == 127)
    return fr_error_set(err, FR_ERR_IO, "%s: plot skipped: gnuplot not found on PATH", png);
  return fr_error_set(err, FR_ERR_IO, "%s: gnuplot failed: %s", png, msg[0] ? msg : "no message");
}

/* 1 if path starts with the 8-byte PNG signature. */
static int fr_is_png(const char *path) {
  static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  unsigned char b[8];
  FILE *fp = fopen(path, "rb");
  if (!fp) return 0;
  size_t n = fread(b, 1, 8, fp);
  fclose(fp);
  return n == 8 && !memcmp(b, sig, 8);
}

frStatus fr_plot_png(const frPlot *p, frError *err) {
  if (!p || !p->png) return fr_error_set(err, FR_ERR_INTERNAL, "plot: no output path");
  char shown_buf[4096]; /* messages name the PNG as published, not in its staging folder */
  const char *shown = fr_out_final_path(p->png, shown_buf, sizeof shown_buf);
  if (p->nseries > FR_PLOT_MAX_SERIES)
    return fr_error_set(err, FR_ERR_INTERNAL, "%s: more than %d series", shown, FR_PLOT_MAX_SERIES);
  frOutFile png, gp, ge;
  frStatus st = fr_outfile_open(&png, p->png, err);
  if (st != FR_OK) return st;
  char gpname[4200], gename[4200];
  snprintf(gpname, sizeof gpname, "%s.gp", p->png);
  snprintf(gename, sizeof gename, "%s.err", p->png);
  st = fr_outfile_open(&gp, gpname, err);
  if (st != FR_OK) {
    fr_outfile_abort(&png);
    return st;
  }
  st = fr_outfile_open(&ge, gename, err);
  if (st != FR_OK) {
    fr_outfile_abort(&gp);
    fr_outfile_abort(&png);
    return st;
  }
  fclose(png.fp); /* gnuplot writes the temporary PNG itself */
  png.fp = NULL;
  fr_gp_script(gp.fp, p, png.tmp_path);
  if (fflush(gp.fp) != 0) st = fr_error_set(err, FR_ERR_IO, "%s: cannot write plot script", shown);
  if (st == FR_OK) st = fr_gp_run(gp.tmp_path, ge.tmp_path, shown, err);
  if (st == FR_OK && !fr_is_png(png.tmp_path))
    st = fr_error_set(err, FR_ERR_IO, "%s: gnuplot wrote no valid PNG", shown);
  if (st == FR_OK && rename(png.tmp_path, p->png) != 0)
    st = fr_error_set(err, FR_ERR_IO, "%s: cannot rename into place: %s", shown, strerror(errno));
  if (st == FR_OK) png.tmp_path[0] = '\0';
  fr_outfile_abort(&png);
  fr_outfile_abort(&gp);
  fr_outfile_abort(&ge);
  return st;
}

static void *fr_plot_task_main(void *arg) {
  frPlotTask *t = arg;
  t->st = fr_plot_png(t->plot, &t->e);
  return NULL;
}

void fr_plot_task_start(frPlotTask *t, const frPlot *p) {
  t->plot = p, t->st = FR_OK;
  fr_error_clear(&t->e);
  pthread_t *th = malloc(sizeof *th);
  t->threaded = th && pthread_create(th, NULL, fr_plot_task_main, t) == 0;
  if (!t->threaded) free(th), th = NULL;
  t->th = th;
}

frStatus fr_plot_task_join(frPlotTask *t) {
  if (t->threaded)
    pthread_join(*(pthread_t *)t->th, NULL);
  else
    fr_plot_task_main(t);
  free(t->th);
  t->th = NULL, t->threaded = 0;
  return t->st;
}
