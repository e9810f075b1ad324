/* flexride rig: the four-poster rig of a scenario with a rig: section: the vehicle at rest on
 * four posts driven by the rig's input from its static equilibrium; writes what flexride run
 * writes and transmissibility.csv (H1 from each post to each measurement point). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexride/output.h"
#include "flexride/rig.h"
#include "flexride/run.h"

#define FR_RIG_MAX_SET 64

static const char fr_rig_help[] =
    "SCENARIO.yaml [--out DIR] [--set KEY=VALUE]... [--quiet]\n\n"
    "The four-poster rig: the scenario's vehicle at rest (no speed, no drive torque) with each\n"
    "tire on a plate whose height the rig: section prescribes, from the static equilibrium\n"
    "(the tires at rest: their slip states hold the contact patch on the plate as a carcass\n"
    "spring and damper). The record is a run's (channels.csv: <corner>_road_height is the\n"
    "post's displacement; spectra.csv, summary.json, plots) and transmissibility.csv (and\n"
    "transmissibility.png, from the FL post): the H1\n"
    "estimate G_xy / G_xx (Welch, periodic Hann windows of rig.transmissibility.segment s,\n"
    "default 8, overlapping by rig.transmissibility.overlap, default 0.75, the last segment\n"
    "ending at the record's end) from each post's vertical acceleration to each measurement\n"
    "point's, per post and point: |H| [-] (the displacement transmissibility), phase [deg]\n"
    "and coherence [-], over the input's band (a sweep has half a segment at rest before and\n"
    "after it). In heave the four posts move as one: each post's H1 is the vehicle's.\n\n"
    "rig: keys: one input of\n"
    "  sweep:  {amplitude (m), f0, f1 (Hz), rate (octaves/min for spacing log, Hz/s for\n"
    "           linear) or duration (s), spacing (log)}\n"
    "  dwell:  {amplitude (m), frequency (Hz), cycles or duration (s), ramp (cycles, 2)}\n"
    "  random: {rms (m) | class (ISO 8608 A-H) with speed (km/h), f0 (0.5), f1 (30 Hz),\n"
    "           duration (s), seed (1)}\n"
    "  file:   a CSV drive file, columns time, fl, fr, rl, rr (m), uniform time from 0\n"
    "and phasing (heave, roll, pitch, warp; not for a file). Every input frequency must lie\n"
    "below output.rate / 2. The scenario has no speed, duration, x_start or driver; its road\n"
    "is flat.\n\n"
    "Options:\n"
    "  --out DIR        output folder (default out/<scenario name>/ in the working folder)\n"
    "  --set KEY=VALUE  override a scenario key, repeatable (rig.sweep.rate=6)\n"
    "  --quiet, -q      no progress bar\n\n"
    "Exit codes: 0 ok; 1 the run failed (what it wrote is kept); 2 bad input or usage\n"
    "(file:line:col: key: expected ..., found ...; nothing written).\n";

static void fr_rig_progress(double f, void *user) { fr_progress_update(user, f); }

/* transmissibility.png: |H| from the FL post to each measurement point, and its coherence,
 * over frequency (a missing gnuplot warns). */
static void fr_rig_plot(frRun *r, const char *dir) {
  frVehicle *v = fr_run_vehicle(r);
  size_t np = fr_vehicle_point_count(v);
  static char csv[4096], png[4096], labels[FR_PLOT_MAX_SERIES][96];
  frError e;
  fr_error_clear(&e);
  if (fr_path_join(csv, sizeof csv, dir, "transmissibility.csv", &e) != FR_OK ||
      fr_path_join(png, sizeof png, dir, "transmissibility.png", &e) != FR_OK)
    return;
  frPlot p;
  memset(&p, 0, sizeof p);
  p.png = png, p.title = "Four-poster rig: H1 from the FL post to the measurement points";
  p.xlabel = "frequency [Hz]", p.ylabel = "|H| [-]", p.logx = 1, p.logy = 1, p.ydecades = 3;
  p.npanels = 2, p.height_px = 900, p.panel_ylabel[1] = "coherence [-]";
  for (size_t q = 0; q < np && p.nseries + 2 <= FR_PLOT_MAX_SERIES; q++) {
    snprintf(labels[p.nseries], sizeof labels[0], "%s az", fr_vehicle_point_name(v, q));
    for (int k = 0; k < 2; k++, p.nseries++) {
      p.series[p.nseries] = (frPlotSeries){
          csv, 0, (int)(1 + 12 * q + 2 * (size_t)k), labels[p.nseries - (size_t)k], 0, 0};
      p.panel[p.nseries] = k;
    }
  }
  if (fr_plot_png(&p, &e) != FR_OK) fr_log(FR_LOG_WARNING, "rig: no plot: %s", e.msg);
}

/* Load, run and write into dir. */
static frStatus fr_rig_case(const char *scenario, const char *const *sets, const char *dir,
                            frProgress *prog, frError *err) {
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frStatus st = fr_app_case_load(scenario, sets, &c, err);
  if (st == FR_OK && !fr_case_rig(c))
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: rig: expected a rig: section (the posts' input), found none (flexride "
                      "run runs a scenario on the road)",
                      scenario);
  if (st == FR_OK) st = fr_run_make(c, NULL, &r, err);
  if (st == FR_OK) st = fr_run_stream_channels(r, dir, err);
  if (st == FR_OK) {
    frError run_err;
    fr_error_clear(&run_err);
    frStatus rs = fr_rig_go(r, fr_rig_progress, prog, &run_err);
    if (rs == FR_OK) st = fr_rig_write(r, dir, err); /* from the record, before the results */
    if (rs == FR_OK && st == FR_OK && fr_case_plots(c)) fr_rig_plot(r, dir);
    if (st == FR_OK) st = fr_run_results(r, &res, err);
    if (st == FR_OK) st = fr_run_results_write(c, res, dir, err);
    if (rs != FR_OK) {
      if (st != FR_OK) fr_cli_error_also(&run_err, err);
      st = rs, *err = run_err;
    }
  }
  fr_run_results_free(res);
  fr_run_free(r);
  fr_case_free(c);
  return st;
}

static const char *const fr_rig_outputs[] = {
    "channels.csv",           "spectra.csv",         "summary.json",         "transmissibility.csv",
    "seat_accelerations.png", "knuckle_spectra.png", "transmissibility.png", NULL};

static int fr_rig_main(int argc, char **argv, const frCli *cli) {
  const char *scenario, *out, *sets[FR_RIG_MAX_SET + 1];
  char outbuf[1024];
  int rc = fr_cli_scenario_args("rig", argc, argv, &scenario, &out, outbuf, sizeof outbuf, sets,
                                FR_RIG_MAX_SET);
  if (rc >= 0) return rc;
  frError err;
  fr_error_clear(&err);
  frOutStage stage;
  if (fr_cli_stage_begin(&stage, out, &err) != FR_OK) return fr_cli_fail(&err);
  frProgress prog;
  fr_progress_start(&prog, cli, "rig");
  frStatus st = fr_rig_case(scenario, sets, stage.stage, &prog, &err);
  fr_progress_end(&prog);
  if (fr_status_exit_code(st) == 2) {
    fr_cli_stage_abort(&stage);
  } else {
    frError perr;
    fr_error_clear(&perr);
    frStatus ps = fr_cli_stage_publish(&stage, fr_rig_outputs, &perr);
    if (st == FR_OK && ps != FR_OK) st = ps, err = perr;
  }
  if (st != FR_OK) return fr_cli_fail(&err);
  return 0;
}

const frCommand fr_cmd_rig = {"rig", "four-poster rig: the vehicle at rest on driven posts",
                              fr_rig_help, fr_rig_main};
