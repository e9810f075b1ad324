/* flexride sweep and sweep-merge: a study's cases run as flexride runs of its base scenario,
 * each into a folder of its own under DIR/cases, by up to --jobs processes at once, only the
 * cases of --shard K/N; a case's folder appears whole (written under a temporary name, then
 * renamed), so a rerun skips the finished cases and redoes the others; a case that fails is
 * recorded (its summary.json with the error) and the others go on. The merge reads the
 * cases back into sweep.csv and sweep.json. Arguments -> library calls. */
#define _DEFAULT_SOURCE /* wait4 */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "flexride/output.h"
#include "flexride/run.h"
#include "flexride/study.h"

static const char fr_sweep_help[] =
    "STUDY.yaml [--jobs N] [--shard K/N] [--out DIR] [--quiet]\n\n"
    "Runs a study: its base scenario once per case with the case's overrides (a factor's value\n"
    "on each of its dotted keys), each as flexride run without plots into DIR/cases/<case>/.\n"
    "Cases are numbered deterministically (00000, 00001, ... or the names of a listed design).\n"
    "  --jobs N     run N cases at once on this machine, one process each (default 1)\n"
    "  --shard K/N  run only the cases i with i mod N = K - 1 (K in 1..N), e.g. one Slurm array\n"
    "               task each; the merge then comes by flexride sweep-merge DIR\n"
    "  --out DIR    the sweep folder (default out/<study name>/)\n"
    "A case's folder is written under a temporary name and renamed when the case ends, so a\n"
    "rerun skips every finished case and redoes the others (a killed sweep loses nothing and\n"
    "duplicates nothing). A case whose run fails is recorded with its error (its summary.json,\n"
    "status failed) and the others go on. Without --shard the merge follows: DIR/sweep.csv and\n"
    "DIR/sweep.json (factors -> outputs per case, the best case per output).\n\n"
    "Study file keys: name, scenario (the base scenario, relative to the study file), design\n"
    "(factorial, lhs or cases), samples and seed (lhs), factors (a list of {name, keys: [dotted\n"
    "keys], values: [...] or range: [from, to, count]}), cases (design cases: a list of {name,\n"
    "values: [one per factor], set: [KEY=VALUE...]}), set (overrides of every case), outputs\n"
    "(summary.json paths, default the driver and rear seats' x and z rmsi_peak).\n\n"
    "Exit codes: 0 every case of the shard ran (failed cases are recorded and counted on\n"
    "stderr); 1 a case could not be run at all (no process, no folder); 2 bad input or usage\n"
    "(file:line:col; nothing written).\n";

static const char fr_merge_help[] =
    "DIR\n\n"
    "Merges a sweep folder: reads DIR/study.json and every DIR/cases/<case>/summary.json into\n"
    "DIR/sweep.csv (case, factors, status, outputs, error) and DIR/sweep.json (the same, the\n"
    "best case per output: the smallest value). Exit codes: 0 merged; 1 cases are missing\n"
    "(listed with status missing; the table is still written); 2 not a sweep folder.\n";

typedef struct frSweepCli {
  const char *study, *out;
  char outbuf[4096];
  size_t jobs, shard_k, shard_n;
} frSweepCli;

static int fr_sweep_args(int argc, char **argv, frSweepCli *r) {
  r->jobs = 1, r->shard_k = 1, r->shard_n = 1;
  for (int i = 1; i < argc; i++) {
    const char *o = argv[i];
    if (!strcmp(o, "--quiet") || !strcmp(o, "-q")) continue;
    if (o[0] != '-') {
      if (r->study) return fr_cli_usage("sweep", "unexpected argument '%s'", o);
      r->study = o;
      continue;
    }
    if (i + 1 >= argc) return fr_cli_usage("sweep", "%s: expected a value", o);
    const char *v = argv[++i];
    if (!strcmp(o, "--out")) {
      r->out = v;
    } else if (!strcmp(o, "--jobs")) {
      if (fr_cli_count("sweep", o, v, 1, 256, &r->jobs)) return 2;
    } else if (!strcmp(o, "--shard")) {
      unsigned long k, n;
      char tail;
      if (sscanf(v, "%lu/%lu%c", &k, &n, &tail) != 2 || n < 1 || k < 1 || k > n || n > 100000)
        return fr_cli_usage("sweep", "--shard: expected K/N with 1 <= K <= N, found '%s'", v);
      r->shard_k = k, r->shard_n = n;
    } else {
      return fr_cli_usage("sweep", "unknown option '%s'", o);
    }
  }
  if (!r->study) return fr_cli_usage("sweep", "expected a STUDY file");
  if (!r->out) r->out = fr_cli_default_out(r->study, r->outbuf, sizeof r->outbuf);
  if (!r->out[0]) return fr_cli_usage("sweep", "--out: expected a folder");
  return -1;
}

/* rm -rf of a folder the sweep made (a case's temporary folder). */
static void fr_rmtree(const char *path) {
  DIR *d = opendir(path);
  if (d) {
    struct dirent *e;
    while ((e = readdir(d))) {
      if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
      char p[8448];
      snprintf(p, sizeof p, "%s/%s", path, e->d_name);
      struct stat st;
      if (lstat(p, &st) == 0 && S_ISDIR(st.st_mode))
        fr_rmtree(p);
      else
        unlink(p);
    }
    closedir(d);
  }
  rmdir(path);
}

/* Temporary folders a killed sweep left for case `name`: removed. */
static void fr_sweep_clean(const char *cases, const char *name) {
  DIR *d = opendir(cases);
  if (!d) return;
  char prefix[128];
  snprintf(prefix, sizeof prefix, ".%s.tmp.", name);
  struct dirent *e;
  while ((e = readdir(d))) {
    if (strncmp(e->d_name, prefix, strlen(prefix))) continue;
    char p[8448];
    snprintf(p, sizeof p, "%s/%s", cases, e->d_name);
    fr_rmtree(p);
  }
  closedir(d);
}

static int fr_case_done(const char *cases, const char *name) {
  char p[8448];
  if (snprintf(p, sizeof p, "%s/%s/summary.json", cases, name) >= (int)sizeof p) return 0;
  return access(p, F_OK) == 0;
}

/* A failure the run could not record itself (bad input of a case): its summary.json. */
static void fr_case_record(const char *dir, const frError *err) {
  char p[8448];
  if (snprintf(p, sizeof p, "%s/summary.json", dir) >= (int)sizeof p) return;
  mkdir(dir, 0777);
  frOutFile f;
  frError e;
  if (fr_outfile_open(&f, p, &e) != FR_OK) return;
  fputs("{\n  \"error\": \"", f.fp);
  for (const char *s = err->msg; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f.fp);
    if ((unsigned char)*s >= 0x20) fputc(*s, f.fp);
  }
  fprintf(f.fp, "\",\n  \"error_kind\": \"%s\",\n  \"status\": \"failed\"\n}\n",
          fr_status_str(err->status));
  fr_outfile_commit(&f, &e);
}

/* The child: one case into cases/.NAME.tmp.PID, renamed to cases/NAME when it ends. */
/* A case's log lines, named by the case (its warnings are in its summary.json too). */
static void fr_case_log(frLogLevel level, const char *msg, void *user) {
  if (level < FR_LOG_WARNING) return;
  fprintf(stderr, "flexride: sweep case %s: %s%s\n", (const char *)user,
          level == FR_LOG_WARNING ? "warning: " : "", msg);
}

static void fr_case_child(const frStudy *s, size_t i, const char *cases) {
  const frStudyCase *c = &s->cases[i];
  fr_log_set_handler(fr_case_log, (void *)c->name);
  char tmp[8448], fin[8448];
  snprintf(tmp, sizeof tmp, "%s/.%s.tmp.%ld", cases, c->name, (long)getpid());
  snprintf(fin, sizeof fin, "%s/%s", cases, c->name);
  const char **set = calloc(c->nset + 2, sizeof *set);
  if (!set) _exit(1);
  for (size_t k = 0; k < c->nset; k++)
    set[k] = c->set[k];
  set[c->nset] = "output.plots=false";
  frError err;
  fr_error_clear(&err);
  frStatus st = fr_run_scenario(s->scenario, set, tmp, NULL, NULL, &err);
  if (st == FR_ERR_INPUT || st == FR_ERR_USAGE) fr_case_record(tmp, &err);
  int rc = fr_status_exit_code(st);
  if (access(tmp, F_OK) != 0 || rename(tmp, fin) != 0) {
    fr_rmtree(tmp);
    _exit(3);
  }
  _exit(rc);
}

typedef struct frSweepRun {
  size_t done, total, failed;
  long rss_min, rss_max; /* the case processes' peak resident memory [KB] */
  frProgress bar;
} frSweepRun;

/* Reap one child: its case counted (a failed run is a recorded result). 0, or 1 when the
 * case could not be run at all. */
static int fr_sweep_reap(frSweepRun *w, int quiet) {
  int status = 0;
  struct rusage ru;
  pid_t p = wait4(-1, &status, 0, &ru);
  if (p < 0) return 1;
  if (w->done == 0 || ru.ru_maxrss < w->rss_min) w->rss_min = ru.ru_maxrss;
  if (ru.ru_maxrss > w->rss_max) w->rss_max = ru.ru_maxrss;
  int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  w->done++;
  if (rc != 0) w->failed++;
  fr_progress_update(&w->bar, (double)w->done / (double)w->total);
  (void)quiet;
  return rc == 3 || rc >= 128;
}

/* The merge's report: the best case per output. */
static void fr_sweep_report(const frStudy *s, const frStudyMerged *m) {
  printf("%-40s %-12s %12s  %s\n", "output", "best case", "value", "unit");
  for (size_t k = 0; k < s->nout; k++) {
    const char *u = fr_study_output_unit(s->out[k]);
    char unit[32];
    snprintf(unit, sizeof unit, u ? "[%s]" : "-", u);
    if (m->best[k] < s->ncase)
      printf("%-40s %-12s %12.6g  %s\n", s->out[k], s->cases[m->best[k]].name, m->value[k], unit);
    else
      printf("%-40s %-12s %12s  %s\n", s->out[k], "none", "-", unit);
  }
  printf("%zu cases, %zu failed, %zu missing\n", s->ncase, m->failed, m->missing);
}

static int fr_sweep_main(int argc, char **argv, const frCli *cli) {
  frSweepCli r = {0};
  int rc = fr_sweep_args(argc, argv, &r);
  if (rc >= 0) return rc;
  frError err;
  fr_error_clear(&err);
  frStudy *s = NULL;
  if (fr_study_load(r.study, &s, &err) != FR_OK) return fr_cli_fail(&err);
  char cases[4200], path[4200];
  snprintf(cases, sizeof cases, "%s/cases", r.out);
  char *text = fr_study_json(s);
  frStatus st = text ? fr_mkdir_p(cases, &err) : fr_error_set(&err, FR_ERR_NOMEM, "out of memory");
  /* the folder's study: written once; another study's folder is refused */
  if (st == FR_OK) st = fr_path_join(path, sizeof path, r.out, "study.json", &err);
  if (st == FR_OK) {
    FILE *fp = fopen(path, "rb");
    if (fp) {
      size_t n = strlen(text);
      char *old = malloc(n + 2);
      size_t got = old ? fread(old, 1, n + 1, fp) : 0;
      fclose(fp);
      if (!old || got != n || memcmp(old, text, n))
        st = fr_error_set(&err, FR_ERR_INPUT,
                          "%s: holds another study (or other settings of it) than %s: use "
                          "another --out",
                          r.out, r.study);
      free(old);
    } else {
      frOutFile f;
      if ((st = fr_outfile_open(&f, path, &err)) == FR_OK) {
        fputs(text, f.fp);
        st = fr_outfile_commit(&f, &err);
      }
    }
  }
  free(text);
  if (st != FR_OK) {
    fr_study_free(s);
    return fr_cli_fail(&err);
  }
  frSweepRun w = {0};
  for (size_t i = r.shard_k - 1; i < s->ncase; i += r.shard_n)
    w.total += !fr_case_done(cases, s->cases[i].name);
  size_t skipped = 0, mine = 0;
  for (size_t i = r.shard_k - 1; i < s->ncase; i += r.shard_n)
    mine++;
  skipped = mine - w.total;
  if (!cli->quiet)
    fprintf(stderr, "sweep %s: %zu cases, %zu in this shard, %zu finished before, %zu to run\n",
            s->name, s->ncase, mine, skipped, w.total);
  fr_progress_start(&w.bar, cli, "sweep");
  size_t running = 0;
  int broken = 0;
  fflush(NULL);
  for (size_t i = r.shard_k - 1; i < s->ncase; i += r.shard_n) {
    if (fr_case_done(cases, s->cases[i].name)) continue;
    fr_sweep_clean(cases, s->cases[i].name);
    if (running == r.jobs) broken |= fr_sweep_reap(&w, cli->quiet), running--;
    pid_t p = fork();
    if (p == 0) fr_case_child(s, i, cases);
    if (p < 0) {
      broken = 1;
      break;
    }
    running++;
  }
  while (running > 0)
    broken |= fr_sweep_reap(&w, cli->quiet), running--;
  fr_progress_end(&w.bar);
  if (w.done && !cli->quiet)
    fprintf(stderr, "sweep %s: %zu cases run, each process's peak memory %.1f to %.1f MB\n",
            s->name, w.done, (double)w.rss_min / 1024.0, (double)w.rss_max / 1024.0);
  if (w.failed && !cli->quiet)
    fprintf(stderr, "sweep %s: %zu of %zu cases run failed (recorded with their errors)\n", s->name,
            w.failed, w.total);
  frStudyMerged mg = {0};
  if (!broken && r.shard_n == 1) st = fr_study_merge(s, r.out, &mg, &err);
  if (st == FR_OK && !broken && r.shard_n == 1 && !cli->quiet) fr_sweep_report(s, &mg);
  size_t missing = mg.missing;
  fr_study_free(s);
  if (st != FR_OK) return fr_cli_fail(&err);
  if (broken || missing) {
    fprintf(stderr, "flexride: sweep: %s\n",
            broken ? "a case could not be run (no process or folder)" : "cases missing");
    return 1;
  }
  return 0;
}

static int fr_merge_main(int argc, char **argv, const frCli *cli) {
  const char *dir = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) continue;
    if (argv[i][0] == '-') return fr_cli_usage("sweep-merge", "unknown option '%s'", argv[i]);
    if (dir) return fr_cli_usage("sweep-merge", "unexpected argument '%s'", argv[i]);
    dir = argv[i];
  }
  if (!dir) return fr_cli_usage("sweep-merge", "expected a sweep folder DIR");
  char path[4200];
  snprintf(path, sizeof path, "%s/study.json", dir);
  frError err;
  fr_error_clear(&err);
  frStudy *s = NULL;
  if (fr_study_from_json(path, &s, &err) != FR_OK) return fr_cli_fail(&err);
  frStudyMerged mg = {0};
  frStatus st = fr_study_merge(s, dir, &mg, &err);
  if (st == FR_OK && !cli->quiet) fr_sweep_report(s, &mg);
  size_t n = s->ncase, missing = mg.missing;
  fr_study_free(s);
  if (st != FR_OK) return fr_cli_fail(&err);
  if (missing) {
    fprintf(stderr, "flexride: sweep-merge: %zu of %zu cases missing in %s (status missing)\n",
            missing, n, dir);
    return 1;
  }
  return 0;
}

const frCommand fr_cmd_sweep = {"sweep", "run a study's cases on every core or a shard of them",
                                fr_sweep_help, fr_sweep_main};
const frCommand fr_cmd_sweep_merge = {"sweep-merge", "merge a sweep folder into one table",
                                      fr_merge_help, fr_merge_main};
