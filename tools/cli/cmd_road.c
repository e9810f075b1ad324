/* flexride road export: a scenario's road (its two wheel tracks as the run builds them) written
 * as an ASAM OpenCRG file. Arguments -> library calls. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "flexride/road_crg.h"

#define FR_ROAD_MAX_SET 64

static const char fr_road_help[] =
    "export SCENARIO.yaml --out FILE.crg [--increment M] [--margin M] [--format F]\n"
    "       [--set KEY=VALUE]... [--quiet]\n\n"
    "Writes the scenario's road, its two wheel tracks as a run builds them (over the run's\n"
    "road range, at the vehicle's half track), as an ASAM OpenCRG file: cross sections every\n"
    "--increment metres along the road (u = 0 at the range's first whole multiple of the\n"
    "increment), four long sections, each\n"
    "track's profile held over +-margin around its line and linear between the tracks. A\n"
    "scenario reads it back with the road feature {type: crg, file: FILE.crg, x0: X0} (X0, the\n"
    "road x of u = 0, is printed and stated in the file's $CT block).\n\n"
    "Options:\n"
    "  --out FILE       the .crg file to write (required)\n"
    "  --increment M    cross-section spacing [m] (default 0.01)\n"
    "  --margin M       half-width of each track's band [m] (default 0.1)\n"
    "  --format F       LDFI (text, 20-character numbers, default), LRFI (text, 10 characters:\n"
    "                   7 decimals), KDBI (binary, 8-byte big-endian), KRBI (binary, 4-byte)\n"
    "  --set KEY=VALUE  override a scenario key (as for flexride run), repeatable\n\n"
    "Exit codes: 0 written; 2 bad input or usage (nothing written); 1 the file could not be\n"
    "written.\n";

static int fr_road_real(const char *opt, const char *v, double *out) {
  char *end;
  *out = strtod(v, &end);
  if (*end || end == v || !(*out > 0.0) || !(*out < 1e3))
    return fr_cli_usage("road", "%s: expected a length in (0, 1000) m, found '%s'", opt, v);
  return 0;
}

typedef struct frRoadArgs {
  const char *scenario, *out, *sets[FR_ROAD_MAX_SET + 1];
  double increment, margin;
  frCrgFormat format;
} frRoadArgs;

static int fr_road_args(int argc, char **argv, frRoadArgs *a) {
  int nset = 0;
  if (argc < 2 || strcmp(argv[1], "export"))
    return fr_cli_usage("road", "expected the subcommand 'export', found '%s'",
                        argc < 2 ? "" : argv[1]);
  for (int i = 2; i < argc; i++) {
    const char *o = argv[i];
    if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (o[0] == '-' && i + 1 >= argc) return fr_cli_usage("road", "%s: expected a value", o);
    if (!strcmp(o, "--out")) {
      a->out = argv[++i];
    } else if (!strcmp(o, "--set")) {
      if (nset >= FR_ROAD_MAX_SET)
        return fr_cli_usage("road", "--set: at most %d overrides", FR_ROAD_MAX_SET);
      a->sets[nset++] = argv[++i];
    } else if (!strcmp(o, "--increment") || !strcmp(o, "--margin")) {
      if (fr_road_real(o, argv[i + 1], o[2] == 'i' ? &a->increment : &a->margin)) return 2;
      i++;
    } else if (!strcmp(o, "--format")) {
      if (fr_crg_format_parse(argv[++i], &a->format))
        return fr_cli_usage("road", "--format: expected LRFI, LDFI, KRBI or KDBI, found '%s'",
                            argv[i]);
    } else if (o[0] == '-') {
      return fr_cli_usage("road", "unknown option '%s'", o);
    } else if (!a->scenario) {
      a->scenario = o;
    } else {
      return fr_cli_usage("road", "unexpected argument '%s'", o);
    }
  }
  a->sets[nset] = NULL;
  if (!a->scenario) return fr_cli_usage("road", "expected a scenario file");
  if (!a->out) return fr_cli_usage("road", "expected --out FILE.crg");
  return 0;
}

static int fr_road_main(int argc, char **argv, const frCli *cli) {
  frRoadArgs a = {.increment = 0.01, .margin = 0.1, .format = FR_CRG_LDFI};
  int rc = fr_road_args(argc, argv, &a);
  if (rc) return rc;
  frError err;
  fr_error_clear(&err);
  frCase *c = NULL;
  frStatus st = fr_app_case_load(a.scenario, a.sets, &c, &err);
  double x0 = 0.0, x1 = 0.0;
  if (st == FR_OK) {
    fr_road_range(fr_case_road(c), &x0, &x1);
    st = fr_road_export_crg(fr_case_road(c), x0, x1, a.increment, a.margin, a.format, a.out, &x0,
                            &err);
  }
  if (st == FR_OK && !cli->quiet)
    printf("wrote %s (%s): x from %.17g to %.17g m every %g m; read back with {type: crg, file: "
           "%s, x0: %.17g}\n",
           a.out, fr_crg_format_name(a.format), x0, x1, a.increment, a.out, x0);
  fr_case_free(c);
  if (st != FR_OK) return fr_cli_fail(&err);
  return 0;
}

const frCommand fr_cmd_road = {"road", "export a scenario's road as an OpenCRG file", fr_road_help,
                               fr_road_main};
