/* Benchmark of the outputs at the size of real work: the whole `flexride run` of the 60 s ISO
 * 8608 class C road (scenarios/iso8608_C_60kph.yaml, duration=60, at its step of 0.5 ms)
 * with plots and without, and with plots at the default step of 0.25 ms, and
 * `flexride metrics` on its channels.csv; medians of several runs of each command, as
 * processes, and the number formatting alone (fr_fmt_g17 against printf "%.17g").
 * Usage: bench_outputs [FLEXRIDE [SOURCE_DIR [RUNS]]] (defaults: the flexride next to this
 * program, the source folder it was built from, 3). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>

#include "bench.h"
#include "flexride/output.h"

#define FR_BENCH_MAX_RUNS 15

/* Median wall time [s] of runs of cmd (a shell command line); -1 if it fails. */
static double fr_bench_cmd(const char *cmd, int runs) {
  double t[FR_BENCH_MAX_RUNS];
  for (int r = 0; r < runs; r++) {
    double t0 = fr_now();
    int ws = system(cmd);
    t[r] = fr_now() - t0;
    if (!WIFEXITED(ws) || WEXITSTATUS(ws) != 0) {
      fprintf(stderr, "bench_outputs: failed: %s\n", cmd);
      return -1;
    }
  }
  qsort(t, (size_t)runs, sizeof t[0], fr_cmp);
  return t[runs / 2];
}

static double fr_file_mb(const char *path) {
  struct stat sb;
  return stat(path, &sb) == 0 ? (double)sb.st_size / 1e6 : 0.0;
}

/* ns per number of fr_fmt_g17 and of snprintf("%.17g") on n channel-like values. */
static void fr_bench_format(void) {
  enum { N = 2000000 };
  static double v[N];
  uint64_t s = 12345;
  for (int i = 0; i < N; i++) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    v[i] = ((double)(s >> 11) / 9007199254740992.0 - 0.5) * (double)(1 + (s >> 60) * 1000);
  }
  char buf[64];
  size_t sum = 0;
  double t0 = fr_now();
  for (int i = 0; i < N; i++)
    sum += fr_fmt_g17(v[i], buf);
  double t1 = fr_now();
  for (int i = 0; i < N; i++)
    sum += (size_t)snprintf(buf, sizeof buf, "%.17g", v[i]);
  double t2 = fr_now();
  printf("%-44s %10.1f ns (printf %%.17g %.1f ns; %zu bytes)\n", "format one number (fr_fmt_g17)",
         1e9 * (t1 - t0) / N, 1e9 * (t2 - t1) / N, sum);
}

int main(int argc, char **argv) {
  char exe[4096], src[4096];
  if (argc > 1) {
    snprintf(exe, sizeof exe, "%s", argv[1]);
  } else {
    snprintf(exe, sizeof exe, "%s", argv[0]);
    char *slash = strrchr(exe, '/');
    snprintf(slash ? slash + 1 : exe, sizeof exe - (size_t)(slash ? slash + 1 - exe : 0),
             "flexride");
  }
  snprintf(src, sizeof src, "%s", argc > 2 ? argv[2] : FR_SOURCE_DIR);
  setvbuf(stdout, NULL, _IOLBF, 0); /* each figure as soon as it is measured */
  int runs = argc > 3 ? atoi(argv[3]) : 3;
  if (runs < 1 || runs > FR_BENCH_MAX_RUNS) runs = 3;
  const char *dir = "bench_outputs_tmp";
  char cmd[9000], csv[4200];
  snprintf(csv, sizeof csv, "%s/run0/channels.csv", dir);
  printf("medians of %d runs; 60 s of ISO 8608 class C road at 60 km/h, 2 kHz output\n", runs);
  fr_bench_format();
  static const char *const what[3] = {"flexride run, 60 s, with plots (dt 0.5 ms)",
                                      "flexride run, 60 s, output.plots=false",
                                      "flexride run, 60 s, with plots, dt 0.25 ms"};
  static const char *const extra[3] = {"", " --set output.plots=false", " --set solver.dt=0.00025"};
  for (int k = 0; k < 3; k++) {
    snprintf(cmd, sizeof cmd,
             "'%s' run '%s/scenarios/iso8608_C_60kph.yaml' --set duration=60%s --out %s/run%d -q "
             "2>/dev/null",
             exe, src, extra[k], dir, k);
    double t = fr_bench_cmd(cmd, runs);
    if (t < 0) return 1;
    printf("%-44s %10.2f s (%.1f x real time)\n", what[k], t, 60.0 / t);
  }
  printf("%-44s %10.1f MB\n", "channels.csv", fr_file_mb(csv));
  snprintf(cmd, sizeof cmd, "'%s' metrics %s --out %s/metrics -q 2>/dev/null", exe, csv, dir);
  double t = fr_bench_cmd(cmd, runs);
  if (t < 0) return 1;
  printf("%-44s %10.2f s\n", "flexride metrics on its channels.csv", t);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  return system(cmd) == 0 ? 0 : 1;
}
