/* Benchmark of the ride-comfort metrics: frequency weighting (oversampled filter cascade),
 * the full channel metric set, FFT (radix 2 and Bluestein) and Welch PSD on a 10-minute record.
 * Prints the median wall time of several runs and the speed relative to real time. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "flexbody/fb_math.h"
#include "flexride/metrics.h"

#define FR_BENCH_RUNS 5
#define FR_BENCH_RECORD_S 600.0

/* A test signal: three sines and deterministic noise [m/s^2]. */
static void fr_signal(double *a, size_t n, double fs) {
  uint64_t s = 12345;
  for (size_t i = 0; i < n; i++) {
    double t = (double)i / fs;
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
    a[i] = sin(2 * FB_PI * 1.3 * t) + 0.5 * sin(2 * FB_PI * 5.1 * t) +
           0.2 * sin(2 * FB_PI * 31 * t) + 0.3 * u;
  }
}

typedef enum { FR_B_WEIGHT, FR_B_METRICS, FR_B_FFT, FR_B_PSD } frBenchKind;

/* Median wall time [s] of FR_BENCH_RUNS runs of one operation on a[n]. */
static double fr_bench(frBenchKind k, const double *a, size_t n, double fs, double *buf,
                       double *buf2) {
  double t[FR_BENCH_RUNS];
  frError err;
  frChannelMetrics m;
  for (int r = 0; r < FR_BENCH_RUNS; r++) {
    double t0 = fr_now();
    frStatus st = FR_OK;
    if (k == FR_B_WEIGHT) st = fr_weighting_apply(FR_W_K, a, n, fs, buf, &err);
    if (k == FR_B_METRICS) st = fr_metrics_channel(a, n, fs, FR_W_K, 0.04, &m, &err);
    if (k == FR_B_FFT) st = fr_fft_real(a, n, buf, buf2, &err);
    if (k == FR_B_PSD) st = fr_psd_welch(a, n, fs, 4096, buf, buf2, &err);
    t[r] = fr_now() - t0;
    if (st != FR_OK) {
      fprintf(stderr, "bench_metrics: %s\n", err.msg);
      exit(1);
    }
  }
  return fr_median(t, FR_BENCH_RUNS);
}

int main(void) {
  static const double rates[] = {500, 1000, 5000};
  static const char *const what[] = {"weighting Wk", "all metrics (Wk)", "real FFT", "Welch PSD"};
  printf("median of %d runs on a %.0f s record\n", FR_BENCH_RUNS, FR_BENCH_RECORD_S);
  printf("%-18s %8s %10s %10s %12s\n", "operation", "fs [Hz]", "samples", "time [ms]",
         "x real time");
  for (size_t ri = 0; ri < sizeof rates / sizeof rates[0]; ri++) {
    double fs = rates[ri];
    size_t n = (size_t)(FR_BENCH_RECORD_S * fs);
    double *a = malloc(n * sizeof *a), *b1 = malloc(n * sizeof *b1), *b2 = malloc(n * sizeof *b2);
    if (!a || !b1 || !b2) return 1;
    fr_signal(a, n, fs);
    for (int k = FR_B_WEIGHT; k <= FR_B_PSD; k++) {
      double sec = fr_bench((frBenchKind)k, a, n, fs, b1, b2);
      printf("%-18s %8.0f %10zu %10.1f %12.0f\n", what[k], fs, n, 1e3 * sec,
             FR_BENCH_RECORD_S / sec);
    }
    free(a);
    free(b1);
    free(b2);
  }
  /* the FFT of a power-of-two length, for comparison with Bluestein above */
  size_t n2 = (size_t)1 << 19;
  double *a = malloc(n2 * sizeof *a), *b1 = malloc(n2 * sizeof *b1), *b2 = malloc(n2 * sizeof *b2);
  if (!a || !b1 || !b2) return 1;
  fr_signal(a, n2, 1000);
  printf("%-18s %8s %10zu %10.1f\n", "real FFT (2^19)", "-", n2,
         1e3 * fr_bench(FR_B_FFT, a, n2, 1000, b1, b2));
  free(a);
  free(b1);
  free(b2);
  return 0;
}
