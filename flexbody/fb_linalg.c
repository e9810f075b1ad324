/* Dense LU factorisation and solve (LAPACKE, row-major) for the small systems of the hosts
 * (the static equilibrium of the vehicle). */
#include <lapacke.h>

#include "flexbody/fb_base.h"

int fb_lu_factor(size_t n, double *A, int *piv) {
  fb_lapack_deterministic();
  lapack_int info =
      LAPACKE_dgetrf(LAPACK_ROW_MAJOR, (lapack_int)n, (lapack_int)n, A, (lapack_int)n, piv);
  return info > 0 ? (int)info : (info < 0 ? -1 : 0);
}

void fb_lu_solve(size_t n, const double *A, const int *piv, double *b) {
  LAPACKE_dgetrs(LAPACK_ROW_MAJOR, 'N', (lapack_int)n, 1, A, (lapack_int)n, piv, b, 1);
}
