/* Inertia-relief static solve of a free FE model: the loads F balanced by the d'Alembert loads
 * of the rigid acceleration they cause, K u = F - M D a with a = (D^T M D)^-1 D^T F, solved on
 * six statically determinate supports, the rigid motion then removed by mass orthogonality
 * (u in the mean axes, D^T M u = 0). A second method beside the modal static deflection. */
#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"
#include "flexbody/fb_math.h"

/* Work arrays of one solve. */
typedef struct fbIrWork {
  size_t n;       /* independent DOFs */
  double *D;      /* rigid-body motions about the centre of mass (n x 6) */
  double *MD;     /* M D (n x 6) */
  double Mrr[36]; /* D^T M D, Cholesky factor (lower) */
  double *x;      /* load, then displacement (n) */
  double *b;      /* the load on the unsupported DOFs, then their displacement (n) */
  double *S;      /* scratch (n x 6) */
  double *Kr;     /* reduced stiffness, its Cholesky factor (n - 6 squared) */
  int *dof;       /* the unsupported DOFs (n - 6) */
  int sup[6];     /* supported DOFs */
} fbIrWork;

/* Whether every id is a grid of the model; else FB_ERR_INPUT naming the id. */
static fbStatus fb_ir_check_ids(const fbFeModel *fe, const int *ids, size_t nid, const char *what,
                                fbError *err) {
  for (size_t k = 0; k < nid; k++)
    if (fb_fe_grid_index(fe, ids[k]) < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "inertia relief: %s node %d is not a grid of the model", what, ids[k]);
  return FB_OK;
}

/* The nodal loads in the independent DOFs: u_grid = sum c x[idx] gives f[idx] += c f_grid. */
static fbStatus fb_ir_loads(const fbFeModel *fe, const int *ids, const double *loads, size_t nload,
                            double *f, fbError *err) {
  memset(f, 0, fe->n * sizeof *f);
  for (size_t k = 0; k < nload; k++) {
    size_t g = (size_t)fb_fe_grid_index(fe, ids[k]);
    for (int c = 0; c < 6; c++) {
      double v = loads[6 * k + (size_t)c];
      if (!isfinite(v))
        return fb_error_set(err, FB_ERR_INPUT,
                            "inertia relief: load at node %d component %d: expected a finite "
                            "value, found %g",
                            ids[k], c + 1, v);
      const fbFeTerm *t = &fe->terms[(6 * g + (size_t)c) * FB_FE_MAXTERM];
      int held = 1;
      for (int p = 0; p < FB_FE_MAXTERM; p++)
        if (t[p].idx >= 0) f[t[p].idx] += t[p].c * v, held = 0;
      if (held && v != 0.0)
        return fb_error_set(err, FB_ERR_INPUT,
                            "inertia relief: load at node %d component %d acts on a constrained "
                            "DOF",
                            ids[k], c + 1);
    }
  }
  return FB_OK;
}

/* D about the centre of mass, M D and the factorised rigid-body mass D^T M D; the model must be
 * free (K D = 0 to round-off). */
static fbStatus fb_ir_rigid(const fbFeModel *fe, fbIrWork *w, fbError *err) {
  size_t n = fe->n;
  double *KD = w->S;
  for (size_t i = 0; i < n; i++) {
    double r[3];
    fb_sub3(&fe->xyz[3 * (size_t)fe->dof_grid[i]], fe->mass.cg, r);
    fb_fe_dof_rigid(fe, i, r, &w->D[6 * i]);
  }
  int ni = (int)n;
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, ni, 6, ni, 1.0, fe->M, ni, w->D, 6, 0.0,
              w->MD, 6);
  cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, 6, 6, ni, 1.0, w->D, 6, w->MD, 6, 0.0,
              w->Mrr, 6);
  if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', 6, w->Mrr, 6) != 0)
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "inertia relief: the rigid-body mass matrix is singular (a massless "
                        "body or one without rotary inertia)");
  /* K D against the round-off of its products: sum |K_ij| |D_jp| */
  cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, ni, 6, ni, 1.0, fe->K, ni, w->D, 6, 0.0,
              KD, 6);
  double kmax = 0, dmax = 0, kd = 0;
  for (size_t i = 0; i < n; i++) {
    double row = 0;
    for (size_t j = 0; j < n; j++)
      row += fabs(fe->K[i * n + j]);
    kmax = fmax(kmax, row);
    for (int p = 0; p < 6; p++)
      dmax = fmax(dmax, fabs(w->D[6 * i + (size_t)p])), kd = fmax(kd, fabs(KD[6 * i + (size_t)p]));
  }
  if (kd > 1e-9 * kmax * dmax)
    return fb_error_set(err, FB_ERR_INPUT,
                        "inertia relief: expected a free body, found a model that its rigid-body "
                        "motions strain (|K D| %.3g of %.3g: SPC or grounded springs)",
                        kd, kmax * dmax);
  return FB_OK;
}

/* x <- x - M D a, a = (D^T M D)^-1 D^T x: the load balanced by the rigid acceleration's
 * d'Alembert load. With displacement, x <- x - D (D^T M D)^-1 (M D)^T x: the rigid part of a
 * displacement removed by mass orthogonality. */
static void fb_ir_remove_rigid(fbIrWork *w, int displacement) {
  const double *P = displacement ? w->MD : w->D, *Q = displacement ? w->D : w->MD;
  double a[6] = {0};
  for (size_t i = 0; i < w->n; i++)
    for (int p = 0; p < 6; p++)
      a[p] += P[6 * i + (size_t)p] * w->x[i];
  lapack_int info = LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', 6, 1, w->Mrr, 6, a, 1);
  FB_ASSERT(info == 0);
  for (size_t i = 0; i < w->n; i++)
    for (int p = 0; p < 6; p++)
      w->x[i] -= Q[6 * i + (size_t)p] * a[p];
}

/* Six DOFs whose rigid-body rows are independent (statically determinate supports): each the
 * DOF whose row lies farthest from the span of those already chosen (Gram-Schmidt). */
static fbStatus fb_ir_supports(fbIrWork *w, fbError *err) {
  size_t n = w->n;
  double *R = w->S;
  memcpy(R, w->D, 6 * n * sizeof *R);
  for (int s = 0; s < 6; s++) {
    size_t best = 0;
    double nbest = -1;
    for (size_t i = 0; i < n; i++) {
      double v = cblas_ddot(6, &R[6 * i], 1, &R[6 * i], 1);
      if (v > nbest) nbest = v, best = i;
    }
    if (!(nbest > 1e-20))
      return fb_error_set(err, FB_ERR_NUMERIC,
                          "inertia relief: the rigid-body motions do not span six DOFs");
    w->sup[s] = (int)best;
    double q[6];
    for (int p = 0; p < 6; p++)
      q[p] = R[6 * best + (size_t)p] / sqrt(nbest);
    for (size_t i = 0; i < n; i++)
      cblas_daxpy(6, -cblas_ddot(6, &R[6 * i], 1, q, 1), q, 1, &R[6 * i], 1);
  }
  return FB_OK;
}

/* K u = x on the DOFs other than the supports (u = 0 there), by Cholesky; a reduced K that is
 * singular or whose reciprocal condition is below n eps is a mechanism. */
static fbStatus fb_ir_solve(const fbFeModel *fe, fbIrWork *w, fbError *err) {
  size_t n = fe->n, nf = 0;
  for (size_t i = 0; i < n; i++) {
    int held = 0;
    for (int s = 0; s < 6; s++)
      held |= w->sup[s] == (int)i;
    if (!held) w->b[nf] = w->x[i], w->dof[nf++] = (int)i;
  }
  for (size_t i = 0; i < nf; i++)
    for (size_t j = 0; j < nf; j++)
      w->Kr[i * nf + j] = fe->K[(size_t)w->dof[i] * n + (size_t)w->dof[j]];
  lapack_int m = (lapack_int)nf;
  double anorm = LAPACKE_dlansy(LAPACK_ROW_MAJOR, '1', 'L', m, w->Kr, m), rcond = 0;
  lapack_int info = LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', m, w->Kr, m);
  if (info == 0) info = LAPACKE_dpocon(LAPACK_ROW_MAJOR, 'L', m, w->Kr, m, anorm, &rcond);
  if (info != 0 || !(rcond > (double)nf * DBL_EPSILON))
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "inertia relief: the stiffness on six statically determinate supports "
                        "is %s: a mechanism",
                        info ? "not positive definite" : "singular to round-off");
  info = LAPACKE_dpotrs(LAPACK_ROW_MAJOR, 'L', m, 1, w->Kr, m, w->b, 1);
  FB_ASSERT(info == 0);
  memset(w->x, 0, n * sizeof *w->x);
  for (size_t i = 0; i < nf; i++)
    w->x[w->dof[i]] = w->b[i];
  return FB_OK;
}

/* Grid displacements u (6 per node) of the independent DOFs x. */
static void fb_ir_gather(const fbFeModel *fe, const double *x, const int *ids, size_t nid,
                         double *u) {
  for (size_t k = 0; k < nid; k++) {
    size_t g = (size_t)fb_fe_grid_index(fe, ids[k]);
    for (size_t c = 0; c < 6; c++) {
      const fbFeTerm *t = &fe->terms[(6 * g + c) * FB_FE_MAXTERM];
      double s = 0;
      for (int p = 0; p < FB_FE_MAXTERM; p++)
        if (t[p].idx >= 0) s += t[p].c * x[t[p].idx];
      u[6 * k + c] = s;
    }
  }
}

static void fb_ir_free(fbIrWork *w) {
  free(w->D), free(w->MD), free(w->x), free(w->b), free(w->S), free(w->Kr), free(w->dof);
}

static fbStatus fb_ir_alloc(size_t n, fbIrWork *w, fbError *err) {
  memset(w, 0, sizeof *w);
  w->n = n;
  size_t nf = n > 6 ? n - 6 : 1;
  w->D = malloc(6 * n * sizeof *w->D), w->MD = malloc(6 * n * sizeof *w->MD);
  w->x = malloc(n * sizeof *w->x), w->b = malloc(n * sizeof *w->b);
  w->S = malloc(6 * n * sizeof *w->S), w->Kr = malloc(nf * nf * sizeof *w->Kr);
  w->dof = malloc(n * sizeof *w->dof);
  if (w->D && w->MD && w->x && w->b && w->S && w->Kr && w->dof) return FB_OK;
  fb_ir_free(w);
  return fb_error_set(err, FB_ERR_NOMEM, "inertia relief: out of memory for %zu DOFs", n);
}

fbStatus fb_fe_inertia_relief(const fbFeModel *fe, const int *load_ids, const double *loads,
                              size_t nload, const int *out_ids, size_t nout, double *u,
                              fbError *err) {
  FB_ASSERT(fe && (nload == 0 || (load_ids && loads)) && (nout == 0 || (out_ids && u)));
  if (fe->n <= 6)
    return fb_error_set(err, FB_ERR_INPUT,
                        "inertia relief: expected a model of more than 6 DOFs, found %zu", fe->n);
  if (fb_fe_need_dense(fe, "inertia relief", err) != FB_OK) return err->status;
  fbStatus st = fb_ir_check_ids(fe, load_ids, nload, "load", err);
  if (st == FB_OK) st = fb_ir_check_ids(fe, out_ids, nout, "output", err);
  if (st != FB_OK) return st;
  fb_lapack_deterministic();
  fbIrWork w;
  st = fb_ir_alloc(fe->n, &w, err);
  if (st == FB_OK) st = fb_ir_loads(fe, load_ids, loads, nload, w.x, err);
  if (st == FB_OK) st = fb_ir_rigid(fe, &w, err);
  if (st == FB_OK) st = fb_ir_supports(&w, err);
  if (st == FB_OK) {
    fb_ir_remove_rigid(&w, 0); /* F - M D a: self-balanced */
    st = fb_ir_solve(fe, &w, err);
  }
  if (st == FB_OK) {
    fb_ir_remove_rigid(&w, 1); /* the mean axes: D^T M u = 0 */
    fb_ir_gather(fe, w.x, out_ids, nout, u);
  }
  fb_ir_free(&w);
  return st;
}
