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
    "STUDY.yaml [--jobs N] [--shard K/N] [--max-cases N] [--out DIR] [--quiet]\n\n"
    "Runs a study: its base scenario once per case with the case's overrides (a factor's value\n"
    "on each of its dotted keys), each as flexride run without plots into DIR/cases/<case>/.\n"
    "Cases are numbered deterministically (00000, 00001, ... or the names of a listed design).\n"
    "  --jobs N     run N cases at once on this machine, one process each (default 1)\n"
    "  --shard K/N  run only the cases i with i mod N = K - 1 (K in 1..N), e.g. one Slurm array\n"
    "               task each; the merge then comes by flexride sweep-merge DIR\n"
    "  --max-cases N  run a design of more than 10000 cases, up to N (at most 100000); a\n"
    "               larger design is refused before anything is written\n"
    "  --out DIR    the sweep folder (default out/<study file name>/); nothing is written\n"
    "               outside it\n"
    "A case's folder is written under a temporary name and renamed when the case ends, so a\n"
    "rerun skips every finished case and redoes the others (a killed sweep loses nothing and\n"
    "duplicates nothing). A case whose run fails is recorded with its error (its summary.json,\n"
    "status failed) and the others go on. Without --shard the merge follows: DIR/sweep.csv and\n"
    "DIR/sweep.json (factors -> outputs per case, the best case per output).\n\n"
    "Study file keys: name, scenario (the base scenario, relative to the study file), design\n"
    "(factorial, lhs or cases), samples and seed (lhs), factors (a list of {name, keys: [dotted\n"
    "keys], values: [...] or range: [from, to, count]}), cases (design cases: a list of {name,\n"
    "values: [one per factor], set: [KEY=VALUE...]}), set (overrides of every case), outputs\n"
    "(summary.json paths, default the driver and rear seats' x and z rmsi_peak). Factor and\n"
    "case names name files and columns: 1 to 63 letters, digits and _ . + -, the first\n"
    "neither '.' nor '-', no two alike.\n\n"
    "SIGTERM or SIGINT is passed on to the running cases, which remove their temporary\n"
    "folders; the sweep waits for them and exits 128 + the signal (143, 130) without merging.\n\n"
    "Exit codes: 0 every case of the shard ran (failed cases are recorded and counted on\n"
    "stderr); 1 a case could not be run or recorded (no process, or a write that failed, such\n"
    "as a full disk: the file and the reason named, nothing of the case put in place; the\n"
    "sweep starts no further case); 2 bad input or usage, or an output folder that cannot be\n"
    "made or written (file:line:col; nothing written).\n";

static const char fr_merge_help[] =
    "DIR\n\n"
    "Merges a sweep folder: reads DIR/study.json and every DIR/cases/<case>/summary.json into\n"
    "DIR/sweep.csv (case, factors, status, outputs, error) and DIR/sweep.json (the same, the\n"
    "best case per output: the smallest value). Exit codes: 0 merged; 1 cases are missing\n"
    "(listed with status missing; the table is still written); 2 not a sweep folder.\n";

typedef struct frSweepCli {
  const char *study, *out;
  char outbuf[4096];
  size_t jobs, shard_k, shard_n, max_cases;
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
    } else if (!strcmp(o, "--max-cases")) {
      if (fr_cli_count("sweep", o, v, 1, FR_STUDY_MAX_CASES, &r->max_cases)) return 2;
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
  if (!r->out && !(r->out = fr_cli_default_out("sweep", r->study, "", r->outbuf, sizeof r->outbuf)))
    return 2;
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
  char prefix[8448];
  if (fr_path_join_name(prefix, sizeof prefix, "", ".", name, ".tmp.", NULL) != FR_OK) return;
  DIR *d = opendir(cases);
  if (!d) return;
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
  if (fr_path_join_name(p, sizeof p, cases, "", name, "/summary.json", NULL) != FR_OK) return 0;
  return access(p, F_OK) == 0;
}

/* A failure the run could not record itself (bad input of a case): its summary.json. */
static frStatus fr_case_record(const char *dir, const frError *err, frError *e) {
  char p[8448];
  if (snprintf(p, sizeof p, "%s/summary.json", dir) >= (int)sizeof p)
    return fr_error_set(e, FR_ERR_IO, "%s/summary.json: path too long", dir);
  if (mkdir(dir, 0777) != 0 && errno != EEXIST)
    return fr_error_set(e, FR_ERR_IO, "%s: cannot create folder: %s", dir, strerror(errno));
  frOutFile f;
  frStatus st = fr_outfile_open(&f, p, e);
  if (st != FR_OK) return st;
  fputs("{\n  \"error\": \"", f.fp);
  for (const char *s = err->msg; *s; s++) {
    if (*s == '"' || *s == '\\') fputc('\\', f.fp);
    if ((unsigned char)*s >= 0x20) fputc(*s, f.fp);
  }
  fprintf(f.fp, "\",\n  \"error_kind\": \"%s\",\n  \"status\": \"failed\"\n}\n",
          fr_status_str(err->status));
  return fr_outfile_commit(&f, e);
}

/* A case's log lines, named by the case (its warnings are in its summary.json too). */
static void fr_case_log(frLogLevel level, const char *msg, void *user) {
  if (level < FR_LOG_WARNING) return;
  fprintf(stderr, "flexride: sweep case %s: %s%s\n", (const char *)user,
          level == FR_LOG_WARNING ? "warning: " : "", msg);
}

/* A case that could not be recorded (a write that failed: a full disk, say): its error on
 * stderr, its temporary folder removed, nothing put in place; exit 3. */
static void fr_case_unrecorded(const char *name, const char *tmp, const frError *err) {
  fprintf(stderr, "flexride: sweep case %s: not recorded: %s\n", name,
          err->msg[0] ? err->msg : fr_status_str(err->status));
  fr_rmtree(tmp);
  _exit(3);
}

/* The child: one case into cases/.NAME.tmp.PID, renamed to cases/NAME when it ends and its
 * summary.json (the result or the error) is whole; exit 0 ok, 1 or 2 failed and recorded,
 * 3 not recorded, 128 + a signal when stopped (its temporary folder removed). *mask: the
 * signal mask to restore once the folder is tracked. */
static void fr_case_child(const frStudy *s, size_t i, const char *cases, sigset_t *mask) {
  const frStudyCase *c = &s->cases[i];
  char tmp[8448], fin[8448], pid[32];
  snprintf(pid, sizeof pid, ".tmp.%ld", (long)getpid());
  if (fr_path_join_name(tmp, sizeof tmp, cases, ".", c->name, pid, NULL) != FR_OK ||
      fr_path_join_name(fin, sizeof fin, cases, "", c->name, "", NULL) != FR_OK)
    _exit(3);
  fr_cli_signals_child();
  fr_cli_track_folder(tmp, 1);
  fr_cli_signals_block(0, mask);
  fr_log_set_handler(fr_case_log, (void *)c->name);
  const char **set = calloc(c->nset + 2, sizeof *set);
  if (!set) fr_case_unrecorded(c->name, tmp, &(frError){FR_ERR_NOMEM, "out of memory"});
  for (size_t k = 0; k < c->nset; k++)
    set[k] = c->set[k];
  set[c->nset] = "output.plots=false";
  frError err, rerr;
  fr_error_clear(&err);
  fr_error_clear(&rerr);
  frStatus st = fr_run_scenario_host(s->scenario, set, tmp, fr_app_host(), NULL, NULL, NULL, &err);
  if (st == FR_ERR_IO) fr_case_unrecorded(c->name, tmp, &err);
  if ((st == FR_ERR_INPUT || st == FR_ERR_USAGE) && fr_case_record(tmp, &err, &rerr) != FR_OK)
    fr_case_unrecorded(c->name, tmp, &rerr);
  char sum[8500];
  snprintf(sum, sizeof sum, "%s/summary.json", tmp);
  if (access(sum, F_OK) != 0) {
    fr_error_set(&rerr, FR_ERR_IO, "%s/summary.json: not written (%s)", fin,
                 err.msg[0] ? err.msg : fr_status_str(st));
    fr_case_unrecorded(c->name, tmp, &rerr);
  }
  fr_cli_signals_defer(1); /* the rename whole, or the folder removed */
  if (rename(tmp, fin) != 0) {
    fr_error_set(&rerr, FR_ERR_IO, "%s: cannot rename into place: %s", fin, strerror(errno));
    fr_case_unrecorded(c->name, tmp, &rerr);
  }
  fr_cli_track_folder(tmp, 0);
  fr_cli_signals_defer(0);
  _exit(fr_status_exit_code(st));
}

typedef struct frSweepRun {
  size_t done, total, failed, unrecorded, stopped;
  long rss_min, rss_max; /* the case processes' peak resident memory [KB] */
  frProgress bar;
} frSweepRun;

/* Reap one child: its case counted (a failed run is a recorded result; one not recorded or
 * stopped by a signal is not). 0, or 1 when the case could not be run or recorded. */
static int fr_sweep_reap(frSweepRun *w) {
  int status = 0;
  struct rusage ru;
  pid_t p;
  while ((p = wait4(-1, &status, 0, &ru)) < 0 && errno == EINTR)
    ;
  if (p < 0) return 1;
  fr_cli_track_child(p, 0);
  if (w->done == 0 || ru.ru_maxrss < w->rss_min) w->rss_min = ru.ru_maxrss;
  if (ru.ru_maxrss > w->rss_max) w->rss_max = ru.ru_maxrss;
  int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  w->done++;
  fr_progress_update(&w->bar, (double)w->done / (double)w->total);
  if (rc >= 128 && fr_cli_signal_received()) {
    w->stopped++;
    return 0;
  }
  if (rc == 1 || rc == 2) w->failed++;
  if (rc == 3 || rc >= 128) w->unrecorded++;
  return rc == 3 || rc >= 128;
}

/* Case i started in a process of its own, tracked before a signal can come: 0, or 1 when
 * no process could be made. */
static int fr_sweep_fork(const frStudy *s, size_t i, const char *cases) {
  sigset_t old;
  fr_cli_signals_block(1, &old);
  pid_t p = fork();
  if (p == 0) fr_case_child(s, i, cases, &old);
  if (p > 0) fr_cli_track_child(p, 1);
  fr_cli_signals_block(0, &old);
  return p < 0;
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

/* The sweep folder and its cases/ made, its study.json written once (another study's folder
 * is refused): a folder that cannot be made or written is refused before any work (a file in
 * the way, a full disk: FR_ERR_INPUT, exit 2), as every command's --out. */
static frStatus fr_sweep_folder(const frStudy *s, const frSweepCli *r, const char *cases,
                                frError *err) {
  char path[4200];
  char *text = fr_study_json(s);
  if (!text) return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  frStatus st = fr_mkdir_p(cases, err);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, r->out, "study.json", err);
  FILE *fp = st == FR_OK ? fopen(path, "rb") : NULL;
  if (fp) {
    size_t n = strlen(text);
    char *old = malloc(n + 2);
    size_t got = old ? fread(old, 1, n + 1, fp) : 0;
    fclose(fp);
    if (!old || got != n || memcmp(old, text, n))
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s: holds another study (or other settings of it) than %s: use "
                        "another --out",
                        r->out, r->study);
    free(old);
  } else if (st == FR_OK) {
    frOutFile f;
    if ((st = fr_outfile_open(&f, path, err)) == FR_OK) {
      fputs(text, f.fp);
      st = fr_outfile_commit(&f, err);
    }
  }
  free(text);
  if (st == FR_ERR_IO) err->status = st = FR_ERR_INPUT;
  return st;
}

/* The sweep's end: counts on stderr, the merge (a whole sweep that nothing stopped), the
 * exit code: 128 + the signal that stopped it; 1 where a case could not be run or recorded or
 * cases are missing; 0. */
static int fr_sweep_end(frStudy *s, const frSweepCli *r, const frSweepRun *w, int broken,
                        const frCli *cli) {
  int sig = fr_cli_signal_received();
  if (w->done && !cli->quiet)
    fprintf(stderr, "sweep %s: %zu cases run, each process's peak memory %.1f to %.1f MB\n",
            s->name, w->done, (double)w->rss_min / 1024.0, (double)w->rss_max / 1024.0);
  if (w->failed && !cli->quiet)
    fprintf(stderr, "sweep %s: %zu of %zu cases run failed (recorded with their errors)\n", s->name,
            w->failed, w->total);
  if (sig) {
    fprintf(stderr,
            "flexride: sweep %s: stopped by signal %d: %zu cases stopped, their temporary "
            "folders removed; a rerun runs them\n",
            s->name, sig, w->stopped);
    fr_study_free(s);
    return 128 + sig;
  }
  frError err;
  fr_error_clear(&err);
  frStatus st = FR_OK;
  frStudyMerged mg = {0};
  if (!broken && r->shard_n == 1) st = fr_study_merge(s, r->out, &mg, &err);
  if (st == FR_OK && !broken && r->shard_n == 1 && !cli->quiet) fr_sweep_report(s, &mg);
  size_t missing = mg.missing;
  fr_study_free(s);
  if (st != FR_OK) return fr_cli_fail_wrote(&err, 1);
  if (broken) {
    fprintf(stderr,
            "flexride: sweep stopped: %zu cases could not be run or recorded (no process, or a "
            "write that failed: above), nothing of them put in place; a rerun runs them\n",
            w->unrecorded ? w->unrecorded : 1);
    return 1;
  }
  if (missing) {
    fprintf(stderr, "flexride: sweep: cases missing\n");
    return 1;
  }
  return 0;
}

static int fr_sweep_main(int argc, char **argv, const frCli *cli) {
  frSweepCli r = {0};
  int rc = fr_sweep_args(argc, argv, &r);
  if (rc >= 0) return rc;
  frError err;
  fr_error_clear(&err);
  frStudy *s = NULL;
  if (fr_study_load(r.study, r.max_cases, &s, &err) != FR_OK) return fr_cli_fail(&err);
  /* from here a signal is passed on to the cases, which remove their temporary folders; the
     sweep waits for them and exits 128 + the signal */
  fr_cli_signals_defer(1);
  char cases[4200];
  snprintf(cases, sizeof cases, "%s/cases", r.out);
  if (fr_sweep_folder(s, &r, cases, &err) != FR_OK) {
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
  for (size_t i = r.shard_k - 1; i < s->ncase && !broken; i += r.shard_n) {
    if (fr_case_done(cases, s->cases[i].name)) continue;
    fr_sweep_clean(cases, s->cases[i].name);
    if (running == r.jobs) broken |= fr_sweep_reap(&w), running--;
    if (broken || fr_cli_signal_received()) break; /* a full disk fails every case */
    int nofork = fr_sweep_fork(s, i, cases);
    broken |= nofork;
    running += !nofork;
  }
  while (running > 0)
    broken |= fr_sweep_reap(&w), running--;
  fr_progress_end(&w.bar);
  rc = fr_sweep_end(s, &r, &w, broken, cli);
  fr_cli_signals_defer(0); /* a signal during the merge: exit 128 + it, the merge whole */
  return rc;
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
  fr_cli_signals_defer(1); /* the merged files whole: a signal waits for the merge's end */
  frStatus st = fr_study_merge(s, dir, &mg, &err);
  if (st == FR_OK && !cli->quiet) fr_sweep_report(s, &mg);
  size_t n = s->ncase, missing = mg.missing;
  fr_study_free(s);
  fr_cli_signals_defer(0);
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
