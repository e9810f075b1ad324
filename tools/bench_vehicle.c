/* Benchmark of the rigid vehicle: the bump-bar scenario at its default step, several runs,
 * medians of the real-time factor and of the microseconds per step split into road contact
 * and tires, force elements, ODE step and outputs; beside the floor, a bare dWorldStep of the
 * same bodies and joints with no forces. Usage: bench_vehicle [SCENARIO] [RUNS] [OUT_DIR]. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "flexride/vehicle.h"

static int fr_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double fr_median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, fr_cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static double fr_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The floor: dWorldStep of the vehicle's bodies and joints, gravity only, no force elements. */
static double fr_floor_us(const char *vehicle, double dt, long steps, frError *err) {
  frVehicleModel *m = NULL;
  if (fr_vehicle_model_load(vehicle, NULL, &m, err) != FR_OK) return -1.0;
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, -9.81);
  frVehicle *v = NULL;
  double us = -1.0;
  if (fr_vehicle_build(m, w, NULL, &v, err) == FR_OK) {
    double t0 = fr_now();
    for (long i = 0; i < steps; i++) dWorldStep(w, dt);
    us = 1e6 * (fr_now() - t0) / (double)steps;
  }
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_vehicle_model_free(m);
  return us;
}

int main(int argc, char **argv) {
  const char *scn = argc > 1 ? argv[1] : "scenarios/bump_bar_40kph.yaml";
  int runs = argc > 2 ? atoi(argv[2]) : 5;
  const char *out = argc > 3 ? argv[3] : "out/bench_vehicle";
  const char *vehicle = argc > 4 ? argv[4] : "vehicles/sedan.yaml";
  if (runs < 1 || runs > 99) runs = 5;
  double rt[99], tire[99], forces[99], ode[99], outp[99], whole[99], floor_us[99], total[99];
  frRunTimings tm;
  frError err;
  fr_error_clear(&err);
  const char *sets[] = {"output.plots=false", NULL};
  for (int r = 0; r < runs; r++) {
    if (fr_run_scenario_timed(scn, sets, out, NULL, NULL, &tm, &err) != FR_OK) {
      fprintf(stderr, "bench_vehicle: %s\n", err.msg);
      return fr_status_exit_code(err.status);
    }
    dInitODE2(0);
    floor_us[r] = fr_floor_us(vehicle, tm.dt, tm.steps, &err);
    dCloseODE();
    rt[r] = tm.duration / tm.wall_loop;
    total[r] = tm.duration / tm.wall_total;
    tire[r] = tm.us_tire, forces[r] = tm.us_forces, ode[r] = tm.us_ode, outp[r] = tm.us_output;
    whole[r] = 1e6 * tm.wall_loop / (double)tm.steps;
  }
  double fl = fr_median(floor_us, runs), wh = fr_median(whole, runs);
  printf("scenario %s: %.3f s simulated at dt = %g s (%ld steps), medians of %d runs\n", scn,
         tm.duration, tm.dt, tm.steps, runs);
  printf("real-time factor, stepping loop       %8.1f x\n", fr_median(rt, runs));
  printf("real-time factor, whole run (settle, run-in, files) %8.1f x\n", fr_median(total, runs));
  printf("us per step: road contact + tires     %8.2f\n", fr_median(tire, runs));
  printf("us per step: force elements           %8.2f\n", fr_median(forces, runs));
  printf("us per step: ODE step                 %8.2f\n", fr_median(ode, runs));
  printf("us per step: outputs and driver       %8.2f\n", fr_median(outp, runs));
  printf("us per step: whole step               %8.2f\n", wh);
  printf("us per step: floor (bare dWorldStep)  %8.2f\n", fl);
  printf("whole step / floor                    %8.2f\n", wh / fl);
  return 0;
}
