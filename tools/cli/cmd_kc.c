/* flexride kc: suspension kinematics and compliance of a vehicle's corners on a virtual K&C
 * rig (body held, wheel centres driven or loaded, each increment solved to static
 * equilibrium); writes kc.csv, summary.json and the rig report's PNG plots into --out and
 * prints the report per axle. Arguments -> library calls. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexride/kc.h"
#include "flexride/output.h"

#define FR_KC_MAX_SET 64

static const char fr_kc_help[] =
    "VEHICLE.yaml [--axle front|rear|both] [--test NAME]... [--travel FROM:TO:STEP]\n"
    "             [--rack FROM:TO:STEP] [--load F] [--torque T] [--load-steps N]\n"
    "             [--rigid-joints] [--brake-front F] [--set KEY=VALUE]... [--out DIR]\n"
    "             [--no-plots] [--quiet]\n\n"
    "Runs the vehicle's corners on a K&C rig: the body held fixed, the wheel centres of an axle\n"
    "driven vertically (free in x and y) or loaded, each increment solved to static equilibrium\n"
    "(Newton on the force and joint residuals) with the springs, stops, anti-roll bar and\n"
    "bushings of the vehicle file active, gravity on. The corners are those flexride run "
    "builds.\n\n"
    "Tests (default: all that apply; steer only on an axle with a rack):\n"
    "  parallel   both wheels through --travel together\n"
    "  opposite   left wheel up, right wheel down by the travel (roll)\n"
    "  steer      rack travel through --rack, wheels held at design height\n"
    "  lateral    lateral force at the contact patch, outboard +, -F..F\n"
    "  braking    longitudinal force at the contact patch, forward + (braking -), -F..F\n"
    "  traction   longitudinal force at the wheel centre, forward +, -F..F\n"
    "  aligning   torque about the vertical, toe-out +, -T..T\n\n"
    "Options:\n"
    "  --axle A           front, rear or both (default: every axle the vehicle has)\n"
    "  --test NAME        a test, repeatable\n"
    "  --travel F:T:S     wheel travel from, to, step [mm] (default -80:80:1)\n"
    "  --rack F:T:S       rack travel from, to, step [mm] (default -30:30:1)\n"
    "  --load F           force of the force tests [N] (default 2000)\n"
    "  --torque T         torque of the aligning test [N m] (default 200)\n"
    "  --load-steps N     increments each side of zero in the force tests (default 10)\n"
    "  --rigid-joints     ideal joints for the bushings (top mount spherical, lower arm\n"
    "                     revolute): the pure kinematics of the hard points\n"
    "  --brake-front F    front share of the braking force, for anti-dive and anti-lift (0.7)\n"
    "  --set KEY=VALUE    override a key of the vehicle file (front.spring.rate=32000)\n"
    "  --out DIR          output folder (default out/<vehicle name>_kc/)\n"
    "  --no-plots         no PNG plots\n"
    "  --quiet, -q        no report table\n\n"
    "Writes DIR/kc.csv (one row per increment and wheel: test, wheel, travel_mm, camber_deg,\n"
    "toe_deg, caster_deg, kpi_deg, trail_mm, scrub_mm, wc_dx_mm, wc_dy_mm, wc_dz_mm,\n"
    "strut_length_mm, motion_ratio, wheel_rate_N_per_mm, wheel_load_N, rch_mm, rack_mm, force),\n"
    "summary.json (options, the tolerance reached, the rig report per axle: bump steer and\n"
    "camber, caster change, wheel and ride rate, roll centre and its migration, roll\n"
    "stiffness with and without the anti-roll bar, anti-dive, anti-lift, anti-squat,\n"
    "compliance steer and camber, wheel-centre compliance) and kc_front.png / kc_rear.png.\n"
    "Definitions and signs: docs/kc.md and docs/kc-reference.md.\n\n"
    "Exit codes: 0 ok; 1 an increment that cannot be solved (a joint that cannot close, a\n"
    "strut outside its length range: the message names the corner, the joint and the travel),\n"
    "or one past what the rig can trust (the linkage at or past a lock, a bushing beyond its\n"
    "range, a held wheel's load far off design): the increments before it are written; 2 bad\n"
    "input or usage, or the first increment unsolvable (nothing written).\n";

typedef struct frKcCli {
  const char *vehicle, *out;
  char outbuf[4096];
  frKcOptions o;
  const char *set[FR_KC_MAX_SET + 1];
  size_t nset;
  int plots, tests_given;
} frKcCli;

static int fr_kc_range(const char *opt, const char *v, double r[3]) {
  char tail;
  double a, b, s;
  if (sscanf(v, "%lf:%lf:%lf%c", &a, &b, &s, &tail) != 3 || !isfinite(a) || !isfinite(b) ||
      !isfinite(s))
    return fr_cli_usage("kc", "%s: expected FROM:TO:STEP in mm, found '%s'", opt, v);
  if (!(s > 0.0) || !(b >= a))
    return fr_cli_usage("kc", "%s: expected FROM <= TO and a step > 0, found '%s'", opt, v);
  if ((b - a) / s > 1e5)
    return fr_cli_usage("kc", "%s: expected at most 100000 increments, found '%s'", opt, v);
  r[0] = 1e-3 * a, r[1] = 1e-3 * b, r[2] = 1e-3 * s;
  return -1;
}

static int fr_kc_real(const char *opt, const char *v, double lo, double hi, double *out) {
  char *end;
  double x = strtod(v, &end);
  if (end == v || *end || !(x >= lo && x <= hi))
    return fr_cli_usage("kc", "%s: expected a number in [%g, %g], found '%s'", opt, lo, hi, v);
  *out = x;
  return -1;
}

static int fr_kc_value(frKcCli *r, const char *o, const char *v) {
  if (!strcmp(o, "--out")) {
    r->out = v;
  } else if (!strcmp(o, "--axle")) {
    if (!strcmp(v, "front"))
      r->o.axles = 1;
    else if (!strcmp(v, "rear"))
      r->o.axles = 2;
    else if (!strcmp(v, "both"))
      r->o.axles = 3;
    else
      return fr_cli_usage("kc", "--axle: expected front, rear or both, found '%s'", v);
  } else if (!strcmp(o, "--test")) {
    int t = fr_kc_test_find(v);
    if (t < 0)
      return fr_cli_usage("kc",
                          "--test: expected parallel, opposite, steer, lateral, braking, "
                          "traction or aligning, found '%s'",
                          v);
    r->o.tests |= 1u << t;
  } else if (!strcmp(o, "--travel")) {
    return fr_kc_range(o, v, r->o.travel);
  } else if (!strcmp(o, "--rack")) {
    return fr_kc_range(o, v, r->o.rack);
  } else if (!strcmp(o, "--load")) {
    return fr_kc_real(o, v, 1e-3, 1e6, &r->o.force);
  } else if (!strcmp(o, "--torque")) {
    return fr_kc_real(o, v, 1e-3, 1e5, &r->o.torque);
  } else if (!strcmp(o, "--brake-front")) {
    return fr_kc_real(o, v, 0.0, 1.0, &r->o.brake_front);
  } else if (!strcmp(o, "--load-steps")) {
    size_t n;
    if (fr_cli_count("kc", o, v, 1, 10000, &n)) return 2;
    r->o.load_steps = (int)n;
  } else if (!strcmp(o, "--set")) {
    if (r->nset == FR_KC_MAX_SET) return fr_cli_usage("kc", "--set: at most %d", FR_KC_MAX_SET);
    if (!strchr(v, '=')) return fr_cli_usage("kc", "--set: expected KEY=VALUE, found '%s'", v);
    r->set[r->nset++] = v;
  } else {
    return fr_cli_usage("kc", "unknown option '%s'", o);
  }
  return -1;
}

static int fr_kc_args(int argc, char **argv, frKcCli *r) {
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i];
    if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (!strcmp(o, "--rigid-joints")) {
      r->o.rigid_joints = 1;
      continue;
    }
    if (!strcmp(o, "--no-plots")) {
      r->plots = 0;
      continue;
    }
    if (o[0] != '-') {
      if (r->vehicle) return fr_cli_usage("kc", "unexpected argument '%s'", o);
      r->vehicle = o;
      continue;
    }
    if (i + 1 >= argc) return fr_cli_usage("kc", "%s: expected a value", o);
    int rc = fr_kc_value(r, o, argv[++i]);
    if (rc >= 0) return rc;
  }
  if (!r->vehicle) return fr_cli_usage("kc", "expected a VEHICLE file");
  if (!r->out &&
      !(r->out = fr_cli_default_out("kc", r->vehicle, "_kc", r->outbuf, sizeof r->outbuf)))
    return 2;
  if (!r->out[0]) return fr_cli_usage("kc", "--out: expected a folder");
  return -1;
}

/* x with prec decimals, or "-" where the figure does not apply (NaN: its test did not run,
 * or not on this axle). */
static const char *fr_kc_num(char b[32], int prec, double x) {
  if (!isfinite(x)) return "-";
  snprintf(b, 32, "%.*f", prec, x);
  return b;
}

static void fr_kc_print(const frKcResult *res) {
  static const char *const axn[2] = {"front", "rear"};
  char b[3][32];
  for (int a = 0; a < 2; a++) {
    const frKcAxle *x = &res->axle[a];
    if (!x->on) continue;
    printf("%s axle (%s):\n", axn[a], res->opt.rigid_joints ? "rigid joints" : "bushings");
    printf("  bump steer %s deg/m, bump camber %s deg/m, caster change %s deg/m\n",
           fr_kc_num(b[0], 4, x->bump_steer_deg_per_m),
           fr_kc_num(b[1], 4, x->bump_camber_deg_per_m),
           fr_kc_num(b[2], 4, x->caster_change_deg_per_m));
    printf("  camber range %s deg, caster range %s deg over the travel\n",
           fr_kc_num(b[0], 4, x->camber_range_deg), fr_kc_num(b[1], 4, x->caster_range_deg));
    printf("  wheel rate %s N/mm (spring %s N/mm), ride rate %s N/mm\n",
           fr_kc_num(b[0], 3, x->wheel_rate_N_per_mm),
           fr_kc_num(b[1], 3, x->spring_wheel_rate_N_per_mm),
           fr_kc_num(b[2], 3, x->ride_rate_N_per_mm));
    printf("  roll centre %s mm, migration %s mm/mm\n", fr_kc_num(b[0], 1, x->rch_mm),
           fr_kc_num(b[1], 3, x->rch_migration_mm_per_mm));
    printf("  roll stiffness %s N m/deg (without anti-roll bar %s)\n",
           fr_kc_num(b[0], 1, x->roll_stiffness_Nm_per_deg),
           fr_kc_num(b[1], 1, x->roll_stiffness_no_arb_Nm_per_deg));
    printf("  anti-dive %s %%, anti-lift %s %%, anti-squat %s %%\n",
           fr_kc_num(b[0], 1, x->anti_dive_pct), fr_kc_num(b[1], 1, x->anti_lift_pct),
           fr_kc_num(b[2], 1, x->anti_squat_pct));
    printf("  lateral: toe %s deg/kN, camber %s deg/kN, wheel centre %s mm/kN\n",
           fr_kc_num(b[0], 4, x->lat_toe_deg_per_kN), fr_kc_num(b[1], 4, x->lat_camber_deg_per_kN),
           fr_kc_num(b[2], 3, x->lat_wc_dy_mm_per_kN));
    printf("  braking: toe %s deg/kN, caster %s deg/kN, wheel centre %s mm/kN\n",
           fr_kc_num(b[0], 4, x->brake_toe_deg_per_kN),
           fr_kc_num(b[1], 4, x->brake_caster_deg_per_kN),
           fr_kc_num(b[2], 3, x->brake_wc_dx_mm_per_kN));
    printf("  traction: toe %s deg/kN, wheel centre %s mm/kN; aligning: toe %s deg/100 N m\n",
           fr_kc_num(b[0], 4, x->trac_toe_deg_per_kN), fr_kc_num(b[1], 3, x->trac_wc_dx_mm_per_kN),
           fr_kc_num(b[2], 4, x->align_toe_deg_per_100Nm));
  }
  printf("tolerance reached: force %.2e N, moment %.2e N m, joints %.2e; %zu rows, %.3f s\n",
         res->f_res, res->m_res, res->g_res, res->nrow, res->wall_s);
}

static const char *const fr_kc_owned[] = {"kc.csv", "summary.json", "kc_front.png", "kc_rear.png",
                                          NULL};

static int fr_kc_main(int argc, char **argv, const frCli *cli) {
  frKcCli r = {0};
  fr_kc_options_default(&r.o);
  r.plots = 1;
  int rc = fr_kc_args(argc, argv, &r);
  if (rc >= 0) return rc;
  r.set[r.nset] = NULL;
  frError err = {0};
  frVehicleModel *m = NULL;
  frStatus st = fr_vehicle_model_load(r.vehicle, r.set, &m, &err);
  if (st != FR_OK) return fr_cli_fail(&err);
  /* the output folder made and staged before the solve: one that cannot be written is found
     first (exit 2, nothing written) */
  frOutStage stage;
  if ((st = fr_cli_stage_begin(&stage, r.out, &err)) != FR_OK) {
    fr_vehicle_model_free(m);
    return fr_cli_fail(&err);
  }
  frKcResult *res = NULL;
  st = fr_kc_run(m, &r.o, &res, &err);
  fr_vehicle_model_free(m);
  if (!res || res->nrow == 0) { /* usage, or the first increment failed: nothing written */
    fr_cli_stage_abort(&stage);
    fr_kc_result_free(res);
    return fr_cli_fail(&err);
  }
  frError werr = {0};
  frStatus ws = fr_kc_write(res, stage.stage, r.plots, &werr);
  if (ws == FR_OK)
    ws = fr_cli_stage_publish(&stage, fr_kc_owned, &werr);
  else
    fr_cli_stage_abort(&stage);
  if (st == FR_OK && !cli->quiet) fr_kc_print(res);
  fr_kc_result_free(res);
  if (ws != FR_OK) return fr_cli_fail(&werr);
  return st == FR_OK ? 0 : fr_cli_fail_wrote(&err, 1); /* stopped: the rows before it written */
}

const frCommand fr_cmd_kc = {"kc", "suspension kinematics and compliance on a virtual K&C rig",
                             fr_kc_help, fr_kc_main};
