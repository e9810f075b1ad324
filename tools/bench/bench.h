/* Shared helpers of the benchmarks: a monotonic clock in seconds, the comparator of doubles for
 * qsort and the median of a sample. */
#ifndef FLEXRIDE_TOOLS_BENCH_H
#define FLEXRIDE_TOOLS_BENCH_H

#include <stdlib.h>
#include <time.h>

/* Monotonic wall-clock time [s]. */
static inline double fr_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* qsort comparator of doubles, ascending. */
static inline int fr_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* Median of v[n] (n >= 1); sorts v in place, so v[0] and v[n - 1] are then min and max. */
static inline double fr_median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, fr_cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
