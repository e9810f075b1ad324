/* flexride run: a scenario (vehicle, road, speed) driven at constant speed from static
 * equilibrium; writes channels.csv, spectra.csv, summary.json and PNG plots into --out and
 * prints the ride metrics of the measurement points. Arguments -> library calls. */
#include <jansson.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "flexride/output.h"
#include "flexride/vehicle.h"

#define FR_RUN_MAX_SET 64

static const char fr_run_help[] =
    "SCENARIO.yaml [--out DIR] [--set KEY=VALUE]...\n\n"
    "Runs the scenario: loads its vehicle and road, settles the vehicle to static equilibrium,\n"
    "brings it to speed and runs it in under the speed controller, then records solver.dt steps\n"
    "for 'duration' seconds. --set overrides a scenario key (e.g. solver.dt=0.00025,\n"
    "road.1.height=0.02). Writes DIR/channels.csv, spectra.csv, summary.json,\n"
    "seat_accelerations.png and knuckle_spectra.png, and prints RMSI peak, a_w and VDV per\n"
    "measurement point and direction.\n";

static void fr_run_progress(double f, void *user) { fr_progress_update(user, f); }

static void fr_run_print(const char *dir) {
  char path[4096];
  frError e;
  if (fr_path_join(path, sizeof path, dir, "summary.json", &e) != FR_OK) return;
  json_t *j = json_load_file(path, 0, NULL);
  if (!j) return;
  json_t *st = json_object_get(j, "static"), *pts = json_object_get(j, "points");
  printf("static: wheel loads sum %.1f N (weight %.1f N, error %.2e), front share %.4f (CG %.4f)\n",
         json_real_value(json_object_get(st, "wheel_load_sum_N")),
         json_real_value(json_object_get(st, "weight_N")),
         json_real_value(json_object_get(st, "wheel_load_sum_error")),
         json_real_value(json_object_get(st, "front_share")),
         json_real_value(json_object_get(st, "front_share_from_cg")));
  printf("%-16s %-3s %12s %12s %12s %12s\n", "point", "dir", "rmsi_peak", "rmsi_mean", "a_w", "vdv");
  const char *name;
  json_t *p;
  json_object_foreach(pts, name, p) {
    const char *ax[3] = {"x", "y", "z"};
    for (int k = 0; k < 3; k++) {
      json_t *d = json_object_get(p, ax[k]);
      printf("%-16s %-3s %12.5f %12.5f %12.5f %12.5f\n", name, ax[k],
             json_real_value(json_object_get(d, "rmsi_peak")),
             json_real_value(json_object_get(d, "rmsi_mean")),
             json_real_value(json_object_get(d, "a_w")), json_real_value(json_object_get(d, "vdv")));
    }
  }
  json_decref(j);
}

static int fr_run_main(int argc, char **argv, const frCli *cli) {
  const char *scenario = NULL, *out = NULL, *sets[FR_RUN_MAX_SET + 1];
  int nset = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) continue;
    if (!strcmp(argv[i], "--out") || !strcmp(argv[i], "--set")) {
      if (i + 1 >= argc) return fr_cli_usage("run", "%s: expected a value", argv[i]);
      if (argv[i][2] == 'o') out = argv[++i];
      else if (nset < FR_RUN_MAX_SET) sets[nset++] = argv[++i];
      else return fr_cli_usage("run", "--set: at most %d overrides", FR_RUN_MAX_SET);
    } else if (argv[i][0] == '-') {
      return fr_cli_usage("run", "unknown option '%s'", argv[i]);
    } else if (!scenario) {
      scenario = argv[i];
    } else {
      return fr_cli_usage("run", "unexpected argument '%s'", argv[i]);
    }
  }
  if (!scenario) return fr_cli_usage("run", "expected a scenario file");
  char outbuf[1024];
  if (!out) out = fr_cli_default_out(scenario, outbuf, sizeof outbuf);
  sets[nset] = NULL;
  frProgress prog;
  fr_progress_start(&prog, cli, "run");
  frError err;
  fr_error_clear(&err);
  frStatus st = fr_run_scenario(scenario, sets, out, fr_run_progress, &prog, &err);
  fr_progress_end(&prog);
  if (st != FR_OK) return fr_cli_fail(&err);
  if (!cli->quiet) fr_run_print(out);
  return 0;
}

const frCommand fr_cmd_run = {"run", "run a scenario: vehicle over a road at speed", fr_run_help,
                              fr_run_main};
