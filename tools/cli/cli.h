/* The flexride command line: the command table, shared option handling, the terminal
 * (log output, progress bar). Commands are thin: arguments -> library calls. */
#ifndef FLEXRIDE_TOOLS_CLI_H
#define FLEXRIDE_TOOLS_CLI_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

#include "flexride/app.h"
#include "flexride/flexride.h"
#include "flexride/output.h"
#include "flexride/run.h"

/* Options common to every command. */
typedef struct frCli {
  int quiet;        /* --quiet: only errors on stderr */
  const char *prog; /* argv[0] */
} frCli;

/* A command: name, one-line summary, its help text, its entry point returning an exit code
 * (0 ok, 1 run failed, 2 bad input or usage). argv[0] is the command name. */
typedef struct frCommand {
  const char *name;
  const char *summary;
  const char *help;
  int (*main)(int argc, char **argv, const frCli *cli);
} frCommand;

/* Print an error to stderr as "flexride: <msg>" and return its exit code. */
int fr_cli_fail(const frError *err);
/* A usage error: prints the message and a hint to --help; returns 2. */
int fr_cli_usage(const char *cmd, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* Option opt's value v as a whole number in [lo, hi] (lo >= 0) into *out: 0, or the usage
 * error (exit code 2) naming opt and v. */
int fr_cli_count(const char *cmd, const char *opt, const char *v, long lo, long hi, size_t *out);
/* 1 if an argument is --help or -h for this command (prints the help). */
int fr_cli_wants_help(int argc, char **argv, const frCommand *cmd);

/* A progress bar on stderr, shown only when stderr is a terminal and not --quiet. */
typedef struct frProgress {
  int enabled;     /* 1 if drawing */
  double t0_wall;  /* wall time at start [s] */
  int last_permil; /* last drawn fraction [1/1000] */
  const char *label;
} frProgress;
void fr_progress_start(frProgress *p, const frCli *cli, const char *label);
void fr_progress_update(frProgress *p, double fraction);
void fr_progress_end(frProgress *p);

/* The default output folder of command cmd on INPUT: out/<INPUT's basename without its
 * extension><suffix>, written into buf (n bytes); returns buf. NULL (the usage error printed:
 * exit 2) where the basename is not a file name by fr_name_ok ("..", "a b") or the path does
 * not fit. */
/* The arguments of a command on one scenario, `CMD SCENARIO [--out DIR] [--set K=V]...
 * [--quiet]`: the scenario, the output folder (out, or its default in outbuf) and up to max_set
 * overrides into sets (NULL-terminated; sets holds max_set + 1). Returns -1 when they parse,
 * else the exit code (2, the usage printed). */
int fr_cli_scenario_args(const char *cmd, int argc, char **argv, const char **scenario,
                         const char **out, char *outbuf, size_t cap, const char **sets,
                         int max_set);
const char *fr_cli_default_out(const char *cmd, const char *input, const char *suffix, char *buf,
                               size_t n);
/* The same folder into buf without printing: FR_OK, or FR_ERR_USAGE with the message. */
frStatus fr_cli_default_dir(const char *input, const char *suffix, char *buf, size_t n,
                            frError *err);

/* Install the CLI's log handler (warnings to stderr unless quiet). */
void fr_cli_install_log(const frCli *cli);

/* Termination signals (cli_signal.c). SIGTERM, SIGINT and SIGHUP remove the tracked folders
 * and exit 128 + the signal (143 for SIGTERM, 130 for SIGINT), after passing the signal on to
 * the tracked child processes; while deferred, a signal is only recorded (and passed on) and
 * acted on when the last deferral ends. Install once in main; fr_cli_signals_child in a forked
 * child forgets the parent's folders, children and signal. */
void fr_cli_signals_install(void);
void fr_cli_signals_child(void);
void fr_cli_signals_defer(int on);
/* The first termination signal received (0: none). */
int fr_cli_signal_received(void);
/* block 1: the termination signals blocked (the mask before into *old); 0: *old restored.
 * Around a fork, so the child is tracked before a signal can come. */
void fr_cli_signals_block(int block, sigset_t *old);
/* on 1: path (a folder) removed on a termination signal; 0: no longer. */
void fr_cli_track_folder(const char *path, int on);
/* on 1: pid is passed the termination signals; 0: no longer (reaped). */
void fr_cli_track_child(pid_t pid, int on);
/* fr_out_stage_begin, _publish, _abort with the staging folder tracked: removed on a
 * termination signal, except during the publish (a signal then waits for its end). */
frStatus fr_cli_stage_begin(frOutStage *s, const char *dir, frError *err);
frStatus fr_cli_stage_publish(frOutStage *s, const char *const *owned, frError *err);
void fr_cli_stage_abort(frOutStage *s);

/* The exit code of a command whose work failed with err (printed as fr_cli_fail does):
 * 2 (input refused) only where nothing was written, else 1 (a run that failed, what it wrote
 * kept); 0 where err holds no error. */
int fr_cli_fail_wrote(const frError *err, int wrote);

/* e's message followed by "; also <also's message>" where also holds an error (a write that
 * failed after the run had failed: both named, the run's status kept). */
void fr_cli_error_also(frError *e, const frError *also);

/* A flexible run's modal participation on stdout: at each measurement point the modes with
 * the FR_CLI_PARTICIPATION_TOP largest shares of its elastic mean-square acceleration, with
 * their frequencies and descriptions (nothing for a rigid run). */
#define FR_CLI_PARTICIPATION_TOP 3
void fr_cli_print_participation(const frRunResults *res);

/* The commands (each in its own cmd_*.c). */
extern const frCommand fr_cmd_metrics;
extern const frCommand fr_cmd_modes;
extern const frCommand fr_cmd_frf;
extern const frCommand fr_cmd_beam;
extern const frCommand fr_cmd_run;
extern const frCommand fr_cmd_rig;
extern const frCommand fr_cmd_compare;
extern const frCommand fr_cmd_kc;
extern const frCommand fr_cmd_linear;
extern const frCommand fr_cmd_sweep;
extern const frCommand fr_cmd_sweep_merge;
extern const frCommand fr_cmd_road; /* cmd_road.c */

#endif
