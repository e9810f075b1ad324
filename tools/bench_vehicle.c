/* Benchmark of the rigid vehicle: the bump-bar scenario at its default step, several runs,
 * medians of the real-time factor and of the microseconds per step split into road contact
 * and tires, force elements, ODE step and outputs; beside the floor, a bare dWorldStep of the
 * same bodies and joints with no forces, timed in the same world right after each run's
 * recorded steps. Usage: bench_vehicle [SCENARIO] [RUNS] [OUT_DIR]. */
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "flexride/run.h"

int main(int argc, char **argv) {
  const char *scn = argc > 1 ? argv[1] : "scenarios/bump_bar_40kph.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 7;
  const char *out = argc > 3 ? argv[3] : "out/bench_vehicle";
  if (runs < 1 || runs > 99) runs = 7;
  double rt[99], tire[99], forces[99], ode[99], outp[99], whole[99], floor_us[99], total[99];
  double ratio[99], ph[4][99], impl[99];
  frRunTimings tm;
  frError err;
  fr_error_clear(&err);
  const char *sets[] = {"output.plots=false", NULL};
  /* the host initialises ODE, once for all the runs */
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    fprintf(stderr, "bench_vehicle: the ODE library could not be initialised\n");
    return 1;
  }
  printf("run  whole step [us]  floor [us]  ratio\n");
  for (int r = 0; r < runs; r++) {
    if (fr_run_scenario_timed(scn, sets, out, NULL, NULL, &tm, &err) != FR_OK) {
      fprintf(stderr, "bench_vehicle: %s\n", err.msg);
      dCloseODE();
      return fr_status_exit_code(err.status);
    }
    floor_us[r] = tm.us_floor;
    rt[r] = tm.duration / tm.wall_loop;
    total[r] = tm.duration / tm.wall_total;
    tire[r] = tm.us_tire, forces[r] = tm.us_forces, ode[r] = tm.us_ode, outp[r] = tm.us_output;
    impl[r] = tm.us_implicit;
    whole[r] = 1e6 * tm.wall_loop / (double)tm.steps;
    ratio[r] = whole[r] / floor_us[r];
    ph[0][r] = tm.wall_load, ph[1][r] = tm.wall_settle, ph[2][r] = tm.wall_run_in;
    ph[3][r] = tm.wall_write;
    printf("%3d  %15.2f  %10.2f  %5.2f\n", r + 1, whole[r], floor_us[r], ratio[r]);
  }
  printf("scenario %s: %.3f s simulated at dt = %g s (%ld steps), medians of %d runs\n", scn,
         tm.duration, tm.dt, tm.steps, runs);
  printf("real-time factor, stepping loop       %8.1f x\n", fr_median(rt, runs));
  printf("real-time factor, whole run (settle, run-in, files) %8.1f x\n", fr_median(total, runs));
  printf("whole run [ms]: load + build %.1f, settle %.1f, run-in %.1f, recorded steps %.1f, "
         "files %.1f\n",
         1e3 * fr_median(ph[0], runs), 1e3 * fr_median(ph[1], runs), 1e3 * fr_median(ph[2], runs),
         1e3 * tm.duration / fr_median(rt, runs), 1e3 * fr_median(ph[3], runs));
  printf("us per step: road contact + tires     %8.2f\n", fr_median(tire, runs));
  printf("us per step: force elements           %8.2f\n", fr_median(forces, runs));
  printf("us per step:   of which arm bushings' implicit share %8.2f\n", fr_median(impl, runs));
  printf("us per step: ODE step                 %8.2f\n", fr_median(ode, runs));
  printf("us per step: outputs and driver       %8.2f\n", fr_median(outp, runs));
  printf("us per step: whole step               %8.2f\n", fr_median(whole, runs));
  printf("us per step: floor (bare dWorldStep)  %8.2f\n", fr_median(floor_us, runs));
  printf("whole step / floor (median per run)   %8.2f\n", fr_median(ratio, runs));
  dCloseODE();
  return 0;
}
