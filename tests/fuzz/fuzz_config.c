/* Fuzz target of the input-file loader: loads the bytes as a YAML document (a first line
 * "#--set KEY=VALUE" is applied as an override), walks it reading every key with the typed
 * accessors, then runs the unknown-key check and the resolved-values JSON. Every failure must
 * be a well-formed input error; a fully walked document must pass the unknown-key check. */
#include <jansson.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* An error from the loader must be an input error that names its mark. */
static void check_error(frStatus s, const frError *err) {
  if (s == FR_OK) return;
  if (s == FR_ERR_NOMEM) return;
  if (s != FR_ERR_INPUT || (strncmp(err->msg, "fuzz", 4) && strncmp(err->msg, "--set:1:", 8))) {
    fprintf(stderr, "bad error (%s): %s\n", fr_status_str(s), err->msg);
    abort();
  }
}

/* Read scalar key of mapping m with every scalar accessor (each records the key as known). */
static void read_scalar(frCfg m, const char *key) {
  static const char *const names[] = {"rigid", "flexible", "true", NULL};
  frError err;
  double x = 0, pt[3], list[8], table[64 * 2];
  long k = 0;
  int b = 0, c = 0;
  size_t n = 0;
  char buf[128];
  check_error(fr_cfg_real(m, key, FR_OPTIONAL, FR_BOUND_POS, &x, &err), &err);
  check_error(fr_cfg_int(m, key, FR_OPTIONAL, -5, 5, &k, &err), &err);
  check_error(fr_cfg_bool(m, key, FR_OPTIONAL, &b, &err), &err);
  check_error(fr_cfg_string(m, key, FR_OPTIONAL, buf, sizeof buf, &err), &err);
  check_error(fr_cfg_choice(m, key, FR_OPTIONAL, names, &c, &err), &err);
  check_error(fr_cfg_path(m, key, FR_OPTIONAL, buf, sizeof buf, &err), &err);
  check_error(fr_cfg_reals(m, key, FR_OPTIONAL, 3, FR_BOUND_ANY, pt, &err), &err);
  check_error(fr_cfg_real_list(m, key, FR_OPTIONAL, 8, FR_BOUND_NONNEG, list, &n, &err), &err);
  check_error(fr_cfg_table(m, key, FR_OPTIONAL, 2, 64, table, &n, &err), &err);
  check_error(fr_cfg_real(m, key, FR_REQUIRED, FR_BOUND_ANY, &x, &err), &err);
}

/* Walk a cursor; *complete is cleared when a key cannot be named (too long, NUL bytes). */
static void walk(frCfg c, int *complete) {
  frError err;
  if (fr_cfg_kind(c) == FR_CFG_MAPPING) {
    for (size_t i = 0; i < fr_cfg_size(c); i++) {
      char key[256];
      if (!fr_cfg_key_at(c, i, key, sizeof key)) {
        *complete = 0;
        continue;
      }
      frCfg sub;
      size_t n = 0;
      frStatus s = fr_cfg_map(c, key, FR_OPTIONAL, &sub, &err);
      if (s == FR_OK) {
        walk(sub, complete);
        continue;
      }
      s = fr_cfg_seq(c, key, FR_OPTIONAL, &sub, &n, &err);
      if (s == FR_OK) {
        walk(sub, complete);
        read_scalar(c, key);
        continue;
      }
      check_error(s, &err);
      read_scalar(c, key);
    }
  } else if (fr_cfg_kind(c) == FR_CFG_SEQUENCE) {
    for (size_t i = 0; i < fr_cfg_size(c); i++) {
      frCfg item = fr_cfg_item(c, i);
      double x;
      if (fr_cfg_kind(item) == FR_CFG_SCALAR)
        check_error(fr_cfg_item_real(c, i, FR_BOUND_ANY, &x, &err), &err);
      else
        walk(item, complete);
    }
  } else {
    double x;
    check_error(fr_cfg_real(c, "key", FR_OPTIONAL, FR_BOUND_ANY, &x, &err), &err);
    if (fr_cfg_kind(c) == FR_CFG_SCALAR) *complete = 0; /* a scalar root has no keys to read */
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  frDoc *doc = NULL;
  frError err;
  const char *text = (const char *)data;
  frStatus s = fr_doc_load_string("fuzz", NULL, text, size, &doc, &err);
  check_error(s, &err);
  if (s != FR_OK) return 0;
  if (size > 7 && !memcmp(text, "#--set ", 7)) {
    char set[256];
    const char *nl = memchr(text + 7, '\n', size - 7);
    size_t n = nl ? (size_t)(nl - (text + 7)) : size - 7;
    if (n >= sizeof set) n = sizeof set - 1;
    memcpy(set, text + 7, n);
    set[n] = '\0';
    if (!memchr(set, '\0', n)) check_error(fr_doc_set(doc, set, &err), &err);
  }
  int complete = 1;
  walk(fr_doc_root(doc), &complete);
  s = fr_doc_check_unknown(doc, &err);
  check_error(s, &err);
  if (s != FR_OK && complete) {
    fprintf(stderr, "a key read by the walker was reported unknown: %s\n", err.msg);
    abort();
  }
  json_t *j = fr_doc_resolved_json(doc);
  char *dump = json_dumps(j, JSON_SORT_KEYS);
  free(dump);
  json_decref(j);
  fr_doc_free(doc);
  return 0;
}
