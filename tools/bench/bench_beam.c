/* Benchmark of the 1-D beam model (the paper's Table 1 parameters): the first 8 natural
 * frequencies by the exact method and by FE, and the 2 s forced response to the impulse by
 * modal superposition (N modes, CVODE) and by Newmark on the full FE model. Prints the
 * median wall time of several runs per item. Targets: 8 modes < 10 ms, forced < 100 ms. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "flexbody/beam.h"

static fbBeamModel paper_model(void) {
  fbBeamModel m;
  memset(&m, 0, sizeof m);
  m.L = 4.0, m.EI = 3.5764e6, m.m = 306.60;
  m.nsupport = 2;
  m.support[0] = (fbBeamSupport){0.0, 31686.5, 2200.0, 76.279, 237901.2, 0.0};
  m.support[1] = (fbBeamSupport){4.0, 40160.0, 2500.0, 80.405, 293639.1, 0.0};
  m.npoint = 2, m.point_x[0] = 2.2, m.point_x[1] = 2.85;
  m.zeta[0] = 0.01, m.zeta[1] = 0.1, m.zeta[2] = 1.0;
  return m;
}

enum { RUNS = 15 };

int main(int argc, char **argv) {
  int runs = argc > 1 ? atoi(argv[1]) : RUNS;
  if (runs < 1 || runs > 1000) runs = RUNS;
  fbBeamModel m = paper_model();
  fbBeamRoad road = {40.0 / 3.6, 0.01, 0.01, 0.1};
  fbBeamRun run = {2.0, 2000.0, 1e-8, 1e-12, 0.0};
  fbError err;
  double t[1000], w[8];
  for (int i = 0; i < runs; i++) {
    double t0 = fr_now();
    if (fb_beam_exact_modes(&m, FB_BEAM_COUPLED, 8, w, &err))
      return fprintf(stderr, "%s\n", err.msg), 1;
    t[i] = fr_now() - t0;
  }
  printf("exact, 8 modes (Wittrick-Williams + bisection 1e-13): median %8.3f ms (target < 10 ms)\n",
         1e3 * fr_median(t, runs));
  for (int i = 0; i < runs; i++) {
    fbBeamFE fe;
    double t0 = fr_now();
    if (fb_beam_fe_solve(&m, FB_BEAM_COUPLED, 0, &fe, &err))
      return fprintf(stderr, "%s\n", err.msg), 1;
    t[i] = fr_now() - t0;
    fb_beam_fe_free(&fe);
  }
  printf("FE, all modes, 40 elements (dsygvd):                median %8.3f ms\n",
         1e3 * fr_median(t, runs));
  const size_t ns[] = {8, 12, 16, 24};
  for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
    for (int i = 0; i < runs; i++) {
      fbBeamBasis b;
      fbBeamResponse r;
      double t0 = fr_now();
      if (fb_beam_basis_exact(&m, ns[k], &b, &err) || fb_beam_forced(&m, &b, &road, &run, &r, &err))
        return fprintf(stderr, "%s\n", err.msg), 1;
      t[i] = fr_now() - t0;
      fb_beam_response_free(&r);
    }
    printf(
        "forced 2 s, N = %2zu (basis + CVODE BDF rtol 1e-8):  median %8.3f ms (target < 100 ms)\n",
        ns[k], 1e3 * fr_median(t, runs));
  }
  int nr = runs < 3 ? runs : 3;
  for (int i = 0; i < nr; i++) {
    fbBeamResponse r;
    double t0 = fr_now();
    if (fb_beam_newmark(&m, &road, &run, &r, &err)) return fprintf(stderr, "%s\n", err.msg), 1;
    t[i] = fr_now() - t0;
    fb_beam_response_free(&r);
  }
  printf("Newmark 2 s, full FE (check only):                  median %8.1f ms (%d runs)\n",
         1e3 * fr_median(t, nr), nr);
  return 0;
}
