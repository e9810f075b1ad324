/* flexride frf: inertance FRFs of a flexible body from its modes (free-free or Craig-Bampton),
 * optionally checked against the direct FE solve, with the paper's presets (IPI at the strut
 * mounts, TPI from each mount to the seat tracks, floor and steering wheel); frf.csv and a
 * log-magnitude PNG; a convergence table of free modes against Craig-Bampton. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body_cli.h"
#include "cli.h"
#include "cmd_frf.h"
#include "flexbody/fb_math.h"
#include "flexbody/modes.h"
#include "flexride/output.h"

static const char fr_frf_help[] =
    "BODY.bdf [--out DIR] (--input NODE:DIR --output NODE:DIR[,NODE:DIR...] | --preset ipi|tpi)\n"
    "         [--vehicle V.yaml] [--range F0:F1] [--step DF] [--modes N] [--method free|cb]\n"
    "         [--direct] [--convergence] [--residual-vector [--blocks B] | --residual |\n"
    "         --no-residual] [--scale GROUP=FACTOR]...\n\n"
    "Inertance (m/s^2)/N of the free-free body from its modal model (rigid-body mass line\n"
    "included), DIR one of x y z rx ry rz. --preset ipi: input point inertance at the strut\n"
    "mounts (z); tpi: transfer from each mount (z) to the seat tracks 9101, 9102,\n"
    "the floor 9103 and the steering wheel 9104 (z). The strut mounts (the presets, the\n"
    "Craig-Bampton interface): the body.mounts of vehicle V.yaml (its body model this deck),\n"
    "else with a warning the deck's nodes 9001-9004. --range in Hz (default 1:200), --step\n"
    "(default 1 Hz). --modes N elastic modes (free, default 40) or fixed-interface modes (cb,\n"
    "default 40). Free modes carry residual modes for the dropped ones by default\n"
    "(--residual-vector, NASTRAN's RESVEC): B blocks (default 2) of Krylov vectors of the\n"
    "dropped modes' flexibility at every input and output point, reduced by Rayleigh-Ritz in\n"
    "each band of uniform default damping (100 Hz, 1 kHz); --residual adds their static\n"
    "correction instead, --no-residual neither. --direct adds the direct FE solve\n"
    "(K - w^2 M + i w C), C = M Phi diag(2 zeta w) Phi' M over all modes, and its error.\n"
    "--convergence prints the input-point error of free modes alone, of free modes with\n"
    "residual modes and of Craig-Bampton against the direct solve for several N. Writes\n"
    "DIR/frf.csv (freq_hz and per pair mag, phase_deg, re, im), DIR/frf.png, and with\n"
    "--convergence DIR/convergence.csv.\n";

static int fr_frf_pair_add(frFrfCli *r, fbFrfPoint in, fbFrfPoint out) {
  if (r->npair == FR_FRF_MAX_PAIRS) return 0;
  r->in[r->npair] = in;
  r->out[r->npair++] = out;
  return 1;
}

/* The preset's pairs at the mounts, after the pairs given before it (0 if not a preset). */
static int fr_frf_preset(frFrfCli *r, const char *v) {
  static const int dest[4] = {9101, 9102, 9103, 9104};
  int ipi = !strcmp(v, "ipi");
  if (!ipi && strcmp(v, "tpi")) return 0;
  if (!r->nmount) return 1; /* the name checked; the pairs once the mounts are known */
  fbFrfPoint in[FR_FRF_MAX_PAIRS], out[FR_FRF_MAX_PAIRS];
  size_t tail = r->npair - r->preset_at;
  memcpy(in, r->in + r->preset_at, tail * sizeof *in);
  memcpy(out, r->out + r->preset_at, tail * sizeof *out);
  r->npair = r->preset_at;
  for (size_t m = 0; m < r->nmount; m++)
    for (int q = 0; q < (ipi ? 1 : 4); q++)
      fr_frf_pair_add(r, (fbFrfPoint){r->mounts[m], 2},
                      (fbFrfPoint){ipi ? r->mounts[m] : dest[q], 2});
  for (size_t k = 0; k < tail; k++)
    fr_frf_pair_add(r, in[k], out[k]);
  return 1;
}

/* --output NODE:DIR[,NODE:DIR...] against the input given. */
static int fr_frf_outputs(frFrfCli *r, const char *v) {
  char buf[4096];
  snprintf(buf, sizeof buf, "%s", v);
  for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
    fbFrfPoint p;
    if (!fb_frf_point_parse(t, &p) || !fr_frf_pair_add(r, r->input, p)) return 0;
  }
  return 1;
}

static int fr_frf_value(frFrfCli *r, const char *o, const char *v) {
  char *end;
  if (!strcmp(o, "--out")) {
    r->outdir = v;
  } else if (!strcmp(o, "--input")) {
    if (!fb_frf_point_parse(v, &r->input))
      return fr_cli_usage("frf", "--input: expected NODE:DIR (DIR x y z rx ry rz), found '%s'", v);
    r->has_input = 1;
  } else if (!strcmp(o, "--output")) {
    if (!r->has_input) return fr_cli_usage("frf", "--output: give --input first");
    if (!fr_frf_outputs(r, v))
      return fr_cli_usage("frf",
                          "--output: expected NODE:DIR[,NODE:DIR...] (at most %d), "
                          "found '%s'",
                          FR_FRF_MAX_PAIRS, v);
  } else if (!strcmp(o, "--preset")) {
    if (!fr_frf_preset(r, v))
      return fr_cli_usage("frf", "--preset: expected ipi or tpi, found '%s'", v);
    r->preset = v;
    r->preset_at = r->npair;
  } else if (!strcmp(o, "--vehicle")) {
    r->vehicle = v;
  } else if (!strcmp(o, "--range")) {
    if (sscanf(v, "%lf:%lf", &r->f0, &r->f1) != 2 || !(r->f0 > 0) || !(r->f1 > r->f0))
      return fr_cli_usage("frf", "--range: expected F0:F1 with 0 < F0 < F1 [Hz], found '%s'", v);
  } else if (!strcmp(o, "--step")) {
    r->df = strtod(v, &end);
    if (*end || !(r->df > 0))
      return fr_cli_usage("frf", "--step: expected DF > 0 [Hz], found '%s'", v);
  } else if (!strcmp(o, "--modes") || !strcmp(o, "--blocks")) {
    int modes = !strcmp(o, "--modes");
    if (fr_cli_count("frf", o, v, 1, modes ? 2000 : 20, modes ? &r->nmodes : &r->blocks)) return 2;
  } else if (!strcmp(o, "--method")) {
    if (strcmp(v, "free") && strcmp(v, "cb"))
      return fr_cli_usage("frf", "--method: expected free or cb, found '%s'", v);
    r->cb = !strcmp(v, "cb");
  } else {
    return fr_cli_usage("frf", "unknown option '%s'", o);
  }
  return -1;
}

static int fr_frf_args(int argc, char **argv, frFrfCli *r) {
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i];
    int used = fr_body_cli_option("frf", argc, argv, &i, &r->body);
    if (used < 0) return 2;
    if (used || !strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (!strcmp(o, "--direct") || !strcmp(o, "--convergence") || !strcmp(o, "--residual") ||
        !strcmp(o, "--residual-vector") || !strcmp(o, "--no-residual")) {
      if (!strcmp(o, "--direct"))
        r->direct = 1;
      else if (!strcmp(o, "--residual"))
        r->residual = 1;
      else if (!strcmp(o, "--residual-vector"))
        r->residual = 2;
      else if (!strcmp(o, "--no-residual"))
        r->residual = 0;
      else
        r->convergence = 1;
      continue;
    }
    if (o[0] != '-') {
      if (r->body.path) return fr_cli_usage("frf", "unexpected argument '%s'", o);
      r->body.path = o;
      continue;
    }
    if (i + 1 >= argc) return fr_cli_usage("frf", "%s: expected a value", o);
    int rc = fr_frf_value(r, o, argv[++i]);
    if (rc >= 0) return rc;
  }
  if (!r->body.path) return fr_cli_usage("frf", "expected a BODY deck");
  if (!r->outdir &&
      !(r->outdir = fr_cli_default_out("frf", r->body.path, "", r->outbuf, sizeof r->outbuf)))
    return 2;
  if (!r->outdir[0]) return fr_cli_usage("frf", "--out: expected a folder");
  if (r->npair == 0 && !r->preset)
    return fr_cli_usage("frf", "expected --input and --output, or --preset");
  if (r->vehicle && !r->preset && !r->cb && !r->convergence)
    return fr_cli_usage("frf", "--vehicle: its strut mounts serve --preset, --method cb and "
                               "--convergence, none given");
  if (r->body.constrained) return fr_cli_usage("frf", "--constrained: the FRF is of the free body");
  if (r->residual > 0 && r->cb)
    return fr_cli_usage("frf", "--residual and --residual-vector correct free modes; "
                               "Craig-Bampton has its own static modes");
  if (r->residual < 0) r->residual = r->cb ? 0 : 2; /* the default: residual modes */
  if (r->blocks && r->residual != 2)
    return fr_cli_usage("frf", "--blocks: only with residual modes (--residual-vector)");
  return -1;
}

/* Modal model of the kind asked for, with n modes (free: elastic; cb: fixed-interface), and
 * with --residual-vector the residual modes of every point of the pairs. */
frStatus fr_frf_modal_model(const frFrfCli *r, const fbFeModel *fe, int cb, size_t n, fbModal **m,
                            frError *err) {
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = n;
  fbError fe_err;
  fbStatus st;
  if (cb) {
    o.interface_ids = r->mounts;
    o.ninterface = r->nmount;
    st = fb_modes_craig_bampton(fe, &o, m, NULL, &fe_err);
  } else { /* the residual modes of every point of the pairs, each once */
    fbFrfPoint pts[2 * FR_FRF_MAX_PAIRS];
    size_t np = 0;
    for (size_t p = 0; p < 2 * r->npair; p++) {
      fbFrfPoint q = p < r->npair ? r->in[p] : r->out[p - r->npair];
      size_t k = 0;
      while (k < np && !(pts[k].node == q.node && pts[k].dof == q.dof))
        k++;
      if (k == np) pts[np++] = q;
    }
    st = fb_modes_solve_residual(fe, &o, pts, np, r->residual == 2 ? r->blocks : 0, m, NULL,
                                 &fe_err);
  }
  return st == FB_OK ? FR_OK : fr_error_from_fb(err, &fe_err);
}

/* The direct solve of every pair into re, im (nf x npair): one solve per frequency and input,
 * shared by all the pairs with that input. */
static frStatus fr_frf_eval_direct(const frFrfCli *r, const fbFrfDirect *d, double *re, double *im,
                                   frError *err) {
  size_t np = r->npair;
  double *tr = malloc((r->nf * np + 1) * sizeof *tr), *ti = malloc((r->nf * np + 1) * sizeof *ti);
  size_t *idx = malloc((np + 1) * sizeof *idx);
  fbFrfPoint *outs = malloc((np + 1) * sizeof *outs);
  char *done = calloc(np + 1, 1);
  frStatus st = tr && ti && idx && outs && done
                    ? FR_OK
                    : fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
  fbError fe_err;
  for (size_t p = 0; p < np && st == FR_OK; p++) {
    if (done[p]) continue;
    size_t nq = 0;
    for (size_t q = p; q < np; q++)
      if (r->in[q].node == r->in[p].node && r->in[q].dof == r->in[p].dof) {
        idx[nq] = q, outs[nq++] = r->out[q];
        done[q] = 1;
      }
    if (fb_frf_direct(d, r->in[p], outs, nq, r->f, r->nf, tr, ti, &fe_err) != FB_OK) {
      st = fr_error_from_fb(err, &fe_err);
      break;
    }
    for (size_t k = 0; k < r->nf; k++)
      for (size_t o = 0; o < nq; o++) {
        re[k * np + idx[o]] = tr[k * nq + o];
        im[k * np + idx[o]] = ti[k * nq + o];
      }
  }
  free(tr), free(ti), free(idx), free(outs), free(done);
  return st;
}

/* FRFs of every pair from modal model m (or the direct solve when d) into re, im (nf x npair). */
frStatus fr_frf_eval(const frFrfCli *r, const fbModal *m, const fbFrfDirect *d, double *re,
                     double *im, frError *err) {
  if (!m) return fr_frf_eval_direct(r, d, re, im, err);
  double *tr = malloc(r->nf * sizeof *tr), *ti = malloc(r->nf * sizeof *ti);
  if (!tr || !ti) {
    free(tr), free(ti);
    return fr_error_set(err, FR_ERR_NOMEM, "frf: out of memory");
  }
  frStatus st = FR_OK;
  fbError fe_err;
  for (size_t p = 0; p < r->npair && st == FR_OK; p++) {
    fbStatus s = fb_frf_modal(m, r->in[p], &r->out[p], 1, r->f, r->nf, 1, 0, tr, ti, &fe_err);
    /* the dropped modes' static correction -w^2 res (their residual modes are in m) */
    double res = 0;
    if (s == FB_OK && m && r->residual == 1 && !strcmp(m->method, "free"))
      s = fb_frf_residual(r->fe, m, r->in[p], &r->out[p], 1, &res, &fe_err);
    for (size_t k = 0; s == FB_OK && res != 0.0 && k < r->nf; k++)
      tr[k] -= pow(FB_TWO_PI * r->f[k], 2) * res;
    if (s != FB_OK) st = fr_error_from_fb(err, &fe_err);
    for (size_t k = 0; st == FR_OK && k < r->nf; k++) {
      re[k * r->npair + p] = tr[k];
      im[k * r->npair + p] = ti[k];
    }
  }
  free(tr), free(ti);
  return st;
}

/* The options against the loaded body, before any work: the points of the pairs (and of
 * Craig-Bampton's interface) are grids, the mode counts fit the DOFs. */
static frStatus fr_frf_check(const frFrfCli *r, const fbFeModel *fe, frError *err) {
  const int *mounts = r->mounts;
  char opt[64];
  frStatus st = FR_OK;
  for (size_t p = 0; st == FR_OK && p < 2 * r->npair; p++) {
    int in = p < r->npair, node = in ? r->in[p].node : r->out[p - r->npair].node;
    if (r->preset)
      snprintf(opt, sizeof opt, "--preset %s", r->preset);
    else
      snprintf(opt, sizeof opt, "%s", in ? "--input" : "--output");
    st = fr_body_cli_check_ids("frf", opt, &r->body, fe, &node, 1, err);
  }
  if (st == FR_OK && (r->cb || r->convergence))
    st = fr_body_cli_check_ids("frf",
                               r->cb ? "--method cb (interface: the strut mounts)"
                                     : "--convergence (Craig-Bampton at the strut mounts)",
                               &r->body, fe, mounts, r->nmount, err);
  /* --convergence takes up to 80 free and 40 fixed-interface modes */
  size_t nfree = r->convergence && r->nmodes < 80 ? 80 : r->nmodes;
  if (st == FR_OK && !r->cb)
    st = fr_body_cli_check_modes("frf",
                                 r->convergence   ? "--modes, --convergence (80)"
                                 : r->modes_given ? "--modes"
                                                  : "--modes (default 40)",
                                 &r->body, fe, nfree, 6, NULL, 0, err);
  if (st == FR_OK && (r->cb || r->convergence))
    st = fr_body_cli_check_modes("frf", "--modes (Craig-Bampton)", &r->body, fe,
                                 r->cb ? r->nmodes : 40, 0, mounts, r->nmount, err);
  return st;
}

/* The strut mounts, where a preset or Craig-Bampton needs them: the vehicle's body.mounts,
 * else the deck's four nodes 9001-9004 (with a warning); refused where neither. */
static frStatus fr_frf_mounts(frFrfCli *r, const fbFeModel *fe, frError *err) {
  int need = r->preset || r->cb || r->convergence;
  const char *what = r->preset ? "--preset" : r->cb ? "--method cb" : "--convergence";
  if (need && r->vehicle) {
    int nodes[FR_BODY_NODE_MAX];
    size_t n;
    frStatus st = fr_body_cli_vehicle("frf", r->vehicle, &r->body, fe, nodes, &n, err);
    if (st != FR_OK) return st;
    memcpy(r->mounts, nodes, sizeof r->mounts); /* body.mounts come first */
    r->nmount = FR_MOUNT_COUNT;
  } else if (need) {
    r->nmount = fr_body_cli_deck_mounts("frf", what, fe, r->mounts);
    if (r->nmount != FR_MOUNT_COUNT)
      return fr_error_set(err, FR_ERR_USAGE,
                          "frf: %s needs --vehicle (the strut mounts: %s has %zu of the nodes "
                          "9001-9004)",
                          what, r->body.path, r->nmount);
  }
  if (r->preset) fr_frf_preset(r, r->preset);
  return FR_OK;
}

/* The command's own output files (a rerun removes those it does not write again). */
static const char *const fr_frf_files[] = {"frf.csv", "frf.png", "convergence.csv", NULL};

static int fr_frf_main(int argc, char **argv, const frCli *cli) {
  frFrfCli r;
  memset(&r, 0, sizeof r);
  r.f0 = 1.0, r.f1 = 200.0, r.df = 1.0;
  r.residual = -1; /* not given */
  int rc = fr_frf_args(argc, argv, &r);
  if (rc >= 0) return rc;
  r.modes_given = r.nmodes > 0;
  if (!r.nmodes) r.nmodes = 40;
  if (!r.blocks) r.blocks = 2;
  r.nf = (size_t)floor((r.f1 - r.f0) / r.df + 1e-9) + 1;
  if (r.nf > 100000)
    return fr_cli_usage("frf", "--range, --step: expected at most 100000 frequencies, found %zu",
                        r.nf);
  frError err;
  fr_error_clear(&err);
  fbBdfDeck *deck = NULL;
  fbFeModel *fe = NULL;
  frStatus st = fr_body_cli_load(&r.body, &deck, &fe, &err);
  if (st == FR_OK) st = fr_frf_mounts(&r, fe, &err);
  if (st == FR_OK) st = fr_frf_check(&r, fe, &err);
  /* the output folder made and tested before the work; the files go to its staging folder
     and appear together, or not at all */
  frOutStage stage;
  int staged = st == FR_OK && (st = fr_cli_stage_begin(&stage, r.outdir, &err)) == FR_OK;
  if (staged) r.outdir = stage.stage;
  r.f = malloc(r.nf * sizeof *r.f);
  if (st == FR_OK && !r.f) st = fr_error_set(&err, FR_ERR_NOMEM, "frf: out of memory");
  for (size_t k = 0; st == FR_OK && k < r.nf; k++)
    r.f[k] = r.f0 + r.df * (double)k;
  r.fe = fe;
  if (st == FR_OK) st = fr_frf_run(&r, cli, fe, &err);
  if (st == FR_OK)
    st = fr_cli_stage_publish(&stage, fr_frf_files, &err);
  else if (staged)
    fr_cli_stage_abort(&stage);
  free(r.f);
  fb_fe_free(fe);
  fb_bdf_free(deck);
  return st == FR_OK ? 0 : fr_cli_fail(&err);
}

const frCommand fr_cmd_frf = {"frf",
                              "inertance FRFs of a flexible body (IPI, TPI), modal and "
                              "direct",
                              fr_frf_help, fr_frf_main};
