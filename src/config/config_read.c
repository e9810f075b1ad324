/* Typed accessors of input documents: each call names a key of a mapping, checks its type
 * and range, records the key as known on that mapping and the value it returns (default
 * included) in the resolved tree. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "config_internal.h"

static int cur_ok(frCfg c) { return c.doc && c.index >= 0 && (size_t)c.index < c.doc->nent; }

static frStatus bad_cursor(frCfg c, frError *err) {
  return fr_error_set(err, FR_ERR_INTERNAL, "%s: read from a cursor of a failed read",
                      c.doc ? c.doc->path : "<input>");
}

/* Look key up in mapping m, record it as asked; *val is NULL when the key is absent. */
static frStatus lookup(frCfg m, const char *key, frNeed need, struct fy_node **val,
                       struct fy_node **keyn, frError *err) {
  *val = NULL;
  if (keyn) *keyn = NULL;
  if (!cur_ok(m)) return bad_cursor(m, err);
  char dotted[600];
  if (m.node && !fy_node_is_mapping(m.node)) {
    char what[160];
    fr_node_describe(m.node, what, sizeof what);
    fr_doc_key_path(m.doc, m.index, NULL, dotted, sizeof dotted);
    return fr_doc_errorf(m.doc, m.node, m.index, dotted, err,
                         "expected a mapping with key '%s', found %s", key, what);
  }
  if (fr_doc_ask(m.doc, m.index, key) != 0) return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  void *it = NULL;
  struct fy_node_pair *p;
  size_t kl = strlen(key);
  while (m.node && (p = fy_node_mapping_iterate(m.node, &it))) {
    size_t len = 0;
    const char *t = fy_node_get_scalar(fy_node_pair_key(p), &len);
    if (t && len == kl && !memcmp(t, key, kl)) {
      /* a key without a value reads as the key node itself (see value_node) */
      *val = fy_node_pair_value(p) ? fy_node_pair_value(p) : fy_node_pair_key(p);
      if (keyn) *keyn = fy_node_pair_key(p);
      return FR_OK;
    }
  }
  if (need == FR_REQUIRED) {
    const char *mp = m.doc->ent[m.index].path;
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    if (*mp)
      return fr_doc_errorf(m.doc, NULL, m.index, dotted, err, "expected key '%s' in '%s'", key, mp);
    return fr_doc_errorf(m.doc, NULL, m.index, dotted, err, "expected key '%s' at the top level",
                         key);
  }
  return FR_OK;
}

/* A value present with a key but no value of its own reads as the key node: treat as empty. */
static struct fy_node *value_node(struct fy_node *val, struct fy_node *keyn) {
  return val == keyn ? NULL : val;
}

/* The shortest of %.15g/%.17g that reads back as x. */
static void num_text(double x, char *buf, size_t size) {
  snprintf(buf, size, "%.15g", x);
  if (strtod(buf, NULL) != x) snprintf(buf, size, "%.17g", x);
}

/* "a number > 0", "a number in [0, 1]" ... into buf. */
static void bound_text(frBound b, char *buf, size_t size) {
  int lo = b.lo > -1e308, hi = b.hi < 1e308;
  char l[32], h[32];
  num_text(b.lo, l, sizeof l);
  num_text(b.hi, h, sizeof h);
  if (lo && hi)
    snprintf(buf, size, "a number in %c%s, %s%c", b.lo_open ? '(' : '[', l, h,
             b.hi_open ? ')' : ']');
  else if (lo)
    snprintf(buf, size, "a number %s %s", b.lo_open ? ">" : ">=", l);
  else if (hi)
    snprintf(buf, size, "a number %s %s", b.hi_open ? "<" : "<=", h);
  else
    snprintf(buf, size, "a number");
}

/* The value of scalar node n as a finite number within b. */
static frStatus node_real(frDoc *doc, struct fy_node *n, int idx, const char *dotted, frBound b,
                          double *out, frError *err) {
  char t[128], what[160], want[128];
  fr_node_describe(n, what, sizeof what);
  bound_text(b, want, sizeof want);
  size_t len = fr_node_text(n, t, sizeof t);
  if (fr_node_is_plain(n) && len < sizeof t && fr_text_is_special_float(t))
    return fr_doc_errorf(doc, n, idx, dotted, err, "expected a finite number, found %s", what);
  if (!fr_node_is_plain(n) || len >= sizeof t || !fr_text_is_number(t))
    return fr_doc_errorf(doc, n, idx, dotted, err, "expected %s, found %s", want, what);
  double x = strtod(t, NULL);
  if (!isfinite(x))
    return fr_doc_errorf(doc, n, idx, dotted, err, "expected a finite number, found %s", what);
  if (x < b.lo || x > b.hi || (b.lo_open && x == b.lo) || (b.hi_open && x == b.hi))
    return fr_doc_errorf(doc, n, idx, dotted, err, "expected %s, found %s", want, what);
  *out = x;
  return FR_OK;
}

frStatus fr_cfg_real(frCfg m, const char *key, frNeed need, frBound b, double *out, frError *err) {
  struct fy_node *v, *k;
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK) return s;
  if (v) {
    char dotted[600];
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    double x;
    if ((s = node_real(m.doc, value_node(v, k), m.index, dotted, b, &x, err)) != FR_OK) return s;
    *out = x;
  }
  fr_doc_record(m.doc, m.index, key, json_real(*out));
  return FR_OK;
}

/* Item i of sequence seq and its dotted path (in dotted[size]); an error when there is none. */
static frStatus seq_item(frCfg seq, size_t i, char *dotted, size_t size, struct fy_node **item,
                         frError *err) {
  if (!cur_ok(seq)) return bad_cursor(seq, err);
  char num[32];
  snprintf(num, sizeof num, "%zu", i);
  fr_doc_key_path(seq.doc, seq.index, num, dotted, size);
  *item = seq.node && fy_node_is_sequence(seq.node)
              ? fy_node_sequence_get_by_index(seq.node, (int)i)
              : NULL;
  if (!*item)
    return fr_doc_errorf(seq.doc, seq.node, seq.index, dotted, err,
                         "expected an item %zu, found none", i);
  return FR_OK;
}

frStatus fr_cfg_item_real(frCfg seq, size_t i, frBound b, double *out, frError *err) {
  char dotted[600];
  struct fy_node *n;
  frStatus s = seq_item(seq, i, dotted, sizeof dotted, &n, err);
  if (s != FR_OK) return s;
  double x;
  s = node_real(seq.doc, n, seq.index, dotted, b, &x, err);
  if (s != FR_OK) return s;
  *out = x;
  fr_doc_record_item(seq.doc, seq.index, i, json_real(x));
  return FR_OK;
}

frStatus fr_cfg_int(frCfg m, const char *key, frNeed need, long lo, long hi, long *out,
                    frError *err) {
  struct fy_node *v, *k;
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK) return s;
  if (v) {
    struct fy_node *n = value_node(v, k);
    char dotted[600], t[64], what[160], want[96];
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    fr_node_describe(n, what, sizeof what);
    if (lo > LONG_MIN && hi < LONG_MAX)
      snprintf(want, sizeof want, "an integer in [%ld, %ld]", lo, hi);
    else if (lo > LONG_MIN)
      snprintf(want, sizeof want, "an integer >= %ld", lo);
    else if (hi < LONG_MAX)
      snprintf(want, sizeof want, "an integer <= %ld", hi);
    else
      snprintf(want, sizeof want, "an integer");
    size_t len = fr_node_text(n, t, sizeof t);
    const char *d = (t[0] == '-' || t[0] == '+') ? t + 1 : t;
    if (!n || !fr_node_is_plain(n) || len >= sizeof t || !*d ||
        strspn(d, "0123456789") != strlen(d))
      return fr_doc_errorf(m.doc, n ? n : k, m.index, dotted, err, "expected %s, found %s", want,
                           what);
    errno = 0;
    long x = strtol(t, NULL, 10);
    if (errno == ERANGE || x < lo || x > hi)
      return fr_doc_errorf(m.doc, n, m.index, dotted, err, "expected %s, found %s", want, what);
    *out = x;
  }
  fr_doc_record(m.doc, m.index, key, json_integer((json_int_t)*out));
  return FR_OK;
}

frStatus fr_cfg_bool(frCfg m, const char *key, frNeed need, int *out, frError *err) {
  struct fy_node *v, *k;
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK) return s;
  if (v) {
    struct fy_node *n = value_node(v, k);
    char t[8], dotted[600], what[160];
    size_t len = fr_node_text(n, t, sizeof t);
    int plain = n && fr_node_is_plain(n) && len < sizeof t;
    if (plain && !strcmp(t, "true")) {
      *out = 1;
    } else if (plain && !strcmp(t, "false")) {
      *out = 0;
    } else {
      fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
      fr_node_describe(n, what, sizeof what);
      return fr_doc_errorf(m.doc, n ? n : k, m.index, dotted, err,
                           "expected true or false, found %s", what);
    }
  }
  fr_doc_record(m.doc, m.index, key, json_boolean(*out));
  return FR_OK;
}

/* The text of a string value of key in m: a scalar that is not null, without NUL bytes. */
static frStatus string_value(frCfg m, const char *key, frNeed need, const char **text, size_t *len,
                             struct fy_node **node, frError *err) {
  struct fy_node *v, *k;
  *text = NULL;
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK || !v) return s;
  struct fy_node *n = value_node(v, k);
  *node = n ? n : k;
  if (n && fy_node_is_scalar(n) && !(fr_node_is_plain(n) && fr_node_is_null(n))) {
    *text = fy_node_get_scalar(n, len);
    if (!*text) *text = "", *len = 0;
    if (!memchr(*text, '\0', *len)) return FR_OK;
  }
  char dotted[600], what[160];
  fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
  fr_node_describe(n, what, sizeof what);
  return fr_doc_errorf(m.doc, *node, m.index, dotted, err, "expected a string, found %s", what);
}

/* Store json_string of text, or an escaped copy when it is not valid UTF-8. */
static json_t *json_text(const char *text) {
  json_t *j = json_string(text);
  if (j) return j;
  char buf[512];
  size_t o = 0;
  for (const unsigned char *p = (const unsigned char *)text; *p && o + 5 < sizeof buf; p++)
    o += (size_t)snprintf(buf + o, sizeof buf - o, *p < 0x80 ? "%c" : "\\x%02x", *p);
  return json_string(buf);
}

frStatus fr_cfg_string(frCfg m, const char *key, frNeed need, char *buf, size_t size,
                       frError *err) {
  const char *t;
  size_t len = 0;
  struct fy_node *n = NULL;
  frStatus s = string_value(m, key, need, &t, &len, &n, err);
  if (s != FR_OK) return s;
  if (t) {
    if (len + 1 > size) {
      char dotted[600];
      fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
      return fr_doc_errorf(m.doc, n, m.index, dotted, err,
                           "expected a string of at most %zu characters, found %zu characters",
                           size ? size - 1 : 0, len);
    }
    memcpy(buf, t, len);
    buf[len] = '\0';
  }
  if (size) fr_doc_record(m.doc, m.index, key, json_text(buf));
  return FR_OK;
}

frStatus fr_cfg_item_string(frCfg seq, size_t i, char *buf, size_t size, frError *err) {
  char dotted[600], what[160];
  struct fy_node *n;
  frStatus s = seq_item(seq, i, dotted, sizeof dotted, &n, err);
  if (s != FR_OK) return s;
  size_t len = 0;
  const char *t = NULL;
  if (fy_node_is_scalar(n) && !(fr_node_is_plain(n) && fr_node_is_null(n))) {
    t = fy_node_get_scalar(n, &len);
    if (!t) t = "", len = 0;
  }
  if (!t || memchr(t, '\0', len)) {
    fr_node_describe(n, what, sizeof what);
    return fr_doc_errorf(seq.doc, n, seq.index, dotted, err, "expected a string, found %s", what);
  }
  if (len + 1 > size)
    return fr_doc_errorf(seq.doc, n, seq.index, dotted, err,
                         "expected a string of at most %zu characters, found %zu characters",
                         size ? size - 1 : 0, len);
  memcpy(buf, t, len);
  buf[len] = '\0';
  fr_doc_record_item(seq.doc, seq.index, i, json_text(buf));
  return FR_OK;
}

frStatus fr_cfg_choice(frCfg m, const char *key, frNeed need, const char *const *names, int *out,
                       frError *err) {
  const char *t;
  size_t len = 0, nn = 0;
  struct fy_node *n = NULL;
  frStatus s = string_value(m, key, need, &t, &len, &n, err);
  if (s != FR_OK) return s;
  while (names[nn])
    nn++;
  if (t) {
    int found = -1;
    for (size_t i = 0; i < nn && found < 0; i++)
      if (strlen(names[i]) == len && !memcmp(names[i], t, len)) found = (int)i;
    if (found < 0) {
      char dotted[600], list[400], what[160], word[128];
      size_t o = 0;
      list[0] = '\0';
      for (size_t i = 0; i < nn && o < sizeof list; i++)
        o += (size_t)snprintf(list + o, sizeof list - o, "%s'%s'", i ? ", " : "", names[i]);
      fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
      fr_node_describe(n, what, sizeof what);
      fr_node_text(n, word, sizeof word);
      const char *hint = fr_suggest(word, names, nn);
      if (hint)
        return fr_doc_errorf(m.doc, n, m.index, dotted, err,
                             "expected one of %s, found %s (did you mean '%s'?)", list, what, hint);
      return fr_doc_errorf(m.doc, n, m.index, dotted, err, "expected one of %s, found %s", list,
                           what);
    }
    *out = found;
  }
  if (*out >= 0 && (size_t)*out < nn) fr_doc_record(m.doc, m.index, key, json_string(names[*out]));
  return FR_OK;
}

/* Resolve a path value against the document's folder (values from --set: the current one). */
static frStatus path_value(frCfg m, const char *key, frNeed need, char *buf, size_t size,
                           struct fy_node **node, int *present, frError *err) {
  const char *t;
  size_t len = 0;
  *present = 0;
  frStatus s = string_value(m, key, need, &t, &len, node, err);
  if (s != FR_OK || !t) return s;
  char dotted[600];
  fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
  if (!len)
    return fr_doc_errorf(m.doc, *node, m.index, dotted, err,
                         "expected a file path, found an empty string");
  const char *dir = m.doc->dir;
  int rel = t[0] != '/' && strcmp(dir, ".") && !fr_doc_node_is_set(m.doc, *node);
  size_t need_len = len + (rel ? strlen(dir) + 1 : 0);
  if (need_len + 1 > size)
    return fr_doc_errorf(m.doc, *node, m.index, dotted, err,
                         "expected a file path of at most %zu characters, found %zu characters",
                         size ? size - 1 : 0, need_len);
  snprintf(buf, size, "%s%s%.*s", rel ? dir : "", rel && dir[strlen(dir) - 1] != '/' ? "/" : "",
           (int)len, t);
  *present = 1;
  return FR_OK;
}

frStatus fr_cfg_path(frCfg m, const char *key, frNeed need, char *buf, size_t size, frError *err) {
  struct fy_node *n = NULL;
  int present;
  frStatus s = path_value(m, key, need, buf, size, &n, &present, err);
  if (s != FR_OK) return s;
  if (size) fr_doc_record(m.doc, m.index, key, json_text(buf));
  return FR_OK;
}

frStatus fr_cfg_file(frCfg m, const char *key, frNeed need, char *buf, size_t size, frError *err) {
  struct fy_node *n = NULL;
  int present;
  frStatus s = path_value(m, key, need, buf, size, &n, &present, err);
  if (s != FR_OK) return s;
  struct stat st;
  int bad = present ? stat(buf, &st) : 0;
  if (present && (bad != 0 || !S_ISREG(st.st_mode))) {
    char dotted[600];
    const char *why = bad != 0              ? strerror(errno)
                      : S_ISDIR(st.st_mode) ? "a folder"
                                            : "not a regular file";
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    return fr_doc_errorf(m.doc, n, m.index, dotted, err,
                         "expected an existing file, found '%s' (%s)", buf, why);
  }
  if (size) fr_doc_record(m.doc, m.index, key, json_text(buf));
  return FR_OK;
}

/* ---- collections ---- */

int fr_cfg_is_null(frCfg c) { return c.node == NULL; }

int fr_cfg_has(frCfg m, const char *key) {
  if (!cur_ok(m) || (m.node && !fy_node_is_mapping(m.node))) return 0;
  struct fy_node *v = NULL;
  frError ignore;
  return lookup(m, key, FR_OPTIONAL, &v, NULL, &ignore) == FR_OK && v != NULL;
}

/* A sub-collection of a mapping: a mapping (want_seq 0) or a sequence (1). An empty value
 * reads as an absent one. */
static frStatus sub(frCfg m, const char *key, frNeed need, int want_seq, frCfg *out, frError *err) {
  struct fy_node *v, *k;
  *out = (frCfg){m.doc, NULL, -1};
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK) return s;
  struct fy_node *n = v ? value_node(v, k) : NULL;
  if (v && fr_node_is_null(n))
    n = NULL; /* "key:" with nothing (e.g. all commented out): empty */
  else if (v && (want_seq ? !fy_node_is_sequence(n) : !fy_node_is_mapping(n))) {
    char dotted[600], what[160];
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    fr_node_describe(n, what, sizeof what);
    return fr_doc_errorf(m.doc, n ? n : k, m.index, dotted, err, "expected %s, found %s",
                         want_seq ? "a sequence" : "a mapping", what);
  }
  int idx = fr_doc_entry(m.doc, n, m.index, key, 0, k, want_seq);
  if (idx < 0) return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  *out = (frCfg){m.doc, n, idx};
  return FR_OK;
}

frStatus fr_cfg_map(frCfg m, const char *key, frNeed need, frCfg *out, frError *err) {
  return sub(m, key, need, 0, out, err);
}

frStatus fr_cfg_seq(frCfg m, const char *key, frNeed need, frCfg *out, size_t *n, frError *err) {
  *n = 0;
  frStatus s = sub(m, key, need, 1, out, err);
  if (s != FR_OK) return s;
  if (out->node) {
    *n = (size_t)fy_node_sequence_item_count(out->node);
  } else {
    fr_doc_record(m.doc, m.index, key, json_array());
  }
  return FR_OK;
}

frCfg fr_cfg_item(frCfg seq, size_t i) {
  frCfg c = {seq.doc, NULL, -1};
  if (!cur_ok(seq) || !seq.node || !fy_node_is_sequence(seq.node) || i > INT32_MAX) return c;
  c.node = fy_node_sequence_get_by_index(seq.node, (int)i);
  if (c.node) c.index = fr_doc_entry(seq.doc, c.node, seq.index, NULL, i, NULL, 0);
  if (c.index < 0) c.node = NULL;
  return c;
}

/* Read the n items of sequence node q as numbers within b into out; errors name path.i. */
static frStatus read_reals(frDoc *doc, int idx, struct fy_node *q, const char *path, size_t n,
                           frBound b, double *out, json_t *rec, frError *err) {
  void *it = NULL;
  struct fy_node *item;
  for (size_t i = 0; i < n && (item = fy_node_sequence_iterate(q, &it)); i++) {
    char dotted[640];
    if (snprintf(dotted, sizeof dotted, "%s.%zu", path, i) >= (int)sizeof dotted)
      dotted[sizeof dotted - 1] = '\0'; /* a path this long is cut in the message only */
    frStatus s = node_real(doc, item, idx, dotted, b, &out[i], err);
    if (s != FR_OK) return s;
    json_array_append_new(rec, json_real(out[i]));
  }
  return FR_OK;
}

/* The sequence value of key with between lo and hi items (hi 0: no limit); *q NULL if absent. */
static frStatus seq_value(frCfg m, const char *key, frNeed need, size_t lo, size_t hi,
                          const char *what_items, struct fy_node **q, size_t *count, frError *err) {
  struct fy_node *v, *k;
  *q = NULL;
  frStatus s = lookup(m, key, need, &v, &k, err);
  if (s != FR_OK || !v) return s;
  struct fy_node *n = value_node(v, k);
  char dotted[600], what[160], want[200];
  fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
  if (lo == hi)
    snprintf(want, sizeof want, "a sequence of %zu %s", lo, what_items);
  else if (hi)
    snprintf(want, sizeof want, "a sequence of at most %zu %s", hi, what_items);
  else
    snprintf(want, sizeof want, "a sequence of %s", what_items);
  if (!n || !fy_node_is_sequence(n)) {
    fr_node_describe(n, what, sizeof what);
    return fr_doc_errorf(m.doc, n ? n : k, m.index, dotted, err, "expected %s, found %s", want,
                         what);
  }
  *count = (size_t)fy_node_sequence_item_count(n);
  if (*count < lo || (hi && *count > hi))
    return fr_doc_errorf(m.doc, n, m.index, dotted, err, "expected %s, found a sequence of %zu",
                         want, *count);
  *q = n;
  return FR_OK;
}

/* Common body of fr_cfg_reals and fr_cfg_real_list. */
static frStatus reals(frCfg m, const char *key, frNeed need, size_t lo, size_t hi, frBound b,
                      double *out, size_t *n, frError *err) {
  struct fy_node *q;
  size_t cnt = 0;
  frStatus s = seq_value(m, key, need, lo, hi, "numbers", &q, &cnt, err);
  if (s != FR_OK) return s;
  json_t *rec = json_array();
  if (q) {
    double *tmp = malloc((cnt ? cnt : 1) * sizeof *tmp);
    char dotted[600];
    fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
    s = tmp ? read_reals(m.doc, m.index, q, dotted, cnt, b, tmp, rec, err)
            : fr_error_set(err, FR_ERR_NOMEM, "out of memory");
    if (s == FR_OK) {
      if (cnt) memcpy(out, tmp, cnt * sizeof *tmp);
      if (n) *n = cnt;
    }
    free(tmp);
  } else {
    for (size_t i = 0; i < (n ? *n : lo); i++)
      json_array_append_new(rec, json_real(out[i]));
  }
  if (s == FR_OK)
    fr_doc_record(m.doc, m.index, key, rec);
  else
    json_decref(rec);
  return s;
}

frStatus fr_cfg_reals(frCfg m, const char *key, frNeed need, size_t n, frBound b, double *out,
                      frError *err) {
  return reals(m, key, need, n, n, b, out, NULL, err);
}

frStatus fr_cfg_real_list(frCfg m, const char *key, frNeed need, size_t max, frBound b, double *out,
                          size_t *n, frError *err) {
  if (!fr_cfg_has(m, key)) *n = 0;
  return reals(m, key, need, 0, max, b, out, n, err);
}

frStatus fr_cfg_table(frCfg m, const char *key, frNeed need, size_t ncol, size_t max_rows,
                      double *out, size_t *nrows, frError *err) {
  struct fy_node *q;
  size_t cnt = 0;
  char what_items[64];
  snprintf(what_items, sizeof what_items, "rows [%zu numbers]", ncol);
  frStatus s = seq_value(m, key, need, 0, max_rows, what_items, &q, &cnt, err);
  if (s != FR_OK) return s;
  if (!q) {
    *nrows = 0;
    fr_doc_record(m.doc, m.index, key, json_array());
    return FR_OK;
  }
  char dotted[600], row[640], what[160];
  fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
  json_t *rec = json_array();
  void *it = NULL;
  struct fy_node *r;
  for (size_t i = 0; s == FR_OK && (r = fy_node_sequence_iterate(q, &it)); i++) {
    snprintf(row, sizeof row, "%s.%zu", dotted, i);
    if (!fy_node_is_sequence(r) || (size_t)fy_node_sequence_item_count(r) != ncol) {
      if (fy_node_is_sequence(r))
        snprintf(what, sizeof what, "a row of %d", fy_node_sequence_item_count(r));
      else
        fr_node_describe(r, what, sizeof what);
      s = fr_doc_errorf(m.doc, r, m.index, row, err, "expected a row of %zu numbers, found %s",
                        ncol, what);
      break;
    }
    json_t *jr = json_array();
    s = read_reals(m.doc, m.index, r, row, ncol, FR_BOUND_ANY, out + i * ncol, jr, err);
    json_array_append_new(rec, jr);
  }
  if (s == FR_OK) {
    *nrows = cnt;
    fr_doc_record(m.doc, m.index, key, rec);
  } else {
    json_decref(rec);
  }
  return s;
}

/* The value node of key in mapping m (its key node if the value is empty), or NULL. */
static struct fy_node *key_node(frCfg m, const char *key) {
  if (!key || !m.node || !fy_node_is_mapping(m.node)) return NULL;
  void *it = NULL;
  struct fy_node_pair *p;
  size_t kl = strlen(key), len;
  while ((p = fy_node_mapping_iterate(m.node, &it))) {
    const char *t = fy_node_get_scalar(fy_node_pair_key(p), &len);
    if (t && len == kl && !memcmp(t, key, kl))
      return fy_node_pair_value(p) ? fy_node_pair_value(p) : fy_node_pair_key(p);
  }
  return NULL;
}

void fr_cfg_mark(frCfg m, const char *key, char *buf, size_t size) {
  if (!size) return;
  if (!cur_ok(m)) {
    snprintf(buf, size, "%s", m.doc ? m.doc->path : "<input>");
    return;
  }
  fr_doc_mark(m.doc, key_node(m, key), m.index, buf, size);
}

frStatus fr_cfg_error(frCfg m, const char *key, frError *err, const char *fmt, ...) {
  char msg[700], dotted[600];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (!cur_ok(m))
    return fr_error_set(err, FR_ERR_INPUT, "%s: %s", m.doc ? m.doc->path : "<input>", msg);
  struct fy_node *at = key_node(m, key);
  fr_doc_key_path(m.doc, m.index, key, dotted, sizeof dotted);
  return fr_doc_errorf(m.doc, at, m.index, dotted, err, "%s", msg);
}

frCfgKind fr_cfg_kind(frCfg c) {
  if (!c.node) return FR_CFG_NONE;
  if (fy_node_is_mapping(c.node)) return FR_CFG_MAPPING;
  if (fy_node_is_sequence(c.node)) return FR_CFG_SEQUENCE;
  return FR_CFG_SCALAR;
}

size_t fr_cfg_size(frCfg c) {
  if (!c.node) return 0;
  if (fy_node_is_mapping(c.node)) return (size_t)fy_node_mapping_item_count(c.node);
  if (fy_node_is_sequence(c.node)) return (size_t)fy_node_sequence_item_count(c.node);
  return 0;
}

const char *fr_cfg_key_at(frCfg m, size_t i, char *buf, size_t size) {
  if (!m.node || !fy_node_is_mapping(m.node) || i > INT32_MAX || !size) return NULL;
  struct fy_node_pair *p = fy_node_mapping_get_by_index(m.node, (int)i);
  if (!p) return NULL;
  size_t len = fr_node_text(fy_node_pair_key(p), buf, size);
  return len < size ? buf : NULL;
}
