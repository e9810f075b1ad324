/* NASTRAN executive and case control, as real decks have them: the statements that steer the
 * normal modes are read (SOL, METHOD = n, SPC = n, per SUBCASE), those that only steer NASTRAN's
 * output or run are skipped (output requests listed in one warning), any other is an error at
 * file:line:col, so that a statement that would change the model is never dropped silently. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "bdf_internal.h"

void fb_bdf_note(char *list, size_t size, const char *name) {
  size_t n = strlen(name), len = strlen(list);
  for (const char *s = list; (s = strstr(s, name)) != NULL; s += n)
    if ((s == list || s[-1] == ' ') && (s[n] == ',' || s[n] == '\0')) return;
  if (len + n + 3 >= size) {
    if (len + 5 < size && !strstr(list, "...")) strcat(list, ", ...");
    return;
  }
  if (len) strcat(list, ", ");
  strcat(list, name);
}

/* Executive statements that do not change the model or the modes (file management, run time,
 * echo, diagnostics, the solver's domain options). */
static const char *const fb_exec_skip[] = {
    "ID",  "TIME",      "ASSIGN",       "INIT",    "EXPAND", "DIAG", "ECHOON", "ECHOOFF",
    "APP", "GEOMCHECK", "DOMAINSOLVER", "NASTRAN", "SOL",    "CEND", NULL};

/* SOLs whose structure is linear and whose normal modes are those of SOL 103. */
static const struct {
  const char *name;
  int sol;
} fb_sols[] = {{"103", 103}, {"SEMODES", 103}, {"101", 101}, {"SESTATIC", 101},
               {"108", 108}, {"SEDFREQ", 108}, {"109", 109}, {"SEDTRAN", 109},
               {"110", 110}, {"SEMCEIG", 110}, {"111", 111}, {"SEMFREQ", 111},
               {"112", 112}, {"SEMTRAN", 112}};

/* Case control statements without effect on the normal modes: titles, echo, sets, paging,
 * superelement selection. Skipped without a word. */
static const char *const fb_case_skip[] = {
    "TITLE", "SUBTITLE", "LABEL", "ECHO",     "ECHOON", "ECHOOFF", "LINE",   "MAXLINES", "PAGE",
    "SET",   "SEALL",    "SUPER", "ANALYSIS", "SKIP",   "SUBCOM",  "SUBSEQ", NULL};

/* Case control statements that request output or steer other solutions (loads, frequency
 * response): accepted, listed in one warning (flexride writes its own outputs). */
static const char *const fb_case_output[] = {
    "DISPLACEMENT", "VECTOR",   "PRESSURE", "SPCFORCES", "MPCFORCES",     "OLOAD",    "FORCE",
    "ELFORCE",      "STRESS",   "ELSTRESS", "STRAIN",    "ESE",           "EKE",      "EDE",
    "GPFORCE",      "GPSTRESS", "GPKE",     "VELOCITY",  "ACCELERATION",  "MEFFMASS", "GROUNDCHECK",
    "WEIGHTCHECK",  "MODALKE",  "MODALSE",  "SVECTOR",   "SDISPLACEMENT", "ELSUM",    "MPRES",
    "OUTPUT",       "LOAD",     "DLOAD",    "FREQUENCY", "SDAMPING",      "TSTEP",    "RANDOM",
    "IC",           NULL};

/* Index of key in list: exact, or NASTRAN's abbreviation (at least 4 leading characters). */
static int fb_ctl_find(const char *const *list, const char *key) {
  for (int i = 0; list[i]; i++)
    if (!strcmp(list[i], key)) return i;
  size_t n = strlen(key);
  for (int i = 0; n >= 4 && list[i]; i++)
    if (!strncmp(list[i], key, n)) return i;
  return -1;
}

/* The statement's keyword (upper case) and where its value starts: after '(describers)' and
 * '=' for KEY(...) = VALUE, after blanks for KEY VALUE. */
static const char *fb_ctl_key(const char *s, char *key, size_t size, char *desc, size_t dsize) {
  size_t k = 0;
  while (*s && (isalnum((unsigned char)*s) || *s == '_') && k + 1 < size)
    key[k++] = (char)toupper((unsigned char)*s++);
  key[k] = '\0';
  desc[0] = '\0';
  while (*s == ' ')
    s++;
  if (*s == '(') {
    const char *e = strchr(s, ')');
    size_t n = e ? (size_t)(e - s - 1) : strlen(s + 1);
    snprintf(desc, dsize, "%.*s", (int)(n < dsize ? n : dsize - 1), s + 1);
    s = e ? e + 1 : s + strlen(s);
  }
  while (*s == ' ')
    s++;
  if (*s == '=') s++;
  while (*s == ' ')
    s++;
  return s;
}

/* A set id value "n" (n > 0), or an error at its column. */
static fbStatus fb_ctl_sid(const char *v, const char *line, const char *file, int lineno,
                           const char *key, int *out, fbError *err) {
  char *end;
  long x = strtol(v, &end, 10);
  while (*end == ' ')
    end++;
  if (end == v || *end || x <= 0 || x > 2147483647L)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: case control %s: expected a set id > 0, found '%s'", file,
                        lineno, (int)(v - line) + 1, key, v);
  *out = (int)x;
  return FB_OK;
}

static fbStatus fb_exec_line(fbBdfParse *p, const char *line, const char *s, const char *file,
                             int lineno, fbError *err) {
  char key[32], desc[32];
  const char *v = fb_ctl_key(s, key, sizeof key, desc, sizeof desc);
  int col = (int)(s - line) + 1;
  if (!strcmp(key, "SOL")) {
    char w[32] = "";
    sscanf(v, "%31s", w);
    for (char *t = w; *t; t++)
      *t = (char)toupper((unsigned char)*t);
    for (size_t i = 0; i < sizeof fb_sols / sizeof fb_sols[0]; i++)
      if (!strcmp(w, fb_sols[i].name)) {
        p->deck->sol = fb_sols[i].sol;
        if (p->deck->sol != 103)
          fb_log(FB_LOG_WARNING,
                 "%s:%d: SOL %s: the deck's structure is read; flexride solves its normal modes "
                 "(as SOL 103)",
                 file, lineno, w);
        return FB_OK;
      }
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: SOL: expected 103 or SEMODES (or a linear solution whose "
                        "modes are SOL 103's: 101, 108-112), found '%s'",
                        file, lineno, (int)(v - line) + 1, w);
  }
  if (fb_ctl_find(fb_exec_skip, key) >= 0) return FB_OK;
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:%d: executive control: expected a statement without effect on the "
                      "model (ID, SOL, TIME, ASSIGN, INIT, DIAG, ECHOON, ECHOOFF, GEOMCHECK, "
                      "DOMAINSOLVER, CEND), found '%s' (DMAP and RESTART unsupported)",
                      file, lineno, col, key);
}

/* Close the open SUBCASE: its selections (or the global ones) must be those of the first. */
static fbStatus fb_subcase_close(fbBdfParse *p, const char *file, fbError *err) {
  if (p->nsubcase == 0) return FB_OK;
  fbBdfDeck *d = p->deck;
  int spc = p->s_spc >= 0 ? p->s_spc : p->g_spc, met = p->s_method >= 0 ? p->s_method : p->g_method;
  fbBdfLoc spc_at = p->s_spc >= 0 ? p->s_spc_at : p->g_spc_at;
  fbBdfLoc met_at = p->s_method >= 0 ? p->s_method_at : p->g_method_at;
  if (p->nsubcase == 1) {
    d->case_spc = spc, d->case_method = met;
    d->case_spc_at = spc_at, d->case_method_at = met_at;
    return FB_OK;
  }
  if (spc != d->case_spc || met != d->case_method)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:1: SUBCASE %d: expected the SPC and METHOD of the first SUBCASE "
                        "(SPC %d, METHOD %d; one set of modes is solved), found SPC %d, METHOD %d",
                        file, p->sub_line, p->sub_id, d->case_spc, d->case_method, spc, met);
  return FB_OK;
}

/* SPC = n or METHOD = n, global or in the open SUBCASE. */
static fbStatus fb_case_select(fbBdfParse *p, int is_spc, const char *line, const char *v,
                               const char *file, int lineno, fbError *err) {
  int sid = 0;
  fbStatus st = fb_ctl_sid(v, line, file, lineno, is_spc ? "SPC" : "METHOD", &sid, err);
  if (st != FB_OK) return st;
  fbBdfLoc at = {file, lineno};
  int sub = p->nsubcase > 0;
  if (is_spc) {
    *(sub ? &p->s_spc : &p->g_spc) = sid;
    *(sub ? &p->s_spc_at : &p->g_spc_at) = at;
  } else {
    *(sub ? &p->s_method : &p->g_method) = sid;
    *(sub ? &p->s_method_at : &p->g_method_at) = at;
  }
  return FB_OK;
}

static fbStatus fb_case_line(fbBdfParse *p, const char *line, const char *s, const char *file,
                             int lineno, int *is_param, fbError *err) {
  char key[32], desc[32];
  const char *v = fb_ctl_key(s, key, sizeof key, desc, sizeof desc);
  int col = (int)(s - line) + 1;
  if (!strcmp(key, "PARAM")) return *is_param = 1, FB_OK;
  if (!strcmp(key, "SUBCASE")) {
    fbStatus st = fb_subcase_close(p, file, err);
    if (st != FB_OK) return st;
    p->nsubcase++;
    p->sub_id = atoi(v), p->sub_line = lineno;
    p->s_spc = p->s_method = -1;
    return FB_OK;
  }
  if (!strcmp(key, "SPC")) return fb_case_select(p, 1, line, v, file, lineno, err);
  if (!strcmp(key, "METHOD") || !strcmp(key, "METH")) {
    if (strstr(desc, "FLUID") || strstr(desc, "fluid")) return FB_OK; /* no fluid here */
    return fb_case_select(p, 0, line, v, file, lineno, err);
  }
  if (fb_ctl_find(fb_case_skip, key) >= 0) return FB_OK;
  int k = fb_ctl_find(fb_case_output, key);
  if (k >= 0) {
    char name[48];
    if (!strcmp(key, "OUTPUT") && desc[0]) { /* OUTPUT(PLOT), OUTPUT(XYPLOT): plots follow */
      for (char *t = desc; *t; t++)
        *t = (char)toupper((unsigned char)*t);
      p->ctl_plot = !!strstr(desc, "PLOT") || !!strstr(desc, "XY");
      snprintf(name, sizeof name, "OUTPUT(%s)", desc);
    } else {
      snprintf(name, sizeof name, "%s", fb_case_output[k]);
    }
    fb_bdf_note(p->deck->ignored_control, sizeof p->deck->ignored_control, name);
    return FB_OK;
  }
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s:%d:%d: case control: expected a statement flexride reads (SPC, METHOD, "
                      "SUBCASE, PARAM) or skips (titles, ECHO, SET, output requests), found '%s'%s",
                      file, lineno, col, key[0] ? key : s,
                      !strcmp(key, "MPC") ? " (MPC equations unsupported)" : "");
}

fbStatus fb_bdf_control_line(fbBdfParse *p, const char *line, const char *file, int lineno,
                             int in_case, int *is_param, fbError *err) {
  *is_param = 0;
  const char *s = line;
  while (*s == ' ')
    s++;
  size_t n = strlen(s);
  while (n && isspace((unsigned char)s[n - 1]))
    n--;
  int cont = p->ctl_cont;
  char key[32], desc[32];
  fb_ctl_key(s, key, sizeof key, desc, sizeof desc);
  /* a title is text to the end of its line, commas included: it continues nothing */
  int text = !cont && in_case &&
             (!strcmp(key, "TITLE") || !strcmp(key, "SUBTITLE") || !strcmp(key, "LABEL"));
  p->ctl_cont = !text && n > 0 && s[n - 1] == ',';
  if (cont) return FB_OK; /* a continuation of the statement above (SET lists, ASSIGN) */
  if (!in_case) return fb_exec_line(p, line, s, file, lineno, err);
  /* inside OUTPUT(PLOT/XYPLOT): plot commands until the next OUTPUT or BEGIN BULK */
  if (p->ctl_plot && strcmp(key, "OUTPUT")) return FB_OK;
  return fb_case_line(p, line, s, file, lineno, is_param, err);
}

fbStatus fb_bdf_control_end(fbBdfParse *p, const char *file, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (p->nsubcase == 0) {
    d->case_spc = p->g_spc, d->case_method = p->g_method;
    d->case_spc_at = p->g_spc_at, d->case_method_at = p->g_method_at;
    return FB_OK;
  }
  return fb_subcase_close(p, file, err);
}
