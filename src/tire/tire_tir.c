/* The TeimOrbit reader (.tir tire property files): "[SECTION]" headers, "KEY = value" lines
 * (numbers, 'quoted' or bare strings), '$' and '!' comments, "{...}" tables (read over); the
 * numbers converted to SI by the file's [UNITS] (LENGTH, FORCE, ANGLE, MASS, TIME) from the
 * dimension each known key has; sections and keys it does not know listed in one warning. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "tire_tir.h"
#include "tire_tir_keys.h"

/* SI per unit of each base quantity ([UNITS] values, any case). */
static const frTirUnit fr_tir_units[] = {{0, "meter", 1.0},
                                         {0, "metre", 1.0},
                                         {0, "m", 1.0},
                                         {0, "millimeter", 1e-3},
                                         {0, "mm", 1e-3},
                                         {0, "centimeter", 1e-2},
                                         {0, "cm", 1e-2},
                                         {0, "kilometer", 1e3},
                                         {0, "km", 1e3},
                                         {0, "inch", 0.0254},
                                         {0, "in", 0.0254},
                                         {0, "foot", 0.3048},
                                         {0, "ft", 0.3048},
                                         {1, "newton", 1.0},
                                         {1, "n", 1.0},
                                         {1, "kilo_newton", 1e3},
                                         {1, "kn", 1e3},
                                         {1, "pound_force", 4.4482216152605},
                                         {1, "lbf", 4.4482216152605},
                                         {1, "kg_force", 9.80665},
                                         {1, "kgf", 9.80665},
                                         {1, "dyne", 1e-5},
                                         {1, "millinewton", 1e-3},
                                         {2, "radians", 1.0},
                                         {2, "radian", 1.0},
                                         {2, "rad", 1.0},
                                         {2, "degrees", 0.017453292519943295},
                                         {2, "degree", 0.017453292519943295},
                                         {2, "deg", 0.017453292519943295},
                                         {3, "kg", 1.0},
                                         {3, "kilogram", 1.0},
                                         {3, "gram", 1e-3},
                                         {3, "g", 1e-3},
                                         {3, "tonne", 1e3},
                                         {3, "pound_mass", 0.45359237},
                                         {3, "lbm", 0.45359237},
                                         {3, "slug", 14.593902937},
                                         {4, "second", 1.0},
                                         {4, "sec", 1.0},
                                         {4, "s", 1.0},
                                         {4, "millisecond", 1e-3},
                                         {4, "ms", 1e-3},
                                         {4, "minute", 60.0},
                                         {4, "min", 60.0},
                                         {4, "hour", 3600.0}};
static const char *const fr_tir_quantity[5] = {"LENGTH", "FORCE", "ANGLE", "MASS", "TIME"};
static const char *const fr_tir_si_name[5] = {"meter", "newton", "radians", "kg", "second"};

static int fr_tir_ieq(const char *a, const char *b) {
  for (; *a && *b; a++, b++)
    if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) return 0;
  return !*a && !*b;
}

static char *fr_tir_trim(char *s) {
  while (isspace((unsigned char)*s))
    s++;
  size_t n = strlen(s);
  while (n > 0 && isspace((unsigned char)s[n - 1]))
    s[--n] = '\0';
  return s;
}

/* Cut a '$' or '!' comment that is not inside quotes. */
static void fr_tir_uncomment(char *s) {
  int q = 0;
  for (; *s; s++) {
    if (*s == '\'' || *s == '"') q = !q;
    if (!q && (*s == '$' || *s == '!')) {
      *s = '\0';
      return;
    }
  }
}

/* A whole-string finite number (Fortran's D exponent too). */
static int fr_tir_number(const char *text, double *out) {
  char tmp[64], *end;
  size_t n = strlen(text);
  if (n == 0 || n >= sizeof tmp) return 0;
  for (size_t i = 0; i <= n; i++)
    tmp[i] = (text[i] == 'd' || text[i] == 'D') ? 'e' : text[i];
  if (strspn(tmp, "0123456789+-.eE") != n) return 0;
  *out = strtod(tmp, &end);
  return *end == '\0' && end != tmp && isfinite(*out);
}

/* The reader's working state: the raw entries, then the unit factors. */
typedef struct frTirRead {
  const char *name;
  frTirFile *t;
  char section[40];
  int in_table;   /* a "{...}" header seen in this section */
  double unit[5]; /* SI per file unit of LENGTH..TIME */
  size_t unit_line[5];
  char unknown[512]; /* the unknown names, listed */
  size_t nunknown;
  size_t cap;
} frTirRead;

static void fr_tir_unknown(frTirRead *r, const char *what) {
  if (r->nunknown++ < 12) {
    size_t n = strlen(r->unknown);
    snprintf(r->unknown + n, sizeof r->unknown - n, "%s%s", n ? ", " : "", what);
  }
}

/* "[NAME]": the section (its name upper case); unknown ones noted once. */
static frStatus fr_tir_section(frTirRead *r, char *s, size_t line, frError *err) {
  char *close = strchr(s, ']');
  if (!close || close - s - 1 <= 0 || close - s - 1 >= (long)sizeof r->section ||
      *fr_tir_trim(close + 1))
    return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: section: expected '[NAME]', found '%.60s'",
                        r->name, line, s);
  *close = '\0';
  for (char *c = s + 1; *c; c++)
    *c = (char)toupper((unsigned char)*c);
  snprintf(r->section, sizeof r->section, "%s", s + 1);
  r->in_table = 0;
  int k = fr_tir_section_index(r->section);
  if (k < 0) {
    char what[48];
    snprintf(what, sizeof what, "[%s]", r->section);
    fr_tir_unknown(r, what);
  } else if (r->t->section_line[k]) {
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: [%s]: expected the section once, found it "
                        "again (first at line %zu)",
                        r->name, line, r->section, r->t->section_line[k]);
  } else {
    r->t->section_line[k] = line;
  }
  return FR_OK;
}

/* [UNITS] KEY = 'unit': the factor of that quantity. */
static frStatus fr_tir_unit(frTirRead *r, const char *key, const char *val, size_t line,
                            frError *err) {
  for (int q = 0; q < 5; q++) {
    if (strcmp(key, fr_tir_quantity[q])) continue;
    for (size_t i = 0; i < sizeof fr_tir_units / sizeof fr_tir_units[0]; i++)
      if (fr_tir_units[i].quantity == q && fr_tir_ieq(val, fr_tir_units[i].name)) {
        r->unit[q] = fr_tir_units[i].si, r->unit_line[q] = line;
        return FR_OK;
      }
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: [UNITS].%s: expected a known %s unit (e.g. "
                        "'%s'), found '%s'",
                        r->name, line, key, fr_tir_quantity[q], fr_tir_si_name[q], val);
  }
  fr_tir_unknown(r, "[UNITS]");
  return FR_OK;
}

static frStatus fr_tir_add(frTirRead *r, const char *key, double value, size_t line, frError *err) {
  frTirFile *t = r->t;
  for (size_t i = 0; i < t->n; i++)
    if (!strcmp(t->e[i].key, key) && !strcmp(t->e[i].section, r->section))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: [%s].%s: expected one value, found a "
                          "second (the first at line %zu)",
                          r->name, line, r->section, key, t->e[i].line);
  if (t->n == r->cap) {
    size_t cap = r->cap ? 2 * r->cap : 128;
    frTirEntry *e = realloc(t->e, cap * sizeof *e);
    if (!e) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", r->name);
    t->e = e, r->cap = cap;
  }
  frTirEntry *e = &t->e[t->n++];
  snprintf(e->section, sizeof e->section, "%s", r->section);
  snprintf(e->key, sizeof e->key, "%s", key);
  e->value = value, e->line = line;
  return FR_OK;
}

/* One "KEY = value" line. */
static frStatus fr_tir_pair(frTirRead *r, char *s, char *eq, size_t line, frError *err) {
  *eq = '\0';
  char *key = fr_tir_trim(s), *val = fr_tir_trim(eq + 1);
  if (!r->section[0])
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: %s: expected a '[SECTION]' before the first "
                        "key, found none",
                        r->name, line, key);
  size_t kn = strlen(key);
  if (kn == 0 || kn >= 40 ||
      strspn(key, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                  "0123456789_") != kn)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: [%s]: expected a key name (letters, digits, "
                        "'_'), found '%.40s'",
                        r->name, line, r->section, key);
  for (char *c = key; *c; c++)
    *c = (char)toupper((unsigned char)*c);
  size_t vn = strlen(val);
  int quoted = vn >= 2 && (val[0] == '\'' || val[0] == '"') && val[vn - 1] == val[0];
  if (quoted) val[vn - 1] = '\0', val++;
  if (!strcmp(r->section, "UNITS")) return fr_tir_unit(r, key, val, line, err);
  double x = NAN;
  if (!quoted && !fr_tir_number(val, &x)) {
    size_t wn = strspn(val, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_");
    if (!isalpha((unsigned char)val[0]) || wn != strlen(val))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:%zu: [%s].%s: expected a number or a "
                          "'quoted' string, found '%.40s'",
                          r->name, line, (size_t)(val - s) + 1, r->section, key, val);
    x = NAN; /* a bare word (a model flag such as TYRESIDE = LEFT) */
  }
  if (!fr_tir_key_known(r->section, key)) {
    char what[96];
    snprintf(what, sizeof what, "[%s].%s", r->section, key);
    if (fr_tir_section_index(r->section) >= 0) fr_tir_unknown(r, what);
  }
  return fr_tir_add(r, key, x, line, err);
}

static frStatus fr_tir_line(frTirRead *r, char *s, size_t line, frError *err) {
  fr_tir_uncomment(s);
  s = fr_tir_trim(s);
  if (!*s) return FR_OK;
  if (*s == '[') return fr_tir_section(r, s, line, err);
  char *eq = strchr(s, '=');
  if (eq) return fr_tir_pair(r, s, eq, line, err);
  if (*s == '{' && r->section[0]) return r->in_table = 1, FR_OK; /* a table's header */
  double x;
  char *tok = strtok(s, " \t");
  int numbers = r->in_table;
  for (; tok && numbers; tok = strtok(NULL, " \t"))
    numbers = fr_tir_number(tok, &x);
  if (numbers) return FR_OK; /* a table row ([SHAPE]) */
  return fr_error_set(err, FR_ERR_INPUT, "%s:%zu:1: [%s]: expected KEY = value, found '%.40s'",
                      r->name, line, r->section[0] ? r->section : "", s);
}

/* Every entry to SI: value times the unit factors to the powers of its key's dimension. */
static frStatus fr_tir_to_si(frTirRead *r, frError *err) {
  for (size_t i = 0; i < r->t->n; i++) {
    frTirEntry *e = &r->t->e[i];
    const signed char *dim = fr_tir_key_dim(e->section, e->key);
    if (!dim || isnan(e->value)) continue;
    double x = e->value;
    for (int q = 0; q < 5; q++)
      e->value *= pow(r->unit[q], dim[q]);
    if (!isfinite(e->value))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%zu:1: [%s].%s: expected a value finite in SI "
                          "units, found %g (by [UNITS])",
                          r->name, e->line, e->section, e->key, x);
  }
  return FR_OK;
}

frStatus fr_tir_read_buffer(const char *name, const char *buf, size_t size, frTirFile *t,
                            frError *err) {
  memset(t, 0, sizeof *t);
  snprintf(t->path, sizeof t->path, "%s", name);
  frTirRead r;
  memset(&r, 0, sizeof r);
  r.name = name, r.t = t;
  for (int q = 0; q < 5; q++)
    r.unit[q] = 1.0;
  char line[1024];
  size_t pos = 0, lineno = 0;
  frStatus st = FR_OK;
  while (pos < size && st == FR_OK) {
    size_t n = 0;
    lineno++;
    for (; pos < size && buf[pos] != '\n'; pos++)
      if (buf[pos] != '\r' && n + 1 < sizeof line) line[n++] = buf[pos] ? buf[pos] : '?';
    pos++;
    line[n] = '\0';
    if (n + 1 >= sizeof line)
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s:%zu:1: line: expected at most %zu characters, "
                        "found more",
                        name, lineno, sizeof line - 2);
    else
      st = fr_tir_line(&r, line, lineno, err);
  }
  t->lines = lineno;
  if (st == FR_OK) st = fr_tir_to_si(&r, err);
  if (st == FR_OK) {
    if (r.nunknown)
      fr_log(FR_LOG_WARNING, "%s: %zu unknown section%s and key%s passed over: %s%s", name,
             r.nunknown, r.nunknown == 1 ? "" : "s", r.nunknown == 1 ? "" : "s", r.unknown,
             r.nunknown > 12 ? ", ..." : "");
  } else {
    fr_tir_free(t);
  }
  return st;
}

frStatus fr_tir_load(const char *path, frTirFile *t, frError *err) {
  memset(t, 0, sizeof *t);
  struct stat sb;
  if (stat(path, &sb) != 0 || !S_ISREG(sb.st_mode))
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected a readable .tir file, found %s", path,
                        stat(path, &sb) != 0 ? "none" : "no regular file");
  if ((unsigned long long)sb.st_size > FR_TIR_MAX_BYTES)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected a .tir file of at most %zu MiB, found "
                        "%lld bytes",
                        path, FR_TIR_MAX_BYTES >> 20, (long long)sb.st_size);
  FILE *f = fopen(path, "rb");
  char *buf = f ? malloc((size_t)sb.st_size + 1) : NULL;
  if (!buf) {
    if (f) fclose(f);
    return fr_error_set(err, f ? FR_ERR_NOMEM : FR_ERR_INPUT, "%s: cannot be read", path);
  }
  size_t got = fread(buf, 1, (size_t)sb.st_size, f);
  fclose(f);
  frStatus st = fr_tir_read_buffer(path, buf, got, t, err);
  free(buf);
  return st;
}

void fr_tir_free(frTirFile *t) {
  free(t->e);
  t->e = NULL, t->n = 0;
}

const frTirEntry *fr_tir_get(const frTirFile *t, const char *section, const char *key) {
  for (size_t i = 0; i < t->n; i++)
    if (!strcmp(t->e[i].key, key) && !strcmp(t->e[i].section, section)) return &t->e[i];
  return NULL;
}
