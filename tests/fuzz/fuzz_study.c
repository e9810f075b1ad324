/* Fuzz target of the study file reader (flexride sweep): writes the bytes as a study file two
 * folders below a scratch folder that links the bundled scenarios/ and vehicles/ (so a study
 * naming ../../scenarios/bump_bar_40kph.yaml loads it, its factors checked against the
 * scenario and the vehicle), and reads it. A failure must be an input error that names a file
 * under the scratch folder with its mark (or out of memory); a study read must have cases,
 * each with its overrides, and its study.json must read back (fr_study_from_json, the merge's
 * reader) to the same names, factors and cases, and write the same bytes again. The bytes are
 * also read as a study.json: a failure must be an input error naming it, a study read must
 * write and read back the same. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "flexride/output.h"
#include "flexride/study.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char root[1024]; /* the scratch folder, made once */

static int fr_setup(void) {
  if (root[0]) return 1;
  const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
  char dir[1024], path[1100];
  snprintf(dir, sizeof dir, "%s/fuzz_study.XXXXXX", tmp);
  if (!mkdtemp(dir)) return 0;
  static const char *const linked[] = {"scenarios", "vehicles"};
  for (int i = 0; i < 2; i++) {
    char target[1100];
    snprintf(target, sizeof target, "%s/%s", FR_SOURCE_DIR, linked[i]);
    snprintf(path, sizeof path, "%s/%s", dir, linked[i]);
    if (symlink(target, path) != 0) return 0;
  }
  snprintf(path, sizeof path, "%s/a", dir);
  if (mkdir(path, 0700) != 0) return 0;
  snprintf(path, sizeof path, "%s/a/b", dir);
  if (mkdir(path, 0700) != 0) return 0;
  snprintf(root, sizeof root, "%s", dir);
  return 1;
}

static int fr_write(const char *path, const void *data, size_t size) {
  FILE *fp = fopen(path, "wb");
  if (!fp) return 0;
  int ok = fwrite(data, 1, size, fp) == size;
  return fclose(fp) == 0 && ok;
}

/* An error must be an input error naming a file under the scratch folder (or out of memory). */
static void check_error(frStatus s, const frError *err) {
  if (s == FR_OK || s == FR_ERR_NOMEM) return;
  if (s != FR_ERR_INPUT || strncmp(err->msg, root, strlen(root))) {
    fprintf(stderr, "bad error (%s): %s\n", fr_status_str(s), err->msg);
    abort();
  }
}

/* Two studies with the same names, factors and cases (values bit for bit). */
static void check_same(const frStudy *a, const frStudy *b) {
  if (strcmp(a->name, b->name) || a->nfactor != b->nfactor || a->ncase != b->ncase ||
      a->nout != b->nout)
    abort();
  for (size_t f = 0; f < a->nfactor; f++)
    if (strcmp(a->factor[f].name, b->factor[f].name)) abort();
  for (size_t o = 0; o < a->nout; o++)
    if (strcmp(a->out[o], b->out[o])) abort();
  for (size_t i = 0; i < a->ncase; i++) {
    if (strcmp(a->cases[i].name, b->cases[i].name) ||
        memcmp(a->cases[i].value, b->cases[i].value, a->nfactor * sizeof(double)))
      abort();
  }
}

/* s's study.json written to json_path reads back to the same study and writes the same
 * bytes. */
static void check_round_trip(const frStudy *s, const char *json_path) {
  frError err;
  char *json = fr_study_json(s);
  if (!json || !fr_write(json_path, json, strlen(json))) abort();
  frStudy *back = NULL;
  if (fr_study_from_json(json_path, &back, &err) != FR_OK) {
    fprintf(stderr, "study.json not read back: %s\n", err.msg);
    abort();
  }
  check_same(s, back);
  char *again = fr_study_json(back);
  if (!again || strcmp(again, json)) abort();
  free(again);
  free(json);
  fr_study_free(back);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!fr_setup()) return 0;
  char path[1200], json_path[1200];
  snprintf(path, sizeof path, "%s/a/b/study.yaml", root);
  snprintf(json_path, sizeof json_path, "%s/a/b/study.json", root);
  if (!fr_write(path, data, size)) return 0;
  frError err;
  fr_error_clear(&err);
  frStudy *s = NULL;
  frStatus st = fr_study_load(path, 0, &s, &err);
  if (getenv("FUZZ_STUDY_VERBOSE")) /* what each input gave, for a look at the corpus */
    fprintf(stderr, "%s\n", st == FR_OK ? "study read" : err.msg);
  check_error(st, &err);
  if (st == FR_OK) {
    if (s->ncase == 0 || !s->cases) abort();
    for (size_t i = 0; i < s->ncase; i++)
      if (s->cases[i].nset > 0 && !s->cases[i].set) abort();
    check_round_trip(s, json_path);
    fr_study_free(s);
  }
  /* the same bytes as a sweep folder's study.json */
  if (!fr_write(json_path, data, size)) return 0;
  frStudy *j = NULL;
  st = fr_study_from_json(json_path, &j, &err);
  check_error(st, &err);
  if (st == FR_OK) check_round_trip(j, json_path); /* what it read writes and reads back */
  fr_study_free(j);
  return 0;
}
