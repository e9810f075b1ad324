/* Command-line overrides "dotted.key=VALUE" applied to a loaded document before it is read:
 * the value is parsed as YAML and placed by dotted path, creating missing mappings; numeric
 * segments index sequences. Nodes made here carry "--set:1:col" marks. */
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "config_internal.h"

#define FR_SET_MAX_SEGS 32 /* most path segments in one assignment */

int fr_doc_add_origin(frDoc *doc, struct fy_node *n, int col, int is_value) {
  if (doc->norigin == doc->caporigin) {
    size_t cap = doc->caporigin ? 2 * doc->caporigin : 8;
    frSetOrigin *o = realloc(doc->origin, cap * sizeof *o);
    if (!o) return -1;
    doc->origin = o;
    doc->caporigin = cap;
  }
  doc->origin[doc->norigin++] = (frSetOrigin){n, col, is_value};
  return 0;
}

/* One parsed assignment: the key split at dots, and the value text. */
typedef struct frSetPath {
  char key[512];                    /* dotted key, '\0' at each dot once split */
  const char *seg[FR_SET_MAX_SEGS]; /* segments (into key) */
  int col[FR_SET_MAX_SEGS];         /* 1-based column of each segment in the assignment */
  size_t nseg;                      /* number of segments */
  char dotted[512];                 /* the key as given */
  const char *value;                /* value text */
  int value_col;                    /* its 1-based column */
} frSetPath;

static frStatus set_error(frError *err, int col, const char *dotted, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* An error "--set:1:col: dotted: message"; returns FR_ERR_INPUT. */
static frStatus set_error(frError *err, int col, const char *dotted, const char *fmt, ...) {
  char msg[700];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  if (dotted && *dotted)
    return fr_error_set(err, FR_ERR_INPUT, "--set:1:%d: %s: %s", col, dotted, msg);
  return fr_error_set(err, FR_ERR_INPUT, "--set:1:%d: %s", col, msg);
}

/* Split assignment a; its first skip characters are a key prefix (fr_doc_set_at): the segments
 * start after it, the columns and the dotted key are those of the whole text. */
static frStatus split_assignment(const char *a, size_t skip, frSetPath *sp, frError *err) {
  const char *eq = strchr(a, '=');
  if (!eq) return set_error(err, 1, NULL, "expected KEY=VALUE, found '%.200s'", a);
  size_t klen = (size_t)(eq - a);
  if (klen >= sizeof sp->key)
    return set_error(err, 1, NULL, "expected a key of at most 511 characters");
  memcpy(sp->key, a, klen);
  sp->key[klen] = '\0';
  memcpy(sp->dotted, a, klen + 1);
  sp->dotted[klen] = '\0';
  sp->nseg = 0;
  if (skip > klen || (skip > 0 && sp->key[skip - 1] != '.'))
    return fr_error_set(err, FR_ERR_USAGE, "--set %s: the prefix of %zu characters is not a key",
                        sp->dotted, skip);
  char *s = sp->key + skip;
  for (;;) {
    char *dot = strchr(s, '.');
    if (dot) *dot = '\0';
    if (!*s)
      return set_error(err, (int)(s - sp->key) + 1, sp->dotted,
                       "expected a key name before '%s', found nothing", dot ? "." : "=");
    if (sp->nseg == FR_SET_MAX_SEGS)
      return set_error(err, 1, sp->dotted, "expected at most %d key segments", FR_SET_MAX_SEGS);
    size_t bad = strcspn(s, " \t\r\n:#{}[],&*!|>'\"%@`\\");
    for (size_t j = 0; j < bad; j++)
      if ((unsigned char)s[j] < 0x20 || s[j] == 0x7f) bad = j;
    if (s[bad])
      return set_error(err, (int)(s - sp->key + bad) + 1, sp->dotted,
                       "expected a key name, found the character '%c' in '%s'", s[bad], s);
    sp->seg[sp->nseg] = s;
    sp->col[sp->nseg++] = (int)(s - sp->key) + 1;
    if (!dot) break;
    s = dot + 1;
  }
  sp->value = eq + 1;
  sp->value_col = (int)klen + 2;
  if (!sp->value[strspn(sp->value, " \t")])
    return set_error(err, sp->value_col, sp->dotted, "expected a value after '=', found nothing");
  return FR_OK;
}

/* Parse the value text as YAML into a detached node of the document. */
static frStatus parse_value(frDoc *doc, const frSetPath *sp, struct fy_node **out, frError *err) {
  if (!doc->fyd) {
    struct fy_parse_cfg cfg = fr_doc_parse_cfg(doc);
    doc->fyd = fy_document_create(&cfg);
    if (!doc->fyd) return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
    doc->own_fyd = 1;
  }
  int before = fr_doc_error_count(doc);
  /* the parsed nodes refer to their text: hand the document a copy it frees itself */
  size_t vlen = strlen(sp->value);
  char *copy = malloc(vlen + 1);
  if (!copy) return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
  memcpy(copy, sp->value, vlen + 1);
  struct fy_node *v = fy_node_build_from_malloc_string(doc->fyd, copy, vlen);
  struct fy_diag_error *e = fr_doc_diag_error(doc, before);
  if (!v || e) {
    if (v) fy_node_free(v);
    int col = sp->value_col;
    if (e && e->line <= 1 && e->column > 0) col += e->column - 1;
    if (e && e->line > 1) col += (int)strlen(sp->value);
    return set_error(err, col, sp->dotted, "invalid YAML value: %s",
                     e && e->msg ? e->msg : "syntax error");
  }
  if (fr_doc_add_origin(doc, v, sp->value_col, 1) != 0) {
    fy_node_free(v);
    return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
  }
  frStatus s = fr_doc_check_tree(doc, v, sp->dotted, err);
  if (s != FR_OK) {
    doc->norigin--;
    fy_node_free(v);
    return s;
  }
  *out = v;
  return FR_OK;
}

/* The pair of mapping m whose key text is exactly key, or NULL. */
static struct fy_node_pair *map_find(struct fy_node *m, const char *key) {
  void *it = NULL;
  struct fy_node_pair *p;
  size_t kl = strlen(key);
  while ((p = fy_node_mapping_iterate(m, &it))) {
    size_t len = 0;
    const char *t = fy_node_get_scalar(fy_node_pair_key(p), &len);
    if (t && len == kl && !memcmp(t, key, kl)) return p;
  }
  return NULL;
}

/* Parse a sequence index segment; -1 if it is not a decimal number. */
static long seg_index(const char *s) {
  if (!*s || strspn(s, "0123456789") != strlen(s) || strlen(s) > 9) return -1;
  return strtol(s, NULL, 10);
}

/* Make a new mapping (for a missing path segment) marked at col. */
static struct fy_node *new_mapping(frDoc *doc, int col) {
  struct fy_node *m = fy_node_create_mapping(doc->fyd);
  if (m && fr_doc_add_origin(doc, m, col, 0) != 0) {
    fy_node_free(m);
    return NULL;
  }
  return m;
}

/* Put v as key seg of mapping cur (replacing its value), or step into it. */
static frStatus step_mapping(frDoc *doc, const frSetPath *sp, size_t i, struct fy_node **cur,
                             struct fy_node *v, frError *err) {
  int last = i + 1 == sp->nseg;
  struct fy_node_pair *p = map_find(*cur, sp->seg[i]);
  if (p) {
    struct fy_node *old = fy_node_pair_value(p);
    if (!last && old && (fy_node_is_mapping(old) || fy_node_is_sequence(old))) {
      *cur = old;
      return FR_OK;
    }
    if (!last && !fr_node_is_null(old)) {
      char what[160];
      fr_node_describe(old, what, sizeof what);
      return set_error(err, sp->col[i], sp->dotted,
                       "expected '%s' to be a mapping or a sequence, found %s", sp->seg[i], what);
    }
    struct fy_node *nv = last ? v : new_mapping(doc, sp->col[i]);
    if (!nv || fy_node_pair_set_value(p, nv) != 0)
      return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
    *cur = nv;
    return FR_OK;
  }
  struct fy_node *k = fy_node_create_scalar_copy(doc->fyd, sp->seg[i], strlen(sp->seg[i]));
  struct fy_node *nv = last ? v : new_mapping(doc, sp->col[i]);
  if (!k || !nv || fr_doc_add_origin(doc, k, sp->col[i], 0) != 0 ||
      fy_node_mapping_append(*cur, k, nv) != 0) {
    if (k) fy_node_free(k);
    if (nv && nv != v) fy_node_free(nv);
    return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
  }
  *cur = nv;
  return FR_OK;
}

/* Put v at index seg of sequence cur (replacing it, or appending at the end), or step in. */
static frStatus step_sequence(frDoc *doc, const frSetPath *sp, size_t i, struct fy_node **cur,
                              struct fy_node *v, frError *err) {
  int last = i + 1 == sp->nseg;
  long idx = seg_index(sp->seg[i]);
  long n = fy_node_sequence_item_count(*cur);
  if (idx < 0 || idx > n)
    return set_error(err, sp->col[i], sp->dotted,
                     "expected a sequence index in [0, %ld], found '%s'", n, sp->seg[i]);
  if (idx == n) {
    /* one past the end appends: the value itself, or a new mapping the rest of the key fills */
    struct fy_node *nv = last ? v : new_mapping(doc, sp->col[i]);
    if (!nv || fy_node_sequence_append(*cur, nv) != 0) {
      if (nv && nv != v) fy_node_free(nv);
      return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
    }
    *cur = nv;
    return FR_OK;
  }
  struct fy_node *old = fy_node_sequence_get_by_index(*cur, (int)idx);
  if (!last) {
    *cur = old;
    return FR_OK;
  }
  if (fy_node_sequence_insert_after(*cur, old, v) != 0)
    return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
  fy_node_free(fy_node_sequence_remove(*cur, old));
  *cur = v;
  return FR_OK;
}

frStatus fr_doc_set(frDoc *doc, const char *assignment, frError *err) {
  return fr_doc_set_at(doc, assignment, 0, err);
}

frStatus fr_doc_set_at(frDoc *doc, const char *assignment, size_t skip, frError *err) {
  frSetPath sp;
  frStatus s = split_assignment(assignment, skip, &sp, err);
  if (s != FR_OK) return s;
  if (skip > 0 && !doc->set_prefix) {
    doc->set_prefix = malloc(skip + 1);
    if (!doc->set_prefix) return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
    memcpy(doc->set_prefix, assignment, skip);
    doc->set_prefix[skip] = '\0';
  }
  if (doc->nent > 0)
    return fr_error_set(err, FR_ERR_USAGE,
                        "--set %s: overrides must be applied before the document is read",
                        sp.dotted);
  struct fy_node *v = NULL;
  if ((s = parse_value(doc, &sp, &v, err)) != FR_OK) return s;
  struct fy_node *cur = fy_document_root(doc->fyd);
  if (fr_node_is_null(cur)) {
    struct fy_node *root = new_mapping(doc, 1);
    if (!root || fy_document_set_root(doc->fyd, root) != 0) {
      fy_node_free(v);
      return fr_error_set(err, FR_ERR_NOMEM, "--set: out of memory");
    }
    cur = root;
  }
  for (size_t i = 0; i < sp.nseg && s == FR_OK; i++) {
    if (fy_node_is_mapping(cur)) {
      s = step_mapping(doc, &sp, i, &cur, v, err);
    } else if (fy_node_is_sequence(cur)) {
      s = step_sequence(doc, &sp, i, &cur, v, err);
    } else {
      char what[160];
      fr_node_describe(cur, what, sizeof what);
      s = set_error(err, sp.col[i], sp.dotted,
                    "expected a mapping or a sequence to hold '%s', found %s", sp.seg[i], what);
    }
  }
  if (s != FR_OK && !fy_node_get_parent(v) && fy_document_root(doc->fyd) != v) {
    for (size_t i = 0; i < doc->norigin; i++)
      if (doc->origin[i].node == v) doc->origin[i] = doc->origin[--doc->norigin];
    fy_node_free(v);
  }
  return s;
}
