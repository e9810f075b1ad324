/* The library's side of the host's operations (flexride/host.h frHostOps) for its files: a plot
 * by the host's renderer, two at once in a host thread, and a CSV read in two halves where the
 * host gives a thread. */
#ifndef FLEXRIDE_IO_INTERNAL_H
#define FLEXRIDE_IO_INTERNAL_H

#include "flexride/host.h"
#include "flexride/output.h"

/* p by host's plot: FR_ERR_IO naming the PNG where there is none ("plot skipped"). */
frStatus fr_host_plot(const frHostOps *host, const frPlot *p, frError *err);
/* A plot rendered in a thread of the host's while the caller goes on (at the join where the
 * host has no thread): start, then join for its outcome (its message in .e). */
typedef struct frHostPlotTask {
  const frHostOps *host;
  const frPlot *plot;
  void *th;
  int threaded;
  frStatus st;
  frError e;
} frHostPlotTask;
void fr_host_plot_start(frHostPlotTask *t, const frHostOps *host, const frPlot *p);
frStatus fr_host_plot_join(frHostPlotTask *t);
/* fr_csv_load (flexride/output.h), its rows in two halves at once where host (may be NULL)
 * gives a thread and the file is large. */
frStatus fr_csv_load_host(const char *path, frTable *t, const frHostOps *host, frError *err);

#endif
