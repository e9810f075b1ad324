/* The CBUSH element matrix in the basic frame: six uncoupled springs K1..K6 along and about
 * the element axes at the spring point, tied rigidly to GA and GB (QRG CBUSH): the relative
 * motion there is T_B u_B - T_A u_A, T = [I, -S(r); 0, I], r from the grid to the point. */
#include <string.h>

#include "fe_internal.h"

/* G (6 x nd): the relative motion at the point in basic from the grids' basic DOFs. */
static void fb_bush_g(const fbBdfBush *b, const double *xa, const double *xb, int nd,
                      double G[6][12]) {
  memset(G, 0, 6 * sizeof G[0]);
  for (int e = 0; e < nd / 6; e++) {
    const double *x = e ? xb : xa;
    double r[3], sg = (nd == 12 && e == 0) || nd == 6 ? -1.0 : 1.0;
    for (int k = 0; k < 3; k++)
      r[k] = b->at[k] - x[k];
    double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
    for (int p = 0; p < 6; p++)
      G[p][6 * e + p] = sg;
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++)
        G[p][6 * e + 3 + q] = -sg * S[p][q];
  }
}

int fb_fe_bush_matrix(const fbBdfBush *b, const double *xa, const double *xb, double *ke) {
  int nd = b->gb ? 12 : 6;
  double G[6][12], Kb[6][6] = {{0}};
  fb_bush_g(b, xa, xb, nd, G);
  /* Kb = blockdiag(R^T diag(K1..K3) R, R^T diag(K4..K6) R), R's rows the element axes */
  for (int blk = 0; blk < 2; blk++)
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++)
        for (int a = 0; a < 3; a++)
          Kb[3 * blk + p][3 * blk + q] += b->axes[a][p] * b->k[3 * blk + a] * b->axes[a][q];
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      double s = 0;
      for (int p = 0; p < 6; p++)
        for (int q = 0; q < 6; q++)
          s += G[p][i] * Kb[p][q] * G[q][j];
      ke[i * nd + j] = s;
    }
  return nd;
}
