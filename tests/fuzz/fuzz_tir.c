/* Fuzz target of the .tir reader (TeimOrbit tire property files): the bytes are read by the
 * reader alone and, written as fuzz.tir, through a tire mapping {file: fuzz.tir} by
 * fr_tire_read. A failure must be an input error (or out of memory), the mapping's at its
 * 'tire.file' key naming fuzz.tir. A file that reads must write back in SI ([UNITS] meter,
 * newton, radians, kg, second) and read again to the same entries bit for bit; a tire that
 * loads has finite parameters within the mapping's bounds, and the ring check either passes
 * or names a missing key of fuzz.tir. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/config.h"
#include "tire_internal.h"
#include "tire_tir.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[64], fz_tir[128], fz_back[128];

static void fz_quiet(frLogLevel level, const char *msg, void *user) {
  (void)level, (void)msg, (void)user;
}

static void fz_cleanup(void) { rmdir(fz_dir); }

static void fz_setup(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_tir_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  snprintf(fz_tir, sizeof fz_tir, "%s/fuzz.tir", fz_dir);
  snprintf(fz_back, sizeof fz_back, "%s/back.tir", fz_dir);
  fr_log_set_handler(fz_quiet, NULL);
  atexit(fz_cleanup);
}

static void bad(const char *what, const char *msg) {
  fprintf(stderr, "%s: %s\n", what, msg);
  abort();
}

/* t written back in SI and read again: the same entries, values bit for bit. */
static void check_rewrite(const frTirFile *t) {
  FILE *f = fopen(fz_back, "w");
  if (!f) abort();
  fprintf(f, "[UNITS]\nLENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'radians'\nMASS = 'kg'\n"
             "TIME = 'second'\n");
  const char *section = "UNITS";
  for (size_t i = 0; i < t->n; i++) {
    const frTirEntry *e = &t->e[i];
    if (strcmp(e->section, section)) fprintf(f, "[%s]\n", section = e->section);
    if (isnan(e->value))
      fprintf(f, "%s = 'text'\n", e->key);
    else
      fprintf(f, "%s = %.17g\n", e->key, e->value);
  }
  fclose(f);
  frTirFile u;
  frError err;
  frStatus s = fr_tir_load(fz_back, &u, &err);
  remove(fz_back);
  if (s == FR_ERR_NOMEM) return;
  if (s != FR_OK) bad("written back, it does not read", err.msg);
  if (u.n != t->n) bad("written back, a different count", "");
  for (size_t i = 0; i < t->n; i++) {
    const frTirEntry *a = &t->e[i], *b = fr_tir_get(&u, a->section, a->key);
    if (!b || (isnan(a->value) ? !isnan(b->value) : b->value != a->value))
      bad("written back, a different value", a->key);
  }
  fr_tir_free(&u);
}

static void check_tire(const frTireParams *p) {
  const double pos[] = {p->r0,      p->cz,      p->width,   p->fz_nom,  p->q_ra1,
                        p->c_kappa, p->c_alpha, p->sigma_x, p->sigma_y, p->mu};
  const double nonneg[] = {p->kz, p->q_ra2, p->f_rr, p->c_x, p->c_y};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (!(isfinite(pos[i]) && pos[i] > 0.0)) bad("a parameter not finite and > 0", "");
  for (size_t i = 0; i < sizeof nonneg / sizeof nonneg[0]; i++)
    if (!(isfinite(nonneg[i]) && nonneg[i] >= 0.0)) bad("a parameter not finite and >= 0", "");
  frError err;
  frStatus s = fr_tire_ring_check(&p->ring, NULL, &err);
  if (s != FR_OK && (s != FR_ERR_INPUT || !strstr(err.msg, "fuzz.tir:")))
    bad("bad ring error", err.msg);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_setup();
  frTirFile t;
  frError err;
  frStatus ts = fr_tir_read_buffer("fuzz.tir", (const char *)data, size, &t, &err);
  if (ts == FR_OK)
    check_rewrite(&t), fr_tir_free(&t);
  else if (ts != FR_ERR_INPUT && ts != FR_ERR_NOMEM)
    bad("bad status", err.msg);
  FILE *f = fopen(fz_tir, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  static const char yaml[] = "tire: {file: fuzz.tir}\n";
  frDoc *doc = NULL;
  frStatus s = fr_doc_read_string("t.yaml", fz_dir, yaml, strlen(yaml), &doc, &err);
  frCfg m;
  frTireParams p;
  memset(&p, 0, sizeof p);
  if (s == FR_OK) s = fr_cfg_map(fr_doc_root(doc), "tire", FR_REQUIRED, &m, &err);
  if (s == FR_OK) s = fr_tire_read(m, &p, &err);
  if (s == FR_OK) {
    if (ts != FR_OK) bad("the tire loads, the file alone does not", "");
    check_tire(&p);
    fr_tire_params_free(&p);
  } else if (s != FR_ERR_NOMEM &&
             (s != FR_ERR_INPUT || strncmp(err.msg, "t.yaml:1:", 9) ||
              !strstr(err.msg, "tire.file: ") || !strstr(err.msg, "fuzz.tir"))) {
    bad("bad error", err.msg);
  }
  fr_doc_free(doc);
  remove(fz_tir);
  return 0;
}
