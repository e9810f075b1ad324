/* The exact method: x = [q, q'], x' = A x + E g(t), A = [0 I; -Kt -Ct], E = [0; I], g linear
 * over the step (first-order hold), discretised exactly through the exponential of the
 * augmented matrix (C. Van Loan, IEEE TAC 23 (1978); Franklin, Powell, Workman, "Digital
 * control of dynamic systems", 4.3.4):
 *   exp(h [A E 0; 0 0 I/h; 0 0 0]) = [F G0 G1; 0 I I; 0 0 I],
 *   x(t + h) = F x(t) + G0 g(t) + G1 (g(t + h) - g(t)).
 * Unconditionally stable (F = exp(A h) of a stable A), exact for the linear system. */
#include <cblas.h>
#include <string.h>

#include "dyn_internal.h"

fbStatus fb_modal_body_exact_prepare(fbModalBody *b, double h, fbError *err) {
  size_t nq = b->nq, n2 = 2 * nq, n4 = 4 * nq;
  double *M = b->aug;
  memset(M, 0, n4 * n4 * sizeof *M);
  for (size_t k = 0; k < nq; k++) {
    M[k * n4 + nq + k] = h;
    for (size_t l = 0; l < nq; l++) {
      M[(nq + k) * n4 + l] = -h * b->Kt[k * nq + l];
      M[(nq + k) * n4 + nq + l] = -h * b->Ct[k * nq + l];
    }
    M[(nq + k) * n4 + n2 + k] = h;
    M[(n2 + k) * n4 + 3 * nq + k] = 1.0;
  }
  b->h_exact = 0.0;
  fbStatus s = fb_expm(n4, M, b->expm, b->expm_work, err);
  if (s) return s;
  /* G = [F, G0 - G1, G1]: rows of x */
  for (size_t i = 0; i < n2; i++) {
    const double *e = &b->expm[i * n4];
    double *g = &b->G[i * n4];
    memcpy(g, e, n2 * sizeof *g);
    for (size_t k = 0; k < nq; k++) {
      g[n2 + k] = e[n2 + k] - e[3 * nq + k];
      g[3 * nq + k] = e[3 * nq + k];
    }
  }
  if (b->on_demand && b->natt) { /* H = [F, (G0 - G1) P, G1 P], P = [PK PC] */
    size_t na6 = 6 * b->natt, n = n2 + 4 * na6;
    for (size_t i = 0; i < n2; i++)
      memcpy(&b->H[i * n], &b->G[i * n4], n2 * sizeof *b->H);
    const double *P[2] = {b->PK, b->PC};
    for (int e = 0; e < 2; e++)     /* the start (G0 - G1), the end G1 */
      for (int m = 0; m < 2; m++) { /* r through PK, v through PC */
        cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n2, (int)na6, (int)nq, 1.0,
                    b->G + n2 + (size_t)e * nq, (int)n4, P[m], (int)na6, 0.0,
                    b->H + n2 + (size_t)(2 * e + m) * na6, (int)n);
      }
  }
  b->h_exact = h;
  return FB_OK;
}

fbStatus fb_modal_body_exact_step(fbModalBody *b, double t, double h, const fbModalBodyInput *in,
                                  fbError *err) {
  size_t nq = b->nq, n4 = 4 * nq;
  fbStatus s = FB_OK;
  if (h != b->h_exact && (s = fb_modal_body_exact_prepare(b, h, err))) return s;
  memcpy(b->x0, b->q, nq * sizeof(double));
  memcpy(b->x0 + nq, b->qd, nq * sizeof(double));
  memcpy(b->x0 + 2 * nq, b->g0, nq * sizeof(double));
  memcpy(b->x0 + 3 * nq, b->g1, nq * sizeof(double));
  cblas_dgemv(CblasRowMajor, CblasNoTrans, (int)(2 * nq), (int)n4, 1.0, b->G, (int)n4, b->x0, 1,
              0.0, b->x1, 1);
  if ((s = fb_modal_body_check_finite(b, b->x1, t + h, err))) return s;
  fb_modal_body_commit(b, t + h, h, b->x1, in);
  return FB_OK;
}
