/* Benchmark of the rigid vehicle: the bump-bar scenario at its default step, several runs,
 * medians of the real-time factor and of the microseconds per step split into road contact
 * and tires, force elements, ODE step and outputs; beside the floor, a bare dWorldStep of the
 * same bodies and joints with no forces, timed here in the run's world right after each run's
 * recorded steps, the vehicle's state saved before and restored after. channels.csv is written
 * after the record (the step alone is timed); with --stream it is written by its thread while
 * the run steps, as flexride run does (on a single core that thread's formatting counts in
 * the step).
 * With --vs-rigid each run is followed by the same scenario with body.type=rigid (a flexible
 * scenario against its rigid body, alternating), and the medians of both whole steps and
 * their ratio are printed.
 * The split into stages is timed on every 7th recorded step (frRunTimings), the whole step
 * and the floor on every step.
 * Usage: bench_vehicle [SCENARIO] [RUNS] [OUT_DIR] [--stream] [--vs-rigid]. */
#include <ode/ode.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "flexride/app.h"
#include "flexride/run.h"

/* The floor: as many bare dWorldStep calls of the run's world (the same bodies and joints,
 * no forces added) as the record had steps, right after them, per step [us]. The vehicle's
 * state (a few hundred doubles: nothing that cools the caches) is saved before and restored
 * after, so the run's vehicle is where its record left it (the bodies only fall meanwhile). */
static double bench_floor(frRun *r, const frRunTimings *tm) {
  frVehicle *v = fr_run_vehicle(r);
  size_t n = fr_vehicle_state_size(v);
  double *keep = malloc(n * sizeof *keep);
  if (keep) fr_vehicle_state_save(v, keep);
  dWorldID w = fr_run_world(r);
  double f0 = fr_now();
  for (long i = 0; i < tm->steps; i++)
    dWorldStep(w, tm->dt);
  double us = tm->steps > 0 ? 1e6 * (fr_now() - f0) / (double)tm->steps : 0.0;
  frError e;
  if (keep) (void)fr_vehicle_state_restore(v, keep, &e);
  free(keep);
  return us;
}

/* One run through the in-memory API, timed as fr_run_scenario_timed times it, then its floor
 * (floor_us); stream: channels.csv written while the run steps. */
static frStatus bench_run(const char *scn, const char *const *sets, const char *out, int stream,
                          frRunTimings *tm, double *floor_us, frError *err) {
  double wall0 = fr_now();
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frStatus st = fr_app_case_load(scn, sets, &c, err);
  if (st == FR_OK) st = fr_run_make(c, tm, &r, err);
  if (st == FR_OK && stream) st = fr_run_stream_channels(r, out, err);
  if (st == FR_OK) {
    tm->wall_load = fr_now() - wall0;
    st = fr_run_go(r, NULL, NULL, err);
  }
  double f0 = fr_now();
  if (st == FR_OK && floor_us) *floor_us = bench_floor(r, tm);
  double ww = fr_now();
  if (st == FR_OK) st = fr_run_results(r, &res, err);
  if (st == FR_OK) st = fr_run_results_write(c, res, out, err);
  tm->wall_write = fr_now() - ww;
  tm->wall_total = fr_now() - wall0 - (ww - f0); /* without the floor */
  fr_run_results_free(res);
  fr_run_free(r);
  fr_case_free(c);
  return st;
}

int main(int argc, char **argv) {
  const char *pos[3] = {"scenarios/bump_bar_40kph.yaml", "7", "out/bench_vehicle"};
  int npos = 0, stream = 0, vs_rigid = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--stream") == 0)
      stream = 1;
    else if (strcmp(argv[i], "--vs-rigid") == 0)
      vs_rigid = 1;
    else if (npos < 3)
      pos[npos++] = argv[i];
  }
  const char *scn = pos[0], *out = pos[2];
  int runs = atoi(pos[1]);
  if (runs < 1 || runs > 99) runs = 7;
  double rt[99], tire[99], forces[99], ode[99], outp[99], whole[99], floor_us[99], total[99];
  double ratio[99], ph[4][99], impl[99], body[99], rigid[99];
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
    memset(&tm, 0, sizeof tm);
    if (bench_run(scn, sets, out, stream, &tm, &floor_us[r], &err) != FR_OK) {
      fprintf(stderr, "bench_vehicle: %s\n", err.msg);
      dCloseODE();
      return fr_status_exit_code(err.status);
    }
    rt[r] = tm.duration / tm.wall_loop;
    total[r] = tm.duration / tm.wall_total;
    tire[r] = tm.us_tire, forces[r] = tm.us_forces, ode[r] = tm.us_ode, outp[r] = tm.us_output;
    impl[r] = tm.us_implicit, body[r] = tm.us_body;
    whole[r] = 1e6 * tm.wall_loop / (double)tm.steps;
    ratio[r] = whole[r] / floor_us[r];
    ph[0][r] = tm.wall_load, ph[1][r] = tm.wall_settle, ph[2][r] = tm.wall_run_in;
    ph[3][r] = tm.wall_write;
    printf("%3d  %15.2f  %10.2f  %5.2f\n", r + 1, whole[r], floor_us[r], ratio[r]);
    if (vs_rigid) { /* the same scenario, the body rigid, right after */
      const char *rsets[] = {"output.plots=false", "body.type=rigid", NULL};
      frRunTimings tr;
      memset(&tr, 0, sizeof tr);
      if (bench_run(scn, rsets, out, stream, &tr, NULL, &err) != FR_OK) {
        fprintf(stderr, "bench_vehicle: %s\n", err.msg);
        dCloseODE();
        return fr_status_exit_code(err.status);
      }
      rigid[r] = 1e6 * tr.wall_loop / (double)tr.steps;
      printf("     %15.2f  (the body rigid)\n", rigid[r]);
    }
  }
  printf("scenario %s: %.3f s simulated at dt = %g s (%ld steps), medians of %d runs; "
         "channels.csv %s\n",
         scn, tm.duration, tm.dt, tm.steps, runs,
         stream ? "streamed while the run steps" : "written after the record");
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
  printf("us per step: flexible body            %8.2f\n", fr_median(body, runs));
  printf("us per step: outputs and driver       %8.2f\n", fr_median(outp, runs));
  printf("us per step: whole step               %8.2f\n", fr_median(whole, runs));
  printf("us per step: floor (bare dWorldStep)  %8.2f\n", fr_median(floor_us, runs));
  printf("whole step / floor (median per run)   %8.2f\n", fr_median(ratio, runs));
  if (vs_rigid) {
    double q[99];
    for (int r = 0; r < runs; r++)
      q[r] = whole[r] / rigid[r];
    printf("us per step: whole step, body rigid   %8.2f\n", fr_median(rigid, runs));
    printf("whole step / rigid (median per run)   %8.2f\n", fr_median(q, runs));
  }
  dCloseODE();
  return 0;
}
