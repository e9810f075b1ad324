/* The unknown-key check of a read document: every key of every mapping must have been asked
 * for by an accessor; the first one that was not (in document order) is reported with the
 * closest asked-for key of its mapping as a suggestion. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "config_internal.h"

static frStatus check_value(frDoc *doc, struct fy_node *n, const char *path, frError *err);

/* Entry index of node n, or -1 if no accessor visited it. */
static int entry_of(const frDoc *doc, struct fy_node *n) {
  uintptr_t meta = (uintptr_t)fy_node_get_meta(n);
  return meta && meta - 1 < doc->nent ? (int)(meta - 1) : -1;
}

static frStatus unknown_key(frDoc *doc, const frCfgEntry *e, struct fy_node *key,
                            const char *dotted, const char *name, frError *err) {
  const char *hint = e ? fr_suggest(name, (const char *const *)e->asked, e->nasked) : NULL;
  if (hint)
    return fr_doc_errorf(doc, key, -1, dotted, err, "unknown key (did you mean '%s'?)", hint);
  if (!e || !e->nasked) return fr_doc_errorf(doc, key, -1, dotted, err, "unknown key");
  char list[400];
  size_t o = 0;
  for (size_t i = 0; i < e->nasked && o + 4 < sizeof list; i++) {
    int k = snprintf(list + o, sizeof list - o, "%s'%s'", i ? ", " : "", e->asked[i]);
    if (k < 0) break;
    o += (size_t)k;
  }
  if (o >= sizeof list) snprintf(list + sizeof list - 5, 5, "...");
  return fr_doc_errorf(doc, key, -1, dotted, err, "unknown key (known keys here: %s)", list);
}

static frStatus check_mapping(frDoc *doc, struct fy_node *n, const char *path, frError *err) {
  int idx = entry_of(doc, n);
  const frCfgEntry *e = idx >= 0 ? &doc->ent[idx] : NULL;
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(n, &it))) {
    char name[256], dotted[512];
    fr_node_text(fy_node_pair_key(p), name, sizeof name);
    snprintf(dotted, sizeof dotted, "%s%s%s", path, *path ? "." : "", name);
    int asked = 0;
    for (size_t i = 0; e && i < e->nasked && !asked; i++)
      asked = !strcmp(e->asked[i], name);
    if (!asked) return unknown_key(doc, e, fy_node_pair_key(p), dotted, name, err);
    frStatus s = check_value(doc, fy_node_pair_value(p), dotted, err);
    if (s != FR_OK) return s;
  }
  return FR_OK;
}

static frStatus check_value(frDoc *doc, struct fy_node *n, const char *path, frError *err) {
  if (!n) return FR_OK;
  if (fy_node_is_mapping(n)) return check_mapping(doc, n, path, err);
  if (fy_node_is_sequence(n)) {
    void *it = NULL;
    struct fy_node *item;
    size_t i = 0;
    while ((item = fy_node_sequence_iterate(n, &it))) {
      char sub[512];
      snprintf(sub, sizeof sub, "%s%s%zu", path, *path ? "." : "", i++);
      frStatus s = check_value(doc, item, sub, err);
      if (s != FR_OK) return s;
    }
  }
  return FR_OK;
}

frStatus fr_doc_check_unknown(frDoc *doc, frError *err) {
  struct fy_node *root = doc->fyd ? fy_document_root(doc->fyd) : NULL;
  return check_value(doc, root, "", err);
}
