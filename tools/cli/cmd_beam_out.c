/* flexride beam outputs: modes.csv, mode_shapes.csv, channels.csv, study CSVs,
 * summary.json (results, settings, resolved inputs, versions, warnings) and the PNG plots,
 * all written atomically into the output folder. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd_beam.h"
#include "flexbody/fb_math.h"
#include "flexride/output.h"

#define FR_BO_MAXCOL 64

/* Column names with storage. */
typedef struct frBoCols {
  size_t n;
  char name[FR_BO_MAXCOL][96];
  const char *ptr[FR_BO_MAXCOL];
} frBoCols;

static void fr_bo_col(frBoCols *c, const char *fmt, const char *a, const char *unit) {
  if (c->n >= FR_BO_MAXCOL) return;
  char base[64];
  snprintf(base, sizeof base, fmt, a);
  snprintf(c->name[c->n], sizeof c->name[c->n], "%s[%s]", base, unit);
  c->ptr[c->n] = c->name[c->n];
  c->n++;
}

static frStatus fr_bo_csv(const frBeamCli *r, const char *file, const frBoCols *c,
                          const double *data, size_t nrow, frError *err) {
  char path[4200];
  frStatus st = fr_path_join(path, sizeof path, r->out, file, err);
  return st ? st : fr_csv_write(path, c->ptr, c->n, data, nrow, err);
}

static frStatus fr_bo_modes(const frBeamCli *r, frError *err) {
  static const char *const names[4] = {"mode", "theory[Hz]", "fe[Hz]", "diff[%]"};
  double d[FB_BEAM_MAX_MODES * 4];
  for (size_t k = 0; k < r->nmode; k++) {
    double ft = r->w_ex[k] / (2 * FB_PI), ff = r->w_fe[k] / (2 * FB_PI);
    d[4 * k] = (double)(k + 1);
    d[4 * k + 1] = ft;
    d[4 * k + 2] = ff;
    d[4 * k + 3] = ft > 0 ? 100.0 * (ff / ft - 1.0) : 0.0;
  }
  char path[4200];
  frStatus st = fr_path_join(path, sizeof path, r->out, "modes.csv", err);
  return st ? st : fr_csv_write(path, names, 4, d, r->nmode, err);
}

static frStatus fr_bo_shapes(const frBeamCli *r, frError *err) {
  size_t nm = r->nmode < 8 ? r->nmode : 8, nc = 1 + 2 * nm;
  frBoCols c = {0};
  fr_bo_col(&c, "%s", "x", "m");
  for (size_t k = 0; k < nm; k++) {
    char a[16];
    snprintf(a, sizeof a, "%zu", k + 1);
    fr_bo_col(&c, "mode%s_exact", a, "1/sqrt(kg)");
    fr_bo_col(&c, "mode%s_fe", a, "1/sqrt(kg)");
  }
  double *d = malloc(FR_BM_SHAPE_NX * nc * sizeof *d);
  if (!d) return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
  for (size_t i = 0; i < FR_BM_SHAPE_NX; i++) {
    d[i * nc] = r->shape_x[i];
    for (size_t k = 0; k < nm; k++) {
      d[i * nc + 1 + 2 * k] = r->shape_ex[k][i];
      d[i * nc + 2 + 2 * k] = r->shape_fe[k][i];
    }
  }
  frStatus st = fr_bo_csv(r, "mode_shapes.csv", &c, d, FR_BM_SHAPE_NX, err);
  free(d);
  return st;
}

static frStatus fr_bo_channels(const frBeamCli *r, frError *err) {
  const frBeamScenario *sc = &r->sc;
  size_t np = sc->model.npoint, ns = sc->model.nsupport, n = r->resp.n;
  frBoCols c = {0};
  fr_bo_col(&c, "%s", "time", "s");
  for (size_t p = 0; p < np; p++) {
    fr_bo_col(&c, "%s_az", sc->point_name[p], "m/s^2");
    fr_bo_col(&c, "%s_rmsi", sc->point_name[p], "m/s^2");
    if (sc->newmark) fr_bo_col(&c, "%s_az_newmark", sc->point_name[p], "m/s^2");
  }
  for (size_t s = 0; s < ns; s++) {
    fr_bo_col(&c, "%s_road", sc->support_name[s], "m");
    fr_bo_col(&c, "%s_unsprung_az", sc->support_name[s], "m/s^2");
  }
  size_t nc = c.n;
  double *d = malloc(n * nc * sizeof *d);
  if (!d) return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
  for (size_t k = 0; k < n; k++) {
    double *row = d + k * nc;
    size_t j = 0;
    row[j++] = (double)k / r->resp.fs;
    for (size_t p = 0; p < np; p++) {
      row[j++] = r->resp.acc[k * np + p];
      row[j++] = r->rmsi[k * np + p];
      if (sc->newmark) row[j++] = r->nm.acc[k * np + p];
    }
    for (size_t s = 0; s < ns; s++) {
      row[j++] = r->resp.road[k * ns + s];
      row[j++] = r->resp.acc_u[k * ns + s];
    }
  }
  frStatus st = fr_bo_csv(r, "channels.csv", &c, d, n, err);
  free(d);
  return st;
}

static frStatus fr_bo_study(const frBeamCli *r, frError *err) {
  const frBeamScenario *sc = &r->sc;
  size_t np = sc->model.npoint, npos = sc->study.npos, nsc = sc->study.nscale;
  frBoCols a = {0}, b = {0};
  fr_bo_col(&a, "%s", "position", "x/L");
  fr_bo_col(&b, "%s", "scale", "-");
  for (size_t p = 0; p < np; p++) {
    fr_bo_col(&a, "%s_rmsi_peak", sc->point_name[p], "m/s^2");
    fr_bo_col(&a, "%s_rmsi_mean", sc->point_name[p], "m/s^2");
    fr_bo_col(&b, "front_scaled_%s_rmsi_mean", sc->point_name[p], "m/s^2");
    fr_bo_col(&b, "rear_scaled_%s_rmsi_mean", sc->point_name[p], "m/s^2");
    fr_bo_col(&b, "front_scaled_%s_rmsi_peak", sc->point_name[p], "m/s^2");
    fr_bo_col(&b, "rear_scaled_%s_rmsi_peak", sc->point_name[p], "m/s^2");
  }
  double da[32 * (1 + 2 * FB_BEAM_MAX_POINTS)], db[16 * (1 + 4 * FB_BEAM_MAX_POINTS)];
  for (size_t i = 0; i < npos; i++) {
    da[i * a.n] = r->cases[i].value;
    for (size_t p = 0; p < np; p++) {
      da[i * a.n + 1 + 2 * p] = r->cases[i].rmsi_peak[p];
      da[i * a.n + 2 + 2 * p] = r->cases[i].rmsi_mean[p];
    }
  }
  for (size_t i = 0; i < nsc; i++) {
    const fbBeamStudyCase *f = &r->cases[npos + i], *q = &r->cases[npos + nsc + i];
    db[i * b.n] = f->value;
    for (size_t p = 0; p < np; p++) {
      double *o = db + i * b.n + 1 + 4 * p;
      o[0] = f->rmsi_mean[p], o[1] = q->rmsi_mean[p], o[2] = f->rmsi_peak[p],
      o[3] = q->rmsi_peak[p];
    }
  }
  frStatus st = fr_bo_csv(r, "study_position.csv", &a, da, npos, err);
  if (!st) st = fr_bo_csv(r, "study_scale.csv", &b, db, nsc, err);
  return st;
}

/* Warnings go to summary.json and the log. */
static void fr_bo_warn(json_t *warn, const frError *e) {
  fr_log(FR_LOG_WARNING, "%s", e->msg);
  json_array_append_new(warn, json_string(e->msg));
}

static void fr_bo_plot_modes(const frBeamCli *r, json_t *warn) {
  char png[4200], csv[4200], lab[16][48], ylab[8][32];
  frError e;
  if (fr_path_join(png, sizeof png, r->out, "modes.png", &e) ||
      fr_path_join(csv, sizeof csv, r->out, "mode_shapes.csv", &e))
    return;
  size_t nm = r->nmode < 8 ? r->nmode : 8;
  frPlot p = {.png = png,
              .title = "Mode shapes (mass-normalised): exact and FE",
              .xlabel = "x [m]",
              .ylabel = "Y [1/sqrt(kg)]",
              .height_px = (int)(170 * nm + 100)};
  p.npanels = (int)nm;
  for (size_t k = 0; k < nm; k++) {
    double f = r->w_ex[k] / (2 * FB_PI);
    snprintf(lab[2 * k], sizeof lab[0], "mode %zu exact, %.2f Hz", k + 1, f);
    snprintf(lab[2 * k + 1], sizeof lab[0], "mode %zu FE", k + 1);
    snprintf(ylab[k], sizeof ylab[k], "mode %zu [kg^-1/2]", k + 1);
    p.panel_ylabel[k] = ylab[k];
    p.series[p.nseries] = (frPlotSeries){csv, 0, (int)(1 + 2 * k), lab[2 * k], 0, 0};
    p.panel[p.nseries++] = (int)k;
    p.series[p.nseries] = (frPlotSeries){csv, 0, (int)(2 + 2 * k), lab[2 * k + 1], 0, 0};
    p.panel[p.nseries++] = (int)k;
  }
  if (fr_plot_png(&p, &e)) fr_bo_warn(warn, &e);
}

static void fr_bo_plot_seats(const frBeamCli *r, json_t *warn) {
  const frBeamScenario *sc = &r->sc;
  char png[4200], csv[4200], lab[16][96], ylab[8][64];
  frError e;
  if (fr_path_join(png, sizeof png, r->out, "seat_acceleration.png", &e) ||
      fr_path_join(csv, sizeof csv, r->out, "channels.csv", &e))
    return;
  size_t np = sc->model.npoint < 5 ? sc->model.npoint : 5, per = sc->newmark ? 3 : 2;
  frPlot p = {.png = png,
              .title = "Vertical acceleration at the output points and its RMSI",
              .xlabel = "time [s]",
              .ylabel = "[m/s^2]",
              .height_px = (int)(350 * np + 100)};
  p.npanels = (int)np;
  for (size_t q = 0; q < np; q++) {
    int c0 = (int)(1 + per * q);
    snprintf(ylab[q], sizeof ylab[q], "%s [m/s^2]", sc->point_name[q]);
    snprintf(lab[3 * q], sizeof lab[0], "%s a_z (modal, N = %zu)", sc->point_name[q],
             sc->nmode_forced);
    snprintf(lab[3 * q + 1], sizeof lab[0], "%s RMSI (%.3g s)", sc->point_name[q],
             sc->rmsi_window_s);
    snprintf(lab[3 * q + 2], sizeof lab[0], "%s a_z (Newmark, full FE)", sc->point_name[q]);
    p.panel_ylabel[q] = ylab[q];
    if (sc->newmark) {
      p.series[p.nseries] = (frPlotSeries){csv, 0, c0 + 2, lab[3 * q + 2], 0, 0};
      p.panel[p.nseries++] = (int)q;
    }
    p.series[p.nseries] = (frPlotSeries){csv, 0, c0, lab[3 * q], 0, 0};
    p.panel[p.nseries++] = (int)q;
    p.series[p.nseries] = (frPlotSeries){csv, 0, c0 + 1, lab[3 * q + 1], 0, 0};
    p.panel[p.nseries++] = (int)q;
  }
  if (fr_plot_png(&p, &e)) fr_bo_warn(warn, &e);
}

static void fr_bo_plot_study(const frBeamCli *r, json_t *warn) {
  const frBeamScenario *sc = &r->sc;
  char png[4200], ca[4200], cb[4200], lab[16][96];
  frError e;
  if (fr_path_join(png, sizeof png, r->out, "study.png", &e) ||
      fr_path_join(ca, sizeof ca, r->out, "study_position.csv", &e) ||
      fr_path_join(cb, sizeof cb, r->out, "study_scale.csv", &e))
    return;
  size_t np = sc->model.npoint < 4 ? sc->model.npoint : 4;
  frPlot p = {.png = png,
              .title = "Mean RMSI: stiffened region position, front/rear scaling",
              .xlabel = "region centre x/L [-]",
              .ylabel = "mean RMSI [m/s^2]",
              .height_px = 900,
              .npanels = 2};
  p.panel_xlabel[1] = "factor on the front or rear region increments d_EI, d_m [-]";
  for (size_t q = 0; q < np; q++) {
    snprintf(lab[3 * q], sizeof lab[0], "%s, region moved", sc->point_name[q]);
    snprintf(lab[3 * q + 1], sizeof lab[0], "%s, front region scaled", sc->point_name[q]);
    snprintf(lab[3 * q + 2], sizeof lab[0], "%s, rear region scaled", sc->point_name[q]);
    p.series[p.nseries] = (frPlotSeries){ca, 0, (int)(2 + 2 * q), lab[3 * q], 0, 0};
    p.panel[p.nseries++] = 0;
    p.series[p.nseries] = (frPlotSeries){cb, 0, (int)(1 + 4 * q), lab[3 * q + 1], 0, 0};
    p.panel[p.nseries++] = 1;
    p.series[p.nseries] = (frPlotSeries){cb, 0, (int)(2 + 4 * q), lab[3 * q + 2], 0, 0};
    p.panel[p.nseries++] = 1;
  }
  if (sc->study.npos && sc->study.nscale && fr_plot_png(&p, &e)) fr_bo_warn(warn, &e);
}

static json_t *fr_bo_metrics_json(const frChannelMetrics *m) {
  return json_pack("{s:f,s:f,s:f,s:f,s:f,s:f,s:f,s:f,s:s}", "a_w", m->a_w, "vdv", m->vdv, "mtvv",
                   m->mtvv, "mtvv_exp", m->mtvv_exp, "crest_factor", m->crest_factor, "rmsi_peak",
                   m->rmsi_peak, "rmsi_mean", m->rmsi_mean, "peak", m->peak, "comfort",
                   m->comfort ? m->comfort : "");
}

static json_t *fr_bo_modes_json(const frBeamCli *r) {
  json_t *a = json_array();
  for (size_t k = 0; k < r->nmode; k++) {
    double ft = r->w_ex[k] / (2 * FB_PI), ff = r->w_fe[k] / (2 * FB_PI);
    json_t *o = json_pack("{s:I,s:f,s:f,s:f}", "mode", (json_int_t)(k + 1), "theory_hz", ft,
                          "fe_hz", ff, "diff_pct", ft > 0 ? 100.0 * (ff / ft - 1.0) : 0.0);
    if (k < r->sc.nref) {
      json_object_set_new(o, "paper_hz", json_real(r->sc.ref_hz[k]));
      json_object_set_new(o, "paper_diff_pct", json_real(100.0 * (ft / r->sc.ref_hz[k] - 1.0)));
    }
    json_array_append_new(a, o);
  }
  return a;
}

static json_t *fr_bo_forced_json(const frBeamCli *r) {
  const frBeamScenario *sc = &r->sc;
  json_t *o = json_object(), *pts = json_object(), *conv = json_array();
  json_object_set_new(o, "modes", json_integer((json_int_t)sc->nmode_forced));
  json_object_set_new(o, "integrator",
                      json_pack("{s:s,s:f,s:f,s:I}", "method", "CVODE BDF, dense", "rtol",
                                sc->run.rtol, "atol_m", sc->run.atol, "steps",
                                (json_int_t)r->resp.nsteps));
  json_object_set_new(o, "weighting", json_string(fr_weighting_name((frWeighting)sc->weighting)));
  for (size_t p = 0; p < sc->model.npoint; p++) {
    json_t *q = fr_bo_metrics_json(&r->met[p]);
    json_object_set_new(q, "x_m", json_real(sc->model.point_x[p]));
    if (sc->newmark) {
      json_object_set_new(q, "newmark", fr_bo_metrics_json(&r->met_nm[p]));
      json_object_set_new(q, "newmark_rms_diff", json_real(r->nm_rms_diff[p]));
    }
    json_object_set_new(pts, sc->point_name[p], q);
  }
  json_object_set_new(o, "points", pts);
  for (size_t i = 0; i < sc->nconv; i++) {
    json_t *c = json_pack("{s:I}", "modes", (json_int_t)sc->conv[i]);
    for (size_t p = 0; p < sc->model.npoint; p++)
      json_object_set_new(
          c, sc->point_name[p],
          json_pack("{s:f,s:f}", "rmsi_peak", r->conv_peak[i][p], "rmsi_mean", r->conv_mean[i][p]));
    json_array_append_new(conv, c);
  }
  json_object_set_new(o, "convergence", conv);
  return o;
}

static json_t *fr_bo_study_json(const frBeamCli *r) {
  static const char *const kinds[3] = {"position", "front_scale", "rear_scale"};
  json_t *a = json_array();
  for (size_t i = 0; i < r->ncase; i++) {
    json_t *c = json_pack("{s:s,s:f}", "case", kinds[r->cases[i].kind], "value", r->cases[i].value);
    for (size_t p = 0; p < r->sc.model.npoint; p++)
      json_object_set_new(c, r->sc.point_name[p],
                          json_pack("{s:f,s:f}", "rmsi_peak", r->cases[i].rmsi_peak[p], "rmsi_mean",
                                    r->cases[i].rmsi_mean[p]));
    json_array_append_new(a, c);
  }
  return a;
}

static frStatus fr_bo_summary(const frBeamCli *r, json_t *warn, frError *err) {
  char libs[512], path[4200];
  fr_library_versions(libs, sizeof libs);
  json_t *root = json_object();
  json_object_set_new(root, "program", json_string("flexride beam"));
  json_object_set_new(root, "version", json_string(fr_version()));
  json_object_set_new(root, "libraries", json_string(libs));
  json_object_set_new(root, "input", json_string(r->file));
  json_object_set_new(root, "fe_dofs", json_integer((json_int_t)r->fe_ndof));
  json_object_set_new(root, "modes", fr_bo_modes_json(r));
  json_object_set_new(root, "forced", fr_bo_forced_json(r));
  if (r->ncase) json_object_set_new(root, "study", fr_bo_study_json(r));
  json_object_set_new(root, "resolved", r->resolved ? json_incref(r->resolved) : json_object());
  json_object_set_new(root, "warnings", json_incref(warn));
  frStatus st = fr_path_join(path, sizeof path, r->out, "summary.json", err);
  if (!st) st = fr_json_write(path, root, err);
  json_decref(root);
  return st;
}

frStatus fr_beam_cli_write(frBeamCli *r, frError *err) {
  json_t *warn = json_array();
  char ev[FB_BEAM_MAX_SUPPORTS][256];
  size_t nev = fr_beam_event_warnings(&r->sc, ev, FB_BEAM_MAX_SUPPORTS);
  for (size_t i = 0; i < nev; i++) {
    fr_log(FR_LOG_WARNING, "%s", ev[i]);
    json_array_append_new(warn, json_string(ev[i]));
  }
  frStatus st = fr_bo_modes(r, err);
  if (!st) st = fr_bo_shapes(r, err);
  if (!st) st = fr_bo_channels(r, err);
  if (!st && r->ncase) st = fr_bo_study(r, err);
  if (!st) {
    fr_bo_plot_modes(r, warn);
    fr_bo_plot_seats(r, warn);
    if (r->ncase) fr_bo_plot_study(r, warn);
    st = fr_bo_summary(r, warn, err);
  }
  json_decref(warn);
  return st;
}
