/* The checksum of a deck body's variant: the deck's, its group scalings and every option of
 * the modal solve (the solver included), the nodes kept and the numeric platform; the key of
 * the host's modes cache (frHostOps modes_load / modes_store) and the variant's summary.json
 * checksum. */
#include <string.h>
#include <unistd.h>

#include "flexbody/bdf.h"
#include "sim_internal.h"

extern int openblas_get_num_threads(void); /* OpenBLAS: the threads LAPACK runs on */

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
  /* LAPACK through OpenBLAS sums in an order set by its thread count (and the CPUs') */
  long thr[2] = {(long)openblas_get_num_threads(), sysconf(_SC_NPROCESSORS_ONLN)};
  h = fr_hash(h, thr, sizeof thr);
  /* and on the BLAS kernel and libm variant of this machine: another CPU gives other bits */
  char plat[512];
  fb_numeric_platform(plat, sizeof plat);
  return fr_hash(h, plat, strlen(plat) + 1);
}
