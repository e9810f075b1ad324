/* What the library leaves to its host program: threads, a cache of body modes across runs,
 * a plot renderer (frHostOps). The library itself starts no thread, runs no program and keeps
 * no file of its own between runs; a host that wants them installs them in a case
 * (flexride/run.h fr_case_load_with); flexride_app's fr_app_host() is the command line's. */
#ifndef FLEXRIDE_HOST_H
#define FLEXRIDE_HOST_H

#include <stddef.h>
#include <stdint.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Every member may be NULL (the host does without it); user goes to each call. */
struct fbModal;
struct frPlot;
typedef struct frHostOps {
  /* a thread running fn(arg): 0 and its handle in *th, else nonzero (none started); join
     waits for it. NULL: the library does the work in the calling thread, or not at all where
     it needs one (fr_run_stream_channels) */
  int (*thread_start)(void **th, void *(*fn)(void *), void *arg, void *user);
  void (*thread_join)(void *th, void *user);
  /* a cache of deck bodies' modes across runs, keyed by the checksum of the body's variant
     (deck, scalings, solver options, nodes kept): load gives a new modal model (the caller
     frees it) or NULL where none is held or it is not the variant's (deck: the deck's
     checksum, nmodes, residual and ids[nid] as asked); store keeps a copy of m. NULL: the
     modes are solved for every case */
  struct fbModal *(*modes_load)(uint64_t variant, uint64_t deck, size_t nmodes, int residual,
                                const int *ids, size_t nid, void *user);
  void (*modes_store)(uint64_t variant, struct fbModal *m, void *user);
  /* renders a plot description (flexride_app's flexride/output.h) into its PNG; NULL: the
     plots fr_run_results_write would make are each a warning in summary.json */
  frStatus (*plot)(const struct frPlot *p, void *user, frError *err);
  void *user;
} frHostOps;

#ifdef __cplusplus
}
#endif
#endif
