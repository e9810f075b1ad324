/* The output folder of one command, all or nothing (flexride/output.h fr_out_stage_*): a
 * staging folder inside it, stale ones of dead processes reaped, published by renames.
 * Command-line support: part of flexride_app. */
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flexride/output.h"

/* The staging folder's name inside the output folder (mkdtemp fills the XXXXXX). */
#define FR_STAGE_NAME ".flexride.tmp.XXXXXX"

/* The topmost missing folder of dir (its first missing prefix) into made, "" if dir exists. */
static void fr_first_missing(const char *dir, char *made, size_t size) {
  made[0] = '\0';
  size_t len = strlen(dir);
  if (len + 1 > size) return;
  memcpy(made, dir, len + 1);
  for (size_t i = 1; i <= len; i++) {
    if (made[i] != '/' && made[i] != '\0') continue;
    char c = made[i];
    made[i] = '\0';
    struct stat sb;
    if (stat(made, &sb) != 0) return;
    made[i] = c;
  }
  made[0] = '\0';
}

/* Remove the plain files of folder d, then d. */
static void fr_rm_flat(const char *d) {
  DIR *dp = opendir(d);
  if (dp) {
    struct dirent *e;
    char p[8400];
    while ((e = readdir(dp)))
      if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") &&
          fr_path_join(p, sizeof p, d, e->d_name, NULL) == FR_OK)
        unlink(p);
    closedir(dp);
  }
  rmdir(d);
}

/* A staging folder's owner, in its file .owner: "PID HOST". */
#define FR_STAGE_OWNER ".owner"

static void fr_stage_owner_text(char *buf, size_t n) {
  char host[256] = "";
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  snprintf(buf, n, "%ld %s\n", (long)getpid(), host);
}

/* 1 if staging folder st was left by a process of this host that is gone (killed before it
 * could remove it); 0 where it has no owner file (being made), or its owner may be alive or
 * on another host (a shared file system). */
static int fr_stage_is_stale(const char *st) {
  char p[8400], text[300] = "", host[260], mine[256] = "";
  if (fr_path_join(p, sizeof p, st, FR_STAGE_OWNER, NULL) != FR_OK) return 0;
  FILE *fp = fopen(p, "r");
  if (!fp) return 0;
  size_t got = fread(text, 1, sizeof text - 1, fp);
  fclose(fp);
  text[got] = '\0';
  long pid;
  if (gethostname(mine, sizeof mine - 1) != 0 || sscanf(text, "%ld %259s", &pid, host) != 2 ||
      pid <= 0 || strcmp(host, mine))
    return 0;
  return pid != (long)getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* The stale staging folders in dir: removed. */
static void fr_out_stage_reap(const char *dir) {
  DIR *dp = opendir(dir);
  if (!dp) return;
  static const char pre[] = ".flexride.tmp.";
  char p[8400];
  for (struct dirent *e; (e = readdir(dp));)
    if (!strncmp(e->d_name, pre, sizeof pre - 1) && strlen(e->d_name) == sizeof FR_STAGE_NAME - 1 &&
        fr_path_join(p, sizeof p, dir, e->d_name, NULL) == FR_OK && fr_stage_is_stale(p))
      fr_rm_flat(p);
  closedir(dp);
}

/* The owner file of staging folder st: 0, or the errno of the failure. */
static int fr_stage_own(const char *st) {
  char p[8400], text[300];
  if (fr_path_join(p, sizeof p, st, FR_STAGE_OWNER, NULL) != FR_OK) return ENAMETOOLONG;
  fr_stage_owner_text(text, sizeof text);
  FILE *fp = fopen(p, "w");
  if (!fp) return errno;
  int bad = fputs(text, fp) < 0 || fflush(fp) != 0;
  int e = errno;
  if (fclose(fp) != 0 && !bad) bad = 1, e = errno;
  return bad ? (e ? e : EIO) : 0;
}

frStatus fr_out_stage_begin(frOutStage *s, const char *dir, frError *err) {
  memset(s, 0, sizeof *s);
  size_t len = strlen(dir);
  if (len == 0 || len + 1 > sizeof s->dir)
    return fr_error_set(err, FR_ERR_INPUT, "%s: output folder: path empty or too long", dir);
  memcpy(s->dir, dir, len + 1);
  fr_first_missing(dir, s->made, sizeof s->made);
  frError e;
  fr_error_clear(&e);
  if (fr_mkdir_p(dir, &e) != FR_OK) {
    fr_out_stage_abort(s);
    return fr_error_set(err, FR_ERR_INPUT, "%s: output folder: %s", dir, e.msg);
  }
  if (fr_path_join(s->stage, sizeof s->stage, dir, FR_STAGE_NAME, &e) != FR_OK ||
      !mkdtemp(s->stage)) {
    int en = errno;
    s->stage[0] = '\0';
    fr_out_stage_abort(s);
    return fr_error_set(err, FR_ERR_INPUT, "%s: output folder not writable: %s", dir, strerror(en));
  }
  int en = fr_stage_own(s->stage);
  if (en) {
    fr_out_stage_abort(s);
    return fr_error_set(err, FR_ERR_INPUT, "%s: output folder not writable: %s", dir, strerror(en));
  }
  fr_out_stage_reap(dir);
  return FR_OK;
}

void fr_out_stage_abort(frOutStage *s) {
  if (s->stage[0]) fr_rm_flat(s->stage);
  s->stage[0] = '\0';
  /* the folders begin made, innermost first, as long as they are empty */
  size_t ml = strlen(s->made);
  if (!ml) return;
  char d[4096];
  memcpy(d, s->dir, strlen(s->dir) + 1);
  for (size_t l = strlen(d); l > 1 && d[l - 1] == '/'; l--)
    d[l - 1] = '\0';
  while (strlen(d) >= ml && rmdir(d) == 0) {
    char *slash = strrchr(d, '/');
    if (!slash || slash == d) break;
    *slash = '\0';
  }
  s->made[0] = '\0';
}

frStatus fr_out_stage_publish(frOutStage *s, const char *const *owned, frError *err) {
  char from[8400], to[8400];
  DIR *dp = opendir(s->stage);
  if (!dp) {
    fr_out_stage_abort(s);
    return fr_error_set(err, FR_ERR_IO, "%s: cannot list the staged outputs", s->dir);
  }
  size_t nstaged = 0;
  for (struct dirent *e; (e = readdir(dp));)
    nstaged += e->d_name[0] != '.';
  rewinddir(dp);
  if (!nstaged) { /* nothing written (a run that failed early): the folder stays as it was */
    closedir(dp);
    fr_out_stage_abort(s);
    return FR_OK;
  }
  /* stale outputs: the command's own names that this run did not write (a name that is no
     plain file name, one made from input, never removes anything) */
  for (size_t i = 0; owned && owned[i]; i++) {
    struct stat sb;
    if (fr_path_join_name(from, sizeof from, s->stage, "", owned[i], "", NULL) == FR_OK &&
        stat(from, &sb) != 0 &&
        fr_path_join_name(to, sizeof to, s->dir, "", owned[i], "", NULL) == FR_OK)
      unlink(to);
  }
  char done[64][256];
  size_t ndone = 0;
  frStatus st = FR_OK;
  struct dirent *e;
  while (st == FR_OK && (e = readdir(dp))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..") || e->d_name[0] == '.') continue;
    if (fr_path_join(from, sizeof from, s->stage, e->d_name, err) != FR_OK ||
        fr_path_join(to, sizeof to, s->dir, e->d_name, err) != FR_OK || ndone == 64 ||
        strlen(e->d_name) >= sizeof done[0] || rename(from, to) != 0) {
      st = fr_error_set(err, FR_ERR_IO, "%s: cannot rename into place: %s", to,
                        ndone == 64 ? "too many files" : strerror(errno));
      break;
    }
    snprintf(done[ndone++], sizeof done[0], "%s", e->d_name);
  }
  closedir(dp);
  if (st != FR_OK) /* all or nothing: take back what was renamed */
    for (size_t i = 0; i < ndone; i++)
      if (fr_path_join(to, sizeof to, s->dir, done[i], NULL) == FR_OK) unlink(to);
  fr_rm_flat(s->stage);
  s->stage[0] = '\0';
  return st;
}
