/* Termination signals of the command line (SIGTERM from scancel or timeout, SIGINT, SIGHUP):
 * the staging folders a command has open are removed and the process exits 128 + the signal
 * (143, 130, 129), the signal first passed on to the case processes of a sweep. A command may
 * defer them (a sweep's parent while it waits for its cases, a publish that must stay whole):
 * the signal is then recorded and acted on when the deferral ends. The handler makes only
 * async-signal-safe calls (kill, open, getdents64, unlinkat, rmdir, close, _exit). */
#define _GNU_SOURCE /* syscall, SYS_getdents64 */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <string.h>
#include <sys/syscall.h>
#include <sys/types.h>
#include <unistd.h>

#include "cli.h"

#define FR_SIG_DIRS 8   /* staging folders open at once (compare: three) */
#define FR_SIG_KIDS 256 /* case processes of a sweep (--jobs at most 256) */

static const int fr_sig_list[] = {SIGTERM, SIGINT, SIGHUP};

/* The folders to remove, written by the command (a slot's path whole before it is used). */
static struct {
  char path[4200];
  volatile sig_atomic_t used;
} fr_sig_dirs[FR_SIG_DIRS];
static volatile sig_atomic_t fr_sig_kids[FR_SIG_KIDS]; /* pids, 0 where free */
static volatile sig_atomic_t fr_sig_got;               /* the first signal received, 0 none */
static volatile sig_atomic_t fr_sig_defer;             /* > 0: record, do not act */

/* The entries of folder dir (its subfolders' if empty), then dir; again where a file came
 * meanwhile (another thread writing). Async-signal-safe: raw getdents64, no opendir. */
static void fr_sig_rmdir(const char *dir) {
  for (int pass = 0; pass < 16; pass++) {
#ifdef SYS_getdents64
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;
    _Alignas(8) char buf[4096];
    long n;
    while ((n = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0)
      for (long off = 0; off < n;) {
        struct {
          uint64_t ino;
          int64_t off;
          unsigned short reclen;
          unsigned char type;
          char name[];
        } *d = (void *)(buf + off);
        const char *s = d->name;
        if (strcmp(s, ".") && strcmp(s, "..") && unlinkat(fd, s, 0) != 0 && errno == EISDIR)
          unlinkat(fd, s, AT_REMOVEDIR);
        off += d->reclen;
      }
    close(fd);
#endif
    if (rmdir(dir) == 0 || errno != ENOTEMPTY) return;
  }
}

static void fr_sig_cleanup_exit(int sig) {
  for (int i = FR_SIG_DIRS - 1; i >= 0; i--)
    if (fr_sig_dirs[i].used) fr_sig_rmdir(fr_sig_dirs[i].path);
  _exit(128 + sig);
}

static void fr_sig_handler(int sig) {
  int e = errno;
  if (!fr_sig_got) fr_sig_got = sig;
  for (int i = 0; i < FR_SIG_KIDS; i++)
    if (fr_sig_kids[i] > 0) kill((pid_t)fr_sig_kids[i], sig);
  if (!fr_sig_defer) fr_sig_cleanup_exit(sig);
  errno = e;
}

void fr_cli_signals_install(void) {
  struct sigaction sa, old;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = fr_sig_handler;
  sa.sa_flags = SA_RESTART; /* the library's reads and writes go on while a signal is deferred */
  sigemptyset(&sa.sa_mask);
  for (size_t i = 0; i < sizeof fr_sig_list / sizeof *fr_sig_list; i++)
    sigaddset(&sa.sa_mask, fr_sig_list[i]);
  for (size_t i = 0; i < sizeof fr_sig_list / sizeof *fr_sig_list; i++)
    if (sigaction(fr_sig_list[i], NULL, &old) == 0 && old.sa_handler != SIG_IGN)
      sigaction(fr_sig_list[i], &sa, NULL); /* a signal ignored by the caller stays ignored */
}

void fr_cli_signals_block(int block, sigset_t *old) {
  if (!block) {
    sigprocmask(SIG_SETMASK, old, NULL);
    return;
  }
  sigset_t set;
  sigemptyset(&set);
  for (size_t i = 0; i < sizeof fr_sig_list / sizeof *fr_sig_list; i++)
    sigaddset(&set, fr_sig_list[i]);
  sigprocmask(SIG_BLOCK, &set, old);
}

void fr_cli_signals_child(void) {
  for (int i = 0; i < FR_SIG_DIRS; i++)
    fr_sig_dirs[i].used = 0;
  for (int i = 0; i < FR_SIG_KIDS; i++)
    fr_sig_kids[i] = 0;
  fr_sig_defer = 0;
  fr_sig_got = 0;
}

void fr_cli_signals_defer(int on) {
  if (on) {
    fr_sig_defer++;
    return;
  }
  if (fr_sig_defer > 0) fr_sig_defer--;
  if (!fr_sig_defer && fr_sig_got) fr_sig_cleanup_exit(fr_sig_got);
}

int fr_cli_signal_received(void) { return fr_sig_got; }

void fr_cli_track_folder(const char *path, int on) {
  for (int i = 0; i < FR_SIG_DIRS; i++) {
    if (on && !fr_sig_dirs[i].used && strlen(path) < sizeof fr_sig_dirs[i].path) {
      memcpy(fr_sig_dirs[i].path, path, strlen(path) + 1);
      atomic_signal_fence(memory_order_seq_cst); /* the path whole before the handler reads it */
      fr_sig_dirs[i].used = 1;
      return;
    }
    if (!on && fr_sig_dirs[i].used && !strcmp(fr_sig_dirs[i].path, path)) {
      fr_sig_dirs[i].used = 0;
      return;
    }
  }
}

void fr_cli_track_child(pid_t pid, int on) {
  for (int i = 0; i < FR_SIG_KIDS; i++)
    if (on ? fr_sig_kids[i] == 0 : fr_sig_kids[i] == (sig_atomic_t)pid) {
      fr_sig_kids[i] = on ? (sig_atomic_t)pid : 0;
      return;
    }
}

frStatus fr_cli_stage_begin(frOutStage *s, const char *dir, frError *err) {
  frStatus st = fr_out_stage_begin(s, dir, err);
  if (st == FR_OK) fr_cli_track_folder(s->stage, 1);
  return st;
}

frStatus fr_cli_stage_publish(frOutStage *s, const char *const *owned, frError *err) {
  char stage[sizeof s->stage];
  memcpy(stage, s->stage, sizeof stage);
  fr_cli_signals_defer(1); /* all or nothing: a signal waits for the renames */
  frStatus st = fr_out_stage_publish(s, owned, err);
  fr_cli_track_folder(stage, 0);
  fr_cli_signals_defer(0);
  return st;
}

void fr_cli_stage_abort(frOutStage *s) {
  char stage[sizeof s->stage];
  memcpy(stage, s->stage, sizeof stage);
  fr_out_stage_abort(s);
  fr_cli_track_folder(stage, 0);
}
