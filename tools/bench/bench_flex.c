/* Benchmark of the flexible body in the vehicle: the comparison scenario (the bump bar at
 * 40 km/h, 3 s record) run rigid and flexible in turn, several times each, with the same
 * step; medians of the microseconds per recorded step, of the flexible body's own stage, and
 * of the flexible-to-rigid ratio per step. Usage: bench_flex [SCENARIO] [RUNS] [OUT_DIR]
 * [KEY=VALUE...] (overrides for both runs, e.g. body.residual=false). */
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "flexride/app.h"
#include "flexride/run.h"

#define FR_BENCH_SETS 16

int main(int argc, char **argv) {
  const char *scn = argc > 1 ? argv[1] : "scenarios/rigid_vs_flex_40kph.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 5;
  const char *out = argc > 3 ? argv[3] : "out/bench_flex";
  if (runs < 1 || runs > 99) runs = 5;
  const char *sets[2][FR_BENCH_SETS + 3];
  int n = 0;
  for (int a = 4; a < argc && n < FR_BENCH_SETS; a++)
    sets[0][n] = sets[1][n] = argv[a], n++;
  sets[0][n] = sets[1][n] = "output.plots=false";
  sets[0][n + 1] = "body.type=rigid", sets[1][n + 1] = "body.type=flexible";
  sets[0][n + 2] = sets[1][n + 2] = NULL;
  double step[2][99], body[99], ode[2][99], ratio[99], load[2][99], forces[2][99], outp[2][99];
  frRunTimings tm;
  frError err;
  fr_error_clear(&err);
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    fprintf(stderr, "bench_flex: the ODE library could not be initialised\n");
    return 1;
  }
  printf("run  rigid step [us]  flexible step [us]  body stage [us]  ratio\n");
  for (int r = 0; r < runs; r++) {
    for (int f = 0; f < 2; f++) {
      if (fr_run_scenario_host(scn, sets[f], out, fr_app_host(), NULL, NULL, &tm, &err) != FR_OK) {
        fprintf(stderr, "bench_flex: %s\n", err.msg);
        dCloseODE();
        return fr_status_exit_code(err.status);
      }
      step[f][r] = 1e6 * tm.wall_loop / (double)tm.steps;
      ode[f][r] = tm.us_ode, load[f][r] = tm.wall_load;
      forces[f][r] = tm.us_forces, outp[f][r] = tm.us_output;
      if (f) body[r] = tm.us_body;
    }
    ratio[r] = step[1][r] / step[0][r];
    printf("%3d  %15.2f  %18.2f  %15.2f  %5.2f\n", r + 1, step[0][r], step[1][r], body[r],
           ratio[r]);
  }
  printf("scenario %s: %.3f s recorded at dt = %g s (%ld steps), medians of %d runs each\n", scn,
         tm.duration, tm.dt, tm.steps, runs);
  printf("us per step: rigid                   %8.2f (ODE step %.2f)\n", fr_median(step[0], runs),
         fr_median(ode[0], runs));
  printf("us per step: flexible                %8.2f (ODE step %.2f)\n", fr_median(step[1], runs),
         fr_median(ode[1], runs));
  printf("us per step: the body stage          %8.2f\n", fr_median(body, runs));
  printf("us per step: force elements          %8.2f rigid, %.2f flexible\n",
         fr_median(forces[0], runs), fr_median(forces[1], runs));
  printf("us per step: outputs and driver      %8.2f rigid, %.2f flexible\n",
         fr_median(outp[0], runs), fr_median(outp[1], runs));
  printf("flexible / rigid per step            %8.2f\n", fr_median(ratio, runs));
  printf("load + build [ms]: rigid %.1f, flexible %.1f (the modes solved from the deck)\n",
         1e3 * fr_median(load[0], runs), 1e3 * fr_median(load[1], runs));
  dCloseODE();
  return 0;
}
