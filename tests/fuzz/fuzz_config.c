/* Fuzz target of the input-file loader: loads the bytes as a YAML document (a first line
 * "#--set KEY=VALUE" is applied as an override), walks it reading every key with the typed
 * accessors, then runs the unknown-key check and the resolved-values JSON; then reads the
 * same bytes, with the override, with the one file loader its top-level keys point to: a
 * vehicle file ("chassis"; its corner files from vehicles/corners), a corner file
 * ("template", "hardpoints"), a scenario ("vehicle", "road") or a beam scenario ("beam");
 * a document with none goes to the loader its size picks (size mod 4), so every loader sees
 * every kind of document; one loader per input keeps the executions fast. Every failure must
 * be a well-formed input error that names a file or the override with its mark; a fully
 * walked document must pass the unknown-key check. */
#include <jansson.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/beam_load.h"
#include "flexride/config.h"
#include "flexride/vehicle.h"
#include "sim_internal.h"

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

static char fz_dir[64], fz_file[128], fz_corners[128];

static void fz_cleanup(void) {
  unlink(fz_corners);
  rmdir(fz_dir);
}

/* A temporary folder holding fuzz.yaml and a link to the bundled corner files, made once. */
static void fz_setup(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_config_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  snprintf(fz_file, sizeof fz_file, "%s/fuzz.yaml", fz_dir);
  snprintf(fz_corners, sizeof fz_corners, "%s/corners", fz_dir);
  if (symlink(FR_SOURCE_DIR "/vehicles/corners", fz_corners) != 0) abort();
  atexit(fz_cleanup);
}

/* A loader's error: input error "<file>:<line>:<col>: " or "--set:1:<col>: " (a file named by
 * the document may be any file), a file named by the document or the override that does not
 * open ("<file>: cannot open: ..."), or out of memory. */
static void check_file_error(frStatus s, const frError *err) {
  if (s == FR_OK || s == FR_ERR_NOMEM) return;
  if (s == FR_ERR_INPUT && strstr(err->msg, ": cannot open: ")) return;
  /* the mark is what comes before the first ": ": FILE:LINE:COL with LINE, COL > 0 */
  const char *end = strstr(err->msg, ": ");
  char mark[sizeof err->msg];
  size_t n = end ? (size_t)(end - err->msg) : 0;
  memcpy(mark, err->msg, n);
  mark[n] = '\0';
  char *c2 = strrchr(mark, ':');
  if (c2) *c2 = '\0';
  char *c1 = c2 ? strrchr(mark, ':') : NULL;
  if (s == FR_ERR_INPUT && c1 && c1 > mark && atoi(c1 + 1) > 0 && atoi(c2 + 1) > 0 &&
      strspn(c1 + 1, "0123456789") == strlen(c1 + 1) &&
      strspn(c2 + 1, "0123456789") == strlen(c2 + 1))
    return;
  fprintf(stderr, "bad loader error (%s): %s\n", fr_status_str(s), err->msg);
  abort();
}

/* Which file loader reads the document: 0 vehicle, 1 corner, 2 scenario, 3 beam scenario. */
static int pick_loader(frCfg root, size_t size) {
  static const char *const keys[][2] = {{"chassis", "wheelbase"},
                                        {"template", "hardpoints"},
                                        {"vehicle", "road"},
                                        {"beam", "suspensions"}};
  if (fr_cfg_kind(root) == FR_CFG_MAPPING)
    for (int k = 0; k < 4; k++)
      for (int j = 0; j < 2; j++)
        if (fr_cfg_has(root, keys[k][j])) return k;
  return (int)(size % 4);
}

/* The bytes read as a vehicle, a corner, a scenario or a beam scenario file (loader), with
 * the override. */
static void load_file(const uint8_t *data, size_t size, const char *set, int loader) {
  fz_setup();
  FILE *f = fopen(fz_file, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  const char *ov[2] = {set, NULL};
  frError err;
  frStatus s = FR_OK;
  if (loader == 0) {
    frVehicleModel *vm = NULL;
    check_file_error(fr_vehicle_model_load(fz_file, ov, &vm, &err), &err);
    fr_vehicle_model_free(vm);
  } else if (loader == 1) {
    frCornerModel l = {0}, r = {0};
    void *res = NULL;
    const double offset[3] = {0, 0, 0.3};
    const char *names[2] = {"FL", "FR"};
    check_file_error(fr_corner_file_load(fz_file, NULL, 0, offset, names, &l, &r, &res, &err),
                     &err);
    fr_corner_forces_free(&l);
    fr_corner_forces_free(&r);
    if (res) json_decref(res);
  } else if (loader == 2) {
    frScenario sc;
    s = fr_scenario_load(fz_file, ov, &sc, &err);
    check_file_error(s, &err);
    if (s == FR_OK) fr_scenario_free(&sc);
  } else {
    frDoc *doc = NULL;
    s = fr_doc_load(fz_file, &doc, &err);
    if (s == FR_OK && set) s = fr_doc_set(doc, set, &err);
    static frBeamScenario beam; /* large: kept off the stack */
    if (s == FR_OK) s = fr_beam_read(doc, &beam, &err);
    check_file_error(s, &err);
    fr_doc_free(doc);
  }
  unlink(fz_file);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  frDoc *doc = NULL;
  frError err;
  const char *text = (const char *)data;
  frStatus s = fr_doc_read_string("fuzz", NULL, text, size, &doc, &err);
  check_error(s, &err);
  if (s != FR_OK) return 0;
  char set[256] = "";
  if (size > 7 && !memcmp(text, "#--set ", 7)) {
    const char *nl = memchr(text + 7, '\n', size - 7);
    size_t n = nl ? (size_t)(nl - (text + 7)) : size - 7;
    if (n >= sizeof set) n = sizeof set - 1;
    memcpy(set, text + 7, n);
    set[n] = '\0';
    if (!memchr(set, '\0', n))
      check_error(fr_doc_set(doc, set, &err), &err);
    else
      set[0] = '\0';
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
  int loader = pick_loader(fr_doc_root(doc), size);
  fr_doc_free(doc);
  load_file(data, size, set[0] ? set : NULL, loader);
  return 0;
}
