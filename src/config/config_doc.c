/* Input documents: loading YAML with libfyaml, structural checks (duplicate keys, aliases,
 * tags, several documents), marks "file:line:col" for any node, the node table of visited
 * mappings, the resolved-values tree and the error/description helpers the accessors use. */
#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_internal.h"

#define FR_DOC_MAX_BYTES ((size_t)64 << 20) /* largest input file accepted */

static char *fr_strdup(const char *s) {
  size_t n = strlen(s) + 1;
  char *d = malloc(n);
  if (d) memcpy(d, s, n);
  return d;
}

/* ---- scalar helpers ---- */

size_t fr_node_text(struct fy_node *n, char *buf, size_t size) {
  size_t len = 0;
  const char *s = (n && fy_node_is_scalar(n)) ? fy_node_get_scalar(n, &len) : NULL;
  if (!s) len = 0;
  if (size) {
    size_t c = len < size - 1 ? len : size - 1;
    if (c) memcpy(buf, s, c);
    buf[c] = '\0';
  }
  return len;
}

int fr_node_is_plain(struct fy_node *n) {
  size_t tl = 0;
  return n && fy_node_is_scalar(n) && !fy_node_is_alias(n) && fy_node_get_style(n) == FYNS_PLAIN &&
         !fy_node_get_tag(n, &tl);
}

int fr_node_is_null(struct fy_node *n) {
  if (!n) return 1;
  if (!fr_node_is_plain(n)) return 0;
  char t[8];
  size_t len = fr_node_text(n, t, sizeof t);
  return len == 0 || (len < sizeof t && (!strcmp(t, "~") || !strcmp(t, "null") ||
                                         !strcmp(t, "Null") || !strcmp(t, "NULL")));
}

int fr_text_is_number(const char *s) {
  if (*s == '+' || *s == '-') s++;
  int digits = 0;
  while (*s >= '0' && *s <= '9')
    s++, digits++;
  if (*s == '.') {
    s++;
    while (*s >= '0' && *s <= '9')
      s++, digits++;
  }
  if (!digits) return 0;
  if (*s == 'e' || *s == 'E') {
    s++;
    if (*s == '+' || *s == '-') s++;
    if (!(*s >= '0' && *s <= '9')) return 0;
    while (*s >= '0' && *s <= '9')
      s++;
  }
  return *s == '\0';
}

int fr_text_is_special_float(const char *t) {
  static const char *const sp[] = {".inf", ".Inf", ".INF", ".nan", ".NaN", ".NAN"};
  if (*t == '+' || *t == '-') t++;
  for (size_t i = 0; i < sizeof sp / sizeof *sp; i++)
    if (!strcmp(t, sp[i])) return 1;
  return 0;
}

/* Copy text into buf quoted or raw, escaping control bytes and cutting it at 40 characters. */
static void describe_text(const char *t, size_t len, int quote, char *buf, size_t size) {
  size_t o = 0;
  const char *q = quote ? "'" : "";
  o += (size_t)snprintf(buf + o, size - o, "%s", q);
  for (size_t i = 0; i < len && o + 8 < size; i++) {
    if (i == 40) {
      o += (size_t)snprintf(buf + o, size - o, "...");
      break;
    }
    unsigned char c = (unsigned char)t[i];
    if (c < 0x20 || c == 0x7f)
      o += (size_t)snprintf(buf + o, size - o, "\\x%02x", c);
    else
      buf[o++] = (char)c;
  }
  if (o < size) snprintf(buf + o, size - o, "%s", q);
}

void fr_node_describe(struct fy_node *n, char *buf, size_t size) {
  if (!n) {
    snprintf(buf, size, "nothing");
  } else if (fy_node_is_mapping(n)) {
    snprintf(buf, size, "a mapping");
  } else if (fy_node_is_sequence(n)) {
    snprintf(buf, size, "a sequence");
  } else if (fy_node_is_alias(n)) {
    snprintf(buf, size, "an alias");
  } else {
    char t[128];
    size_t len = 0;
    const char *s = fy_node_get_scalar(n, &len);
    if (!s) len = 0;
    fr_node_text(n, t, sizeof t);
    if (!fr_node_is_plain(n)) {
      int k = snprintf(buf, size, "the quoted string ");
      if (k > 0 && (size_t)k < size) describe_text(s, len, 1, buf + k, size - (size_t)k);
    } else if (len == 0) {
      snprintf(buf, size, "nothing");
    } else if (fr_node_is_null(n) || fr_text_is_number(t) || fr_text_is_special_float(t) ||
               !strcmp(t, "true") || !strcmp(t, "false")) {
      describe_text(s, len, 0, buf, size);
    } else {
      describe_text(s, len, 1, buf, size);
    }
  }
}

/* ---- edit distance and suggestions ---- */

size_t fr_edit_distance(const char *a, const char *b) {
  enum { MAXL = 96 };
  size_t la = strlen(a), lb = strlen(b);
  if (la >= MAXL || lb >= MAXL) return la > lb ? la : lb;
  size_t d[3][MAXL]; /* rows i-2, i-1, i (rolling) */
  for (size_t j = 0; j <= lb; j++)
    d[0][j] = j;
  for (size_t i = 1; i <= la; i++) {
    size_t *cur = d[i % 3], *prev = d[(i - 1) % 3], *pp = d[(i + 1) % 3];
    cur[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      size_t v = prev[j] + 1;
      if (cur[j - 1] + 1 < v) v = cur[j - 1] + 1;
      if (prev[j - 1] + cost < v) v = prev[j - 1] + cost;
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && pp[j - 2] + 1 < v)
        v = pp[j - 2] + 1; /* transposition */
      cur[j] = v;
    }
  }
  return d[la % 3][lb];
}

const char *fr_suggest(const char *word, const char *const *names, size_t n) {
  const char *best = NULL;
  size_t bestd = (size_t)-1;
  for (size_t i = 0; i < n; i++) {
    size_t d = fr_edit_distance(word, names[i]);
    size_t lw = strlen(word), ln = strlen(names[i]);
    size_t maxl = lw > ln ? lw : ln;
    size_t limit = maxl <= 4 ? 1 : maxl <= 8 ? 2 : 3;
    if (d <= limit && d < ln && d < bestd) best = names[i], bestd = d;
  }
  return best;
}

/* ---- marks ---- */

static const frSetOrigin *find_origin(const frDoc *doc, struct fy_node *n) {
  for (struct fy_node *m = n; m; m = fy_node_get_parent(m))
    for (size_t i = 0; i < doc->norigin; i++)
      if (doc->origin[i].node == m) return &doc->origin[i];
  return NULL;
}

int fr_doc_node_is_set(const frDoc *doc, struct fy_node *n) { return find_origin(doc, n) != NULL; }

static int is_origin(const frDoc *doc, struct fy_node *n) {
  for (size_t i = 0; i < doc->norigin; i++)
    if (doc->origin[i].node == n) return 1;
  return 0;
}

/* 1-based position of a node's own text, or of its first key/item; 0 if it has none. */
static int node_pos(const frDoc *doc, struct fy_node *n, int *line, int *col) {
  if (!n || is_origin(doc, n)) return 0;
  if (fy_node_is_scalar(n)) {
    size_t tl = 0;
    struct fy_token *t = fy_node_get_tag(n, &tl) ? fy_node_get_tag_token(n) : NULL;
    if (!t) t = fy_node_get_scalar_token(n);
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    if (!m) return 0;
    *line = m->line + 1;
    *col = m->column + 1;
    /* quoted scalars and aliases are marked after their opening quote or '*' */
    char c = m->input_pos > 0 && m->input_pos <= doc->len ? doc->text[m->input_pos - 1] : 0;
    if (*col > 1 && (c == '\'' || c == '"' || c == '*') && fy_node_get_style(n) != FYNS_PLAIN)
      (*col)--;
    return 1;
  }
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
    return p ? node_pos(doc, fy_node_pair_key(p), line, col) : 0;
  }
  struct fy_node *item = fy_node_sequence_iterate(n, &it);
  return item ? node_pos(doc, item, line, col) : 0;
}

/* The key node of value n in its parent mapping, NULL if none. */
static struct fy_node *key_of(struct fy_node *n) {
  struct fy_node *p = fy_node_get_parent(n);
  if (!p || !fy_node_is_mapping(p)) return NULL;
  void *it = NULL;
  struct fy_node_pair *pair;
  while ((pair = fy_node_mapping_iterate(p, &it)))
    if (fy_node_pair_value(pair) == n) return fy_node_pair_key(pair);
  return NULL;
}

static void mark_of_node(const frDoc *doc, struct fy_node *n, char *buf, size_t size) {
  const frSetOrigin *o = find_origin(doc, n);
  if (o) {
    int col = o->col;
    struct fy_token *t = (o->is_value && fy_node_is_scalar(n)) ? fy_node_get_scalar_token(n) : NULL;
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    if (m && m->line == 0) col = o->col + m->column;
    snprintf(buf, size, "--set:1:%d", col);
    return;
  }
  int line = 1, col = 1;
  /* a node without text of its own (empty value or collection): its key, else its parent */
  for (struct fy_node *m = n; m; m = fy_node_get_parent(m)) {
    if (node_pos(doc, m, &line, &col)) break;
    struct fy_node *k = key_of(m);
    if (k && find_origin(doc, k)) {
      mark_of_node(doc, k, buf, size);
      return;
    }
    if (k && node_pos(doc, k, &line, &col)) break;
  }
  snprintf(buf, size, "%s:%d:%d", doc->path, line, col);
}

void fr_doc_mark(const frDoc *doc, struct fy_node *node, int idx, char *buf, size_t size) {
  for (int i = idx; !node && i >= 0 && (size_t)i < doc->nent; i = doc->ent[i].parent)
    node = doc->ent[i].keynode ? doc->ent[i].keynode : doc->ent[i].node;
  if (!node) node = doc->fyd ? fy_document_root(doc->fyd) : NULL;
  mark_of_node(doc, node, buf, size);
}

frStatus fr_doc_errorf(const frDoc *doc, struct fy_node *at, int idx, const char *dotted,
                       frError *err, const char *fmt, ...) {
  char mark[600], msg[700];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  fr_doc_mark(doc, at, idx, mark, sizeof mark);
  /* a node from --set is named by the whole key as typed */
  const char *pre = doc->set_prefix && !strncmp(mark, "--set:", 6) ? doc->set_prefix : "";
  if (dotted && *dotted)
    return fr_error_set(err, FR_ERR_INPUT, "%s: %s%s: %s", mark, pre, dotted, msg);
  return fr_error_set(err, FR_ERR_INPUT, "%s: %s", mark, msg);
}

/* ---- node table ---- */

void fr_doc_key_path(const frDoc *doc, int idx, const char *key, char *buf, size_t size) {
  const char *p = (idx >= 0 && (size_t)idx < doc->nent) ? doc->ent[idx].path : "";
  if (!key)
    snprintf(buf, size, "%s", p);
  else if (*p)
    snprintf(buf, size, "%s.%s", p, key);
  else
    snprintf(buf, size, "%s", key);
}

int fr_doc_entry(frDoc *doc, struct fy_node *node, int parent, const char *seg, size_t item,
                 struct fy_node *keynode, int is_array) {
  if (node) {
    uintptr_t meta = (uintptr_t)fy_node_get_meta(node);
    if (meta) return (int)(meta - 1);
  } else {
    for (size_t i = 0; i < doc->nent; i++)
      if (!doc->ent[i].node && doc->ent[i].parent == parent && doc->ent[i].seg && seg &&
          !strcmp(doc->ent[i].seg, seg))
        return (int)i;
  }
  if (doc->nent == doc->capent) {
    size_t cap = doc->capent ? 2 * doc->capent : 16;
    frCfgEntry *e = realloc(doc->ent, cap * sizeof *e);
    if (!e || cap > INT32_MAX) return -1;
    doc->ent = e;
    doc->capent = cap;
  }
  char path[512], num[32];
  if (!seg) snprintf(num, sizeof num, "%zu", item);
  if (parent < 0)
    path[0] = '\0';
  else
    fr_doc_key_path(doc, parent, seg ? seg : num, path, sizeof path);
  frCfgEntry *e = &doc->ent[doc->nent];
  memset(e, 0, sizeof *e);
  e->path = fr_strdup(path);
  e->seg = seg ? fr_strdup(seg) : NULL;
  if (!e->path || (seg && !e->seg)) {
    free(e->path);
    free(e->seg);
    return -1;
  }
  e->node = node;
  e->keynode = keynode;
  e->parent = parent;
  e->item = item;
  e->is_array = node ? fy_node_is_sequence(node) : is_array;
  if (node) fy_node_set_meta(node, (void *)(uintptr_t)(doc->nent + 1));
  return (int)doc->nent++;
}

int fr_doc_ask(frDoc *doc, int idx, const char *key) {
  frCfgEntry *e = &doc->ent[idx];
  for (size_t i = 0; i < e->nasked; i++)
    if (!strcmp(e->asked[i], key)) return 0;
  if (e->nasked == e->capasked) {
    size_t cap = e->capasked ? 2 * e->capasked : 8;
    char **a = realloc(e->asked, cap * sizeof *a);
    if (!a) return -1;
    e->asked = a;
    e->capasked = cap;
  }
  if (!(e->asked[e->nasked] = fr_strdup(key))) return -1;
  e->nasked++;
  return 0;
}

/* ---- resolved values ---- */

/* Store v (stolen) in container p under key, or at index i when key is NULL. */
static int json_put(json_t *p, const char *key, size_t i, json_t *v) {
  if (!v) return -1;
  if (key && json_is_object(p)) return json_object_set_new(p, key, v);
  if (!key && json_is_array(p)) {
    while (json_array_size(p) < i)
      json_array_append_new(p, json_null());
    if (i < json_array_size(p)) return json_array_set_new(p, i, v);
    return json_array_append_new(p, v);
  }
  json_decref(v);
  return -1;
}

/* The JSON container of entry idx, created on the way down from the root (borrowed). */
static json_t *entry_json(frDoc *doc, int idx) {
  const frCfgEntry *e = &doc->ent[idx];
  if (e->parent < 0) return doc->resolved;
  json_t *p = entry_json(doc, e->parent);
  if (!p) return NULL;
  json_t *c = NULL;
  if (e->seg && json_is_object(p)) c = json_object_get(p, e->seg);
  if (!e->seg && json_is_array(p) && e->item < json_array_size(p)) c = json_array_get(p, e->item);
  if (c && (e->is_array ? json_is_array(c) : json_is_object(c))) return c;
  c = e->is_array ? json_array() : json_object();
  if (json_put(p, e->seg, e->item, json_incref(c)) != 0) {
    json_decref(c);
    return NULL;
  }
  json_decref(c);
  return c;
}

void fr_doc_record(frDoc *doc, int idx, const char *key, json_t *value) {
  json_t *c = (idx >= 0 && (size_t)idx < doc->nent) ? entry_json(doc, idx) : NULL;
  if (c)
    json_put(c, key, 0, value);
  else
    json_decref(value);
}

void fr_doc_record_item(frDoc *doc, int idx, size_t i, json_t *value) {
  json_t *c = (idx >= 0 && (size_t)idx < doc->nent) ? entry_json(doc, idx) : NULL;
  if (c)
    json_put(c, NULL, i, value);
  else
    json_decref(value);
}

void *fr_doc_resolved_json(const frDoc *doc) { return json_deep_copy(doc->resolved); }

/* ---- structural checks ---- */

typedef struct frKeyRef {
  const char *s;       /* key text (not terminated) */
  size_t len;          /* its length */
  size_t order;        /* position in the mapping */
  struct fy_node *key; /* the key node */
} frKeyRef;

static int keyref_cmp(const void *a, const void *b) {
  const frKeyRef *x = a, *y = b;
  size_t n = x->len < y->len ? x->len : y->len;
  int c = n ? memcmp(x->s, y->s, n) : 0;
  if (c) return c;
  if (x->len != y->len) return x->len < y->len ? -1 : 1;
  return x->order < y->order ? -1 : (x->order > y->order);
}

static frStatus check_node(const frDoc *doc, struct fy_node *n, const char *path, frError *err);

/* Keys of mapping n: plain scalars, no duplicates (the first duplicate in order is named). */
static frStatus check_keys(const frDoc *doc, struct fy_node *n, const char *path, frError *err) {
  int cnt = fy_node_mapping_item_count(n);
  if (cnt <= 0) return FR_OK;
  frKeyRef *k = calloc((size_t)cnt, sizeof *k);
  if (!k) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", doc->path);
  void *it = NULL;
  struct fy_node_pair *p;
  size_t m = 0;
  frStatus s = FR_OK;
  while (s == FR_OK && (p = fy_node_mapping_iterate(n, &it)) && m < (size_t)cnt) {
    struct fy_node *key = fy_node_pair_key(p);
    if (!key || !fy_node_is_scalar(key) || fy_node_is_alias(key)) {
      char what[160];
      fr_node_describe(key, what, sizeof what);
      s = fr_doc_errorf(doc, key ? key : n, -1, path, err, "expected a key name, found %s", what);
      break;
    }
    k[m].s = fy_node_get_scalar(key, &k[m].len);
    if (!k[m].s) k[m].s = "", k[m].len = 0;
    k[m].order = m;
    k[m].key = key;
    m++;
  }
  if (s == FR_OK && m > 1) {
    /* sorted by (text, order): a key equal to its run's first is a duplicate */
    qsort(k, m, sizeof *k, keyref_cmp);
    size_t run = 0, dup = m, first = 0;
    for (size_t i = 1; i < m; i++) {
      if (k[i].len == k[run].len && (!k[i].len || !memcmp(k[i].s, k[run].s, k[i].len))) {
        if (dup == m || k[i].order < k[dup].order) dup = i, first = run;
      } else {
        run = i;
      }
    }
    if (dup < m) {
      char name[256], full[800], where[600];
      describe_text(k[dup].s, k[dup].len, 0, name, sizeof name);
      snprintf(full, sizeof full, "%s%s%s", path, *path ? "." : "", name);
      fr_doc_mark(doc, k[first].key, -1, where, sizeof where);
      s = fr_doc_errorf(doc, k[dup].key, -1, full, err, "duplicate key (first given at %s)", where);
    }
  }
  free(k);
  return s;
}

static frStatus check_node(const frDoc *doc, struct fy_node *n, const char *path, frError *err) {
  if (!n) return FR_OK;
  size_t tl = 0;
  const char *tag = fy_node_get_tag(n, &tl);
  if (fy_node_is_alias(n))
    return fr_doc_errorf(doc, n, -1, path, err,
                         "expected a value, found an alias (aliases are "
                         "not supported: write the value out)");
  struct fy_anchor *anchor = fy_node_get_anchor(n);
  if (anchor) { /* an anchor alone reads as its value, but the rule is one: neither is taken */
    size_t al = 0;
    const char *a = fy_anchor_get_text(anchor, &al);
    return fr_doc_errorf(doc, n, -1, path, err,
                         "expected a value, found the anchor '&%.*s' (anchors and aliases are "
                         "not supported: write the value out)",
                         (int)(a && al < 60 ? al : 0), a ? a : "");
  }
  if (tag) {
    /* the tag as written (the token's text is the resolved tag URI) */
    struct fy_token *t = fy_node_get_tag_token(n);
    const struct fy_mark *a = t ? fy_token_start_mark(t) : NULL,
                         *b = t ? fy_token_end_mark(t) : NULL;
    if (a && b && !find_origin(doc, n) && a->input_pos < b->input_pos && b->input_pos <= doc->len)
      tag = doc->text + a->input_pos, tl = b->input_pos - a->input_pos;
    return fr_doc_errorf(doc, n, -1, path, err,
                         "expected a value, found the tag '%.*s' (tags are "
                         "not supported)",
                         (int)(tl > 60 ? 60 : tl), tag);
  }
  char sub[512];
  void *it = NULL;
  if (fy_node_is_mapping(n)) {
    frStatus s = check_keys(doc, n, path, err);
    struct fy_node_pair *p;
    while (s == FR_OK && (p = fy_node_mapping_iterate(n, &it))) {
      char key[256];
      fr_node_text(fy_node_pair_key(p), key, sizeof key);
      snprintf(sub, sizeof sub, "%s%s%s", path, *path ? "." : "", key);
      s = check_node(doc, fy_node_pair_value(p), sub, err);
    }
    return s;
  }
  if (fy_node_is_sequence(n)) {
    struct fy_node *item;
    size_t i = 0;
    while ((item = fy_node_sequence_iterate(n, &it))) {
      snprintf(sub, sizeof sub, "%s%s%zu", path, *path ? "." : "", i++);
      frStatus s = check_node(doc, item, sub, err);
      if (s != FR_OK) return s;
    }
  }
  return FR_OK;
}

frStatus fr_doc_check_tree(const frDoc *doc, struct fy_node *n, const char *path, frError *err) {
  return check_node(doc, n, path, err);
}

/* ---- loading ---- */

struct fy_diag_error *fr_doc_diag_error(const frDoc *doc, int skip) {
  void *it = NULL;
  struct fy_diag_error *e;
  while ((e = fy_diag_errors_iterate(doc->diag, &it)))
    if (skip-- <= 0) return e;
  return NULL;
}

int fr_doc_error_count(const frDoc *doc) {
  int n = 0;
  void *it = NULL;
  while (fy_diag_errors_iterate(doc->diag, &it))
    n++;
  return n;
}

static frStatus syntax_error(const frDoc *doc, frError *err) {
  struct fy_diag_error *e = fr_doc_diag_error(doc, 0);
  if (!e) return fr_error_set(err, FR_ERR_INPUT, "%s:1:1: invalid YAML", doc->path);
  return fr_error_set(err, FR_ERR_INPUT, "%s:%d:%d: invalid YAML: %s", doc->path,
                      e->line > 0 ? e->line : 1, e->column > 0 ? e->column : 1,
                      e->msg ? e->msg : "syntax error");
}

struct fy_parse_cfg fr_doc_parse_cfg(const frDoc *doc) {
  struct fy_parse_cfg cfg;
  memset(&cfg, 0, sizeof cfg);
  cfg.flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS | FYPCF_JSON_NONE;
  cfg.diag = doc->diag;
  return cfg;
}

/* Length of the UTF-8 sequence at p (n bytes left), 0 if it is not valid UTF-8. */
static size_t utf8_len(const unsigned char *p, size_t n) {
  size_t len = p[0] < 0x80             ? 1
               : (p[0] & 0xe0) == 0xc0 ? 2
               : (p[0] & 0xf0) == 0xe0 ? 3
               : (p[0] & 0xf8) == 0xf0 ? 4
                                       : 0;
  if (!len || len > n || (len == 2 && p[0] < 0xc2)) return 0;
  for (size_t i = 1; i < len; i++)
    if ((p[i] & 0xc0) != 0x80) return 0;
  if (len == 3 && ((p[0] == 0xe0 && p[1] < 0xa0) || (p[0] == 0xed && p[1] >= 0xa0))) return 0;
  if (len == 4 && ((p[0] == 0xf0 && p[1] < 0x90) || p[0] > 0xf4 || (p[0] == 0xf4 && p[1] >= 0x90)))
    return 0;
  return len;
}

/* The input must be UTF-8 text without NUL bytes or directives (libfyaml 0.7 can loop on
 * such input); names the first offending character. */
static frStatus check_text(const frDoc *doc, size_t len, frError *err) {
  const unsigned char *t = (const unsigned char *)doc->text;
  int line = 1, col = 1;
  for (size_t i = 0; i < len;) {
    size_t n = utf8_len(t + i, len - i);
    const char *what = !n ? "a byte that is not UTF-8" : !t[i] ? "a NUL byte" : NULL;
    if (what)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%d:%d: invalid YAML: expected UTF-8 text, found %s", doc->path, line,
                          col, what);
    if (t[i] == '%' && col == 1)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s:%d:%d: invalid YAML: expected a key, found a '%%' directive "
                          "(directives are not supported)",
                          doc->path, line, col);
    if (t[i] == '\n')
      line++, col = 1;
    else
      col++;
    i += n;
  }
  return FR_OK;
}

static frStatus doc_parse(frDoc *doc, size_t len, frError *err) {
  frStatus s = check_text(doc, len, err);
  if (s != FR_OK) return s;
  struct fy_diag_cfg dc;
  fy_diag_cfg_default(&dc);
  dc.fp = NULL;
  dc.colorize = false;
  doc->diag = fy_diag_create(&dc);
  if (!doc->diag) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", doc->path);
  fy_diag_set_collect_errors(doc->diag, true);
  struct fy_parse_cfg cfg = fr_doc_parse_cfg(doc);
  doc->parser = fy_parser_create(&cfg);
  if (!doc->parser || fy_parser_set_string(doc->parser, doc->text, len) != 0)
    return fr_error_set(err, FR_ERR_NOMEM, "%s: cannot create the YAML parser", doc->path);
  doc->fyd = fy_parse_load_document(doc->parser);
  if (fr_doc_error_count(doc) > 0) return syntax_error(doc, err);
  if (!doc->fyd) return FR_OK; /* empty stream */
  struct fy_document *next = fy_parse_load_document(doc->parser);
  if (next) {
    int line = 0, col = 1;
    if (!node_pos(doc, fy_document_root(next), &line, &col)) line = 0;
    fy_parse_document_destroy(doc->parser, next);
    if (!line)
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s: expected one YAML document, found "
                          "several ('---' separators)",
                          doc->path);
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s:%d:%d: expected one YAML document, found a second one", doc->path, line,
                        col);
  }
  if (fr_doc_error_count(doc) > 0) return syntax_error(doc, err);
  return check_node(doc, fy_document_root(doc->fyd), "", err);
}

frStatus fr_doc_read_string(const char *name, const char *dir, const char *text, size_t len,
                            frDoc **out, frError *err) {
  *out = NULL;
  frDoc *doc = calloc(1, sizeof *doc);
  if (!doc) return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  doc->path = fr_strdup(name ? name : "<input>");
  doc->dir = fr_strdup(dir && *dir ? dir : ".");
  doc->text = malloc(len + 1);
  doc->resolved = json_object();
  if (!doc->path || !doc->dir || !doc->text || !doc->resolved) {
    fr_doc_free(doc);
    return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  }
  if (len) memcpy(doc->text, text, len);
  doc->text[len] = '\0';
  doc->len = len;
  frStatus s = doc_parse(doc, len, err);
  if (s != FR_OK) {
    fr_doc_free(doc);
    return s;
  }
  *out = doc;
  return FR_OK;
}

/* Read a whole file into a new buffer. */
static frStatus read_file(const char *path, char **text, size_t *len, frError *err) {
  FILE *f = fopen(path, "rb");
  if (!f) return fr_error_set(err, FR_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
  size_t cap = 4096, n = 0;
  char *buf = malloc(cap);
  while (buf) {
    n += fread(buf + n, 1, cap - n, f);
    if (n < cap || cap >= FR_DOC_MAX_BYTES) break;
    char *b = realloc(buf, cap * 2);
    if (!b) free(buf);
    buf = b;
    cap *= 2;
  }
  int bad = ferror(f);
  fclose(f);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", path);
  if (bad || n >= FR_DOC_MAX_BYTES) {
    free(buf);
    return fr_error_set(err, FR_ERR_INPUT, "%s: %s", path,
                        bad ? "cannot read the file" : "file too large (over 64 MiB)");
  }
  *text = buf;
  *len = n;
  return FR_OK;
}

frStatus fr_doc_load(const char *path, frDoc **out, frError *err) {
  *out = NULL;
  char *text = NULL;
  size_t len = 0;
  frStatus s = read_file(path, &text, &len, err);
  if (s != FR_OK) return s;
  char *dir = fr_strdup(path);
  if (!dir) {
    free(text);
    return fr_error_set(err, FR_ERR_NOMEM, "out of memory");
  }
  char *slash = strrchr(dir, '/');
  if (!slash)
    dir[0] = '\0';
  else if (slash == dir)
    dir[1] = '\0';
  else
    *slash = '\0';
  s = fr_doc_read_string(path, dir, text, len, out, err);
  free(dir);
  free(text);
  return s;
}

void fr_doc_free(frDoc *doc) {
  if (!doc) return;
  for (size_t i = 0; i < doc->nent; i++) {
    for (size_t j = 0; j < doc->ent[i].nasked; j++)
      free(doc->ent[i].asked[j]);
    free(doc->ent[i].asked);
    free(doc->ent[i].path);
    free(doc->ent[i].seg);
  }
  free(doc->ent);
  free(doc->origin);
  free(doc->set_prefix);
  json_decref(doc->resolved);
  if (doc->fyd && !doc->own_fyd)
    fy_parse_document_destroy(doc->parser, doc->fyd);
  else if (doc->fyd)
    fy_document_destroy(doc->fyd);
  if (doc->parser) fy_parser_destroy(doc->parser);
  if (doc->diag) fy_diag_destroy(doc->diag);
  free(doc->text);
  free(doc->dir);
  free(doc->path);
  free(doc);
}

frCfg fr_doc_root(frDoc *doc) {
  struct fy_node *r = doc->fyd ? fy_document_root(doc->fyd) : NULL;
  int idx = doc->nent ? 0 : fr_doc_entry(doc, r, -1, NULL, 0, NULL, 0);
  return (frCfg){doc, idx >= 0 ? r : NULL, idx};
}

const char *fr_doc_path(const frDoc *doc) { return doc->path; }
const char *fr_doc_dir(const frDoc *doc) { return doc->dir; }
