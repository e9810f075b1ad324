/* The OpenCRG reader, header part (ASAM OpenCRG 1.2, section 3: data file structure): the
 * sections $CT, $ROAD_CRG (the reference line's u range and increment, the v range, slope
 * and banking at its ends), $KD_Definition (the data format and the channels) up to the
 * "$$$$" line that starts the data; each key remembered with its line for the messages. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "road_crg_parse.h"

static const char *const fr_crg_key_names[FR_CRGK_N] = {
    "REFERENCE_LINE_START_U", "REFERENCE_LINE_END_U",    "REFERENCE_LINE_INCREMENT",
    "LONG_SECTION_V_RIGHT",   "LONG_SECTION_V_LEFT",     "LONG_SECTION_V_INCREMENT",
    "REFERENCE_LINE_START_S", "REFERENCE_LINE_END_S",    "REFERENCE_LINE_START_B",
    "REFERENCE_LINE_END_B",   "REFERENCE_LINE_START_PHI"};

const char *fr_crg_key_name(int k) { return fr_crg_key_names[k]; }

/* The next line of the buffer from *pos into line (cap bytes, '\r' and '\n' dropped): its
 * length, or -1 at the end of the buffer, -2 if longer than cap - 1. */
static long fr_crg_line(const frCrgParse *p, size_t *pos, char *line, size_t cap) {
  if (*pos >= p->size) return -1;
  size_t n = 0, i = *pos;
  for (; i < p->size && p->buf[i] != '\n'; i++) {
    if (n + 1 >= cap) return -2;
    if (p->buf[i] != '\r') line[n++] = p->buf[i];
  }
  line[n] = '\0';
  *pos = i < p->size ? i + 1 : i;
  return (long)n;
}

static char *fr_crg_trim(char *s) {
  while (isspace((unsigned char)*s))
    s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1]))
    s[--n] = '\0';
  return s;
}

/* Strip an inline comment ('!' and what follows). */
static void fr_crg_uncomment(char *s) {
  char *c = strchr(s, '!');
  if (c) *c = '\0';
}

static int fr_crg_ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (toupper((unsigned char)*a) != toupper((unsigned char)*b)) return 0;
  return !*a && !*b;
}

static int fr_crg_iprefix(const char *s, const char *prefix) {
  for (; *prefix; s++, prefix++)
    if (toupper((unsigned char)*s) != toupper((unsigned char)*prefix)) return 0;
  return 1;
}

/* A whole-string number into *out: 1, or 0 if text is not one (or is not finite). */
int fr_crg_number(const char *text, double *out) {
  char tmp[64], *end;
  size_t n = strlen(text);
  if (n == 0 || n >= sizeof tmp) return 0;
  for (size_t i = 0; i <= n; i++) /* Fortran's D exponent */
    tmp[i] = (text[i] == 'd' || text[i] == 'D') ? 'e' : text[i];
  if (strspn(tmp, "0123456789+-.eE") != n) return 0;
  *out = strtod(tmp, &end);
  return *end == '\0' && end != tmp && isfinite(*out);
}

/* "KEY = value" of $ROAD_CRG: the known keys stored with their line, others passed over. */
static frStatus fr_crg_road_key(frCrgParse *p, char *s, size_t line, frError *err) {
  fr_crg_uncomment(s);
  s = fr_crg_trim(s);
  if (!*s) return FR_OK;
  char *eq = strchr(s, '=');
  if (!eq)
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: $ROAD_CRG: expected KEY = value, found '%s'",
                        p->path, line, s);
  *eq = '\0';
  char *key = fr_crg_trim(s), *val = fr_crg_trim(eq + 1);
  for (int k = 0; k < FR_CRGK_N; k++) {
    if (!fr_crg_ieq(key, fr_crg_key_names[k])) continue;
    if (p->key[k].line)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: %s: expected one value, found a second "
                          "(the first at line %zu)",
                          p->path, line, key, p->key[k].line);
    if (!fr_crg_number(val, &p->key[k].value) || fabs(p->key[k].value) > FR_CRG_MAX_UV)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: %s: expected a number within +-%g, found "
                          "'%s'",
                          p->path, line, key, FR_CRG_MAX_UV, val);
    p->key[k].line = line;
  }
  return FR_OK;
}

/* One channel definition "D:name,unit" of $KD_Definition. */
static frStatus fr_crg_channel(frCrgParse *p, char *def, size_t line, frError *err) {
  if (p->nch >= FR_CRG_MAX_CHANNELS)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: $KD_Definition: expected at most %d "
                        "channels, found more",
                        p->path, line, FR_CRG_MAX_CHANNELS);
  frCrgChannel *c = &p->ch[p->nch++];
  memset(c, 0, sizeof *c);
  c->line = line, c->v = NAN;
  char *comma = strchr(def, ',');
  char *unit = comma ? fr_crg_trim(comma + 1) : (char *)"";
  if (comma) *comma = '\0';
  char *name = fr_crg_trim(def);
  double x;
  if (fr_crg_iprefix(name, "long section at v")) {
    char *eq = strchr(name, '=');
    if (!eq || !fr_crg_number(fr_crg_trim(eq + 1), &x) || fabs(x) > FR_CRG_MAX_UV)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: D:long section at v: expected 'v = "
                          "NUMBER', found '%s'",
                          p->path, line, name);
    c->kind = FR_CRGCH_Z, c->v = x;
  } else if (fr_crg_iprefix(name, "long section")) {
    if (!fr_crg_number(fr_crg_trim(name + 12), &x) || x < 1 || x > FR_CRG_MAX_CHANNELS ||
        x != floor(x))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: D:long section: expected a section "
                          "number 1..%d, found '%s'",
                          p->path, line, FR_CRG_MAX_CHANNELS, name);
    c->kind = FR_CRGCH_Z, c->index = (long)x;
  } else if (fr_crg_ieq(name, "reference line slope")) {
    c->kind = FR_CRGCH_SLOPE;
  } else if (fr_crg_ieq(name, "reference line banking")) {
    c->kind = FR_CRGCH_BANK;
  } else if (fr_crg_ieq(name, "reference line u")) {
    c->kind = FR_CRGCH_U;
  } else {
    c->kind = FR_CRGCH_OTHER; /* heading, x/y, friction, ...: read, not used */
  }
  if ((c->kind == FR_CRGCH_Z || c->kind == FR_CRGCH_U) && !fr_crg_ieq(unit, "m"))
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: D:%s: expected the unit m, found '%s'",
                        p->path, line, name, unit);
  return FR_OK;
}

/* One line of $KD_Definition: the format, a virtual channel, a channel. */
static frStatus fr_crg_kd_line(frCrgParse *p, char *s, size_t line, frError *err) {
  static const char *const formats[] = {"LRFI", "LDFI", "KRBI", "KDBI"};
  fr_crg_uncomment(s);
  s = fr_crg_trim(s);
  if (!*s || !strncmp(s, "U:", 2)) return FR_OK;
  if (!strncmp(s, "D:", 2)) return fr_crg_channel(p, s + 2, line, err);
  if (!strncmp(s, "#:", 2)) {
    char *f = fr_crg_trim(s + 2);
    for (int i = 0; i < 4; i++)
      if (fr_crg_ieq(f, formats[i])) {
        p->format = (frCrgFormat)i, p->format_line = line;
        return FR_OK;
      }
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: #: expected the format LRFI, LDFI, KRBI or "
                        "KDBI, found '%s'",
                        p->path, line, f);
  }
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s:%zu:1: $KD_Definition: expected '#:FORMAT', 'U:...' "
                      "or 'D:name,unit', found '%s'",
                      p->path, line, s);
}

/* A "$KEYWORD" line: the section it opens (or FR_CRGS_NONE for a terminator). */
static frStatus fr_crg_section(frCrgParse *p, const char *s, size_t line, int *section,
                               frError *err) {
  char kw[64];
  size_t n = 0;
  for (s++; *s && !isspace((unsigned char)*s) && *s != '!' && n + 1 < sizeof kw; s++)
    kw[n++] = *s;
  kw[n] = '\0';
  static const struct {
    const char *kw;
    int section;
  } known[] = {{"", FR_CRGS_NONE},
               {"CT", FR_CRGS_SKIP},
               {"ROAD_CRG", FR_CRGS_ROAD},
               {"KD_DEFINITION", FR_CRGS_KD},
               {"ROAD_CRG_OPTS", FR_CRGS_SKIP},
               {"ROAD_CRG_MPRO", FR_CRGS_SKIP}};
  for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
    if (fr_crg_ieq(kw, known[i].kw)) {
      *section = known[i].section;
      if (*section == FR_CRGS_ROAD) p->road_line = line;
      if (*section == FR_CRGS_KD) p->kd_line = line;
      return FR_OK;
    }
  if (fr_crg_ieq(kw, "ROAD_CRG_MODS") || fr_crg_ieq(kw, "ROAD_CRG_FILE"))
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: $%s: expected a file without modifiers or "
                        "file references (not applied by this reader), found the section",
                        p->path, line, kw);
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s:%zu:1: header: expected a section $CT, $ROAD_CRG, "
                      "$KD_Definition, $ROAD_CRG_OPTS or $ROAD_CRG_MPRO, found '$%s'",
                      p->path, line, kw);
}

frStatus fr_crg_header(frCrgParse *p, frError *err) {
  char line[1024];
  size_t pos = 0, lineno = 0;
  int section = FR_CRGS_NONE;
  for (;;) {
    long n = fr_crg_line(p, &pos, line, sizeof line);
    lineno++;
    if (n == -1) break;
    if (n == -2)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: header: expected a header line of at most %zu "
                          "characters, found a longer one",
                          p->path, lineno, sizeof line - 1);
    if (strlen(line) != (size_t)n)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: header: expected text in the header, found a NUL "
                          "byte",
                          p->path, lineno);
    if (line[0] == '*') continue;
    if (line[0] == '$' && !strncmp(line, "$$$$", 4)) {
      p->data_at = pos, p->data_line = lineno + 1;
      return FR_OK;
    }
    frStatus st = FR_OK;
    if (line[0] == '$')
      st = fr_crg_section(p, line, lineno, &section, err);
    else if (section == FR_CRGS_ROAD)
      st = fr_crg_road_key(p, line, lineno, err);
    else if (section == FR_CRGS_KD)
      st = fr_crg_kd_line(p, line, lineno, err);
    else if (section == FR_CRGS_NONE && *fr_crg_trim(line))
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: header: expected a '$' section keyword or a '*' "
                        "comment, found '%.40s'",
                        p->path, lineno, fr_crg_trim(line));
    if (st != FR_OK) return st;
  }
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s:%zu:1: header: expected a '$$$$' line followed by the road "
                      "data, found the end of the file",
                      p->path, lineno);
}
