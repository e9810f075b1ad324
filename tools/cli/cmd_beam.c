/* flexride beam: the paper's 1-D model. Reads a beam scenario, computes the natural
 * frequencies by the exact and the FE method, the forced response to the road impulse
 * (modal superposition, its convergence in N, the Newmark check), the seat metrics and,
 * on request, the stiffened-region study; prints the tables and writes the outputs. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd_beam.h"
#include "flexbody/fb_math.h"
#include "flexbody/fb_signal.h"
#include "flexride/config.h"

#define FR_BM_MAX_SET 64

static const char fr_beam_help[] =
    "FILE.yaml [--out DIR] [--set KEY=VALUE]... [--study]\n\n"
    "The paper's 1-D model: a free-free Euler-Bernoulli beam with stepped EI(x), m(x) on\n"
    "suspensions, unsprung masses and tires. Prints the natural frequencies by the exact\n"
    "(dynamic stiffness, Wittrick-Williams) and the FE method beside the scenario's reference\n"
    "frequencies, the RMSI at the output points against the number of modes, the check\n"
    "against direct FE integration (Newmark), the ISO 2631 seat metrics and, with --study or\n"
    "a 'study' section, the stiffened-region study beside the paper's finding. Writes\n"
    "modes.csv, mode_shapes.csv, modes.png, channels.csv, seat_acceleration.png,\n"
    "summary.json (and study_position.csv, study_scale.csv, study.png) to DIR.\n";

/* Parse the command line into r; returns -1 to go on, else the exit code. */
static int fr_beam_args(int argc, char **argv, frBeamCli *r, const char **sets, size_t *nset) {
  *nset = 0;
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i];
    if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (!strcmp(o, "--study")) {
      r->study = 1;
    } else if (!strcmp(o, "--out") || !strcmp(o, "--set")) {
      if (i + 1 >= argc) return fr_cli_usage("beam", "%s: expected a value", o);
      if (!strcmp(o, "--out")) {
        r->out = argv[++i];
      } else {
        if (*nset == FR_BM_MAX_SET) return fr_cli_usage("beam", "--set: at most %d", FR_BM_MAX_SET);
        sets[(*nset)++] = argv[++i];
      }
    } else if (o[0] == '-' && o[1]) {
      return fr_cli_usage("beam", "unknown option '%s'", o);
    } else if (!r->file) {
      r->file = o;
    } else {
      return fr_cli_usage("beam", "unexpected argument '%s'", o);
    }
  }
  if (!r->file) return fr_cli_usage("beam", "expected a scenario file");
  if (!r->out && !(r->out = fr_cli_default_out("beam", r->file, "", r->outbuf, sizeof r->outbuf)))
    return 2;
  if (!r->out[0]) return fr_cli_usage("beam", "--out: expected a folder");
  return -1;
}

/* Load the scenario with the overrides applied; keeps the resolved inputs. */
static frStatus fr_beam_cli_load(frBeamCli *r, const char **sets, size_t nset, frError *err) {
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(r->file, &doc, err);
  for (size_t i = 0; st == FR_OK && i < nset; i++)
    st = fr_doc_set(doc, sets[i], err);
  if (st == FR_OK) st = fr_beam_read(doc, &r->sc, err);
  if (st == FR_OK) r->resolved = fr_doc_resolved_json(doc);
  fr_doc_free(doc);
  return st;
}

/* Natural frequencies (exact and FE) and the first 8 shapes of the coupled system. */
static frStatus fr_beam_cli_modes(frBeamCli *r, frError *err) {
  const fbBeamModel *m = &r->sc.model;
  fbError fe_err;
  fbBeamFE fe;
  r->nmode = r->sc.nmode_table;
  if (fb_beam_exact_modes(m, FB_BEAM_COUPLED, r->nmode, r->w_ex, &fe_err) ||
      fb_beam_fe_solve(m, FB_BEAM_COUPLED, 0, &fe, &fe_err))
    return fr_error_from_fb(err, &fe_err);
  r->fe_ndof = fe.ndof;
  for (size_t k = 0; k < r->nmode; k++)
    r->w_fe[k] = k < fe.ndof ? fe.omega[k] : NAN;
  for (size_t i = 0; i < FR_BM_SHAPE_NX; i++)
    r->shape_x[i] = m->L * (double)i / (double)(FR_BM_SHAPE_NX - 1);
  frStatus st = FR_OK;
  for (size_t k = 0; k < r->nmode && k < 8 && k < fe.ndof && !st; k++) {
    if (fb_beam_exact_shape(m, FB_BEAM_COUPLED, r->w_ex[k], r->shape_x, FR_BM_SHAPE_NX,
                            r->shape_ex[k], NULL, &fe_err))
      st = fr_error_from_fb(err, &fe_err);
    for (size_t i = 0; i < FR_BM_SHAPE_NX; i++)
      r->shape_fe[k][i] = fb_beam_fe_interp(&fe, fe.phi + k, fe.ndof, r->shape_x[i]);
  }
  fb_beam_fe_free(&fe);
  return st;
}

/* RMSI peak and mean of point p of a response (metrics.h, paper Eq. 10). */
static frStatus fr_beam_cli_rmsi(const frBeamCli *r, const fbBeamResponse *x, size_t p,
                                 double *rmsi, double *peak, double *mean, frError *err) {
  size_t np = x->npoint, n = x->n;
  double *a = calloc(n, sizeof *a), *q = calloc(rmsi ? 1 : n, sizeof *q);
  double *out = rmsi ? rmsi : q;
  if (!a || !q) {
    free(a);
    free(q);
    return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
  }
  for (size_t k = 0; k < n; k++)
    a[k] = x->acc[k * np + p];
  frStatus st = fr_rmsi(a, n, x->fs, r->sc.rmsi_window_s, out, err);
  /* over the full windows only, as every RMSI peak and mean of the program */
  if (st == FR_OK) fb_rmsi_stats(out, n, x->fs, r->sc.rmsi_window_s, 0, peak, mean);
  free(a);
  free(q);
  return st;
}

/* One modal forced response with N modes. */
static frStatus fr_beam_cli_forced_n(const frBeamCli *r, size_t N, fbBeamResponse *out,
                                     frError *err) {
  fbBeamBasis b;
  fbError fe_err;
  if (fb_beam_basis_exact(&r->sc.model, N, &b, &fe_err) ||
      fb_beam_forced(&r->sc.model, &b, &r->sc.road, &r->sc.run, out, &fe_err))
    return fr_error_from_fb(err, &fe_err);
  return FR_OK;
}

/* ISO metrics of point p of a response (the weighting of the scenario). */
static frStatus fr_beam_cli_metrics(const frBeamCli *r, const fbBeamResponse *x, size_t p,
                                    frChannelMetrics *met, frError *err) {
  double *a = malloc(x->n * sizeof *a);
  if (!a) return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
  for (size_t k = 0; k < x->n; k++)
    a[k] = x->acc[k * x->npoint + p];
  frStatus st = fr_metrics_channel(a, x->n, x->fs, (frWeighting)r->sc.weighting,
                                   r->sc.rmsi_window_s, met, err);
  free(a);
  if (st == FR_ERR_INPUT) { /* the response out of the metrics' range: a failed run */
    char why[sizeof err->msg];
    snprintf(why, sizeof why, "%s", err->msg);
    st = fr_error_set(err, FR_ERR_NUMERIC, "beam: point %zu: %s", p + 1, why);
  }
  return st;
}

/* The forced response, its metrics, the convergence table and the Newmark check. */
static frStatus fr_beam_cli_forced(frBeamCli *r, frProgress *pg, frError *err) {
  const fbBeamModel *m = &r->sc.model;
  frStatus st = fr_beam_cli_forced_n(r, r->sc.nmode_forced, &r->resp, err);
  if (st) return st;
  r->rmsi = calloc(r->resp.n * (m->npoint ? m->npoint : 1), sizeof *r->rmsi);
  if (!r->rmsi) return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
  for (size_t p = 0; p < m->npoint && !st; p++) {
    double *tmp = malloc(r->resp.n * sizeof *tmp), pk, mn;
    if (!tmp) return fr_error_set(err, FR_ERR_NOMEM, "beam: out of memory");
    st = fr_beam_cli_rmsi(r, &r->resp, p, tmp, &pk, &mn, err);
    for (size_t k = 0; k < r->resp.n; k++)
      r->rmsi[k * m->npoint + p] = tmp[k];
    free(tmp);
    if (!st) st = fr_beam_cli_metrics(r, &r->resp, p, &r->met[p], err);
  }
  for (size_t i = 0; i < r->sc.nconv && !st; i++) {
    fbBeamResponse x;
    if ((st = fr_beam_cli_forced_n(r, r->sc.conv[i], &x, err))) break;
    for (size_t p = 0; p < m->npoint && !st; p++)
      st = fr_beam_cli_rmsi(r, &x, p, NULL, &r->conv_peak[i][p], &r->conv_mean[i][p], err);
    fb_beam_response_free(&x);
    fr_progress_update(pg, 0.2 + 0.2 * (double)(i + 1) / (double)r->sc.nconv);
  }
  if (st || !r->sc.newmark) return st;
  fbError fe_err;
  if (fb_beam_newmark(m, &r->sc.road, &r->sc.run, &r->nm, &fe_err))
    return fr_error_from_fb(err, &fe_err);
  for (size_t p = 0; p < m->npoint && !st; p++) {
    double d2 = 0.0, a2 = 0.0;
    for (size_t k = 0; k < r->nm.n; k++) {
      double an = r->nm.acc[k * m->npoint + p], d = r->resp.acc[k * m->npoint + p] - an;
      d2 += d * d, a2 += an * an;
    }
    r->nm_rms_diff[p] = a2 > 0.0 ? sqrt(d2 / a2) : 0.0;
    st = fr_beam_cli_metrics(r, &r->nm, p, &r->met_nm[p], err);
  }
  return st;
}

static frStatus fr_beam_cli_study(frBeamCli *r, frError *err) {
  const fbBeamStudy *s = &r->sc.study;
  r->ncase = s->npos + 2 * s->nscale;
  fbError fe_err;
  if (fb_beam_study(&r->sc.model, s, &r->sc.road, &r->sc.run, r->cases, &fe_err)) {
    r->ncase = 0;
    return fr_error_from_fb(err, &fe_err);
  }
  return FR_OK;
}

static double fr_pct(double a, double b) { return 100.0 * (a / b - 1.0); }

static void fr_beam_print_modes(const frBeamCli *r) {
  printf("%4s %12s %12s %10s %10s %15s\n", "mode", "theory", "fe", "diff", "paper", "paper_diff");
  printf("%4s %12s %12s %10s %10s %15s\n", "", "[Hz]", "[Hz]", "[%]", "[Hz]", "[%]");
  for (size_t k = 0; k < r->nmode; k++) {
    double ft = r->w_ex[k] / (2 * FB_PI), ff = r->w_fe[k] / (2 * FB_PI);
    printf("%4zu %12.6f %12.6f %10.5f", k + 1, ft, ff, ft > 0 ? fr_pct(ff, ft) : 0.0);
    if (k < r->sc.nref)
      printf(" %10.2f %15.3f\n", r->sc.ref_hz[k], fr_pct(ft, r->sc.ref_hz[k]));
    else
      printf(" %10s %15s\n", "-", "-");
  }
}

static void fr_beam_print_forced(const frBeamCli *r) {
  const frBeamScenario *sc = &r->sc;
  size_t np = sc->model.npoint;
  printf("\nforced response: %.4g km/h, impulse %.4g m long x %.4g m high, %.4g s at %.5g Hz; "
         "CVODE BDF rtol %.1e, %ld steps\n",
         sc->road.speed * 3.6, sc->road.width, sc->road.height, sc->run.t_end, sc->run.fs,
         sc->run.rtol, r->resp.nsteps);
  printf("RMSI [m/s^2] (window %.4g s) against the number of modes N:\n%8s", sc->rmsi_window_s,
         "N");
  for (size_t p = 0; p < np; p++)
    printf(" %20.20s_peak %20.20s_mean", sc->point_name[p], sc->point_name[p]);
  printf("\n%8s", "");
  for (size_t p = 0; p < np; p++)
    printf(" %25s %25s", "[m/s^2]", "[m/s^2]");
  printf("\n");
  for (size_t i = 0; i < sc->nconv; i++) {
    printf("%8zu", sc->conv[i]);
    for (size_t p = 0; p < np; p++)
      printf(" %25.6e %25.6e", r->conv_peak[i][p], r->conv_mean[i][p]);
    printf("\n");
  }
  if (sc->newmark) {
    printf("%8s", "Newmark");
    for (size_t p = 0; p < np; p++)
      printf(" %25.6e %25.6e", r->met_nm[p].rmsi_peak, r->met_nm[p].rmsi_mean);
    printf("\n%8s", "diff[%]");
    for (size_t p = 0; p < np; p++)
      printf(" %25.4f %25.4f", fr_pct(r->met[p].rmsi_peak, r->met_nm[p].rmsi_peak),
             fr_pct(r->met[p].rmsi_mean, r->met_nm[p].rmsi_mean));
    printf("\n(N = %zu against direct FE integration by Newmark; RMS of the acceleration "
           "difference:",
           sc->nmode_forced);
    for (size_t p = 0; p < np; p++)
      printf(" %s %.4f %%", sc->point_name[p], 100 * r->nm_rms_diff[p]);
    printf(")\n");
  }
  printf("\nseat metrics (N = %zu, weighting %s):\n%-16s %8s %8s %10s %8s %8s %10s %10s  %s\n",
         sc->nmode_forced, fr_weighting_name((frWeighting)sc->weighting), "point", "x", "a_w",
         "vdv", "mtvv", "crest", "rmsi_peak", "rmsi_mean", "comfort");
  printf("%-16s %8s %8s %10s %8s %8s %10s %10s\n", "", "[m]", "[m/s^2]", "[m/s^1.75]", "[m/s^2]",
         "[-]", "[m/s^2]", "[m/s^2]");
  for (size_t p = 0; p < np; p++) {
    const frChannelMetrics *q = &r->met[p];
    printf("%-16s %8.3f %8.4f %10.4f %8.4f %8.3f %10.5f %10.6f  %s\n", sc->point_name[p],
           sc->model.point_x[p], q->a_w, q->vdv, q->mtvv, q->crest_factor, q->rmsi_peak,
           q->rmsi_mean, q->comfort);
  }
}

/* Relative range (max - min) / min [%] of the mean RMSI of point p over cases of a kind. */
static double fr_study_range(const frBeamCli *r, int kind, size_t p) {
  double lo = 1e300, hi = -1e300;
  for (size_t i = 0; i < r->ncase; i++)
    if (r->cases[i].kind == kind) {
      lo = fmin(lo, r->cases[i].rmsi_mean[p]);
      hi = fmax(hi, r->cases[i].rmsi_mean[p]);
    }
  return hi >= lo && lo > 0 ? 100.0 * (hi - lo) / lo : 0.0;
}

static void fr_beam_print_study(const frBeamCli *r) {
  const frBeamScenario *sc = &r->sc;
  size_t np = sc->model.npoint;
  static const char *const kinds[3] = {"position", "front_scale", "rear_scale"};
  printf("\nstudy: a region %.4g m long, d_EI %.4g N m^2, d_m %.4g kg/m, centred at x / L; "
         "then the model's front / rear region increments scaled\n%-12s %6s",
         sc->study.length, sc->study.d_EI, sc->study.d_m, "case", "value");
  for (size_t p = 0; p < np; p++)
    printf(" %16.16s_peak %16.16s_mean", sc->point_name[p], sc->point_name[p]);
  printf("\n%-12s %6s", "", "[-]");
  for (size_t p = 0; p < np; p++)
    printf(" %21s %21s", "[m/s^2]", "[m/s^2]");
  printf("\n");
  for (size_t i = 0; i < r->ncase; i++) {
    printf("%-12s %6.3g", kinds[r->cases[i].kind], r->cases[i].value);
    for (size_t p = 0; p < np; p++)
      printf(" %21.6e %21.6e", r->cases[i].rmsi_peak[p], r->cases[i].rmsi_mean[p]);
    printf("\n");
  }
  printf("paper:      mean RMSI lowest with the region at 0.8 L, highest at 0.1 L; the rear "
         "mount more sensitive than the front\n");
  for (size_t p = 0; p < np; p++) {
    size_t lo = 0, hi = 0;
    for (size_t i = 0; i < sc->study.npos; i++) {
      if (r->cases[i].rmsi_mean[p] < r->cases[lo].rmsi_mean[p]) lo = i;
      if (r->cases[i].rmsi_mean[p] > r->cases[hi].rmsi_mean[p]) hi = i;
    }
    double fr = fr_study_range(r, 1, p), rr = fr_study_range(r, 2, p);
    printf("this model: %s: mean RMSI lowest at %.2g L, highest at %.2g L; scaling changes it "
           "by %.3g %% (front) and %.3g %% (rear): %s\n",
           sc->point_name[p], sc->study.npos ? r->cases[lo].value : NAN,
           sc->study.npos ? r->cases[hi].value : NAN, fr, rr,
           fr == rr  ? "no difference (no front or rear region to scale?)"
           : rr > fr ? "rear more sensitive"
                     : "front more sensitive");
  }
}

static void fr_beam_cli_free(frBeamCli *r) {
  fb_beam_response_free(&r->resp);
  fb_beam_response_free(&r->nm);
  free(r->rmsi);
  if (r->resolved) json_decref(r->resolved);
}

/* All computation, before anything is written. */
static frStatus fr_beam_cli_compute(frBeamCli *r, const frCli *cli, frError *err) {
  frProgress pg;
  fr_progress_start(&pg, cli, "beam");
  frStatus st = fr_beam_cli_modes(r, err);
  fr_progress_update(&pg, 0.1);
  if (!st) st = fr_beam_cli_forced(r, &pg, err);
  fr_progress_update(&pg, 0.6);
  if (!st && (r->study || r->sc.has_study)) st = fr_beam_cli_study(r, err);
  fr_progress_end(&pg);
  return st;
}

/* The files flexride beam writes: a rerun removes those it does not write again. */
static const char *const fr_beam_outputs[] = {"modes.csv",          "mode_shapes.csv",
                                              "modes.png",          "channels.csv",
                                              "summary.json",       "seat_acceleration.png",
                                              "study_position.csv", "study_scale.csv",
                                              "study.png",          NULL};

static int fr_beam_main(int argc, char **argv, const frCli *cli) {
  frBeamCli *r = calloc(1, sizeof *r);
  const char *sets[FR_BM_MAX_SET];
  size_t nset;
  if (!r) return fr_cli_fail(&(frError){FR_ERR_NOMEM, "out of memory"});
  int rc = fr_beam_args(argc, argv, r, sets, &nset);
  frError err;
  fr_error_clear(&err);
  frStatus st = FR_OK;
  if (rc < 0) {
    st = fr_beam_cli_load(r, sets, nset, &err);
    /* the output folder is made and tested before the work; the files go to its staging folder */
    if (!st) st = fr_cli_stage_begin(&r->stage, r->out, &err);
    if (!st) r->out = r->stage.stage;
    if (!st) st = fr_beam_cli_compute(r, cli, &err);
    if (!st) st = fr_beam_cli_write(r, &err);
    if (!st)
      st = fr_cli_stage_publish(&r->stage, fr_beam_outputs, &err);
    else
      fr_cli_stage_abort(&r->stage);
    if (!st && !cli->quiet) {
      fr_beam_print_modes(r);
      fr_beam_print_forced(r);
      if (r->ncase) fr_beam_print_study(r);
    }
    rc = st ? fr_cli_fail(&err) : 0;
  }
  fr_beam_cli_free(r);
  free(r);
  return rc;
}

const frCommand fr_cmd_beam = {"beam", "the paper's 1-D beam model: modes, forced response, study",
                               fr_beam_help, fr_beam_main};
