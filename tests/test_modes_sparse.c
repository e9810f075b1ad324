/* The sparse assembly and the sparse eigen solver against the dense ones: every test deck
 * below 10^4 DOFs (the bundled sedan body, the MSC beam deck, the reader's corpus) gives the
 * same frequencies to 1e-9 and the same shapes up to sign; the dense copies equal the sparse
 * matrices; a sparse-only model is refused by the dense consumers; Matrix Market round trip. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "fe_test.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"

static const char *const decks[] = {
    "vehicles/sedan_body.bdf",
    "tests/nastran_beam_modes/beam_modes.dat",
    "tests/fuzz/corpus_bdf/case_control_chain.bdf",
    "tests/fuzz/corpus_bdf/case_control_subcases.bdf",
    "tests/fuzz/corpus_bdf/cbar_cbeam.blk",
    "tests/fuzz/corpus_bdf/cbush_pbush.bdf",
    "tests/fuzz/corpus_bdf/conm1_celas.bdf",
    "tests/fuzz/corpus_bdf/coord_systems.bdf",
    "tests/fuzz/corpus_bdf/fixed_cantilever.bdf",
    "tests/fuzz/corpus_bdf/frame_free.bdf",
    "tests/fuzz/corpus_bdf/params_output_only.bdf",
    "tests/fuzz/corpus_bdf/rbe3_spider.bdf",
    "tests/fuzz/corpus_bdf/sedan_cut.bdf",
};

static fbFeModel *build(const char *rel, int constrained, int dense) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", FR_SOURCE_DIR, rel);
  fbBdfDeck *d = NULL;
  fbError err;
  if (fb_bdf_load(path, &d, &err) != FB_OK) return NULL;
  fbFeOptions o = fb_fe_options_default();
  if (!constrained) o.spc_set = 0, o.ignore_ps = 1;
  o.dense = dense;
  fbFeModel *fe = NULL;
  if (constrained && d->case_spc <= 0) { /* nothing constrains this deck */
    fb_bdf_free(d);
    return NULL;
  }
  if (fb_fe_build(d, &o, &fe, &err) != FB_OK) fe = NULL;
  fb_bdf_free(d);
  return fe;
}

/* Shape j of b in the span of a's shapes of the modes within 1e-3 of its frequency (one mode:
 * equal up to sign; a cluster of close modes: any basis of it is right), to 1e-6. */
static void check_shape(const fbModal *a, const fbModal *b, size_t j) {
  size_t m = a->nrigid + a->nmode, len = 6 * a->nnode, nq = 0;
  double f = a->freq_hz[j], *Q = malloc(m * len * sizeof *Q), *v = malloc(len * sizeof *v);
  assert_true(Q && v);
  for (size_t k = a->nrigid; k < m; k++) { /* Gram-Schmidt on the cluster's shapes */
    if (fabs(a->freq_hz[k] - f) > 1e-3 * f) continue;
    double *q = &Q[nq * len];
    memcpy(q, &a->phi[k * len], len * sizeof *q);
    for (int pass = 0; pass < 2; pass++)
      for (size_t p = 0; p < nq; p++) {
        double c = 0;
        for (size_t i = 0; i < len; i++)
          c += Q[p * len + i] * q[i];
        for (size_t i = 0; i < len; i++)
          q[i] -= c * Q[p * len + i];
      }
    double nn = 0;
    for (size_t i = 0; i < len; i++)
      nn += q[i] * q[i];
    for (size_t i = 0; i < len; i++)
      q[i] /= sqrt(nn);
    nq++;
  }
  memcpy(v, &b->phi[j * len], len * sizeof *v);
  double n0 = 0, n1 = 0;
  for (size_t i = 0; i < len; i++)
    n0 += v[i] * v[i];
  for (size_t p = 0; p < nq; p++) {
    double c = 0;
    for (size_t i = 0; i < len; i++)
      c += Q[p * len + i] * v[i];
    for (size_t i = 0; i < len; i++)
      v[i] -= c * Q[p * len + i];
  }
  for (size_t i = 0; i < len; i++)
    n1 += v[i] * v[i];
  if (sqrt(n1) > 1e-6 * sqrt(n0))
    print_message("mode %zu: %.3g of the shape outside the dense modes' (%zu)\n", j + 1,
                  sqrt(n1 / n0), nq);
  assert_true(sqrt(n1) <= 1e-6 * sqrt(n0));
  free(Q), free(v);
}

/* Both solvers on one model: the same status; when solved, frequencies and shapes. */
static void compare_solvers(const char *name, fbFeModel *fe, int free_free) {
  fbModesOptions o = fb_modes_options_default();
  o.free_free = free_free;
  size_t nmass = 0;
  for (size_t i = 0; i < fe->n; i++)
    nmass += fb_fe_diag(fe, i, 1) > 0;
  size_t room = nmass > (size_t)(free_free ? 7 : 1) ? nmass - (free_free ? 7 : 1) : 0;
  o.nmodes = room < 20 ? room : 20;
  if (o.nmodes == 0) return;
  fbModal *d = NULL, *s = NULL, *dx = NULL;
  fbError ed, es;
  o.solver = FB_SOLVER_DENSE;
  fbStatus std = fb_modes_solve(fe, &o, &d, &ed);
  /* the shapes' reference: two dense modes more, when the model has them, so that a cluster
     of close modes at the top is whole */
  int extra = o.nmodes + 2 <= room;
  o.nmodes += extra ? 2 : 0;
  if (std == FB_OK && fb_modes_solve(fe, &o, &dx, &ed) != FB_OK) dx = NULL;
  o.nmodes = room < 20 ? room : 20;
  o.solver = FB_SOLVER_SPARSE;
  fbStatus sts = fb_modes_solve(fe, &o, &s, &es);
  print_message("%s (%s, %zu DOF, %zu modes): dense %s, sparse %s\n", name,
                free_free ? "free" : "constrained", fe->n, o.nmodes, std == FB_OK ? "ok" : ed.msg,
                sts == FB_OK ? "ok" : es.msg);
  assert_int_equal(std, sts);
  if (std == FB_OK) {
    assert_int_equal(d->nrigid, s->nrigid);
    assert_int_equal(d->nmode, s->nmode);
    for (size_t j = d->nrigid; j < d->nrigid + d->nmode; j++) {
      /* 1e-9; above 10 kHz the dense solver's own round-off, eps (f / f_shift)^2 (it solves
         for mu = 1 / (lambda + s), the small mu of high modes to eps of the largest) */
      double rel = fabs(d->freq_hz[j] - s->freq_hz[j]) / d->freq_hz[j];
      double tol = fmax(1e-9, 1e-15 * pow(d->freq_hz[j] / o.shift_hz, 2));
      if (rel > tol)
        print_message("mode %zu: %.12g vs %.12g Hz\n", j + 1, d->freq_hz[j], s->freq_hz[j]);
      assert_true(rel <= tol);
      /* without modes beyond, the top mode may be one of a cut pair (rbe3_spider's ring) */
      if (dx && (extra || j + 1 < d->nrigid + d->nmode)) check_shape(dx, s, j);
    }
    print_message("  ortho mass %.2e/%.2e stiff %.2e/%.2e coupling %.2e/%.2e\n", d->ortho_mass,
                  s->ortho_mass, d->ortho_stiff, s->ortho_stiff, d->rigid_coupling,
                  s->rigid_coupling);
    /* as orthogonal as the dense modes (within 10 x theirs, or 1e-10) */
    assert_true(s->ortho_mass <= fmax(1e-10, 10 * d->ortho_mass));
    assert_true(s->ortho_stiff <= fmax(1e-10, 10 * d->ortho_stiff));
    if (free_free) assert_true(s->rigid_coupling <= fmax(1e-10, 10 * d->rigid_coupling));
  }
  fb_modal_free(d);
  fb_modal_free(dx);
  fb_modal_free(s);
}

static void test_decks_dense_vs_sparse(void **state) {
  (void)state;
  size_t nsolved = 0;
  for (size_t k = 0; k < sizeof decks / sizeof *decks; k++)
    for (int constrained = 0; constrained < 2; constrained++) {
      fbFeModel *fe = build(decks[k], constrained, -1);
      if (!fe) continue;
      assert_non_null(fe->K);
      compare_solvers(decks[k], fe, !constrained);
      nsolved++;
      fb_fe_free(fe);
    }
  assert_true(nsolved >= 12);
}

/* The dense copies are the sparse matrices; products and diagonals agree with them. */
static void test_dense_copy_is_sparse(void **state) {
  (void)state;
  fbFeModel *fe = build("tests/fuzz/corpus_bdf/coord_systems.bdf", 0, 1);
  assert_non_null(fe);
  size_t n = fe->n;
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
  assert_true(x && y);
  for (size_t i = 0; i < n; i++)
    x[i] = sin(1.0 + (double)i);
  for (int mass = 0; mass < 2; mass++) {
    const double *A = mass ? fe->M : fe->K;
    size_t nz = 0;
    for (size_t i = 0; i < n * n; i++)
      nz += A[i] != 0.0;
    assert_true(nz <= fe->S.nnz);
    fb_fe_spmv(fe, mass, x, y);
    for (size_t i = 0; i < n; i++) {
      double s = 0, big = 0;
      for (size_t j = 0; j < n; j++)
        s += A[i * n + j] * x[j], big += fabs(A[i * n + j] * x[j]);
      assert_true(fabs(s - y[i]) <= 1e-14 * big);
      assert_true(fb_fe_diag(fe, i, mass) == A[i * n + i]);
      for (size_t p = fe->S.rowptr[i]; p < fe->S.rowptr[i + 1]; p++) {
        assert_true(p == fe->S.rowptr[i] || fe->S.col[p] > fe->S.col[p - 1]);
        assert_true((mass ? fe->S.M : fe->S.K)[p] == A[i * n + (size_t)fe->S.col[p]]);
      }
    }
  }
  free(x), free(y);
  fb_fe_free(fe);
}

/* Without dense matrices: auto takes the sparse solver (residual modes too), the dense
 * consumers refuse. */
static void test_sparse_only_model(void **state) {
  (void)state;
  fbFeModel *fe = build("vehicles/sedan_body.bdf", 0, 0);
  assert_non_null(fe);
  assert_null(fe->K);
  assert_null(fe->M);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 5;
  fbModal *m = NULL;
  fbError err;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  assert_int_equal(m->nrigid, 6);
  assert_true(m->freq_hz[6] > 20.0 && m->freq_hz[6] < 40.0);
  o.solver = FB_SOLVER_DENSE;
  fbModal *d = NULL;
  assert_int_equal(fb_modes_solve(fe, &o, &d, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "dense eigen solver: expected a model of at most 10000 DOFs"));
  static const int ifc[2] = {9001, 9002};
  o.interface_ids = ifc, o.ninterface = 2;
  assert_int_equal(fb_modes_craig_bampton(fe, &o, &d, NULL, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "Craig-Bampton"));
  double u[6];
  static const double load[6] = {1, 0, 0, 0, 0, 0};
  assert_int_equal(fb_fe_inertia_relief(fe, ifc, load, 1, ifc, 1, u, &err), FB_ERR_INPUT);
  fbFrfPoint pts[1] = {{9001, 0}};
  size_t nadd = 0; /* the residual modes on the sparse matrices alone */
  assert_int_equal(fb_modal_residual_modes(fe, m, pts, 1, 2, &d, &nadd, &err), FB_OK);
  assert_true(nadd > 0 && d->nresidual == nadd);
  fb_modal_free(d);
  assert_int_equal(
      fb_modal_residual_modes_solver(fe, m, pts, 1, 2, FB_SOLVER_DENSE, &d, NULL, &err),
      FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "residual modes: expected a model of at most"));
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* Matrix Market: the lower triangle, 1-based, every value exact. */
static void test_matrix_market(void **state) {
  (void)state;
  fbFeModel *fe = build("tests/fuzz/corpus_bdf/frame_free.bdf", 0, 1);
  assert_non_null(fe);
  char kp[] = "/tmp/test_mtx_K_XXXXXX", mp[] = "/tmp/test_mtx_M_XXXXXX";
  int fk = mkstemp(kp), fm = mkstemp(mp);
  assert_true(fk >= 0 && fm >= 0);
  fbError err;
  assert_int_equal(fb_fe_write_mtx(fe, kp, mp, &err), FB_OK);
  for (int mass = 0; mass < 2; mass++) {
    FILE *fp = fopen(mass ? mp : kp, "r");
    assert_non_null(fp);
    char line[256];
    assert_non_null(fgets(line, sizeof line, fp));
    assert_string_equal(line, "%%MatrixMarket matrix coordinate real symmetric\n");
    while (fgets(line, sizeof line, fp) && line[0] == '%')
      ;
    size_t r, c, nl, seen = 0;
    assert_int_equal(sscanf(line, "%zu %zu %zu", &r, &c, &nl), 3);
    assert_int_equal(r, fe->n);
    double v;
    while (fscanf(fp, "%zu %zu %lf", &r, &c, &v) == 3) {
      assert_true(c <= r && r <= fe->n);
      assert_true(v == (mass ? fe->M : fe->K)[(r - 1) * fe->n + c - 1]);
      seen++;
    }
    assert_int_equal(seen, nl);
    fclose(fp);
  }
  remove(kp), remove(mp);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_decks_dense_vs_sparse),
      cmocka_unit_test(test_dense_copy_is_sparse),
      cmocka_unit_test(test_sparse_only_model),
      cmocka_unit_test(test_matrix_market),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
