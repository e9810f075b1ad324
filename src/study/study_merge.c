/* A study's cases as JSON (study.json of a sweep folder), and the merge of their results:
 * each case's summary.json read back, its outputs looked up by their dotted paths, into one
 * table (sweep.csv, sweep.json) with the best case per output (the smallest value: every
 * output of a ride study is a level of vibration). */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/output.h"
#include "study_internal.h"

char *fr_study_json(const frStudy *s) {
  json_t *j = json_object(), *fs = json_array(), *cs = json_array(), *os = json_array();
  static const char *const designs[] = {"factorial", "lhs", "cases"};
  json_object_set_new(j, "study", json_string(s->name));
  json_object_set_new(j, "scenario", json_string(s->scenario));
  json_object_set_new(j, "design", json_string(designs[s->design]));
  for (size_t f = 0; f < s->nfactor; f++) {
    json_t *k = json_array();
    for (size_t i = 0; i < s->factor[f].nkey; i++)
      json_array_append_new(k, json_string(s->factor[f].key[i]));
    json_t *vals = json_array();
    for (size_t i = 0; i < s->factor[f].nvalue; i++)
      json_array_append_new(vals, json_real(s->factor[f].value[i]));
    json_t *x = json_pack("{s:s,s:o,s:o,s:[f,f]}", "name", s->factor[f].name, "keys", k, "values",
                          vals, "range", s->factor[f].lo, s->factor[f].hi);
    /* the unit only where the study gives one: a study without units keeps the study.json of
       a sweep folder written before them (a rerun resumes it) */
    if (s->factor[f].unit[0]) json_object_set_new(x, "unit", json_string(s->factor[f].unit));
    json_array_append_new(fs, x);
  }
  for (size_t i = 0; i < s->nout; i++)
    json_array_append_new(os, json_string(s->out[i]));
  for (size_t i = 0; i < s->ncase; i++) {
    const frStudyCase *c = &s->cases[i];
    json_t *v = json_array(), *set = json_array();
    for (size_t f = 0; f < s->nfactor; f++)
      json_array_append_new(v, json_real(c->value[f]));
    for (size_t k = 0; k < c->nset; k++)
      json_array_append_new(set, json_string(c->set[k]));
    json_array_append_new(cs, json_pack("{s:s,s:o,s:o,s:b}", "name", c->name, "values", v, "set",
                                        set, "reference", c->reference));
  }
  json_object_set_new(j, "factors", fs);
  json_object_set_new(j, "outputs", os);
  json_object_set_new(j, "cases", cs);
  char *text = json_dumps(j, JSON_SORT_KEYS | JSON_INDENT(2));
  json_decref(j);
  return text;
}

/* The value at a dotted path of a JSON document, or NaN. */
static double fr_json_path(json_t *j, const char *path) {
  char buf[256];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *save = NULL, *t = strtok_r(buf, ".", &save); t && j; t = strtok_r(NULL, ".", &save))
    j = json_is_object(j) ? json_object_get(j, t) : NULL;
  return j && json_is_number(j) ? json_number_value(j) : NAN;
}

/* The unit of an output, a dotted path of a case's summary.json: that of its metric (the last
 * component, e.g. rmsi_peak) or, scanning back from the end, of the first component whose name
 * ends in a unit (wheel_loads_N.FL: N); NULL where none says it. */
const char *fr_study_output_unit(const char *path) {
  static const struct {
    const char *name, *unit;
  } metric[] = {{"rmsi_peak", "m/s^2"}, {"rmsi_mean", "m/s^2"}, {"a_w", "m/s^2"},
                {"mtvv", "m/s^2"},      {"mtvv_exp", "m/s^2"},  {"peak", "m/s^2"},
                {"vdv", "m/s^1.75"},    {"crest_factor", "-"},  {"a_v", "m/s^2"}},
    suffix[] = {{"_N_per_mm", "N/mm"},
                {"_Nm_per_deg", "N m/deg"},
                {"_m_s2_per_N", "(m/s^2)/N"},
                {"_m_s2", "m/s^2"},
                {"_Nm", "N m"},
                {"_N", "N"},
                {"_mm", "mm"},
                {"_m", "m"},
                {"_deg", "deg"},
                {"_hz", "Hz"},
                {"_s", "s"},
                {"_kg", "kg"},
                {"_pct", "%"},
                {"_share", "-"}};
  const char *end = path + strlen(path), *last = strrchr(path, '.');
  last = last ? last + 1 : path;
  for (size_t i = 0; i < sizeof metric / sizeof metric[0]; i++)
    if (!strcmp(last, metric[i].name)) return metric[i].unit;
  while (end > path) {
    const char *b = end;
    while (b > path && b[-1] != '.')
      b--;
    for (size_t i = 0; i < sizeof suffix / sizeof suffix[0]; i++) {
      size_t n = strlen(suffix[i].name);
      if ((size_t)(end - b) > n && !strncmp(end - n, suffix[i].name, n)) return suffix[i].unit;
    }
    end = b > path ? b - 1 : path;
  }
  return NULL;
}

/* A CSV field: quoted, with its quotes doubled, where it holds a comma, quote or newline. */
static void fr_csv_field(FILE *fp, const char *s) {
  if (!strpbrk(s, ",\"\n")) {
    fputs(s, fp);
    return;
  }
  fputc('"', fp);
  for (; *s; s++) {
    if (*s == '"') fputc('"', fp);
    fputc(*s == '\n' ? ' ' : *s, fp);
  }
  fputc('"', fp);
}

frStatus fr_study_case_path(const frStudy *s, size_t i, const char *dir, const char *suffix,
                            char *buf, size_t size, frError *err) {
  char cases[4200];
  frStatus st = fr_path_join(cases, sizeof cases, dir, "cases", err);
  return st == FR_OK ? fr_path_join_name(buf, size, cases, "", s->cases[i].name, suffix, err) : st;
}

void fr_study_out_head(FILE *fp, const char *out) {
  const char *u = fr_study_output_unit(out);
  char buf[160];
  snprintf(buf, sizeof buf, u ? "%s[%s]" : "%s", out, u);
  fr_csv_field(fp, buf);
}

static void fr_merge_read(const frStudy *s, const char *dir, size_t i, frMergeRow *r) {
  char path[4200];
  json_t *j = fr_study_case_path(s, i, dir, "/summary.json", path, sizeof path, NULL) == FR_OK
                  ? json_load_file(path, 0, NULL)
                  : NULL;
  r->error[0] = 0;
  for (size_t k = 0; k < s->nout; k++)
    r->out[k] = NAN;
  if (!j) {
    r->status = "missing";
    return;
  }
  const char *st = json_string_value(json_object_get(j, "status"));
  r->status = st && !strcmp(st, "ok") ? "ok" : "failed";
  const char *e = json_string_value(json_object_get(j, "error"));
  if (e) snprintf(r->error, sizeof r->error, "%s", e);
  for (size_t k = 0; k < s->nout; k++)
    r->out[k] = fr_json_path(j, s->out[k]);
  json_decref(j);
}

static frStatus fr_merge_csv(const frStudy *s, const frMergeRow *rows, const char *path,
                             frError *err) {
  frOutFile f;
  frStatus st = fr_outfile_open(&f, path, err);
  if (st != FR_OK) return st;
  fputs("case", f.fp);
  for (size_t k = 0; k < s->nfactor; k++) { /* name[unit] where the study gives the unit */
    char head[128];
    snprintf(head, sizeof head, s->factor[k].unit[0] ? "%s[%s]" : "%s", s->factor[k].name,
             s->factor[k].unit);
    fputc(',', f.fp), fr_csv_field(f.fp, head);
  }
  fputs(",status", f.fp);
  for (size_t k = 0; k < s->nout; k++)
    fputc(',', f.fp), fr_study_out_head(f.fp, s->out[k]);
  fputs(",error\n", f.fp);
  char num[FR_FMT_G17_MAX];
  for (size_t i = 0; i < s->ncase; i++) {
    fr_csv_field(f.fp, s->cases[i].name);
    for (size_t k = 0; k < s->nfactor; k++)
      fr_fmt_g17(s->cases[i].value[k], num), fprintf(f.fp, ",%s", num);
    fprintf(f.fp, ",%s", rows[i].status);
    for (size_t k = 0; k < s->nout; k++) {
      fputc(',', f.fp);
      if (isfinite(rows[i].out[k])) fr_fmt_g17(rows[i].out[k], num), fputs(num, f.fp);
    }
    fputc(',', f.fp);
    fr_csv_field(f.fp, rows[i].error);
    fputc('\n', f.fp);
  }
  return fr_outfile_commit(&f, err);
}

static frStatus fr_merge_json(const frStudy *s, const frMergeRow *rows, size_t missing,
                              size_t failed, const char *path, frError *err) {
  json_t *j = json_object(), *cs = json_array(), *best = json_object();
  for (size_t i = 0; i < s->ncase; i++) {
    json_t *v = json_object(), *o = json_object();
    for (size_t k = 0; k < s->nfactor; k++)
      json_object_set_new(v, s->factor[k].name, json_real(s->cases[i].value[k]));
    for (size_t k = 0; k < s->nout; k++)
      json_object_set_new(o, s->out[k],
                          isfinite(rows[i].out[k]) ? json_real(rows[i].out[k]) : json_null());
    json_t *c = json_pack("{s:s,s:o,s:s,s:o}", "case", s->cases[i].name, "factors", v, "status",
                          rows[i].status, "outputs", o);
    if (rows[i].error[0]) json_object_set_new(c, "error", json_string(rows[i].error));
    json_array_append_new(cs, c);
  }
  for (size_t k = 0; k < s->nout; k++) {
    size_t b = s->ncase;
    for (size_t i = 0; i < s->ncase; i++)
      if (!strcmp(rows[i].status, "ok") && !s->cases[i].reference && isfinite(rows[i].out[k]) &&
          (b == s->ncase || rows[i].out[k] < rows[b].out[k]))
        b = i;
    json_object_set_new(
        best, s->out[k],
        b < s->ncase ? json_pack("{s:s,s:f}", "case", s->cases[b].name, "value", rows[b].out[k])
                     : json_null());
  }
  json_object_set_new(j, "study", json_string(s->name));
  json_object_set_new(j, "cases", cs);
  json_object_set_new(j, "best", best);
  json_object_set_new(j, "missing", json_integer((json_int_t)missing));
  json_object_set_new(j, "failed", json_integer((json_int_t)failed));
  frStatus st = fr_json_write(path, j, err);
  json_decref(j);
  return st;
}

frStatus fr_study_merge(const frStudy *s, const char *dir, frStudyMerged *m, frError *err) {
  frMergeRow *rows = calloc(s->ncase ? s->ncase : 1, sizeof *rows);
  if (!rows) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  size_t miss = 0, failed = 0;
  for (size_t i = 0; i < s->ncase; i++) {
    fr_merge_read(s, dir, i, &rows[i]);
    miss += !strcmp(rows[i].status, "missing");
    failed += !strcmp(rows[i].status, "failed");
  }
  char path[4200];
  frStatus st = fr_path_join(path, sizeof path, dir, "sweep.csv", err);
  if (st == FR_OK) st = fr_merge_csv(s, rows, path, err);
  if (st == FR_OK) st = fr_path_join(path, sizeof path, dir, "sweep.json", err);
  if (st == FR_OK) st = fr_merge_json(s, rows, miss, failed, path, err);
  if (st == FR_OK && s->ncase) st = fr_study_plots(s, rows, dir, err);
  if (m) {
    m->missing = miss, m->failed = failed;
    for (size_t k = 0; k < s->nout; k++) {
      m->best[k] = s->ncase, m->value[k] = NAN;
      for (size_t i = 0; i < s->ncase; i++)
        if (!strcmp(rows[i].status, "ok") && !s->cases[i].reference && isfinite(rows[i].out[k]) &&
            (m->best[k] == s->ncase || rows[i].out[k] < m->value[k]))
          m->best[k] = i, m->value[k] = rows[i].out[k];
    }
  }
  free(rows);
  return st;
}

/* 1 if every item of JSON array a is a number. */
static int fr_json_numbers(const json_t *a) {
  for (size_t i = 0; i < json_array_size(a); i++)
    if (!json_is_number(json_array_get(a, i))) return 0;
  return 1;
}

/* A sweep folder's study back from its study.json: the factors' names, keys, values and
 * ranges, the outputs, the cases with their values and overrides (what fr_study_json wrote,
 * bit for bit; items of the wrong type are refused). */
static frStatus fr_study_json_read(json_t *j, frStudy *s, const char *path, frError *err) {
  json_t *fs = json_object_get(j, "factors"), *os = json_object_get(j, "outputs");
  json_t *cs = json_object_get(j, "cases");
  const char *name = json_string_value(json_object_get(j, "study"));
  const char *scn = json_string_value(json_object_get(j, "scenario"));
  if (!name || !scn || !json_is_array(fs) || !json_is_array(os) || !json_is_array(cs) ||
      json_array_size(fs) > FR_STUDY_MAX_FACTORS || json_array_size(os) > FR_STUDY_MAX_OUTPUTS ||
      json_array_size(cs) > FR_STUDY_MAX_CASES)
    return fr_error_set(err, FR_ERR_INPUT, "%s: expected a sweep folder's study.json", path);
  snprintf(s->name, sizeof s->name, "%s", name);
  snprintf(s->scenario, sizeof s->scenario, "%s", scn);
  s->nfactor = json_array_size(fs);
  static const char *const designs[] = {"factorial", "lhs", "cases"};
  const char *d = json_string_value(json_object_get(j, "design"));
  for (int k = 0; k < 3; k++)
    if (d && !strcmp(d, designs[k])) s->design = k;
  for (size_t f = 0; f < s->nfactor; f++) {
    json_t *x = json_array_get(fs, f), *v = json_object_get(x, "values");
    json_t *r = json_object_get(x, "range"), *ks = json_object_get(x, "keys");
    const char *n = json_string_value(json_object_get(x, "name"));
    if (!fr_name_ok(n) || !json_is_array(v) || !fr_json_numbers(v) || !json_is_array(r) ||
        json_array_size(r) != 2 || !fr_json_numbers(r) || !json_is_array(ks) ||
        json_array_size(ks) > FR_STUDY_MAX_KEYS)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s: factor %zu: expected %s, keys, numeric values and a range", path,
                          f + 1, FR_NAME_RULE);
    snprintf(s->factor[f].name, sizeof s->factor[f].name, "%s", n);
    const char *u = json_string_value(json_object_get(x, "unit")); /* absent before units */
    snprintf(s->factor[f].unit, sizeof s->factor[f].unit, "%s", u ? u : "");
    s->factor[f].nkey = json_array_size(ks);
    for (size_t i = 0; i < s->factor[f].nkey; i++) {
      const char *k = json_string_value(json_array_get(ks, i));
      if (!k)
        return fr_error_set(err, FR_ERR_INPUT, "%s: factor %zu: expected its keys as strings", path,
                            f + 1);
      snprintf(s->factor[f].key[i], sizeof s->factor[f].key[i], "%s", k);
    }
    size_t nv = json_array_size(v);
    s->factor[f].value = nv ? malloc(nv * sizeof *s->factor[f].value) : NULL;
    if (nv && !s->factor[f].value) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
    for (size_t i = 0; i < nv; i++)
      s->factor[f].value[i] = json_number_value(json_array_get(v, i));
    s->factor[f].nvalue = nv;
    s->factor[f].lo = json_number_value(json_array_get(r, 0));
    s->factor[f].hi = json_number_value(json_array_get(r, 1));
  }
  s->nout = json_array_size(os);
  for (size_t k = 0; k < s->nout; k++) {
    const char *o = json_string_value(json_array_get(os, k));
    snprintf(s->out[k], sizeof s->out[k], "%s", o ? o : "");
  }
  s->ncase = json_array_size(cs);
  s->cases = calloc(s->ncase ? s->ncase : 1, sizeof *s->cases);
  if (!s->cases) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  for (size_t i = 0; i < s->ncase; i++) {
    json_t *c = json_array_get(cs, i), *v = json_object_get(c, "values");
    json_t *set = json_object_get(c, "set");
    const char *n = json_string_value(json_object_get(c, "name"));
    if (!fr_name_ok(n) || !json_is_array(v) || json_array_size(v) != s->nfactor ||
        !fr_json_numbers(v) || (set && !json_is_array(set)))
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s: case %zu: expected %s, %zu numeric values and its overrides", path,
                          i, FR_NAME_RULE, s->nfactor);
    snprintf(s->cases[i].name, sizeof s->cases[i].name, "%s", n);
    s->cases[i].reference = json_is_true(json_object_get(c, "reference"));
    for (size_t f = 0; f < s->nfactor; f++)
      s->cases[i].value[f] = json_number_value(json_array_get(v, f));
    size_t ns = set ? json_array_size(set) : 0;
    s->cases[i].set = calloc(ns ? ns : 1, sizeof *s->cases[i].set);
    if (!s->cases[i].set) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
    for (size_t k = 0; k < ns; k++) {
      const char *o = json_string_value(json_array_get(set, k));
      if (!o)
        return fr_error_set(err, FR_ERR_INPUT, "%s: case %zu: expected its overrides as strings",
                            path, i);
      if (!(s->cases[i].set[k] = strdup(o)))
        return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
      s->cases[i].nset = k + 1;
    }
  }
  return FR_OK;
}

/* No two factors, no two cases of a study.json named alike (as fr_study_load refuses). */
static frStatus fr_study_json_twins(const frStudy *s, const char *path, frError *err) {
  size_t twin, f = fr_study_twin(s->factor[0].name, sizeof s->factor[0], s->nfactor, &twin);
  if (f < s->nfactor)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: factor %zu: expected a name of its own, found '%s' (factor %zu)", path,
                        f + 1, s->factor[f].name, twin + 1);
  size_t i = s->ncase ? fr_study_twin(s->cases[0].name, sizeof s->cases[0], s->ncase, &twin) : 0;
  if (i < s->ncase)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: case %zu: expected a name of its own, found '%s' (case %zu)", path, i,
                        s->cases[i].name, twin);
  return FR_OK;
}

/* study.json is read through this callback, at most FR_STUDY_JSON_MAX bytes (a larger file,
 * or a pipe or device that passes it, is refused). */
#define FR_STUDY_JSON_MAX ((size_t)64 << 20)
typedef struct frJsonIn {
  FILE *fp;
  size_t n;
  int over;
} frJsonIn;

static size_t fr_json_in(void *buf, size_t len, void *arg) {
  frJsonIn *in = arg;
  if (in->n >= FR_STUDY_JSON_MAX) {
    if (fgetc(in->fp) == EOF) return 0;
    in->over = 1;
    return (size_t)-1;
  }
  size_t want = len < FR_STUDY_JSON_MAX - in->n ? len : FR_STUDY_JSON_MAX - in->n;
  size_t got = fread(buf, 1, want, in->fp);
  in->n += got;
  return got;
}

frStatus fr_study_from_json(const char *path, frStudy **out, frError *err) {
  *out = NULL;
  json_error_t je;
  frJsonIn in = {fopen(path, "rb"), 0, 0};
  if (!in.fp) return fr_error_set(err, FR_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
  json_t *j = json_load_callback(fr_json_in, &in, 0, &je);
  fclose(in.fp);
  if (in.over) {
    json_decref(j);
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected a study.json of at most %g MiB, found more (reading stopped "
                        "there)",
                        path, (double)FR_STUDY_JSON_MAX / (1 << 20));
  }
  if (!j) return fr_error_set(err, FR_ERR_INPUT, "%s:%d:%d: %s", path, je.line, je.column, je.text);
  frStudy *s = calloc(1, sizeof *s);
  frStatus st = s ? fr_study_json_read(j, s, path, err)
                  : fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  if (st == FR_OK) st = fr_study_json_twins(s, path, err);
  json_decref(j);
  if (st != FR_OK) {
    fr_study_free(s);
    return st;
  }
  snprintf(s->path, sizeof s->path, "%s", path);
  *out = s;
  return FR_OK;
}
