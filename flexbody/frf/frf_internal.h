/* Shared by frf_residual.c and modal_resvec.c: the elastic flexibility of a free body. */
#ifndef FLEXBODY_FRF_INTERNAL_H
#define FLEXBODY_FRF_INTERNAL_H
#include "flexbody/frf.h"

/* The elastic (inertia-relief) flexibility G = Kt^-1 - R R^T / a of a free body, Kt = K + a (M R)
 * (M R)^T factorised, a = the first elastic w^2 of m (else tr K / tr M). */
typedef struct fbElasticFlex {
  size_t n;
  double *Kt; /* Cholesky factor (n x n, lower) */
  double *R;  /* mass-normalised rigid modes (n x 6) */
  double a;   /* the rigid modes' shift [1/s^2] */
  /* sparse (fb_eflex_init_sparse): G x by the fixed point y = B^-1 (x_e + s M y) on the
   * elastic DOFs, B = K + s M (s = a / 100) factored, x_e = x without its rigid-body part */
  const fbFeModel *fe;
  struct fbSpFactor *sp; /* the factor of B (NULL: dense) */
  double *w;             /* scratch (3 n) */
} fbElasticFlex;

fbStatus fb_eflex_init(const fbFeModel *fe, const fbModal *m, fbElasticFlex *g, fbError *err);
/* The same G on the sparse matrices (fe->S): no dense K or M needed. */
fbStatus fb_eflex_init_sparse(const fbFeModel *fe, const fbModal *m, fbElasticFlex *g,
                              fbError *err);
void fb_eflex_free(fbElasticFlex *g);
/* x <- G x (n): the elastic static response to load x. */
fbStatus fb_eflex_apply(const fbElasticFlex *g, double *x, fbError *err);
/* v (n) <- the unit load at point p in the independent DOFs; 0 (err set) if p is no grid. */
size_t fb_term_vec(const fbFeModel *fe, fbFrfPoint p, double *v, fbError *err);

#endif
