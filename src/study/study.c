/* A study file read into its cases: factors (lists or ranges of values driving dotted
 * scenario keys), crossed as a full factorial (the first factor slowest), sampled as a Latin
 * hypercube (a seeded permutation per factor, each stratum's midpoint jittered by the same
 * generator), or listed as named cases; each case's overrides checked against the base
 * scenario before anything runs. */
#include <ctype.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "flexride/config.h"
#include "flexride/output.h"
#include "flexride/run.h"
#include "flexride/study.h"
#include "study_internal.h"

static const char *const fr_study_outputs_default[] = {
    "points.driver_seat.x.rmsi_peak", "points.driver_seat.z.rmsi_peak",
    "points.rear_seat.x.rmsi_peak", "points.rear_seat.z.rmsi_peak", NULL};

/* splitmix64: a small deterministic generator, the same stream on every machine. */
static uint64_t fr_mix(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
static double fr_unit(uint64_t *s) { return (double)(fr_mix(s) >> 11) * 0x1.0p-53; }

/* A factor's or a listed case's name: it names files (the case's folder, a factor's figure)
 * and columns, so it follows the file-name rule; a factor is never named like the table's
 * own columns. */
static frStatus fr_name_read(frCfg m, int factor, char *name, size_t size, frError *err) {
  static const char *const columns[] = {"case", "status", "error", NULL};
  frStatus st = fr_cfg_string(m, "name", FR_REQUIRED, name, size, err);
  if (st == FR_OK && !fr_name_ok(name))
    return fr_cfg_error(m, "name", err, "expected %s, found '%s'", FR_NAME_RULE, name);
  for (size_t i = 0; st == FR_OK && factor && columns[i]; i++)
    if (!strcasecmp(name, columns[i]))
      return fr_cfg_error(m, "name", err,
                          "expected a factor name other than sweep.csv's columns case, status "
                          "and error, found '%s'",
                          name);
  return st;
}

typedef struct frNameAt {
  const char *name;
  size_t i;
} frNameAt;

static int fr_name_cmp(const void *a, const void *b) {
  const frNameAt *x = a, *y = b;
  int c = strcasecmp(x->name, y->name);
  return c ? c : (x->i > y->i) - (x->i < y->i);
}

size_t fr_study_twin(const char *names, size_t stride, size_t n, size_t *twin) {
  frNameAt *v = malloc((n ? n : 1) * sizeof *v);
  size_t first = n;
  *twin = n;
  if (!v) { /* no room to sort: pair by pair */
    for (size_t i = 1; i < n && first == n; i++)
      for (size_t j = 0; j < i && first == n; j++)
        if (!strcasecmp(names + i * stride, names + j * stride)) first = i, *twin = j;
    return first;
  }
  for (size_t i = 0; i < n; i++)
    v[i] = (frNameAt){names + i * stride, i};
  qsort(v, n, sizeof *v, fr_name_cmp);
  for (size_t k = 1, run = 0; k < n; k++) {
    if (strcasecmp(v[k].name, v[run].name)) {
      run = k;
    } else if (v[k].i < first) {
      first = v[k].i, *twin = v[run].i;
    }
  }
  free(v);
  return first;
}

/* The factor's optional unit, sweep.csv's name[unit]: letters, digits and / ^ * . % ( ) - and
 * blanks, nothing that would break the CSV header or the brackets. */
static frStatus fr_factor_unit(frCfg f, frStudyFactor *x, frError *err) {
  x->unit[0] = '\0';
  frStatus st = fr_cfg_string(f, "unit", FR_OPTIONAL, x->unit, sizeof x->unit, err);
  if (st != FR_OK) return st;
  for (const char *c = x->unit; *c; c++)
    if (!isalnum((unsigned char)*c) && !strchr("/^*.%()- ", *c))
      return fr_cfg_error(f, "unit", err,
                          "expected a unit of letters, digits and / ^ * . %% ( ) -, found '%s'",
                          x->unit);
  return FR_OK;
}

static frStatus fr_factor_read(frCfg f, frStudyFactor *x, int design, frError *err) {
  int lhs = design == 1;
  frStatus st = fr_name_read(f, 1, x->name, sizeof x->name, err);
  frCfg keys;
  size_t nk = 0;
  if (st == FR_OK) st = fr_cfg_seq(f, "keys", FR_REQUIRED, &keys, &nk, err);
  if (st == FR_OK && (nk == 0 || nk > FR_STUDY_MAX_KEYS))
    st = fr_cfg_error(f, "keys", err, "expected 1 to %d dotted keys, found %zu", FR_STUDY_MAX_KEYS,
                      nk);
  for (size_t k = 0; st == FR_OK && k < nk; k++)
    st = fr_cfg_item_string(keys, k, x->key[k], sizeof x->key[k], err);
  x->nkey = nk;
  if (st == FR_OK) st = fr_factor_unit(f, x, err);
  if (st != FR_OK) return st;
  int has_v = fr_cfg_has(f, "values"), has_r = fr_cfg_has(f, "range");
  if (design == 2 && !has_v && !has_r) return FR_OK; /* listed cases give the values */
  if (has_v == has_r)
    return fr_cfg_error(f, "name", err, "factor %s: expected values or range, found %s", x->name,
                        has_v ? "both" : "neither");
  if (has_v) {
    frCfg v;
    size_t n = 0;
    if ((st = fr_cfg_seq(f, "values", FR_REQUIRED, &v, &n, err))) return st;
    if (n == 0) return fr_cfg_error(f, "values", err, "expected at least one value, found none");
    x->value = malloc(n * sizeof *x->value);
    if (!x->value) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
    for (size_t i = 0; i < n && st == FR_OK; i++)
      st = fr_cfg_item_real(v, i, FR_BOUND_ANY, &x->value[i], err);
    x->nvalue = n;
    x->lo = x->hi = x->value[0];
    for (size_t i = 0; i < n; i++)
      x->lo = fmin(x->lo, x->value[i]), x->hi = fmax(x->hi, x->value[i]);
    return st;
  }
  double r[3] = {0, 0, 0};
  size_t nr = 0;
  if ((st = fr_cfg_real_list(f, "range", FR_REQUIRED, 3, FR_BOUND_ANY, r, &nr, err))) return st;
  if (nr < 2 || !(r[1] > r[0]) || (nr == 3 && !(r[2] >= 2 && r[2] <= 1e5 && r[2] == floor(r[2]))) ||
      (nr == 2 && !lhs))
    return fr_cfg_error(f, "range", err,
                        "expected [from, to, count] with from < to and a whole count of at least "
                        "2 ([from, to] for a Latin hypercube)");
  x->lo = r[0], x->hi = r[1];
  size_t n = nr == 3 ? (size_t)r[2] : 0;
  if (n) {
    x->value = malloc(n * sizeof *x->value);
    if (!x->value) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
    for (size_t i = 0; i < n; i++)
      x->value[i] = r[0] + (r[1] - r[0]) * (double)i / (double)(n - 1);
    x->nvalue = n;
  }
  return FR_OK;
}

/* A case's overrides: the study's fixed ones, each factor's keys at its value, the case's own. */
static frStatus fr_case_make(const frStudy *s, frStudyCase *c, const char *const *fixed,
                             size_t nfixed, const char *const *own, size_t nown, frError *err) {
  size_t n = nfixed + nown;
  for (size_t f = 0; f < s->nfactor; f++)
    n += s->factor[f].nkey;
  c->set = calloc(n + 1, sizeof *c->set);
  if (!c->set) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  size_t k = 0;
  for (size_t i = 0; i < nfixed; i++)
    c->set[k++] = strdup(fixed[i]);
  for (size_t f = 0; f < s->nfactor; f++)
    for (size_t j = 0; j < s->factor[f].nkey; j++) {
      char num[FR_FMT_G17_MAX], buf[512];
      fr_fmt_g17(c->value[f], num);
      snprintf(buf, sizeof buf, "%s=%s", s->factor[f].key[j], num);
      c->set[k++] = strdup(buf);
    }
  for (size_t i = 0; i < nown; i++)
    c->set[k++] = strdup(own[i]);
  c->nset = k;
  for (size_t i = 0; i < k; i++)
    if (!c->set[i]) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  return FR_OK;
}

static frStatus fr_strings(frCfg m, const char *key, char ***out, size_t *n, frError *err) {
  frCfg q;
  *out = NULL, *n = 0;
  if (!fr_cfg_has(m, key)) return FR_OK;
  frStatus st = fr_cfg_seq(m, key, FR_REQUIRED, &q, n, err);
  if (st != FR_OK) return st;
  *out = calloc(*n + 1, sizeof **out);
  if (!*out) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  for (size_t i = 0; i < *n && st == FR_OK; i++) {
    char buf[512];
    st = fr_cfg_item_string(q, i, buf, sizeof buf, err);
    if (st == FR_OK && !strchr(buf, '='))
      st = fr_cfg_error(m, key, err, "expected KEY=VALUE items, found '%s'", buf);
    if (st == FR_OK && !((*out)[i] = strdup(buf)))
      st = fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  }
  return st;
}

static void fr_strings_free(char **v) {
  for (size_t i = 0; v && v[i]; i++)
    free(v[i]);
  free(v);
}

/* A design of n cases (count: n as a real, a factorial's product may not fit) against the
 * limit max, at key of the study file: refused above it before any case is made. */
static frStatus fr_study_limit(frCfg root, const char *key, double count, size_t max,
                               frError *err) {
  if (count <= (double)max) return FR_OK;
  return fr_cfg_error(root, key, err,
                      "expected at most %zu cases (--max-cases N runs up to %d), found %.15g", max,
                      FR_STUDY_MAX_CASES, count);
}

/* Listed cases: each its name (the file-name rule; no two alike), values and overrides. */
static frStatus fr_study_listed(frStudy *s, frCfg root, char **fixed, size_t nfixed, size_t max,
                                frError *err) {
  frCfg cs;
  size_t n = 0;
  frStatus st = fr_cfg_seq(root, "cases", FR_REQUIRED, &cs, &n, err);
  if (st != FR_OK) return st;
  if (n == 0) return fr_cfg_error(root, "cases", err, "expected at least one case, found none");
  if ((st = fr_study_limit(root, "cases", (double)n, max, err))) return st;
  s->cases = calloc(n, sizeof *s->cases);
  if (!s->cases) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  s->ncase = n;
  for (size_t i = 0; i < n && st == FR_OK; i++) {
    frCfg c = fr_cfg_item(cs, i);
    frStudyCase *k = &s->cases[i];
    char **own = NULL;
    size_t nown = 0, nv = 0;
    st = fr_name_read(c, 0, k->name, sizeof k->name, err);
    fr_cfg_mark(c, "name", k->at, sizeof k->at);
    if (st == FR_OK && s->nfactor)
      st = fr_cfg_real_list(c, "values", FR_REQUIRED, FR_STUDY_MAX_FACTORS, FR_BOUND_ANY, k->value,
                            &nv, err);
    if (st == FR_OK && nv != s->nfactor)
      st = fr_cfg_error(c, "values", err, "expected %zu values (one per factor), found %zu",
                        s->nfactor, nv);
    if (st == FR_OK) st = fr_strings(c, "set", &own, &nown, err);
    if (st == FR_OK) st = fr_cfg_bool(c, "reference", FR_OPTIONAL, &k->reference, err);
    if (st == FR_OK)
      st = fr_case_make(s, k, (const char *const *)fixed, nfixed, (const char *const *)own, nown,
                        err);
    fr_strings_free(own);
  }
  size_t twin, i = st == FR_OK ? fr_study_twin(s->cases[0].name, sizeof s->cases[0], n, &twin) : n;
  if (i < n) /* one folder for both: the second would run into the first */
    st = fr_cfg_error(fr_cfg_item(cs, i), "name", err,
                      "expected a case name of its own, found '%s' (the case at %s; names "
                      "differing only in case are one folder on some file systems)",
                      s->cases[i].name, s->cases[twin].at);
  return st;
}

/* A factorial's or a hypercube's cases: the values of each (a hypercube's drawn here). */
static void fr_study_values(frStudy *s, size_t n, long seed, size_t *perm) {
  uint64_t rng = (uint64_t)seed;
  for (size_t f = 0; f < s->nfactor && s->design == 1; f++) {
    for (size_t i = 0; i < n; i++)
      perm[i] = i;
    for (size_t i = n - 1; i > 0; i--) { /* Fisher-Yates */
      size_t j = (size_t)(fr_mix(&rng) % (uint64_t)(i + 1)), t = perm[i];
      perm[i] = perm[j], perm[j] = t;
    }
    const frStudyFactor *x = &s->factor[f];
    for (size_t i = 0; i < n; i++) {
      double u = ((double)perm[i] + fr_unit(&rng)) / (double)n;
      s->cases[i].value[f] = x->nvalue ? x->value[(size_t)(u * (double)x->nvalue) % x->nvalue]
                                       : x->lo + u * (x->hi - x->lo);
    }
  }
  for (size_t i = 0; i < n && s->design == 0; i++) { /* the last factor fastest */
    size_t r = i;
    for (size_t f = s->nfactor; f-- > 0;) {
      s->cases[i].value[f] = s->factor[f].value[r % s->factor[f].nvalue];
      r /= s->factor[f].nvalue;
    }
  }
}

/* The cases of the design, at most max of them. */
static frStatus fr_study_cases(frStudy *s, frCfg root, char **fixed, size_t nfixed, long samples,
                               long seed, size_t max, frError *err) {
  if (s->design == 2) return fr_study_listed(s, root, fixed, nfixed, max, err);
  double count = (double)samples;
  if (s->design == 0) {
    count = 1;
    for (size_t f = 0; f < s->nfactor; f++) {
      if (s->factor[f].nvalue == 0)
        return fr_error_set(err, FR_ERR_INPUT, "%s: factor %s: a factorial needs a count",
                            s->factor[f].at, s->factor[f].name);
      count *= (double)s->factor[f].nvalue;
    }
  }
  frStatus st = fr_study_limit(root, s->design == 0 ? "factors" : "samples", count, max, err);
  if (st != FR_OK) return st;
  size_t n = (size_t)count;
  s->cases = calloc(n, sizeof *s->cases);
  if (!s->cases) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  s->ncase = n;
  size_t *perm = s->design == 1 ? malloc(n * sizeof *perm) : NULL;
  if (s->design == 1 && !perm) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  fr_study_values(s, n, seed, perm);
  free(perm);
  for (size_t i = 0; i < n && st == FR_OK; i++) {
    snprintf(s->cases[i].name, sizeof s->cases[i].name, "%05zu", i);
    st = fr_case_make(s, &s->cases[i], (const char *const *)fixed, nfixed, NULL, 0, err);
  }
  return st;
}

/* The values factor x is checked at: its smallest and largest (a range's ends, a list's
 * extremes: a key's bounds are an interval) and, where both are whole numbers, the first of
 * its values that is not (a key that takes whole numbers refuses it): at most 3, whatever
 * the number of values, so a study loads in time proportional to its factors. */
static size_t fr_check_values(const frStudyFactor *x, double v[3]) {
  size_t n = 0;
  v[n++] = x->lo;
  if (x->hi != x->lo) v[n++] = x->hi;
  if (x->lo != floor(x->lo) || x->hi != floor(x->hi)) return n;
  for (size_t i = 0; i < x->nvalue; i++)
    if (x->value[i] != floor(x->value[i])) {
      v[n++] = x->value[i];
      break;
    }
  return n;
}

/* Each factor's keys at its check values alone (fr_check_values), and each listed case's
 * overrides, against the base scenario and its vehicle: an error is the factor's or the
 * case's, at its mark in the study file. */
static frStatus fr_study_check(frStudy *s, char **fixed, frError *err) {
  for (size_t f = 0; f < s->nfactor; f++) {
    const frStudyFactor *x = &s->factor[f];
    if (s->design == 2 && x->nvalue == 0) continue; /* the listed cases give its values */
    double vals[3];
    size_t nv = fr_check_values(x, vals);
    for (size_t v = 0; v < nv; v++) {
      char *set[FR_STUDY_MAX_KEYS + 64];
      char buf[FR_STUDY_MAX_KEYS][512], num[FR_FMT_G17_MAX];
      size_t k = 0;
      for (size_t i = 0; fixed && fixed[i] && k < 64; i++)
        set[k++] = fixed[i];
      fr_fmt_g17(vals[v], num);
      for (size_t j = 0; j < x->nkey; j++) {
        snprintf(buf[j], sizeof buf[j], "%s=%s", x->key[j], num);
        set[k++] = buf[j];
      }
      set[k] = NULL;
      frError e;
      fr_error_clear(&e);
      if (fr_case_check(s->scenario, (const char *const *)set, &e) != FR_OK)
        return fr_error_set(err, FR_ERR_INPUT, "%s: factor %s at %g: %s", x->at, x->name, vals[v],
                            e.msg);
    }
  }
  for (size_t i = 0; s->design == 2 && i < s->ncase; i++) {
    frError e;
    fr_error_clear(&e);
    if (fr_case_check(s->scenario, (const char *const *)s->cases[i].set, &e) != FR_OK)
      return fr_error_set(err, FR_ERR_INPUT, "%s: case %s: %s", s->cases[i].at, s->cases[i].name,
                          e.msg);
  }
  return FR_OK;
}

/* The factors: each read, no two named alike (one column, one figure for both). */
static frStatus fr_study_factors(frCfg root, frStudy *s, frError *err) {
  frCfg fs;
  size_t nf = 0, twin;
  frStatus st =
      fr_cfg_seq(root, "factors", s->design == 2 ? FR_OPTIONAL : FR_REQUIRED, &fs, &nf, err);
  if (st == FR_OK && s->design != 2 && nf == 0)
    st = fr_cfg_error(root, "factors", err, "expected at least one factor, found none");
  if (st == FR_OK && nf > FR_STUDY_MAX_FACTORS)
    st = fr_cfg_error(root, "factors", err, "expected at most %d factors, found %zu",
                      FR_STUDY_MAX_FACTORS, nf);
  for (size_t f = 0; f < nf && st == FR_OK; f++) {
    frCfg x = fr_cfg_item(fs, f);
    fr_cfg_mark(x, "name", s->factor[f].at, sizeof s->factor[f].at);
    st = fr_factor_read(x, &s->factor[f], s->design, err);
    s->nfactor = f + 1;
  }
  size_t f = st == FR_OK ? fr_study_twin(s->factor[0].name, sizeof s->factor[0], nf, &twin) : nf;
  if (f < nf)
    st = fr_cfg_error(fr_cfg_item(fs, f), "name", err,
                      "expected a factor name of its own, found '%s' (the factor at %s)",
                      s->factor[f].name, s->factor[twin].at);
  return st;
}

/* The outputs (summary.json paths, columns of sweep.csv): no two alike. */
static frStatus fr_study_outputs(frCfg root, frStudy *s, frError *err) {
  frCfg outs;
  size_t no = 0;
  if (!fr_cfg_has(root, "outputs")) {
    for (; fr_study_outputs_default[s->nout]; s->nout++)
      snprintf(s->out[s->nout], sizeof s->out[0], "%s", fr_study_outputs_default[s->nout]);
    return FR_OK;
  }
  frStatus st = fr_cfg_seq(root, "outputs", FR_REQUIRED, &outs, &no, err);
  if (st != FR_OK) return st;
  if (no == 0 || no > FR_STUDY_MAX_OUTPUTS)
    return fr_cfg_error(root, "outputs", err, "expected 1 to %d summary.json paths, found %zu",
                        FR_STUDY_MAX_OUTPUTS, no);
  for (size_t i = 0; i < no && st == FR_OK; i++) {
    st = fr_cfg_item_string(outs, i, s->out[i], sizeof s->out[i], err);
    for (size_t j = 0; j < i && st == FR_OK; j++)
      if (!strcmp(s->out[i], s->out[j]))
        st = fr_cfg_error(root, "outputs", err, "expected each output once, found '%s' twice",
                          s->out[i]);
  }
  s->nout = no;
  return st;
}

static frStatus fr_study_doc(frDoc *doc, frStudy *s, size_t max, frError *err) {
  frCfg root = fr_doc_root(doc);
  static const char *const designs[] = {"factorial", "lhs", "cases", NULL};
  long samples = 0, seed = 1;
  frStatus st = fr_cfg_expect_kind(root, "scenario", "study file", err);
  if (st == FR_OK) st = fr_cfg_string(root, "name", FR_REQUIRED, s->name, sizeof s->name, err);
  if (st == FR_OK)
    st = fr_cfg_file(root, "scenario", FR_REQUIRED, s->scenario, sizeof s->scenario, err);
  if (st == FR_OK) st = fr_cfg_choice(root, "design", FR_OPTIONAL, designs, &s->design, err);
  if (st == FR_OK && s->design == 1)
    st = fr_cfg_int(root, "samples", FR_REQUIRED, 2, FR_STUDY_MAX_CASES, &samples, err);
  if (st == FR_OK && s->design == 1)
    st = fr_cfg_int(root, "seed", FR_OPTIONAL, 0, 2147483647L, &seed, err);
  if (st == FR_OK) st = fr_study_factors(root, s, err);
  if (st == FR_OK) st = fr_study_outputs(root, s, err);
  char **fixed = NULL;
  size_t nfixed = 0;
  if (st == FR_OK) st = fr_strings(root, "set", &fixed, &nfixed, err);
  if (st == FR_OK) st = fr_study_cases(s, root, fixed, nfixed, samples, seed, max, err);
  if (st == FR_OK) st = fr_doc_check_unknown(root.doc, err);
  if (st == FR_OK) st = fr_study_check(s, fixed, err);
  fr_strings_free(fixed);
  return st;
}

frStatus fr_study_load(const char *path, size_t max_cases, frStudy **out, frError *err) {
  *out = NULL;
  frStudy *s = calloc(1, sizeof *s);
  if (!s) return fr_error_set(err, FR_ERR_NOMEM, "study: out of memory");
  snprintf(s->path, sizeof s->path, "%s", path);
  size_t max = max_cases == 0                   ? FR_STUDY_CASES_DEFAULT
               : max_cases < FR_STUDY_MAX_CASES ? max_cases
                                                : FR_STUDY_MAX_CASES;
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(path, &doc, err);
  if (st == FR_OK) st = fr_study_doc(doc, s, max, err);
  fr_doc_free(doc);
  if (st != FR_OK) {
    fr_study_free(s);
    return st;
  }
  *out = s;
  return FR_OK;
}

void fr_study_free(frStudy *s) {
  if (!s) return;
  for (size_t f = 0; f < s->nfactor; f++)
    free(s->factor[f].value);
  for (size_t i = 0; s->cases && i < s->ncase; i++) {
    for (size_t k = 0; k < s->cases[i].nset; k++)
      free(s->cases[i].set[k]);
    free(s->cases[i].set);
  }
  free(s->cases);
  free(s);
}
