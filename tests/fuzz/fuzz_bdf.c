/* Fuzz target of the NASTRAN bulk-data reader: parses the bytes as a deck (INCLUDE relative to
 * a scratch folder holding a bulk-data file, a case control file and a file that includes
 * itself) and, when it reads and is small (FZ_MAX_GRID grids), assembles the FE model, whose K
 * and M must be finite and symmetric with non-negative diagonals. Every failure must be an
 * input error naming the deck ("fuzz.bdf:") or an included file, or an allocation failure;
 * nothing may crash or leak. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The FE assembly is dense: 100 grids, 600 DOF, 3 MB for K and M. */
#define FZ_MAX_GRID 100

static char fz_dir[64];

static void fz_cleanup(void) {
  static const char *const names[] = {"inc.bdf", "ctl.inc", "self.inc"};
  char path[128];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    snprintf(path, sizeof path, "%s/%s", fz_dir, names[i]);
    unlink(path);
  }
  rmdir(fz_dir);
}

static void fz_write(const char *name, const char *text) {
  char path[128];
  snprintf(path, sizeof path, "%s/%s", fz_dir, name);
  FILE *f = fopen(path, "w");
  if (!f || fputs(text, f) < 0 || fclose(f)) abort();
}

/* The scratch folder of the INCLUDE targets, made once per process. */
static const char *fz_include_dir(void) {
  if (fz_dir[0]) return fz_dir;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_bdf_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  atexit(fz_cleanup);
  fz_write("inc.bdf", "GRID,901,,0.,0.,1.\nGRID,902,,1.,0.,1.\nCONM2,901,901,,1.\n"
                      "CELAS2,902,1.E3,901,3,902,3\nRBAR,903,901,902,123456\n");
  fz_write("ctl.inc", "SUBCASE 1\n  SPC = 1\n  METHOD = 1\n");
  fz_write("self.inc", "INCLUDE 'self.inc'\n");
  return fz_dir;
}

static void check(fbStatus s, const fbError *err) {
  if (s == FB_OK || s == FB_ERR_NOMEM) return;
  int input = s == FB_ERR_INPUT || s == FB_ERR_IO; /* a missing INCLUDE is an IO error */
  if (input && (!strncmp(err->msg, "fuzz.bdf:", 9) || !strncmp(err->msg, fz_dir, strlen(fz_dir)) ||
                strstr(err->msg, "INCLUDE")))
    return;
  if (s == FB_ERR_INPUT && (strstr(err->msg, "stiffness scaling") || strstr(err->msg, "no GRID") ||
                            strstr(err->msg, "no free DOF") || strstr(err->msg, "component")))
    return;
  fprintf(stderr, "bad error (%s): %s\n", fb_status_str(s), err->msg);
  abort();
}

/* K and M of an assembled model: finite, symmetric, diagonals >= 0 (both are sums of positive
 * semi-definite element matrices), mass properties finite. */
static void check_model(const fbFeModel *m) {
  size_t n = m->n;
  double kmax = 0, mmax = 0;
  for (size_t i = 0; i < n * n; i++) {
    if (!isfinite(m->K[i]) || !isfinite(m->M[i])) {
      fprintf(stderr, "non-finite K or M at %zu: %g %g\n", i, m->K[i], m->M[i]);
      abort();
    }
    kmax = fmax(kmax, fabs(m->K[i])), mmax = fmax(mmax, fabs(m->M[i]));
  }
  for (size_t i = 0; i < n; i++) {
    if (m->K[i * n + i] < -1e-9 * kmax || m->M[i * n + i] < -1e-9 * mmax) {
      fprintf(stderr, "negative diagonal %zu: K %g M %g\n", i, m->K[i * n + i], m->M[i * n + i]);
      abort();
    }
    for (size_t j = 0; j < i; j++)
      if (fabs(m->K[i * n + j] - m->K[j * n + i]) > 1e-9 * kmax ||
          fabs(m->M[i * n + j] - m->M[j * n + i]) > 1e-9 * mmax) {
        fprintf(stderr, "asymmetric K or M at %zu,%zu\n", i, j);
        abort();
      }
  }
  if (!isfinite(m->mass.mass) || !isfinite(m->mass.cg[0] + m->mass.cg[1] + m->mass.cg[2])) {
    fprintf(stderr, "non-finite mass properties\n");
    abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20) || memchr(data, 0, size)) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus s = fb_bdf_read_string(text, "fuzz.bdf", fz_include_dir(), &d, &err);
  check(s, &err);
  if (s == FB_OK && d->ngrid <= FZ_MAX_GRID) {
    fbFeModel *fe = NULL;
    fbStatus sf = fb_fe_build(d, NULL, &fe, &err);
    check(sf, &err);
    if (sf == FB_OK) check_model(fe);
    fb_fe_free(fe);
  }
  fb_bdf_free(d);
  free(text);
  return 0;
}
