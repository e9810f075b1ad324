/* Fuzz target of the OpenCRG road (road type "crg"): the bytes are written as fuzz.crg and
 * read twice: by the CRG reader alone, and by the road loader through a road list naming it
 * (tracks at +-0.75 m). A failure must be an input error (or out of memory): the loader's at
 * the road file's 'road.0.file' key naming fuzz.crg. A grid that reads must write and read back
 * bit for bit as binary doubles (KDBI) and within 13 digits as text doubles (LDFI); a road
 * that loads must be finite everywhere and equal to the grid's bilinear height on each track
 * at the cross sections. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/road.h"
#include "road_crg.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[64], fz_crg[128], fz_yaml[128], fz_back[128];
static const double fz_x0 = -5.0, fz_x1 = 50.0, fz_half_track = 0.75;

static void fz_cleanup(void) {
  remove(fz_yaml);
  rmdir(fz_dir);
}

/* The temporary folder with road.yaml naming fuzz.crg, made once. */
static void fz_setup(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_crg_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  snprintf(fz_crg, sizeof fz_crg, "%s/fuzz.crg", fz_dir);
  snprintf(fz_back, sizeof fz_back, "%s/back.crg", fz_dir);
  snprintf(fz_yaml, sizeof fz_yaml, "%s/road.yaml", fz_dir);
  FILE *f = fopen(fz_yaml, "w");
  if (!f) abort();
  fprintf(f, "road:\n  - type: crg\n    file: fuzz.crg\n    x0: 0\n");
  fclose(f);
  atexit(fz_cleanup);
}

static void fail(const char *what, double got, double want) {
  fprintf(stderr, "%s: %.17g, expected %.17g\n", what, got, want);
  abort();
}

static void check_load_error(frStatus s, const frError *err) {
  size_t n = strlen(fz_yaml);
  if (s == FR_ERR_NOMEM) return;
  if (s == FR_ERR_INPUT && !strncmp(err->msg, fz_yaml, n) && err->msg[n] == ':' &&
      strstr(err->msg, "road.0.file: ") && strstr(err->msg, "fuzz.crg"))
    return;
  fprintf(stderr, "bad error (%s): %s\n", fr_status_str(s), err->msg);
  abort();
}

/* g written in format fmt and read back: the same grid (z to rel; u and v exactly). */
static void check_rewrite(const frCrgGrid *g, frCrgFormat fmt, double rel) {
  frCrgGrid h;
  frError err;
  if (fr_crg_write(fz_back, g, fmt, "fuzz", &err) != FR_OK) abort();
  frStatus s = fr_crg_read(fz_back, &h, &err);
  remove(fz_back);
  if (s == FR_ERR_NOMEM) return;
  if (s != FR_OK) {
    fprintf(stderr, "written %s does not read: %s\n", fr_crg_format_name(fmt), err.msg);
    abort();
  }
  if (h.nu != g->nu || h.nv != g->nv) fail("rewritten size", (double)h.nu, (double)g->nu);
  if (h.u0 != g->u0 || h.du != g->du) fail("rewritten u", h.du, g->du);
  for (size_t j = 0; j < g->nv; j++)
    if (h.v[j] != g->v[j]) fail("rewritten v", h.v[j], g->v[j]);
  for (size_t i = 0; i < g->nu * g->nv; i++)
    if (!(fabs(h.z[i] - g->z[i]) <= rel * fabs(g->z[i]))) fail("rewritten z", h.z[i], g->z[i]);
  fr_crg_free(&h);
}

/* The loaded road: finite, and on each track at the cross sections (its break points, x0 = 0)
 * the grid's own bilinear height there. */
static void check_road(const frRoad *road, const frCrgGrid *g) {
  for (int k = 0; k < 2; k++) {
    double v = k == 0 ? fz_half_track : -fz_half_track;
    for (int i = 0; i <= 200; i++) {
      double x = fz_x0 + (fz_x1 - fz_x0) * i / 200.0, z = fr_road_height(road, k, x);
      if (!isfinite(z)) fail("road height not finite", z, 0.0);
    }
    double lo = fmax(0.0, ceil((fz_x0 + 1e-6) / g->du)), hi = floor((fz_x1 - 1e-6) / g->du);
    hi = fmin(hi, (double)(g->nu - 1));
    double step = fmax(1.0, floor((hi - lo) / 200.0));
    for (double r = lo; r <= hi; r += step) {
      double x = r * g->du, z = fr_road_height(road, k, x), want = fr_crg_eval(g, g->u0 + x, v);
      if (z != want) fail("road height at a cross section", z, want);
    }
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_setup();
  frCrgGrid g;
  frError err;
  fr_error_clear(&err);
  frStatus gs = fr_crg_read_buffer("fuzz.crg", (const char *)data, size, &g, &err);
  if (gs != FR_OK && gs != FR_ERR_INPUT && gs != FR_ERR_NOMEM) abort();
  if (gs == FR_OK && g.nu * g.nv <= 100000) {
    check_rewrite(&g, FR_CRG_KDBI, 0.0);
    check_rewrite(&g, FR_CRG_LDFI, 1e-12);
  }
  FILE *f = fopen(fz_crg, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  frRoad *road = NULL;
  fr_error_clear(&err);
  frStatus s = fr_road_load_file(fz_yaml, fz_half_track, fz_x0, fz_x1, &road, &err);
  if (s == FR_OK) {
    if (gs != FR_OK) fail("the road loads, the grid alone does not", 0, 0);
    check_road(road, &g);
  } else {
    check_load_error(s, &err);
  }
  fr_road_free(road);
  if (gs == FR_OK) fr_crg_free(&g);
  remove(fz_crg);
  return 0;
}
