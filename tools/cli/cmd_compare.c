/* flexride compare: a scenario run with the body rigid and flexible (the same road, settle and
 * step; the two runs at once in two threads, each as flexride run makes it) into DIR/rigid/
 * and DIR/flexible/, then their metrics side by side with the difference in % and overlay
 * plots per seat into DIR. Arguments -> library calls. */
#include <jansson.h>
#include <ode/ode.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cmd_compare.h"

#define FR_CMP_MAX_SET 64

static const char fr_cmp_help[] =
    "SCENARIO.yaml [--out DIR] [--set KEY=VALUE]... [--quiet]\n\n"
    "Runs the scenario twice, with body.type=rigid and with body.type=flexible appended to\n"
    "the overrides (same road, same settle, same step; the two runs at once, each giving the\n"
    "same results bit for bit as flexride run of it), and prints per measurement point and\n"
    "direction rmsi_peak, rmsi_mean, a_w and vdv, and per corner the peak knuckle\n"
    "accelerations x y z: rigid, flexible and the difference 100 (flexible - rigid) / rigid\n"
    "in % ('-' where the rigid value is 0). The scenario's vehicle needs a body section.\n\n"
    "Options:\n"
    "  --out DIR        output folder (default out/<scenario name>/ in the working folder)\n"
    "  --set KEY=VALUE  override a scenario or vehicle key in both runs, repeatable, as for\n"
    "                   flexride run (body.modes=40, vehicle.front.anti_roll_bar.stiffness=12000)\n"
    "  --quiet, -q      no progress bar and no table\n\n"
    "Writes DIR/rigid/ and DIR/flexible/ (each run's channels.csv, spectra.csv, summary.json\n"
    "and plots, as flexride run writes them), DIR/compare.csv (point,dir,metric,\n"
    "rigid[m/s^2; vdv m/s^1.75],flexible[...],diff[%]; knuckles as point FL_knuckle ...\n"
    "with metric peak; diff[%] empty\n"
    "where the rigid value is 0), DIR/summary.json ('rigid', 'flexible' and 'diff_pct', each\n"
    "point -> dir -> metric; 'runs': each run's folder, status, versions and resolved inputs;\n"
    "versions, status, overrides, plots, warnings) and per seat (driver_seat and rear_seat,\n"
    "else the first two measurement points) SEAT_acceleration.png (z and x in time) and\n"
    "SEAT_psd.png (Welch PSD weighted Wk for z, Wd for x, 0.5-100 Hz), rigid and flexible\n"
    "on each.\n\n"
    "Exit codes: 0 ok; 1 a run failed (what exists is written: both runs' folders, the\n"
    "summary with status \"failed\" and the error); 2 bad input or usage, in either run's\n"
    "inputs (file:line:col: key: expected ..., found ...; nothing written).\n";

/* Warnings name the run they come from: the label of the thread's run (NULL: the
 * comparison's own). */
static _Thread_local const char *fr_cmp_label;

static void fr_cmp_log(frLogLevel level, const char *msg, void *user) {
  (void)user;
  if (level < FR_LOG_WARNING) return;
  fprintf(stderr, "flexride: %s%s%s%s\n", level == FR_LOG_WARNING ? "warning: " : "",
          fr_cmp_label ? fr_cmp_label : "", fr_cmp_label ? " run: " : "", msg);
}

/* One progress bar for both runs: the mean of their fractions. */
typedef struct frCmpProgress {
  pthread_mutex_t lock;
  double f[2];
  frProgress bar;
} frCmpProgress;

static void fr_cmp_progress(double fraction, void *user) {
  frCmpRun *u = user;
  frCmpProgress *p = u->prog;
  pthread_mutex_lock(&p->lock);
  p->f[u->index] = fraction;
  fr_progress_update(&p->bar, 0.5 * (p->f[0] + p->f[1]));
  pthread_mutex_unlock(&p->lock);
}

/* Run u to its end and write its files into its staging folder: u->st the outcome. */
static void fr_cmp_go(frCmpRun *u) {
  fr_cmp_label = u->label;
  frError run_err;
  fr_error_clear(&run_err);
  frStatus rs = fr_run_go(u->r, fr_cmp_progress, u, &run_err);
  u->st = fr_run_results(u->r, &u->res, &u->err);
  if (u->st == FR_OK && rs == FR_OK) u->st = fr_run_check_step(u->c, u->sets, u->res, &u->err);
  if (u->st == FR_OK) u->st = fr_run_results_write(u->c, u->res, u->stage.stage, &u->err);
  if (rs != FR_OK) { /* the run's error, and the write's where that failed too */
    if (u->st != FR_OK) fr_cli_error_also(&run_err, &u->err);
    u->st = rs, u->err = run_err;
  }
}

/* The second thread: ODE's data for it (see flexride/run.h), then the run. */
static void *fr_cmp_thread(void *arg) {
  frCmpRun *u = arg;
  if (!dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    u->st = fr_error_set(&u->err, FR_ERR_ODE, "%s run: ODE data for its thread", u->label);
    return NULL;
  }
  fr_cmp_go(u);
  dCleanupODEAllDataForThread();
  return NULL;
}

/* DIR and DIR/<label> made and staged before any work (an output folder that cannot be made
 * or written is bad input). */
static frStatus fr_cmp_stages(const char *out, frOutStage *top, frCmpRun run[2], frError *err) {
  frStatus st = fr_cli_stage_begin(top, out, err);
  char sub[4200];
  for (int i = 0; i < 2 && st == FR_OK; i++) {
    st = fr_path_join(sub, sizeof sub, out, run[i].label, err);
    if (st == FR_OK) st = fr_cli_stage_begin(&run[i].stage, sub, err);
    run[i].staged = st == FR_OK;
  }
  return st;
}

/* Run u's case loaded and its run made, streaming channels.csv into its staging folder: the
 * input errors of its scenario, vehicle and channels. */
static frStatus fr_cmp_make(const char *scenario, frCmpRun *u, frError *err) {
  fr_cmp_label = u->label;
  frStatus st = fr_app_case_load(scenario, u->sets, &u->c, err);
  if (st == FR_OK && !fr_case_body_model(u->c))
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: vehicle: expected a vehicle with a body section (body.model, "
                      "body.mounts, body.points) to compare rigid and flexible, found %s without "
                      "one",
                      scenario, fr_case_vehicle_path(u->c));
  if (st == FR_OK) st = fr_run_make(u->c, NULL, &u->r, err);
  if (st == FR_OK) st = fr_run_stream_channels(u->r, u->stage.stage, err);
  fr_cmp_label = NULL;
  return st;
}

/* Both runs: the rigid one (the quicker to load) made first and stepped in a second thread
 * while the flexible case loads (its modes are solved at load) and runs in this thread. An
 * input error of the flexible case waits for the rigid run, whose staged files are then
 * discarded: nothing is written. */
static frStatus fr_cmp_run_both(const char *scenario, frCmpRun run[2], frError *err) {
  frStatus st = fr_cmp_make(scenario, &run[0], err);
  if (st != FR_OK) return st;
  pthread_t th;
  int threaded = pthread_create(&th, NULL, fr_cmp_thread, &run[0]) == 0;
  st = fr_cmp_make(scenario, &run[1], err);
  if (st == FR_OK && !threaded) fr_cmp_go(&run[0]);
  if (st == FR_OK) fr_cmp_go(&run[1]);
  fr_cmp_label = NULL;
  if (threaded) pthread_join(th, NULL);
  return st;
}

/* The comparison: table rows, compare.csv, plots and summary.json into the top stage.
 * Returns the comparison's outcome (a failed run's, else a write's). *rows gets the rows. */
static frStatus fr_cmp_report(const char *scenario, const char *const *user_sets,
                              const frOutStage *top, frCmpRun run[2], frCmpRow **rows, size_t *nrow,
                              frError *err) {
  frRunResults *rg = run[0].res, *fx = run[1].res;
  frStatus st = FR_OK;
  char msg[2100] = "";
  for (int i = 0; i < 2; i++)
    if (run[i].st != FR_OK) {
      if (st == FR_OK) st = run[i].st;
      size_t l = strlen(msg);
      snprintf(msg + l, sizeof msg - l, "%s%s run: %s", l ? "; " : "", run[i].label,
               run[i].err.msg[0] ? run[i].err.msg : fr_status_str(run[i].st));
    }
  *rows = NULL, *nrow = 0;
  json_t *warn = json_array();
  size_t seat[2], nseat = 0;
  int both = st == FR_OK && rg && fx && rg->has_metrics && fx->has_metrics;
  if (both && (*rows = malloc(fr_cmp_rows_max(rg) * sizeof **rows)))
    *nrow = fr_cmp_rows(rg, fx, *rows, fr_cmp_rows_max(rg));
  frError werr;
  fr_error_clear(&werr);
  frStatus ws = *nrow ? fr_cmp_write_csv(top->stage, *rows, *nrow, &werr) : FR_OK;
  if (*nrow) nseat = fr_cmp_seats(rg, seat);
  if (*nrow && fr_case_plots(run[0].c))
    fr_cmp_plots(top->stage, rg, fx, seat, nseat, fr_case_rate(run[0].c), warn);
  if (st == FR_OK && ws != FR_OK) st = ws, snprintf(msg, sizeof msg, "%s", werr.msg);
  frCmpSummary s = {top->stage, scenario, user_sets, {&run[0], &run[1]}, *rows, *nrow, seat, nseat,
                    warn,       st,       msg};
  ws = fr_cmp_write_summary(&s, &werr);
  json_decref(warn);
  if (st == FR_OK && ws != FR_OK) st = ws, snprintf(msg, sizeof msg, "%s", werr.msg);
  if (st != FR_OK) fr_error_set(err, st, "%s", msg);
  return st;
}

/* The arguments: scenario, --out, the user's --set (sets[nset], NULL-terminated). 0, or the
 * usage error's exit code. */
static int fr_cmp_args(int argc, char **argv, const char **scenario, const char **out,
                       const char **sets, int *nset) {
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) continue;
    if (!strcmp(argv[i], "--out") || !strcmp(argv[i], "--set")) {
      if (i + 1 >= argc) return fr_cli_usage("compare", "%s: expected a value", argv[i]);
      if (argv[i][2] == 'o')
        *out = argv[++i];
      else if (*nset < FR_CMP_MAX_SET)
        sets[(*nset)++] = argv[++i];
      else
        return fr_cli_usage("compare", "--set: at most %d overrides", FR_CMP_MAX_SET);
    } else if (argv[i][0] == '-') {
      return fr_cli_usage("compare", "unknown option '%s'", argv[i]);
    } else if (!*scenario) {
      *scenario = argv[i];
    } else {
      return fr_cli_usage("compare", "unexpected argument '%s'", argv[i]);
    }
  }
  sets[*nset] = NULL;
  if (!*scenario) return fr_cli_usage("compare", "expected a scenario file");
  return 0;
}

/* The files flexride run writes (a rerun removes those it does not write again). */
static const char *const fr_cmp_run_outputs[] = {"channels.csv",        "spectra.csv",
                                                 "summary.json",        "seat_accelerations.png",
                                                 "knuckle_spectra.png", NULL};

/* Put every staged folder in place (input errors: remove them, nothing written); the first
 * failure to publish into *err where st is FR_OK. The top folder's own files: compare.csv,
 * summary.json and the plots of the seats. */
static frStatus fr_cmp_finish(frStatus st, frOutStage *top, frCmpRun run[2], size_t nrow,
                              frError *err) {
  int input = fr_status_exit_code(st) == 2;
  for (int i = 0; i < 2; i++) { /* the runs' folders first: aborted, they go before DIR */
    if (!run[i].staged) continue;
    frError perr;
    fr_error_clear(&perr);
    frStatus ps = FR_OK;
    if (input)
      fr_cli_stage_abort(&run[i].stage);
    else
      ps = fr_cli_stage_publish(&run[i].stage, fr_cmp_run_outputs, &perr);
    if (st == FR_OK && ps != FR_OK) st = ps, *err = perr;
  }
  if (!top->stage[0]) return st;
  if (input) {
    fr_cli_stage_abort(top);
    return st;
  }
  char plot[4][64];
  const char *owned[7] = {"compare.csv", "summary.json", NULL};
  size_t seat[2], nseat = nrow ? fr_cmp_seats(run[0].res, seat) : 0, k = 2;
  for (size_t s = 0; s < nseat; s++) {
    fr_cmp_plot_names(run[0].res->point[seat[s]].name, plot[2 * s], plot[2 * s + 1]);
    owned[k++] = plot[2 * s], owned[k++] = plot[2 * s + 1];
  }
  owned[k] = NULL;
  frError perr;
  fr_error_clear(&perr);
  frStatus ps = fr_cli_stage_publish(top, owned, &perr);
  if (st == FR_OK && ps != FR_OK) st = ps, *err = perr;
  return st;
}

static void fr_cmp_free(frCmpRun run[2]) {
  for (int i = 0; i < 2; i++) {
    fr_run_results_free(run[i].res);
    fr_run_free(run[i].r);
    fr_case_free(run[i].c);
  }
}

static int fr_cmp_main(int argc, char **argv, const frCli *cli) {
  const char *scenario = NULL, *out = NULL, *sets[FR_CMP_MAX_SET + 1];
  const char *sets_r[FR_CMP_MAX_SET + 2], *sets_f[FR_CMP_MAX_SET + 2];
  int nset = 0, rc = fr_cmp_args(argc, argv, &scenario, &out, sets, &nset);
  if (rc) return rc;
  char outbuf[1024];
  if (!out && !(out = fr_cli_default_out("compare", scenario, "", outbuf, sizeof outbuf))) return 2;
  /* the body's type appended last: it wins over a body.type of the user's */
  memcpy(sets_r, sets, (size_t)nset * sizeof *sets);
  memcpy(sets_f, sets, (size_t)nset * sizeof *sets);
  sets_r[nset] = "body.type=rigid", sets_f[nset] = "body.type=flexible";
  sets_r[nset + 1] = sets_f[nset + 1] = NULL;
  frCmpProgress prog = {.f = {0, 0}};
  pthread_mutex_init(&prog.lock, NULL);
  frCmpRun run[2] = {{.label = "rigid", .sets = sets_r, .prog = &prog, .index = 0},
                     {.label = "flexible", .sets = sets_f, .prog = &prog, .index = 1}};
  fr_log_set_handler(fr_cmp_log, NULL);
  frError err;
  fr_error_clear(&err);
  frOutStage top;
  memset(&top, 0, sizeof top);
  fr_progress_start(&prog.bar, cli, "compare");
  frStatus st = fr_cmp_stages(out, &top, run, &err);
  if (st == FR_OK) st = fr_cmp_run_both(scenario, run, &err);
  frCmpRow *rows = NULL;
  size_t nrow = 0;
  if (st == FR_OK) st = fr_cmp_report(scenario, sets, &top, run, &rows, &nrow, &err);
  fr_progress_end(&prog.bar);
  st = fr_cmp_finish(st, &top, run, nrow, &err);
  if (st == FR_OK && !cli->quiet) fr_cmp_print(rows, nrow);
  if (st == FR_OK && !cli->quiet && run[1].res) fr_cli_print_participation(run[1].res);
  free(rows);
  fr_cmp_free(run);
  pthread_mutex_destroy(&prog.lock);
  fr_cli_install_log(cli);
  if (st != FR_OK) return fr_cli_fail(&err);
  return 0;
}

const frCommand fr_cmd_compare = {"compare",
                                  "run a scenario with the body rigid and flexible, compare",
                                  fr_cmp_help, fr_cmp_main};
