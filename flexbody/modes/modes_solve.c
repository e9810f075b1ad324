/* Normal modes by dense LAPACKE: the lowest eigenpairs of K x = lambda M x from the shifted,
 * inverted problem M x = mu (K + s M) x (B = K + s M is positive definite for a free body and
 * tolerates massless DOFs; lambda = 1/mu - s), rigid modes counted, mass normalisation and
 * orthogonality checks, shapes expanded to the nodes. */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "modes_internal.h"

fbModesOptions fb_modes_options_default(void) {
  fbModesOptions o;
  memset(&o, 0, sizeof o);
  o.nmodes = 20;
  o.free_free = 1;
  o.rigid_tol_hz = 0.5;
  o.shift_hz = 10.0;
  o.solver = FB_SOLVER_AUTO;
  return o;
}

double fb_modal_default_zeta(double f) { return f < 100.0 ? 0.01 : (f < 1000.0 ? 0.10 : 1.0); }

size_t fb_modal_default_zeta_breaks(const double **f_hz) {
  static const double brk[2] = {100.0, 1000.0};
  *f_hz = brk;
  return 2;
}

/* A mode has mass when its mu = z'M z (z'B z = 1) is above this fraction of the largest mu,
 * the lowest mode's. A massless direction of M gives mu at round-off, about 1e-16 of the
 * largest (the frame of tests/cli_body_input.sh asked for one mode too many: 0.5-0.7 GHz);
 * a real mode at 1e-12 is 10^6 times the shift frequency (10 MHz for the default 10 Hz). */
#define FB_EIG_MASS_REL 1e-12

/* The DOFs with mass (M_ii > 0): a positive semi-definite M has at most that rank, so at most
 * that many modes; beyond them a solver returns round-off. */
static size_t fb_eig_mass_dofs(const double *M, size_t n) {
  size_t k = 0;
  for (size_t i = 0; i < n; i++)
    k += M[i * n + i] > 0;
  return k;
}

static fbStatus fb_eig_check_mass(const double *M, size_t n, size_t nwant, fbError *err) {
  size_t nmass = fb_eig_mass_dofs(M, n);
  if (nwant <= nmass) return FB_OK;
  return fb_error_set(err, FB_ERR_INPUT,
                      "expected at most %zu modes: the model has %zu DOFs with mass (of %zu), "
                      "found %zu asked for",
                      nmass, nmass, n, nwant);
}

/* Dense: LAPACKE_dsygvx on the shifted, inverted problem, eigenvalue indices n-nwant+1..n. */
fbStatus fb_eig_lowest_dense(const double *K, const double *M, size_t n, size_t nwant, double shift,
                             double *lambda, double *X, fbError *err) {
  fbStatus st = fb_eig_check_mass(M, n, nwant, err);
  if (st != FB_OK) return st;
  double *A = malloc(n * n * sizeof *A), *B = malloc(n * n * sizeof *B);
  double *w = malloc(n * sizeof *w), *Z = malloc(n * nwant * sizeof *Z);
  lapack_int *ifail = malloc(n * sizeof *ifail);
  if (!A || !B || !w || !Z || !ifail) {
    st = fb_error_set(err, FB_ERR_NOMEM, "out of memory for a %zu-DOF eigenproblem", n);
    goto done;
  }
  for (size_t i = 0; i < n * n; i++)
    A[i] = M[i], B[i] = K[i] + shift * M[i];
  lapack_int nfound = 0, N = (lapack_int)n;
  lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'I', 'L', N, A, N, B, N, 0.0, 0.0,
                                   N - (lapack_int)nwant + 1, N, 0.0, &nfound, w, Z, N, ifail);
  if (info > N) {
    st = fb_error_set(err, FB_ERR_NUMERIC,
                      "eigen solution: K + s M is not positive definite "
                      "(a mechanism or negative stiffness; LAPACK info %d)",
                      (int)info);
    goto done;
  }
  if (info != 0 || nfound != (lapack_int)nwant) {
    st = fb_error_set(err, FB_ERR_SOLVER,
                      "eigen solution failed (LAPACKE_dsygvx info %d, %d "
                      "of %zu found)",
                      (int)info, (int)nfound, nwant);
    goto done;
  }
  /* mu ascending -> lambda ascending from the last column; z^T B z = 1, z^T M z = mu. */
  double mu_max = w[nwant - 1];
  for (size_t j = 0; j < nwant; j++) {
    size_t c = nwant - 1 - j;
    double mu = w[c];
    if (!(mu > 0 && mu > FB_EIG_MASS_REL * mu_max)) { /* M of lower rank than its mass DOFs */
      st = fb_error_set(err, FB_ERR_INPUT,
                        "expected at most %zu modes: the model has %zu DOFs with mass but %zu "
                        "modes with mass (z'M z / z'(K + s M) z above %.0e of the lowest "
                        "mode's), found %zu asked for",
                        j, fb_eig_mass_dofs(M, n), j, FB_EIG_MASS_REL, nwant);
      goto done;
    }
    lambda[j] = 1.0 / mu - shift;
    double s = 1.0 / sqrt(mu);
    for (size_t i = 0; i < n; i++)
      X[i * nwant + j] = Z[c * n + i] * s;
  }
done:
  free(A);
  free(B);
  free(w);
  free(Z);
  free(ifail);
  return st;
}

fbStatus fb_eig_lowest(const double *K, const double *M, size_t n, size_t nwant, double shift,
                       double *lambda, double *X, fbError *err) {
  if (nwant == 0 || nwant > n)
    return fb_error_set(err, FB_ERR_INPUT, "asked for %zu modes of a %zu-DOF model", nwant, n);
  fbStatus mst = fb_eig_check_mass(M, n, nwant, err);
  if (mst != FB_OK) return mst;
  if (n >= 1000 && 20 * nwant <= n) { /* a few modes of a large model: Krylov first */
    int ok = 0;
    fbStatus st = fb_eig_lowest_krylov(K, M, n, nwant, shift, lambda, X, &ok, err);
    if (st != FB_OK || ok) return st;
    fb_log(FB_LOG_DEBUG, "Krylov eigen solver did not converge; dense solution");
  }
  return fb_eig_lowest_dense(K, M, n, nwant, shift, lambda, X, err);
}

/* T = A X (n x m, row-major) for A = K (pass 1) or M: dense when the model has it. */
static void fb_ortho_product(const fbFeModel *fe, int pass, const double *X, size_t m, double *T) {
  size_t n = fe->n;
  const double *A = pass ? fe->K : fe->M;
  if (A) {
    cblas_dgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, (int)n, (int)m, (int)n, 1.0, A, (int)n,
                X, (int)m, 0.0, T, (int)m);
    return;
  }
  const fbFeSparse *S = &fe->S;
  const double *v = pass ? S->K : S->M;
  for (size_t i = 0; i < n; i++) {
    double *t = &T[i * m];
    memset(t, 0, m * sizeof *t);
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++) {
      const double *x = &X[(size_t)S->col[p] * m];
      for (size_t j = 0; j < m; j++)
        t[j] += v[p] * x[j];
    }
  }
}

/* Largest rigid coupling |D^T M phi| of the elastic modes j >= j0, T = M X (n x m): one sweep
 * over the DOFs, each DOF's rigid row computed once. */
static double fb_rigid_coupling(const fbFeModel *fe, const double *T, size_t m, size_t j0) {
  double *s = calloc(6 * m, sizeof *s), rc = 0;
  if (!s) return NAN;
  for (size_t i = 0; i < fe->n; i++) {
    double D[6]; /* row of the rigid motions at this DOF */
    fb_fe_dof_rigid(fe, i, &fe->xyz[3 * (size_t)fe->dof_grid[i]], D);
    for (size_t j = j0; j < m; j++)
      for (int p = 0; p < 6; p++)
        s[6 * j + (size_t)p] += D[p] * T[i * m + j];
  }
  for (size_t k = 6 * j0; k < 6 * m; k++)
    rc = fmax(rc, fabs(s[k]));
  free(s);
  return rc;
}

/* Orthogonality residuals of X (n x m, row-major) against M and K. */
void fb_modes_ortho(const fbFeModel *fe, const double *X, size_t m, const double *lambda,
                    fbModal *out, fbError *err) {
  size_t n = fe->n;
  double *T = malloc(n * m * sizeof *T), *G = malloc(m * m * sizeof *G);
  if (!T || !G) {
    fb_error_set(err, FB_ERR_NOMEM, "out of memory");
    free(T), free(G);
    out->ortho_mass = out->ortho_stiff = NAN;
    return;
  }
  double lmax = 0;
  for (size_t j = 0; j < m; j++)
    lmax = fmax(lmax, fabs(lambda[j]));
  for (int pass = 0; pass < 2; pass++) {
    fb_ortho_product(fe, pass, X, m, T);
    cblas_dgemm(CblasRowMajor, CblasTrans, CblasNoTrans, (int)m, (int)m, (int)n, 1.0, X, (int)m, T,
                (int)m, 0.0, G, (int)m);
    double r = 0;
    for (size_t i = 0; i < m; i++)
      for (size_t j = 0; j < m; j++) {
        double ref = i == j ? (pass ? lambda[i] : 1.0) : 0.0;
        r = fmax(r, fabs(G[i * m + j] - ref) / (pass ? (lmax > 0 ? lmax : 1.0) : 1.0));
      }
    if (pass)
      out->ortho_stiff = r;
    else
      out->ortho_mass = r;
    if (pass) break;
    out->rigid_coupling = out->nrigid ? fb_rigid_coupling(fe, T, m, out->nrigid) : NAN;
  }
  free(T);
  free(G);
}

fbStatus fb_modes_pack(const fbFeModel *fe, const fbModesOptions *o, const double *lambda,
                       const double *X, size_t m, size_t nrigid, const char *method, fbModal **out,
                       fbError *err) {
  size_t nnode = o->node_ids ? o->nnode : fe->ngrid;
  fbModal *md = fb_modal_alloc(nrigid, m - nrigid, nnode, err);
  if (!md) return err->status;
  snprintf(md->method, sizeof md->method, "%s", method);
  md->mass = fe->mass;
  md->checksum = fe->checksum;
  long *gi = malloc((nnode + 1) * sizeof *gi);
  double *x = malloc((fe->n + 1) * sizeof *x), *u = malloc(6 * fe->ngrid * sizeof *u);
  if (!gi || !x || !u) {
    free(gi), free(x), free(u), fb_modal_free(md);
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  }
  for (size_t k = 0; k < nnode; k++) {
    gi[k] = o->node_ids ? fb_fe_grid_index(fe, o->node_ids[k]) : (long)k;
    if (gi[k] < 0) {
      int id = o->node_ids[k];
      free(gi), free(x), free(u), fb_modal_free(md);
      return fb_error_set(err, FB_ERR_INPUT, "node %d is not a grid of the model", id);
    }
    md->node_id[k] = fe->grid_id[gi[k]];
    memcpy(&md->xyz[3 * k], &fe->xyz[3 * (size_t)gi[k]], 3 * sizeof(double));
  }
  for (size_t j = 0; j < m; j++) {
    double f = j < nrigid ? 0.0 : sqrt(fmax(lambda[j], 0.0)) / FB_TWO_PI;
    md->freq_hz[j] = f;
    md->zeta[j] = j < nrigid ? 0.0 : fb_modal_default_zeta(f);
    for (size_t i = 0; i < fe->n; i++)
      x[i] = X[i * m + j];
    fb_fe_expand(fe, x, u);
    for (size_t k = 0; k < nnode; k++)
      memcpy(&md->phi[(j * nnode + k) * 6], &u[6 * (size_t)gi[k]], 6 * sizeof(double));
  }
  fb_modes_ortho(fe, X, m, lambda, md, err);
  free(gi), free(x), free(u);
  *out = md;
  return FB_OK;
}

/* Count the rigid modes (lambda below the tolerance) and check against the expectation. */
fbStatus fb_modes_rigid_count(const double *lambda, size_t m, const fbModesOptions *o,
                              size_t *nrigid, fbError *err) {
  double tol = FB_TWO_PI * o->rigid_tol_hz;
  size_t k = 0;
  while (k < m && lambda[k] < tol * tol)
    k++;
  size_t want = o->free_free ? 6 : 0;
  if (k != want)
    return fb_error_set(err, FB_ERR_NUMERIC,
                        "%zu modes below %g Hz where %zu rigid-body "
                        "modes were expected (%s)",
                        k, o->rigid_tol_hz, want,
                        k > want ? "a mechanism or an unconnected part"
                                 : "the model is constrained; use a free-free model");
  *nrigid = k;
  return FB_OK;
}

fbStatus fb_modes_solve(const fbFeModel *fe, const fbModesOptions *opt, fbModal **out,
                        fbError *err) {
  FB_ASSERT(fe && out);
  *out = NULL;
  fbModesOptions o = opt ? *opt : fb_modes_options_default();
  if (o.solver == FB_SOLVER_SPARSE || (o.solver == FB_SOLVER_AUTO && !fe->K))
    return fb_modes_solve_sparse(fe, &o, out, err);
  if (fb_fe_need_dense(fe, "dense eigen solver", err) != FB_OK) return err->status;
  size_t want = o.nmodes + (o.free_free ? 6 : 0);
  if (want > fe->n) want = fe->n;
  double *lambda = malloc(want * sizeof *lambda), *X = malloc(fe->n * want * sizeof *X);
  if (!lambda || !X) {
    free(lambda), free(X);
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  }
  double s = FB_TWO_PI * o.shift_hz;
  fbStatus st = fb_eig_lowest(fe->K, fe->M, fe->n, want, s * s, lambda, X, err);
  size_t nr = 0;
  if (st == FB_OK) st = fb_modes_rigid_count(lambda, want, &o, &nr, err);
  if (st == FB_OK) st = fb_modes_pack(fe, &o, lambda, X, want, nr, "free", out, err);
  free(lambda);
  free(X);
  return st;
}
