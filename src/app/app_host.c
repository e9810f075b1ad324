/* The command line's host operations (flexride/app.h fr_app_host): pthreads, the modes cache
 * on disk (sim_body_cache.c), gnuplot (plot.c); and the CSV reader with two threads. */
#include <pthread.h>
#include <stdlib.h>

#include "flexride/app.h"
#include "io_internal.h"
#include "sim_internal.h"

static int fr_app_thread_start(void **th, void *(*fn)(void *), void *arg, void *user) {
  (void)user;
  pthread_t *t = malloc(sizeof *t);
  if (!t) return 1;
  if (pthread_create(t, NULL, fn, arg) != 0) {
    free(t);
    return 1;
  }
  *th = t;
  return 0;
}

static void fr_app_thread_join(void *th, void *user) {
  (void)user;
  pthread_join(*(pthread_t *)th, NULL);
  free(th);
}

static fbModal *fr_app_modes_load(uint64_t variant, uint64_t deck, size_t nmodes, int residual,
                                  const int *ids, size_t nid, void *user) {
  (void)user;
  return fr_body_cache_load(variant, deck, nmodes, residual, ids, nid);
}

static void fr_app_modes_store(uint64_t variant, fbModal *m, void *user) {
  (void)user;
  fr_body_cache_store(variant, m);
}

static frStatus fr_app_plot(const frPlot *p, void *user, frError *err) {
  (void)user;
  return fr_plot_png(p, err);
}

static const frHostOps fr_app_ops = {
    .thread_start = fr_app_thread_start,
    .thread_join = fr_app_thread_join,
    .modes_load = fr_app_modes_load,
    .modes_store = fr_app_modes_store,
    .plot = fr_app_plot,
    .user = NULL,
};

const frHostOps *fr_app_host(void) { return &fr_app_ops; }

frStatus fr_app_case_load(const char *scenario_path, const char *const *overrides, frCase **out,
                          frError *err) {
  return fr_case_load_with(scenario_path, overrides, &fr_app_ops, out, err);
}

frStatus fr_csv_load(const char *path, frTable *t, frError *err) {
  return fr_csv_load_host(path, t, &fr_app_ops, err);
}
