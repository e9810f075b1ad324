/* Shared by the flexbody reader fuzz targets (fuzz_fbm, fuzz_punch): a scratch folder made
 * once per process for the files a target writes, and the error oracle (an input error must
 * name the file it read, "path:", or be an allocation failure). */
#ifndef FLEXRIDE_FUZZ_FLEXBODY_H
#define FLEXRIDE_FUZZ_FLEXBODY_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/fb_base.h"

static char fz_dir[64];

static void fz_cleanup(void) { rmdir(fz_dir); }

/* buf = "<scratch folder>/name"; the folder /tmp/flexride_fuzz_<tag>_XXXXXX is made on the
 * first call and removed at exit. */
static const char *fz_path(char *buf, size_t n, const char *tag, const char *name) {
  if (!fz_dir[0]) {
    snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_%s_XXXXXX", tag);
    if (!mkdtemp(fz_dir)) abort();
    atexit(fz_cleanup);
  }
  snprintf(buf, n, "%s/%s", fz_dir, name);
  return buf;
}

static void check(fbStatus s, const fbError *err, const char *path) {
  if (s == FB_OK || s == FB_ERR_NOMEM) return;
  size_t n = strlen(path);
  if (s == FB_ERR_INPUT && !strncmp(err->msg, path, n) && err->msg[n] == ':') return;
  fprintf(stderr, "bad error (%s): %s\n", fb_status_str(s), err->msg);
  abort();
}

#endif
