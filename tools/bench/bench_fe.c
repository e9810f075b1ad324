/* bench_fe: timing of the flexible-body pipeline on a 3,000-DOF free-free space frame (500
 * grids): deck parse, FE assembly, 30 elastic modes (block Krylov shift-invert, the dense
 * LAPACKE_dsygvx solver as its fallback), Craig-Bampton with four interface nodes. Prints the
 * median of several runs per stage. usage: bench_fe [runs] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"

/* A tube frame of 125 bays x 4 corner grids, 3 m long: longerons, frames, diagonals. */
static char *fb_bench_deck(void) {
  size_t cap = 1 << 20, n = 0;
  char *s = malloc(cap);
  if (!s) return NULL;
  n += (size_t)snprintf(s + n, cap - n,
                        "MAT1,1,2.1E11,,0.3,7850.\nPBARL,1,1,,BOX\n"
                        ",0.04,0.04,0.002,0.002\nPBARL,2,1,,TUBE\n,0.01,0.008\n");
  const int nb = 125;
  const double yz[4][2] = {{-0.2, -0.15}, {0.2, -0.15}, {0.2, 0.15}, {-0.2, 0.15}};
  for (int i = 0; i < nb; i++)
    for (int c = 0; c < 4; c++)
      n += (size_t)snprintf(s + n, cap - n, "GRID,%d,,%.6f,%.3f,%.3f\n", 1 + 4 * i + c,
                            3.0 * i / (nb - 1), yz[c][0], yz[c][1]);
  int e = 1;
  for (int i = 0; i < nb; i++)
    for (int c = 0; c < 4; c++) {
      int g = 1 + 4 * i + c, gn = 1 + 4 * i + (c + 1) % 4;
      n += (size_t)snprintf(s + n, cap - n, "CBAR,%d,2,%d,%d,1.,0.,0.\n", e++, g, gn);
      if (i + 1 < nb) {
        n += (size_t)snprintf(s + n, cap - n, "CBAR,%d,1,%d,%d,0.,0.,1.\n", e++, g, g + 4);
        n += (size_t)snprintf(s + n, cap - n, "CBAR,%d,2,%d,%d,0.,0.,1.\n", e++, g, gn + 4);
      }
    }
  return s;
}

int main(int argc, char **argv) {
  int runs = argc > 1 ? atoi(argv[1]) : 5;
  if (runs < 1 || runs > 100) runs = 5;
  char *text = fb_bench_deck();
  if (!text) return 1;
  double t[4][100];
  size_t ndof = 0, nmode = 0;
  double f7 = 0;
  for (int r = 0; r < runs; r++) {
    fbError err;
    fbBdfDeck *d = NULL;
    fbFeModel *fe = NULL;
    fbModal *m = NULL, *c = NULL;
    double t0 = fr_now();
    if (fb_bdf_read_string(text, "bench.bdf", NULL, &d, &err)) goto fail;
    double t1 = fr_now();
    if (fb_fe_build(d, NULL, &fe, &err)) goto fail;
    double t2 = fr_now();
    fbModesOptions o = fb_modes_options_default();
    o.nmodes = 30;
    if (fb_modes_solve(fe, &o, &m, &err)) goto fail;
    double t3 = fr_now();
    static const int ifc[4] = {1, 4, 497, 500};
    o.interface_ids = ifc;
    o.ninterface = 4;
    if (fb_modes_craig_bampton(fe, &o, &c, NULL, &err)) goto fail;
    double t4 = fr_now();
    t[0][r] = t1 - t0, t[1][r] = t2 - t1, t[2][r] = t3 - t2, t[3][r] = t4 - t3;
    ndof = fe->n, nmode = m->nmode, f7 = m->freq_hz[6];
    fb_modal_free(c);
    fb_modal_free(m);
    fb_fe_free(fe);
    fb_bdf_free(d);
    continue;
  fail:
    fprintf(stderr, "bench_fe: %s\n", err.msg);
    return 1;
  }
  static const char *const names[4] = {"deck parse", "FE assembly", "30 free-free modes",
                                       "Craig-Bampton (4 nodes, 30 fixed)"};
  printf("bench_fe: %zu-DOF free-free frame, %zu elastic modes (first %.2f Hz), %d runs\n", ndof,
         nmode, f7, runs);
  for (int k = 0; k < 4; k++) {
    double med = fr_median(t[k], runs);
    printf("  %-36s median %8.3f s  (min %.3f, max %.3f)\n", names[k], med, t[k][0],
           t[k][runs - 1]);
  }
  free(text);
  return 0;
}
