/* Benchmark of the K&C rig: a 161-increment parallel wheel travel (-80..80 mm, 1 mm) of one
 * axle, bushings active, several runs: the median wall time of the solves, Newton iterations
 * per increment; also with rigid joints, and every test of both axles. Usage:
 * bench_kc [VEHICLE] [RUNS]. */
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "flexride/kc.h"

static int fr_bench_case(const frVehicleModel *m, const char *label, unsigned axles, unsigned tests,
                         int rigid, int runs) {
  double t[99];
  size_t rows = 0;
  int it = 0;
  for (int r = 0; r < runs; r++) {
    frKcOptions o;
    fr_kc_options_default(&o);
    o.axles = axles, o.tests = tests, o.rigid_joints = rigid;
    frKcResult *res = NULL;
    frError err;
    fr_error_clear(&err);
    double t0 = fr_now();
    frStatus st = fr_kc_run(m, &o, &res, &err);
    t[r] = fr_now() - t0;
    if (st != FR_OK) {
      fprintf(stderr, "bench_kc: %s\n", err.msg);
      fr_kc_result_free(res);
      return 1;
    }
    rows = res->nrow, it = res->iterations;
    fr_kc_result_free(res);
  }
  double med = fr_median(t, runs);
  printf("%-44s rows %5zu  iterations %5d  median %.3f s (min %.3f, max %.3f, %d runs)\n", label,
         rows, it, med, t[0], t[runs - 1], runs);
  return 0;
}

int main(int argc, char **argv) {
  const char *path = argc > 1 ? argv[1] : "vehicles/sedan.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 7;
  if (runs < 1 || runs > 99) runs = 7;
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    fprintf(stderr, "bench_kc: the ODE library could not be initialised\n");
    return 1;
  }
  frVehicleModel *m = NULL;
  frError err;
  fr_error_clear(&err);
  if (fr_vehicle_model_load(path, NULL, &m, &err) != FR_OK) {
    fprintf(stderr, "bench_kc: %s\n", err.msg);
    dCloseODE();
    return 2;
  }
  int rc = fr_bench_case(m, "front parallel travel, bushings (161 incr.)", 1u, 1u << FR_KC_PARALLEL,
                         0, runs);
  if (!rc)
    rc = fr_bench_case(m, "front parallel travel, rigid joints", 1u, 1u << FR_KC_PARALLEL, 1, runs);
  if (!rc)
    rc = fr_bench_case(m, "rear parallel travel, bushings", 2u, 1u << FR_KC_PARALLEL, 0, runs);
  if (!rc) rc = fr_bench_case(m, "every test, both axles, bushings", 0u, 0u, 0, runs);
  fr_vehicle_model_free(m);
  dCloseODE();
  return rc;
}
