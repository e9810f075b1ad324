/* The command line's modes cache on disk (flexride_app; frHostOps modes_load / modes_store of
 * fr_app_host): the cache folder, and the .fbm file of a variant's modes there (its
 * source_checksum the variant's checksum, sim_body_variant.c), read back only when it is
 * whole and matches. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/bdf.h"
#include "flexride/output.h"
#include "sim_internal.h"

/* $FLEXRIDE_CACHE, else $XDG_CACHE_HOME/flexride, else ~/.cache/flexride; 0 if none. */
static int fr_body_cache_dir(char *buf, size_t size) {
  const char *e = getenv("FLEXRIDE_CACHE"), *x = getenv("XDG_CACHE_HOME"), *h = getenv("HOME");
  int n;
  if (e && *e)
    n = snprintf(buf, size, "%s", e);
  else if (x && *x)
    n = snprintf(buf, size, "%s/flexride", x);
  else if (h && *h)
    n = snprintf(buf, size, "%s/.cache/flexride", h);
  else
    return 0;
  return n > 0 && (size_t)n < size;
}

static int fr_body_cache_path(uint64_t variant, char *buf, size_t size) {
  char dir[3072];
  if (!fr_body_cache_dir(dir, sizeof dir)) return 0;
  int n = snprintf(buf, size, "%s/%016llx.fbm", dir, (unsigned long long)variant);
  return n > 0 && (size_t)n < size;
}

/* The cached modes are the variant's: its checksum (the file's source_checksum), the mode counts,
 * the rigid modes and the nodes the case needs. */
static int fr_body_cache_matches(const fbModal *m, uint64_t variant, size_t nmodes, int residual,
                                 const int *ids, size_t nid) {
  if (m->checksum != variant || m->nrigid != 6 || m->nmode < nmodes ||
      m->nmode - m->nresidual != nmodes || (m->nresidual > 0) != (residual != 0))
    return 0;
  for (size_t i = 0; i < nid; i++)
    if (fb_modal_node_index(m, ids[i]) < 0) return 0;
  return 1;
}

fbModal *fr_body_cache_load(uint64_t variant, uint64_t deck, size_t nmodes, int residual,
                            const int *ids, size_t nid) {
  char path[4096];
  if (!fr_body_cache_path(variant, path, sizeof path) || access(path, R_OK) != 0) return NULL;
  fbModal *m = NULL;
  fbError e;
  fb_error_clear(&e);
  if (fb_modal_file_load(path, &m, &e) != FB_OK) {
    fr_log(FR_LOG_WARNING, "body variant cache: %s ignored (%s)", path, e.msg);
    return NULL;
  }
  if (!fr_body_cache_matches(m, variant, nmodes, residual, ids, nid)) {
    fr_log(FR_LOG_WARNING, "body variant cache: %s ignored (not the variant's modes)", path);
    fb_modal_free(m);
    return NULL;
  }
  m->checksum = deck;
  fr_log(FR_LOG_INFO, "body variant %016llx: modes read from the cache %s",
         (unsigned long long)variant, path);
  return m;
}

/* Written under a name of this process, then renamed: readers see the whole file or none,
 * and processes writing the same variant at once each rename a whole file. */
void fr_body_cache_store(uint64_t variant, fbModal *m) {
  char dir[3072], path[4096], tmp[4200];
  frError ferr;
  if (!fr_body_cache_dir(dir, sizeof dir) || !fr_body_cache_path(variant, path, sizeof path))
    return;
  if (fr_mkdir_p(dir, &ferr) != FR_OK) {
    fr_log(FR_LOG_WARNING, "body variant cache: %s", ferr.msg);
    return;
  }
  snprintf(tmp, sizeof tmp, "%s/.%016llx.%ld.fbm", dir, (unsigned long long)variant,
           (long)getpid());
  fbError e;
  fb_error_clear(&e);
  uint64_t deck = m->checksum; /* the file's source_checksum: the variant's */
  m->checksum = variant;
  fbStatus fs = fb_modal_file_write(tmp, m, &e);
  m->checksum = deck;
  if (fs != FB_OK) {
    fr_log(FR_LOG_WARNING, "body variant cache: %s", e.msg);
    return;
  }
  if (rename(tmp, path) != 0) {
    fr_log(FR_LOG_WARNING, "body variant cache: %s: cannot rename: %s", path, strerror(errno));
    remove(tmp);
    return;
  }
  fr_log(FR_LOG_INFO, "body variant %016llx: modes solved, written to the cache %s",
         (unsigned long long)variant, path);
}
