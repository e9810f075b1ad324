/* flexride run: a scenario (vehicle, road, speed) driven at constant speed from static
 * equilibrium; writes channels.csv, spectra.csv, summary.json and PNG plots into --out and
 * prints the ride metrics of the measurement points. Arguments -> library calls. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexride/output.h"
#include "flexride/run.h"

#define FR_RUN_MAX_SET 64

static const char fr_run_help[] =
    "SCENARIO.yaml [--out DIR] [--set KEY=VALUE]... [--quiet]\n\n"
    "Runs the scenario: loads its vehicle (and corner files) and road, builds the vehicle on\n"
    "ODE, solves its static equilibrium at rest (Newton; solver.settle: dynamic for damped\n"
    "steps instead), brings it to speed and runs it in for\n"
    "solver.run_in seconds under the PI speed controller, then records 'duration' seconds at\n"
    "the fixed step solver.dt. Prints the static check (wheel-load sum against the weight,\n"
    "front share against the centre of mass) and RMSI peak and mean, a_w and VDV per\n"
    "measurement point and direction.\n\n"
    "Options:\n"
    "  --out DIR        output folder (default out/<scenario name>/ in the working folder)\n"
    "  --set KEY=VALUE  override a scenario key, repeatable (e.g. solver.dt=0.000125,\n"
    "                   road.1.height=0.02, driver.kp=800); vehicle.KEY=VALUE overrides a key\n"
    "                   of the vehicle file (vehicle.chassis.mass=1500) and, through its axle,\n"
    "                   of a corner file (vehicle.front.spring.rate=32000 sets both front\n"
    "                   corners; the axle's own keys are corner, offset, anti_roll_bar, driven)\n"
    "  --quiet, -q      no progress bar and no metrics table\n\n"
    "Scenario keys (SI unless stated): vehicle (path), speed (km/h), duration (s), x_start (m),\n"
    "damper_scale (-), road (list of features: flat, bar, impulse, ramp, pothole, iso8608,\n"
    "measured, obstacle, kerb, crg), tire_slices (1-16), solver.dt (s, 0.00025),\n"
    "solver.settle (static or dynamic), solver.settle_max (s, 20, at most 600; dynamic),\n"
    "solver.settle_tol (m/s, 1e-4), solver.run_in (s, 1, at most 60), solver.check_step (false:\n"
    "true repeats the run at dt/2 and prints the largest change of every seat metric, warned\n"
    "above 1 %), driver.kp (N m s/m, 400), driver.ki (N m/m, 2000), output.rate (Hz, 2000,\n"
    "at least 500: the Wk/Wd band's 80 Hz at 0.16 of it), output.rmsi_window (s, 0.04),\n"
    "output.plots (true), output.channels (all; names or groups such as [seats, knuckles]).\n"
    "docs/input-files.md lists every key, the road feature keys,\n"
    "and the vehicle and corner files.\n\n"
    "Writes DIR/channels.csv (time, position, speed, drive torque; accelerations x y z of the\n"
    "measurement points, knuckles and wheel centres; strut, spring, damper, stop and tire\n"
    "forces; strut and wheel travel; effective road), spectra.csv (Fourier amplitude |X| dt\n"
    "of the knuckle vertical accelerations [m/s^2/Hz]), summary.json (static equilibrium, ride\n"
    "heights, metrics per point and direction, peak knuckle accelerations, resolved inputs,\n"
    "versions, warnings),\n"
    "seat_accelerations.png and knuckle_spectra.png.\n\n"
    "Warnings (stderr and summary.json 'warnings', one line per corner and kind): wheel\n"
    "lift-off, bump/rebound stop contact, strut bottomed or topped out, the speed outside the\n"
    "larger of 2 % and 0.3 m/s, a strut at static within 5 mm of a stop, an obstacle reached\n"
    "during the run-in or not within the record, solver.dt above 80 % of an explicit element's\n"
    "stability bound (with a step that keeps it within).\n\n"
    "Exit codes: 0 ok; 1 the run failed (not settled within solver.settle_max, wheel loads\n"
    "more than 0.1 % off the weight, diverged, chassis above 50 g, a body above 20 m/s\n"
    "relative to the chassis, the speed more than the larger of 25 % and 1 m/s off, a step\n"
    "too large (the seats ringing at the step's Nyquist rate in the run-in on the flat road,\n"
    "above 0.005 m/s^2 rms): the\n"
    "message names the element and the time; channels.csv with the rows so far and\n"
    "summary.json with status \"failed\" and the error are written); 2 bad input or usage\n"
    "(file:line:col: key: expected ..., found ...; nothing written); 143 (130) stopped by\n"
    "SIGTERM (SIGINT): the staging folder removed, nothing written.\n";

static void fr_run_progress(double f, void *user) { fr_progress_update(user, f); }

/* The static check and the metrics table, from the results. */
static void fr_run_print(const frRunResults *res) {
  const frRunStatic *st = &res->stat;
  if (res->has_static) {
    printf("static: wheel loads sum %.1f N (weight %.1f N, error %.2e), front share %.5f (CG "
           "%.5f)\n",
           st->wheel_load_sum, st->weight, st->wheel_load_sum_error, st->front_share,
           st->front_share_from_cg);
    static const char *const corners[4] = {"FL", "FR", "RL", "RR"};
    printf("ride heights (body at the design wheel centre above the ground, and above the wheel "
           "centre):");
    for (size_t c = 0; c < st->ncorner && c < 4; c++)
      printf(" %s %.4f m (%+.4f m)", corners[c], st->body_point_height[c],
             st->body_above_wheel_centre[c]);
    printf("\n");
  }
  if (!res->has_metrics) return;
  printf("%-16s %-3s %12s %12s %12s %12s\n", "point", "dir", "rmsi_peak", "rmsi_mean", "a_w",
         "vdv");
  printf("%-16s %-3s %12s %12s %12s %12s\n", "", "", "[m/s^2]", "[m/s^2]", "[m/s^2]", "[m/s^1.75]");
  static const char *const ax[3] = {"x", "y", "z"};
  for (size_t p = 0; p < res->npoint; p++)
    for (int k = 0; k < 3; k++) {
      const frChannelMetrics *m = &res->point[p].axis[k];
      printf("%-16s %-3s %12.5f %12.5f %12.5f %12.5f\n", res->point[p].name, ax[k], m->rmsi_peak,
             m->rmsi_mean, m->a_w, m->vdv);
    }
  fr_cli_print_participation(res);
  if (!res->has_check) return;
  printf("step check: the largest change of each metric at half the step (%.6g s), the step's "
         "own error about twice it\n",
         res->check_dt);
  printf("%-14s %10s  %s\n", "metric", "change[%]", "at");
  for (int j = 0; j < FR_CHECK_METRICS; j++) {
    const frStepChange *c = &res->check[j];
    printf("%-14s %+10.4f  %s %s\n", c->metric, 100.0 * c->change, c->point, ax[c->axis]);
  }
}

/* Load, run and write into dir: the library's in-memory run; *res gets the results (NULL
 * where the run could not be made). A failed run still writes its record and summary. */
static frStatus fr_run_case(const char *scenario, const char *const *sets, const char *dir,
                            frProgress *prog, frRunResults **res, frError *err) {
  frCase *c = NULL;
  frRun *r = NULL;
  *res = NULL;
  frStatus st = fr_app_case_load(scenario, sets, &c, err);
  if (st == FR_OK) st = fr_run_make(c, NULL, &r, err);
  if (st == FR_OK) st = fr_run_stream_channels(r, dir, err); /* written while the run steps */
  if (st == FR_OK) {
    frError run_err;
    fr_error_clear(&run_err);
    frStatus rs = fr_run_go(r, fr_run_progress, prog, &run_err);
    st = fr_run_results(r, res, err);
    if (st == FR_OK && rs == FR_OK) st = fr_run_check_step(c, sets, *res, err);
    if (st == FR_OK) st = fr_run_results_write(c, *res, dir, err);
    if (rs != FR_OK) { /* the run's error, and the write's where that failed too */
      if (st != FR_OK) fr_cli_error_also(&run_err, err);
      st = rs, *err = run_err;
    }
  }
  fr_run_free(r);
  fr_case_free(c);
  return st;
}

/* The files flexride run writes: a rerun removes those it does not write again. */
static const char *const fr_run_outputs[] = {"channels.csv",        "spectra.csv",
                                             "summary.json",        "seat_accelerations.png",
                                             "knuckle_spectra.png", NULL};

static int fr_run_main(int argc, char **argv, const frCli *cli) {
  const char *scenario, *out, *sets[FR_RUN_MAX_SET + 1];
  char outbuf[1024];
  int rc = fr_cli_scenario_args("run", argc, argv, &scenario, &out, outbuf, sizeof outbuf, sets,
                                FR_RUN_MAX_SET);
  if (rc >= 0) return rc;
  frError err;
  fr_error_clear(&err);
  /* the output folder is made and tested before the work; the files go to its staging folder
     and appear together (a failed run's partial channels and summary included) */
  frOutStage stage;
  if (fr_cli_stage_begin(&stage, out, &err) != FR_OK) return fr_cli_fail(&err);
  frProgress prog;
  fr_progress_start(&prog, cli, "run");
  frRunResults *res = NULL;
  frStatus st = fr_run_case(scenario, sets, stage.stage, &prog, &res, &err);
  fr_progress_end(&prog);
  if (fr_status_exit_code(st) == 2) {
    fr_cli_stage_abort(&stage);
  } else {
    frError perr;
    fr_error_clear(&perr);
    frStatus ps = fr_cli_stage_publish(&stage, fr_run_outputs, &perr);
    if (st == FR_OK && ps != FR_OK) st = ps, err = perr;
  }
  if (st == FR_OK && !cli->quiet) fr_run_print(res);
  fr_run_results_free(res);
  if (st != FR_OK) return fr_cli_fail(&err);
  return 0;
}

const frCommand fr_cmd_run = {"run", "run a scenario: vehicle over a road at speed", fr_run_help,
                              fr_run_main};
