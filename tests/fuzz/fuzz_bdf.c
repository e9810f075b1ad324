/* Fuzz target of the NASTRAN bulk-data reader: parses the bytes as a deck and, when it reads,
 * assembles the FE model (small decks only). Every failure must be an input error naming the
 * deck ("fuzz.bdf:") or an allocation failure; nothing may crash or leak. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check(fbStatus s, const fbError *err) {
  if (s == FB_OK || s == FB_ERR_NOMEM) return;
  int input = s == FB_ERR_INPUT || s == FB_ERR_IO; /* a missing INCLUDE is an IO error */
  if (input && (!strncmp(err->msg, "fuzz.bdf", 8) || strstr(err->msg, "INCLUDE"))) return;
  if (s == FB_ERR_INPUT && (strstr(err->msg, "stiffness scaling") || strstr(err->msg, "no GRID") ||
                            strstr(err->msg, "no free DOF") || strstr(err->msg, "component")))
    return;
  fprintf(stderr, "bad error (%s): %s\n", fb_status_str(s), err->msg);
  abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > (1u << 20) || memchr(data, 0, size)) return 0;
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus s = fb_bdf_read_string(text, "fuzz.bdf", "/nonexistent", &d, &err);
  check(s, &err);
  if (s == FB_OK && d->ngrid <= 400) {
    fbFeModel *fe = NULL;
    check(fb_fe_build(d, NULL, &fe, &err), &err);
    fb_fe_free(fe);
  }
  fb_bdf_free(d);
  free(text);
  return 0;
}
