/* Plots through the host's renderer (frHostOps plot), one of them in a host thread: the
 * library itself spawns no program and starts no thread. */
#include <string.h>

#include "io_internal.h"

frStatus fr_host_plot(const frHostOps *host, const frPlot *p, frError *err) {
  if (!p || !p->png) return fr_error_set(err, FR_ERR_INTERNAL, "plot: no output path");
  if (!host || !host->plot) {
    char shown[4096];
    return fr_error_set(err, FR_ERR_IO, "%s: plot skipped: no plot renderer (frHostOps plot)",
                        fr_out_final_path(p->png, shown, sizeof shown));
  }
  return host->plot(p, host->user, err);
}

static void *fr_host_plot_main(void *arg) {
  frHostPlotTask *t = arg;
  t->st = fr_host_plot(t->host, t->plot, &t->e);
  return NULL;
}

void fr_host_plot_start(frHostPlotTask *t, const frHostOps *host, const frPlot *p) {
  memset(t, 0, sizeof *t);
  t->host = host, t->plot = p, t->st = FR_OK;
  t->threaded = host && host->thread_start && host->thread_join &&
                host->thread_start(&t->th, fr_host_plot_main, t, host->user) == 0;
}

frStatus fr_host_plot_join(frHostPlotTask *t) {
  if (t->threaded)
    t->host->thread_join(t->th, t->host->user);
  else
    fr_host_plot_main(t);
  t->threaded = 0;
  return t->st;
}
