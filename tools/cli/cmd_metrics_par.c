/* flexride metrics, the channels in parallel: a task run for every channel on a few threads
 * (each channel's numbers do not depend on the others, so the results are the same bits as
 * one after the other); the first failing channel's error is reported. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd_metrics.h"

#define FR_MX_THREADS_MAX 16

typedef struct frMxPool {
  frMxRun *r;
  frMxTask task;
  void *arg;
  size_t fft_n;    /* length of each thread's FFT plan (0: none) */
  atomic_int next; /* next channel to take */
  frStatus *st;    /* per channel (nch) */
  frError *err;    /* per channel (nch) */
} frMxPool;

static void *fr_mx_worker(void *p_) {
  frMxPool *p = p_;
  frMxScratch s;
  memset(&s, 0, sizeof s);
  frError e;
  int ok = 1;
  if (p->fft_n) {
    size_t nb = p->fft_n / 2 + 1;
    s.re = malloc(4 * nb * sizeof *s.re);
    s.im = s.re ? s.re + nb : NULL;
    s.re2 = s.re ? s.re + 2 * nb : NULL;
    s.im2 = s.re ? s.re + 3 * nb : NULL;
    ok = s.re && fr_fft_plan_make(p->fft_n, &s.plan, &e) == FR_OK;
  }
  for (int c; (c = atomic_fetch_add(&p->next, 1)) < p->r->nch;) {
    if (!ok) {
      p->st[c] = fr_error_set(&p->err[c], FR_ERR_NOMEM, "spectrum: out of memory");
      continue;
    }
    p->st[c] = p->task(p->r, c, p->arg, &s, &p->err[c]);
  }
  fr_fft_plan_free(s.plan);
  free(s.re);
  return NULL;
}

frStatus fr_mx_parallel(frMxRun *r, frMxTask task, void *arg, size_t fft_n, frError *err) {
  frMxPool p = {r,
                task,
                arg,
                fft_n,
                0,
                calloc((size_t)r->nch + 1, sizeof(frStatus)),
                calloc((size_t)r->nch + 1, sizeof(frError))};
  if (!p.st || !p.err) {
    free(p.st), free(p.err);
    return fr_error_set(err, FR_ERR_NOMEM, "%s: out of memory", r->args.csv);
  }
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  int nt = ncpu < 1 ? 1 : ncpu > FR_MX_THREADS_MAX ? FR_MX_THREADS_MAX : (int)ncpu;
  if (nt > r->nch) nt = r->nch;
  pthread_t th[FR_MX_THREADS_MAX];
  int started = 0;
  for (int i = 1; i < nt; i++, started++)
    if (pthread_create(&th[i], NULL, fr_mx_worker, &p) != 0) break;
  fr_mx_worker(&p); /* this thread works too */
  for (int i = 1; i <= started; i++)
    pthread_join(th[i], NULL);
  frStatus st = FR_OK;
  for (int c = 0; c < r->nch && st == FR_OK; c++)
    if (p.st[c] != FR_OK) *err = p.err[c], st = p.st[c];
  free(p.st), free(p.err);
  return st;
}
