/* Fuzz target of the measured road profile (road type "measured"): the bytes are written as
 * fuzz.csv and read by the road loader through a scenario road list naming it. A failure
 * must be an input error at the road file's 'file' key naming the CSV (or out of memory); a
 * road that loads must be finite everywhere, zero before the profile, and pass through each
 * measured point of each track exactly (each column in the unit its header names: m, cm, mm). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/output.h"
#include "flexride/vehicle.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[64], fz_csv[128], fz_yaml[128];
static const double fz_x0 = -5.0, fz_x1 = 200.0, fz_half_track = 0.75;

static void fz_cleanup(void) {
  remove(fz_yaml);
  rmdir(fz_dir);
}

/* The temporary folder with road.yaml naming fuzz.csv, made once. */
static void fz_setup(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_road_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  snprintf(fz_csv, sizeof fz_csv, "%s/fuzz.csv", fz_dir);
  snprintf(fz_yaml, sizeof fz_yaml, "%s/road.yaml", fz_dir);
  FILE *f = fopen(fz_yaml, "w");
  if (!f) abort();
  fprintf(f, "road:\n  - type: measured\n    file: fuzz.csv\n");
  fclose(f);
  atexit(fz_cleanup);
}

static void check_error(frStatus s, const frError *err) {
  size_t n = strlen(fz_yaml);
  if (s == FR_ERR_NOMEM) return;
  if (s == FR_ERR_INPUT && !strncmp(err->msg, fz_yaml, n) && err->msg[n] == ':' &&
      strstr(err->msg, "file: ") && strstr(err->msg, "fuzz.csv"))
    return;
  fprintf(stderr, "bad error (%s): %s\n", fr_status_str(s), err->msg);
  abort();
}

static void fail(const char *what, double x, double got, double want) {
  fprintf(stderr, "road %s at x = %.17g: %.17g, expected %.17g\n", what, x, got, want);
  abort();
}

/* Metres per unit of column c, as its "[unit]" says (the loader refused any other unit). */
static double fz_scale(const frTable *t, int c) {
  char u[64];
  fr_table_unit(t, (size_t)c, u, sizeof u);
  return !strcmp(u, "cm") ? 0.01 : !strcmp(u, "mm") ? 0.001 : 1.0;
}

/* The loaded road against the profile read back from the CSV (columns x, left, right). */
static void check_road(const frRoad *road) {
  frTable t;
  frError err;
  if (fr_csv_load(fz_csv, &t, &err) != FR_OK) abort();
  int cx = fr_table_column(&t, "x"),
      cs[2] = {fr_table_column(&t, "left"), fr_table_column(&t, "right")};
  if (cx < 0 || cs[0] < 0 || cs[1] < 0 || t.nrow < 2) abort();
  const double *d = t.data;
  size_t nc = t.ncol, n = t.nrow;
  double sx = fz_scale(&t, cx);
  for (int k = 0; k < 2; k++) {
    double sz = fz_scale(&t, cs[k]);
    for (int i = 0; i <= 100; i++) {
      double x = fz_x0 + (fz_x1 - fz_x0) * i / 100.0, z = fr_road_height(road, k, x);
      if (!isfinite(z)) fail("height not finite", x, z, 0);
      if (x < sx * d[cx] && z != 0.0) fail("height before the profile", x, z, 0);
    }
    for (size_t i = 1; i + 1 < n; i++) {
      double x = sx * d[i * nc + cx], want = sz * d[i * nc + cs[k]];
      int apart = x - sx * d[(i - 1) * nc + cx] >= 1e-6 && sx * d[(i + 1) * nc + cx] - x >= 1e-6;
      if (apart && x > fz_x0 + 1e-6 && x < fz_x1 - 1e-6 && fr_road_height(road, k, x) != want)
        fail(k ? "right track" : "left track", x, fr_road_height(road, k, x), want);
    }
  }
  fr_table_free(&t);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_setup();
  FILE *f = fopen(fz_csv, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  frRoad *road = NULL;
  frError err;
  fr_error_clear(&err);
  frStatus s = fr_road_load_file(fz_yaml, fz_half_track, fz_x0, fz_x1, &road, &err);
  if (s == FR_OK)
    check_road(road);
  else
    check_error(s, &err);
  fr_road_free(road);
  remove(fz_csv);
  return 0;
}
