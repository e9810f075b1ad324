/* Shared command-line services: error and usage printing, help, log handler, progress bar. */
#include "cli.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/output.h"

int fr_cli_fail(const frError *err) {
  fprintf(stderr, "flexride: %s\n", err->msg[0] ? err->msg : fr_status_str(err->status));
  return fr_status_exit_code(err->status);
}

int fr_cli_fail_wrote(const frError *err, int wrote) {
  if (err->status == FR_OK) return 0;
  int rc = fr_cli_fail(err);
  return wrote ? 1 : rc;
}

void fr_cli_error_also(frError *e, const frError *also) {
  size_t n = strlen(e->msg);
  if (also->status != FR_OK && n + 8 < sizeof e->msg)
    snprintf(e->msg + n, sizeof e->msg - n, "; also %.*s", (int)(sizeof e->msg - n - 8),
             also->msg[0] ? also->msg : fr_status_str(also->status));
}

int fr_cli_usage(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "flexride %s: ", cmd);
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\nTry 'flexride %s --help'.\n", cmd);
  va_end(ap);
  return 2;
}

int fr_cli_count(const char *cmd, const char *opt, const char *v, long lo, long hi, size_t *out) {
  char *end;
  long n = strtol(v, &end, 10);
  if (*end || n < lo || n > hi)
    return fr_cli_usage(cmd, "%s: expected %ld..%ld, found '%s'", opt, lo, hi, v);
  *out = (size_t)n;
  return 0;
}

int fr_cli_wants_help(int argc, char **argv, const frCommand *cmd) {
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--")) break;
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      printf("usage: flexride %s %s", cmd->name, cmd->help);
      return 1;
    }
  }
  return 0;
}

static void fr_cli_log(frLogLevel level, const char *msg, void *user) {
  (void)user; /* --quiet silences the table and the progress bar, never a warning */
  if (level < FR_LOG_WARNING) return;
  fprintf(stderr, "flexride: %s%s\n", level == FR_LOG_WARNING ? "warning: " : "", msg);
}

void fr_cli_install_log(const frCli *cli) { fr_log_set_handler(fr_cli_log, (void *)cli); }

void fr_progress_start(frProgress *p, const frCli *cli, const char *label) {
  p->enabled = !cli->quiet && isatty(STDERR_FILENO);
  p->t0_wall = fr_clock_seconds();
  p->last_permil = -1;
  p->label = label;
}

void fr_progress_update(frProgress *p, double fraction) {
  if (!p->enabled) return;
  int permil = (int)(fraction * 1000.0);
  if (permil == p->last_permil) return;
  double elapsed = fr_clock_seconds() - p->t0_wall;
  if (elapsed < 1.0) return; /* only for work that runs over a second */
  p->last_permil = permil;
  int width = 40, fill = (int)(fraction * width);
  char bar[64];
  for (int i = 0; i < width; i++)
    bar[i] = i < fill ? '#' : '.';
  bar[width] = '\0';
  if (fraction > 0.0 && fraction < 1.0) /* the time left at the rate so far */
    fprintf(stderr, "\r%s [%s] %5.1f%%  %.0f s, ETA %.0f s ", p->label, bar, 100.0 * fraction,
            elapsed, elapsed * (1.0 - fraction) / fraction);
  else
    fprintf(stderr, "\r%s [%s] %5.1f%%  %.0f s          ", p->label, bar, 100.0 * fraction,
            elapsed);
  fflush(stderr);
}

void fr_progress_end(frProgress *p) {
  if (p->enabled && p->last_permil >= 0) fprintf(stderr, "\r\033[K");
}

frStatus fr_cli_default_dir(const char *input, const char *suffix, char *buf, size_t n,
                            frError *err) {
  const char *b = strrchr(input, '/');
  b = b ? b + 1 : input;
  const char *dot = strrchr(b, '.');
  int l = dot && dot != b ? (int)(dot - b) : (int)strlen(b);
  char stem[256];
  snprintf(stem, sizeof stem, "%.*s", l, b);
  if (fr_path_join_name(buf, n, "out", "", stem, suffix, NULL) == FR_OK) return FR_OK;
  return fr_error_set(err, FR_ERR_USAGE,
                      "--out: the default folder out/<input file name> needs %s, found '%.*s': "
                      "name the folder with --out DIR",
                      FR_NAME_RULE, l > 80 ? 80 : l, b);
}

const char *fr_cli_default_out(const char *cmd, const char *input, const char *suffix, char *buf,
                               size_t n) {
  frError err;
  if (fr_cli_default_dir(input, suffix, buf, n, &err) == FR_OK) return buf;
  fr_cli_usage(cmd, "%s", err.msg);
  return NULL;
}

void fr_cli_print_participation(const frRunResults *res) {
  if (!res->flexible || !res->nmode) return;
  printf("modal participation: the largest shares of each point's elastic mean-square "
         "acceleration\n");
  printf("%-16s %5s %10s %8s  %s\n", "point", "mode", "frequency", "share", "description");
  printf("%-16s %5s %10s %8s\n", "", "", "[Hz]", "[-]");
  for (size_t p = 0; p < res->npoint && p < FR_RUN_POINT_MAX; p++) {
    size_t top[FR_CLI_PARTICIPATION_TOP], ntop = 0;
    for (size_t k = 0; k < res->nmode; k++) { /* insertion into the few largest */
      double s = res->mode[k].share[p];
      size_t i = ntop < FR_CLI_PARTICIPATION_TOP ? ntop++ : FR_CLI_PARTICIPATION_TOP;
      if (i == FR_CLI_PARTICIPATION_TOP && s <= res->mode[top[i - 1]].share[p]) continue;
      if (i == FR_CLI_PARTICIPATION_TOP) i--;
      for (; i > 0 && res->mode[top[i - 1]].share[p] < s; i--)
        top[i] = top[i - 1];
      top[i] = k;
    }
    for (size_t i = 0; i < ntop; i++) {
      const frModeResult *m = &res->mode[top[i]];
      printf("%-16s %5zu %10.2f %8.3f  %s\n", res->point[p].name, m->mode, m->freq_hz, m->share[p],
             m->desc);
    }
  }
}

int fr_cli_scenario_args(const char *cmd, int argc, char **argv, const char **scenario,
                         const char **out, char *outbuf, size_t cap, const char **sets,
                         int max_set) {
  int nset = 0;
  *scenario = NULL, *out = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) continue;
    if (!strcmp(argv[i], "--out") || !strcmp(argv[i], "--set")) {
      if (i + 1 >= argc) return fr_cli_usage(cmd, "%s: expected a value", argv[i]);
      if (argv[i][2] == 'o')
        *out = argv[++i];
      else if (nset < max_set)
        sets[nset++] = argv[++i];
      else
        return fr_cli_usage(cmd, "--set: at most %d overrides", max_set);
    } else if (argv[i][0] == '-') {
      return fr_cli_usage(cmd, "unknown option '%s'", argv[i]);
    } else if (!*scenario) {
      *scenario = argv[i];
    } else {
      return fr_cli_usage(cmd, "unexpected argument '%s'", argv[i]);
    }
  }
  if (!*scenario) return fr_cli_usage(cmd, "expected a scenario file");
  if (!*out && !(*out = fr_cli_default_out(cmd, *scenario, "", outbuf, cap))) return 2;
  sets[nset] = NULL;
  return -1;
}
