/* Fuzz target of the study file reader (flexride sweep): writes the bytes as a study file two
 * folders below a scratch folder that links the bundled scenarios/ and vehicles/ (so a study
 * naming ../../scenarios/bump_bar_40kph.yaml loads it, its factors checked against the
 * scenario and the vehicle), and reads it. A failure must be an input error that names a file
 * under the scratch folder with its mark (or out of memory); a study read must have cases,
 * each with its overrides, and its study.json must read back (fr_study_from_json, the merge's
 * reader) to the same names, factors and cases, and write the same bytes again. The bytes are
 * also read as a study.json: a failure must be an input error naming it, a study read must
 * write and read back the same. Every study read, either way, must name no file outside its
 * sweep folder: each factor and case name a plain file name (no '/', not "." or "..", no
 * leading '.' or '-', at most 63 characters), no two alike ignoring case, and every path the
 * sweep plans from them (a case's folder and temporary folder, a factor's figures) inside the
 * folder when resolved; a study file's design at most FR_STUDY_CASES_DEFAULT cases. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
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

/* path with "." and ".." resolved as the kernel would without links, into out. */
static void fr_resolve(const char *path, char *out, size_t size) {
  size_t n = 0;
  out[0] = '\0';
  for (const char *p = path; *p;) {
    while (*p == '/')
      p++;
    size_t l = strcspn(p, "/");
    if (l == 0) break;
    if (l == 2 && !strncmp(p, "..", 2)) {
      while (n > 0 && out[n - 1] != '/')
        n--;
      if (n > 0) n--;
    } else if (!(l == 1 && p[0] == '.') && n + l + 2 < size) {
      out[n++] = '/';
      memcpy(out + n, p, l);
      n += l;
    }
    out[n] = '\0';
    p += l;
  }
}

/* A path the sweep plans must lie strictly inside dir (both resolved). */
static void check_inside(const char *dir, const char *path) {
  char d[1400], q[9000];
  fr_resolve(dir, d, sizeof d);
  fr_resolve(path, q, sizeof q);
  size_t l = strlen(d);
  if (strncmp(q, d, l) || q[l] != '/' || !q[l + 1]) {
    fprintf(stderr, "planned path %s outside %s\n", path, dir);
    abort();
  }
}

/* A name the study gives a file: a plain file name, checked here on its own terms. */
static void check_name(const char *what, const char *name) {
  size_t l = strlen(name);
  if (l == 0 || l > 63 || strchr(name, '/') || name[0] == '.' || name[0] == '-' ||
      strchr(name, '\\')) {
    fprintf(stderr, "%s name '%s' is no plain file name\n", what, name);
    abort();
  }
}

static int fr_name_cmp(const void *a, const void *b) {
  return strcasecmp(*(const char *const *)a, *(const char *const *)b);
}

/* No two of the n names alike, ignoring case (one file on a case-blind file system). */
static void check_twins(const char *what, const char **names, size_t n) {
  qsort(names, n, sizeof *names, fr_name_cmp);
  for (size_t i = 1; i < n; i++)
    if (!strcasecmp(names[i - 1], names[i])) {
      fprintf(stderr, "two %s names '%s' and '%s'\n", what, names[i - 1], names[i]);
      abort();
    }
}

/* Every file the sweep of s into root/out would make, from its names, inside root/out. */
static void check_paths(const frStudy *s) {
  char dir[1100], cases[1200], p[9000];
  snprintf(dir, sizeof dir, "%s/out", root);
  snprintf(cases, sizeof cases, "%s/cases", dir);
  const char **names = malloc((s->ncase + s->nfactor + 1) * sizeof *names);
  if (!names) return;
  for (size_t f = 0; f < s->nfactor; f++) {
    check_name("factor", s->factor[f].name);
    names[f] = s->factor[f].name;
    if (fr_path_join_name(p, sizeof p, dir, "effect_", names[f], ".png", NULL) != FR_OK) abort();
    check_inside(dir, p);
    if (fr_path_join_name(p, sizeof p, dir, ".effect_", names[f], ".csv", NULL) != FR_OK) abort();
    check_inside(dir, p);
  }
  check_twins("factor", names, s->nfactor);
  for (size_t i = 0; i < s->ncase; i++) {
    check_name("case", s->cases[i].name);
    names[i] = s->cases[i].name;
    if (fr_study_case_path(s, i, dir, "", p, sizeof p, NULL) != FR_OK) abort();
    check_inside(cases, p);
    if (fr_path_join_name(p, sizeof p, cases, ".", names[i], ".tmp.1", NULL) != FR_OK) abort();
    check_inside(cases, p);
  }
  check_twins("case", names, s->ncase);
  free(names);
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
    if (s->ncase == 0 || !s->cases || s->ncase > FR_STUDY_CASES_DEFAULT) abort();
    check_paths(s);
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
  if (st == FR_OK) check_paths(j);
  if (st == FR_OK) check_round_trip(j, json_path); /* what it read writes and reads back */
  fr_study_free(j);
  return 0;
}
