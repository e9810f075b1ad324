/* Fuzz target of the modal-file (.fbm) reader: the bytes are written to a file and read.
 * Every failure must be an input error naming the file and its line ("fuzz.fbm:N:") or an
 * allocation failure; a modal file that reads must write and read back bit for bit; no size
 * declared in the header may allocate more than the file can hold; nothing may crash or leak. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/modal.h"
#include "flexbody/modes.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#include "fuzz_flexbody.h"

static void same(const void *a, const void *b, size_t n) {
  if (n && memcmp(a, b, n)) {
    fprintf(stderr, "modal file round trip differs\n");
    abort();
  }
}

/* What was read is at most what the file holds: 16 bytes per shape line, 8 per node. */
static void check_size(const fbModal *m, size_t size) {
  size_t nt = m->nrigid + m->nmode;
  if (m->nnode > size / 8 || (m->nnode && nt > size / 16 / m->nnode)) {
    fprintf(stderr, "%zu modes x %zu nodes read from %zu bytes\n", nt, m->nnode, size);
    abort();
  }
}

/* A modal file that reads writes and reads back the same. */
static void round_trip(const fbModal *m, const char *again) {
  fbError err;
  fbModal *r = NULL;
  char d[64];
  for (size_t j = 0; j < m->nrigid + m->nmode; j++)
    fb_modal_describe(m, j, d, sizeof d);
  if (fb_modal_file_write(again, m, &err) != FB_OK) abort();
  if (fb_modal_file_load(again, &r, &err) != FB_OK) {
    fprintf(stderr, "written modal file does not read: %s\n", err.msg);
    abort();
  }
  size_t nt = m->nrigid + m->nmode;
  if (r->nrigid != m->nrigid || r->nmode != m->nmode || r->nnode != m->nnode ||
      r->nresidual != m->nresidual || r->checksum != m->checksum || strcmp(r->method, m->method))
    abort();
  same(r->freq_hz, m->freq_hz, nt * sizeof *m->freq_hz);
  same(r->zeta, m->zeta, nt * sizeof *m->zeta);
  same(r->node_id, m->node_id, m->nnode * sizeof *m->node_id);
  same(r->xyz, m->xyz, 3 * m->nnode * sizeof *m->xyz);
  same(r->phi, m->phi, 6 * m->nnode * nt * sizeof *m->phi);
  fb_modal_free(r);
  remove(again);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20)) return 0;
  char fbm[128], again[128];
  fz_path(fbm, sizeof fbm, "fbm", "fuzz.fbm");
  fz_path(again, sizeof again, "fbm", "again.fbm");
  FILE *f = fopen(fbm, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  fbError err;
  fbModal *m = NULL;
  fbStatus s = fb_modal_file_load(fbm, &m, &err);
  check(s, &err, fbm);
  if (s == FB_OK) {
    check_size(m, size);
    if (m->nnode * (m->nrigid + m->nmode) <= 100000) round_trip(m, again);
  }
  fb_modal_free(m);
  remove(fbm);
  return 0;
}
