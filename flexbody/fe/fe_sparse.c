/* Sparse K and M of the FE model: the pattern from the element loops (contributions counted,
 * listed, sorted and merged per row), values summed in element order into compressed rows;
 * AUTOSPC compaction, dense copies for small models, products and Matrix Market export. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fe_internal.h"

fbStatus fb_sp_begin(fbSpAsm *a, fbFeSparse *S, size_t n, fbError *err) {
  memset(a, 0, sizeof *a);
  memset(S, 0, sizeof *S);
  a->S = S;
  a->n = n;
  a->pass = FB_SP_COUNT;
  a->start = calloc(n + 1, sizeof *a->start);
  a->fill = calloc(n + 1, sizeof *a->fill);
  if (!a->start || !a->fill) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  return FB_OK;
}

/* The slot of column j in row i (the pattern holds it). */
static size_t fb_sp_slot(const fbFeSparse *S, int i, int j) {
  size_t lo = S->rowptr[i], hi = S->rowptr[i + 1];
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (S->col[mid] < j)
      lo = mid + 1;
    else
      hi = mid;
  }
  FB_ASSERT(lo < S->rowptr[i + 1] && S->col[lo] == j);
  return lo;
}

void fb_sp_add(fbSpAsm *a, int i, int j, double v, int is_mass) {
  if (a->pass == FB_SP_COUNT) {
    a->fill[i]++;
  } else if (a->pass == FB_SP_LIST) {
    a->raw[a->start[i] + a->fill[i]++] = j;
  } else {
    size_t s = fb_sp_slot(a->S, i, j);
    (is_mass ? a->S->M : a->S->K)[s] += v;
  }
}

static int fb_int_cmp(const void *x, const void *y) {
  int a = *(const int *)x, b = *(const int *)y;
  return (a > b) - (a < b);
}

/* Every row's listed columns sorted, repeats merged: rowptr and col. */
static fbStatus fb_sp_pattern(fbSpAsm *a, fbError *err) {
  fbFeSparse *S = a->S;
  S->rowptr = malloc((a->n + 1) * sizeof *S->rowptr);
  if (!S->rowptr) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  size_t k = 0;
  for (size_t i = 0; i < a->n; i++) { /* in place: row i's merged columns never pass its start */
    int *r = &a->raw[a->start[i]];
    size_t len = a->fill[i]; /* listed; the count was an upper bound */
    qsort(r, len, sizeof *r, fb_int_cmp);
    S->rowptr[i] = k;
    for (size_t p = 0; p < len; p++)
      if (p == 0 || r[p] != r[p - 1]) a->raw[k++] = r[p];
  }
  S->rowptr[a->n] = S->nnz = k;
  S->col = realloc(a->raw, (k + 1) * sizeof *S->col);
  if (!S->col) S->col = a->raw;
  a->raw = NULL;
  S->K = calloc(k + 1, sizeof *S->K);
  S->M = calloc(k + 1, sizeof *S->M);
  if (!S->K || !S->M)
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory for %zu sparse entries", k);
  return FB_OK;
}

fbStatus fb_sp_next(fbSpAsm *a, fbError *err) {
  if (a->pass == FB_SP_COUNT) {
    for (size_t i = 0; i < a->n; i++)
      a->start[i + 1] = a->start[i] + a->fill[i], a->fill[i] = 0;
    a->raw = malloc((a->start[a->n] + 1) * sizeof *a->raw);
    if (!a->raw)
      return fb_error_set(err, FB_ERR_NOMEM, "out of memory for %zu matrix contributions",
                          a->start[a->n]);
  } else if (a->pass == FB_SP_LIST) {
    fbStatus st = fb_sp_pattern(a, err);
    if (st != FB_OK) return st;
  }
  a->pass++;
  return FB_OK;
}

void fb_sp_end(fbSpAsm *a) {
  free(a->start);
  free(a->fill);
  free(a->raw);
  a->start = a->fill = NULL;
  a->raw = NULL;
}

void fb_fe_sparse_free(fbFeSparse *S) {
  free(S->rowptr);
  free(S->col);
  free(S->K);
  free(S->M);
  memset(S, 0, sizeof *S);
}

void fb_fe_sparse_compact(fbFeSparse *S, size_t n, const int *map) {
  size_t k = 0, r = 0;
  for (size_t i = 0; i < n; i++) {
    size_t b = S->rowptr[i], e = S->rowptr[i + 1];
    if (map[i] < 0) continue;
    S->rowptr[r++] = k;
    for (size_t p = b; p < e; p++) {
      int j = map[S->col[p]];
      if (j < 0) continue;
      S->col[k] = j, S->K[k] = S->K[p], S->M[k] = S->M[p];
      k++;
    }
  }
  S->rowptr[r] = S->nnz = k;
}

fbStatus fb_fe_sparse_dense(const fbFeSparse *S, size_t n, double **K, double **M, fbError *err) {
  *K = calloc(n * n, sizeof **K);
  *M = calloc(n * n, sizeof **M);
  if (!*K || !*M)
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory for %zu x %zu matrices", n, n);
  for (size_t i = 0; i < n; i++)
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++) {
      (*K)[i * n + (size_t)S->col[p]] = S->K[p];
      (*M)[i * n + (size_t)S->col[p]] = S->M[p];
    }
  return FB_OK;
}

fbStatus fb_fe_dense(fbFeModel *m, fbError *err) {
  if (m->K && m->M) return FB_OK;
  free(m->K), free(m->M);
  m->K = m->M = NULL;
  fbStatus st = fb_fe_sparse_dense(&m->S, m->n, &m->K, &m->M, err);
  if (st != FB_OK) free(m->K), free(m->M), m->K = m->M = NULL;
  return st;
}

fbStatus fb_fe_need_dense(const fbFeModel *m, const char *what, fbError *err) {
  if (m->K && m->M) return FB_OK;
  return fb_error_set(err, FB_ERR_INPUT,
                      "%s: expected a model of at most %d DOFs (it needs the dense K and M), "
                      "found %zu DOFs (a larger model: normal modes by the sparse eigen solver "
                      "only)",
                      what, FB_FE_DENSE_MAX_DOF, m->n);
}

double fb_fe_diag(const fbFeModel *m, size_t i, int is_mass) {
  const fbFeSparse *S = &m->S;
  for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++)
    if ((size_t)S->col[p] == i) return (is_mass ? S->M : S->K)[p];
  return 0.0;
}

void fb_fe_spmv(const fbFeModel *m, int is_mass, const double *x, double *y) {
  const fbFeSparse *S = &m->S;
  const double *v = is_mass ? S->M : S->K;
  for (size_t i = 0; i < m->n; i++) {
    double s = 0;
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++)
      s += v[p] * x[S->col[p]];
    y[i] = s;
  }
}

void fb_fe_spmv_km(const fbFeModel *m, const double *x, double *Kx, double *Mx) {
  const fbFeSparse *S = &m->S;
  for (size_t i = 0; i < m->n; i++) {
    double k = 0, g = 0;
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++) {
      double v = x[S->col[p]];
      k += S->K[p] * v, g += S->M[p] * v;
    }
    Kx[i] = k, Mx[i] = g;
  }
}

/* One matrix, lower triangle, 1-based, %.17g (exact round trip). */
static fbStatus fb_mtx_one(const fbFeModel *m, int is_mass, const char *path, fbError *err) {
  const fbFeSparse *S = &m->S;
  const double *v = is_mass ? S->M : S->K;
  FILE *fp = fopen(path, "w");
  if (!fp) return fb_error_set(err, FB_ERR_IO, "%s: %s", path, strerror(errno));
  size_t nl = 0;
  for (size_t i = 0; i < m->n; i++)
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++)
      nl += (size_t)S->col[p] <= i;
  fprintf(fp, "%%%%MatrixMarket matrix coordinate real symmetric\n%% flexride %s, %zu DOF\n",
          is_mass ? "mass M [kg, kg m^2]" : "stiffness K [N/m, N m/rad]", m->n);
  fprintf(fp, "%zu %zu %zu\n", m->n, m->n, nl);
  for (size_t i = 0; i < m->n; i++)
    for (size_t p = S->rowptr[i]; p < S->rowptr[i + 1]; p++)
      if ((size_t)S->col[p] <= i) fprintf(fp, "%zu %d %.17g\n", i + 1, S->col[p] + 1, v[p]);
  int bad = ferror(fp);
  if (fclose(fp) != 0 || bad) return fb_error_set(err, FB_ERR_IO, "%s: write failed", path);
  return FB_OK;
}

fbStatus fb_fe_write_mtx(const fbFeModel *m, const char *kpath, const char *mpath, fbError *err) {
  fbStatus st = fb_mtx_one(m, 0, kpath, err);
  return st == FB_OK ? fb_mtx_one(m, 1, mpath, err) : st;
}
