/* The modes of deck bodies and their variants cached on disk: a variant's checksum (the deck's,
 * its group scalings and every option of the modal solve, the solver included), the cache folder,
 * and the .fbm file of the variant's modes there (its source_checksum the variant's checksum), read
 * back only when it is whole and matches. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexbody/bdf.h"
#include "flexride/output.h"
#include "sim_internal.h"

/* 4: the modes carry their descriptions, made on the full model (a file without them would
   name its modes "elastic") */
#define FR_BODY_CACHE_VERSION "flexride body variant modes 4"

static uint64_t fr_hash(uint64_t h, const void *p, size_t n) { return fb_fnv1a(h, p, n); }

/* The scalings of one kind in group-name order (the order of the keys does not matter). */
static uint64_t fr_hash_scales(uint64_t h, const frScnScale *sc, size_t n) {
  int used[FR_SCN_BODY_SCALES] = {0};
  h = fr_hash(h, &n, sizeof n);
  for (size_t k = 0; k < n; k++) {
    size_t best = n;
    for (size_t i = 0; i < n; i++)
      if (!used[i] && (best == n || strcmp(sc[i].group, sc[best].group) < 0)) best = i;
    used[best] = 1;
    h = fr_hash(h, sc[best].group, strlen(sc[best].group) + 1);
    h = fr_hash(h, &sc[best].factor, sizeof sc[best].factor);
  }
  return h;
}

uint64_t fr_body_variant_checksum(const frScnBody *sb, uint64_t deck, const fbFeOptions *fo,
                                  const fbModesOptions *mo, long sparse_above, const int *mounts,
                                  int nmount, int nblock, const int *ids, size_t nid) {
  uint64_t h = fr_hash(FB_FNV1A_INIT, FR_BODY_CACHE_VERSION, sizeof FR_BODY_CACHE_VERSION);
  h = fr_hash(h, &deck, sizeof deck);
  h = fr_hash_scales(h, sb->scale_E, sb->nscale_E);
  h = fr_hash_scales(h, sb->scale_section, sb->nscale_section);
  int fopt[3] = {fo->spc_set, fo->ignore_ps, fo->coupmass};
  h = fr_hash(h, fopt, sizeof fopt);
  h = fr_hash(h, &mo->nmodes, sizeof mo->nmodes);
  h = fr_hash(h, &mo->free_free, sizeof mo->free_free);
  h = fr_hash(h, &mo->rigid_tol_hz, sizeof mo->rigid_tol_hz);
  h = fr_hash(h, &mo->shift_hz, sizeof mo->shift_hz);
  /* the eigen solver (dense and sparse agree to 1e-9 only), auto's choice by the DOF count */
  long solver[2] = {(long)mo->solver, mo->solver == FB_SOLVER_AUTO ? sparse_above : 0};
  h = fr_hash(h, solver, sizeof solver);
  int res[2] = {sb->residual, nblock};
  h = fr_hash(h, res, sizeof res);
  if (sb->residual) h = fr_hash(h, mounts, (size_t)nmount * sizeof *mounts);
  /* the nodes the file holds shapes at: another vehicle file on the deck, another file */
  h = fr_hash(h, &nid, sizeof nid);
  h = fr_hash(h, ids, nid * sizeof *ids);
  /* LAPACK through OpenBLAS sums in an order set by its thread count */
  const char *thr = getenv("OPENBLAS_NUM_THREADS");
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  h = fr_hash(h, thr ? thr : "", thr ? strlen(thr) + 1 : 1);
  h = fr_hash(h, &ncpu, sizeof ncpu);
  /* and on the BLAS kernel and libm variant of this machine: another CPU gives other bits */
  char plat[512];
  fb_numeric_platform(plat, sizeof plat);
  return fr_hash(h, plat, strlen(plat) + 1);
}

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
