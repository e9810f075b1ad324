/* flexride linear: the scenario's vehicle linearised about its static equilibrium at rest;
 * writes modes.csv, modes.json and frf.csv into --out and prints the modes. Arguments ->
 * library calls. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexride/app.h"
#include "flexride/linear.h"
#include "flexride/output.h"

#define FR_LINEAR_MAX_SET 64

static const char fr_linear_help[] =
    "SCENARIO.yaml [--out DIR] [--freq LO:HI:N] [--speed KMH] [--tires rolling|rest]\n"
    "              [--set KEY=VALUE]... [--quiet]\n\n"
    "Linearises the scenario's vehicle about its static equilibrium at rest on the road (the\n"
    "static solve of flexride run): minimal coordinates (the free bodies' pose rates on the\n"
    "null space of the joints' Jacobian, the chassis free fore and aft), M from the bodies'\n"
    "mass matrices, K and C by central differences of the force evaluation over each\n"
    "coordinate and its rate (steps h and h/2, Richardson, checked to agree within 0.1 %),\n"
    "the road height under each tire as the input. Prints the damped modes, each named by\n"
    "its dominant motion from kinetic energy shares (bounce, pitch, roll, <corner> wheel hop,\n"
    "front/rear axle hop or tramp, ...).\n\n"
    "The tires roll at the scenario's speed: their longitudinal and lateral carcass\n"
    "deflections (first-order relaxation, u' = -V_s - (V / sigma) u) and the wheels' spin are\n"
    "states of the model. Left out: a flexible body's elastic coordinates (the body rigid at\n"
    "its static deflection: a warning says so), the speed controller, the enveloping\n"
    "contact's filtering of short wavelengths.\n\n"
    "Options:\n"
    "  --out DIR        output folder (default out/<scenario name>_linear/)\n"
    "  --freq LO:HI:N   FRF grid, log-spaced [Hz] (default 0.5:80:500)\n"
    "  --speed KMH      the tires' rolling speed (default the scenario's; 0: at rest)\n"
    "  --tires T        rolling (default: relaxation and spin states) or rest (the static\n"
    "                   solver's tires: free to roll, a lateral spring; no states)\n"
    "  --set KEY=VALUE  override a scenario key (vehicle.KEY=VALUE: of the vehicle file)\n"
    "  --quiet, -q      no modes table\n\n"
    "Writes DIR/modes.csv (mode,freq[Hz],damping[-],description; freq the undamped natural\n"
    "frequency |lambda|/2pi), modes.json (per mode also the damped frequency, each body's\n"
    "share of the kinetic energy and the chassis's split; the model's coordinates, residuals,\n"
    "steps and what it leaves out) and frf.csv (freq[Hz],input,output,unit,magnitude,\n"
    "phase[deg]: road height under each tire (road_FL ...) and, rolling, each track's profile\n"
    "(track_left, track_right: the rear wheel's input the front one's delayed by wheelbase / V)\n"
    "to each measurement point's acceleration x y z [m/s^2/m] and each tire's load [N/m]).\n"
    "With an iso8608 road also psd.csv (the response spectra at the road's own bands: road\n"
    "[m^2/Hz], each point's acceleration [(m/s^2)^2/Hz], each tire load [N^2/Hz]) and\n"
    "summary.json (the road's G_d(n0), its tracks' coherence (0 independent, 1 identical, as\n"
    "the road model makes them), the wheelbase delay; per point and direction a_w with the\n"
    "ISO 2631-1 weightings Wd (x, y) and Wk (z) over 0.5-80 Hz, rms, octave band powers;\n"
    "the tire loads' rms).\n\n"
    "Exit codes: 0 ok; 1 the linearisation failed (the vehicle does not settle, the state is\n"
    "not an equilibrium: the message names the residual and the body; the stiffness or\n"
    "damping differences disagree between the steps: a force not smooth at the equilibrium);\n"
    "nothing written; 2 bad input or usage (nothing written).\n";

typedef struct frLinearCli {
  const char *scenario, *out;
  const char *set[FR_LINEAR_MAX_SET + 1];
  size_t nset;
  frLinearOptions o;
  char outbuf[1024];
} frLinearCli;

static int fr_linear_freq(const char *v, frLinearOptions *o) {
  double lo, hi;
  long n;
  char tail;
  if (sscanf(v, "%lf:%lf:%ld%c", &lo, &hi, &n, &tail) != 3 || !(lo > 0.0) || !(hi > lo) ||
      !isfinite(hi) || n < 2 || n > 100000)
    return fr_cli_usage("linear",
                        "--freq: expected LO:HI:N with 0 < LO < HI [Hz] and 2 <= N <= 100000, "
                        "found '%s'",
                        v);
  o->f_lo = lo, o->f_hi = hi, o->nfreq = (size_t)n;
  return -1;
}

static int fr_linear_args(int argc, char **argv, frLinearCli *r) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) continue;
    if (!strcmp(a, "--out") || !strcmp(a, "--set") || !strcmp(a, "--freq") ||
        !strcmp(a, "--speed") || !strcmp(a, "--tires")) {
      if (i + 1 >= argc) return fr_cli_usage("linear", "%s: expected a value", a);
      const char *v = argv[++i];
      if (!strcmp(a, "--out")) {
        r->out = v;
      } else if (!strcmp(a, "--freq")) {
        int rc = fr_linear_freq(v, &r->o);
        if (rc >= 0) return rc;
      } else if (!strcmp(a, "--speed")) {
        char *end;
        double kph = strtod(v, &end);
        if (end == v || *end || !(kph >= 0.0 && kph <= 300.0))
          return fr_cli_usage("linear", "--speed: expected km/h in [0, 300], found '%s'", v);
        r->o.speed = kph / 3.6;
      } else if (!strcmp(a, "--tires")) {
        if (strcmp(v, "rolling") && strcmp(v, "rest"))
          return fr_cli_usage("linear", "--tires: expected rolling or rest, found '%s'", v);
        r->o.tire_states = !strcmp(v, "rolling");
      } else if (r->nset < FR_LINEAR_MAX_SET) {
        r->set[r->nset++] = v;
      } else {
        return fr_cli_usage("linear", "--set: at most %d overrides", FR_LINEAR_MAX_SET);
      }
    } else if (a[0] == '-') {
      return fr_cli_usage("linear", "unknown option '%s'", a);
    } else if (!r->scenario) {
      r->scenario = a;
    } else {
      return fr_cli_usage("linear", "unexpected argument '%s'", a);
    }
  }
  if (!r->scenario) return fr_cli_usage("linear", "expected a scenario file");
  if (!r->out &&
      !(r->out = fr_cli_default_out("linear", r->scenario, "_linear", r->outbuf, sizeof r->outbuf)))
    return 2;
  if (!r->out[0]) return fr_cli_usage("linear", "--out: expected a folder");
  return -1;
}

static void fr_linear_print(const frLinear *l) {
  printf("%4s %10s %10s  %s\n", "mode", "freq[Hz]", "damping", "description");
  for (size_t j = 0; j < fr_linear_mode_count(l); j++) {
    const frLinMode *m = fr_linear_mode(l, j);
    printf("%4zu %10.4f %10.4f  %s\n", j + 1, m->freq_hz, m->zeta, fr_linear_mode_name(l, j));
  }
  printf("%zu coordinates\n", fr_linear_dof(l));
}

static const char *const fr_linear_owned[] = {"modes.csv", "modes.json",   "frf.csv",
                                              "psd.csv",   "summary.json", NULL};

static int fr_linear_main(int argc, char **argv, const frCli *cli) {
  frLinearCli r = {0};
  fr_linear_options_default(&r.o);
  int rc = fr_linear_args(argc, argv, &r);
  if (rc >= 0) return rc;
  r.set[r.nset] = NULL;
  frError err;
  fr_error_clear(&err);
  frCase *c = NULL;
  frStatus st = fr_app_case_load(r.scenario, r.set, &c, &err);
  if (st != FR_OK) return fr_cli_fail(&err);
  frOutStage stage;
  if ((st = fr_cli_stage_begin(&stage, r.out, &err)) != FR_OK) {
    fr_case_free(c);
    return fr_cli_fail(&err);
  }
  frLinear *l = NULL;
  st = fr_linear_make(c, &r.o, &l, &err);
  fr_case_free(c);
  if (st == FR_OK) st = fr_linear_write(l, stage.stage, &err);
  if (st == FR_OK)
    st = fr_cli_stage_publish(&stage, fr_linear_owned, &err);
  else
    fr_cli_stage_abort(&stage);
  if (st == FR_OK && !cli->quiet) fr_linear_print(l);
  fr_linear_free(l);
  return st == FR_OK ? 0 : fr_cli_fail(&err);
}

const frCommand fr_cmd_linear = {"linear",
                                 "the vehicle linearised at rest: modes and road-to-seat FRFs",
                                 fr_linear_help, fr_linear_main};
