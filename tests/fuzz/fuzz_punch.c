/* Fuzz target of the NASTRAN punch reader (SOL 103 eigenvalues and eigenvectors): the bytes
 * are written to a file and read. Every failure must be an input error naming the file and
 * its line ("fuzz.pch:N:") or an allocation failure; punched modes that read must write as a
 * punch and read back with the same modes, grids and (to the 11 digits punched) values;
 * nothing may crash or leak. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/modal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#include "fuzz_flexbody.h"

static int close_to(double a, double b, double tol) {
  return fabs(a - b) <= tol * fmax(fabs(a), fabs(b)) + 1e-290;
}

/* Values the punch format writes back within its digits (no overflow near DBL_MAX). */
static int writable(const fbModal *m) {
  size_t nt = m->nrigid + m->nmode;
  for (size_t j = 0; j < nt; j++)
    if (!(m->freq_hz[j] < 1e150)) return 0;
  for (size_t i = 0; i < 6 * m->nnode * nt; i++)
    if (!(fabs(m->phi[i]) < 1e300)) return 0;
  return 1;
}

/* Modes that read write as a punch and read back the same. */
static void round_trip(const fbModal *m, const char *again) {
  fbError err;
  fbModal *r = NULL;
  if (fb_punch_write(again, m, &err) != FB_OK) abort();
  if (fb_punch_load(again, 0.5, &r, &err) != FB_OK) {
    fprintf(stderr, "written punch does not read: %s\n", err.msg);
    abort();
  }
  size_t nt = m->nrigid + m->nmode;
  if (r->nrigid + r->nmode != nt || r->nnode != m->nnode ||
      memcmp(r->node_id, m->node_id, m->nnode * sizeof *m->node_id))
    abort();
  for (size_t j = 0; j < nt; j++)
    if (!close_to(r->freq_hz[j], m->freq_hz[j], 1e-9) && fabs(m->freq_hz[j] - 0.5) > 1e-6) {
      fprintf(stderr, "mode %zu: %.17g Hz read back as %.17g Hz\n", j + 1, m->freq_hz[j],
              r->freq_hz[j]);
      abort();
    }
  for (size_t i = 0; i < 6 * m->nnode * nt; i++)
    if (!close_to(r->phi[i], m->phi[i], 1e-9)) {
      fprintf(stderr, "shape value %.17g read back as %.17g\n", m->phi[i], r->phi[i]);
      abort();
    }
  fb_modal_free(r);
  remove(again);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20)) return 0;
  char pch[128], again[128];
  fz_path(pch, sizeof pch, "punch", "fuzz.pch");
  fz_path(again, sizeof again, "punch", "again.pch");
  FILE *f = fopen(pch, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  fbError err;
  fbModal *m = NULL;
  fbStatus s = fb_punch_load(pch, 0.5, &m, &err);
  check(s, &err, pch);
  if (s == FB_OK && m->nnode * (m->nrigid + m->nmode) <= 100000 && writable(m))
    round_trip(m, again);
  fb_modal_free(m);
  remove(pch);
  return 0;
}
