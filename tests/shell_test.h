/* Shared helpers of the shell tests: a growing text buffer for decks written inline, a plate
 * mesh of CQUAD4 or CTRIA3 with GRID PS boundary conditions, and the lowest frequencies of an
 * assembled model. Include after cmocka.h and fe_test.h. */
#ifndef SHELL_TEST_H
#define SHELL_TEST_H

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "flexbody/modes.h"

typedef struct stBuf {
  char *s;
  size_t n, cap;
} stBuf;

static inline void st_put(stBuf *b, const char *fmt, ...) {
  va_list ap;
  for (;;) {
    va_start(ap, fmt);
    int k = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
    va_end(ap);
    if (b->s && b->n + (size_t)k < b->cap) {
      b->n += (size_t)k;
      return;
    }
    b->cap = 2 * (b->cap + (size_t)k) + 256;
    b->s = realloc(b->s, b->cap);
    assert_non_null(b->s);
    if (b->n == 0) b->s[0] = '\0';
  }
}

/* Plate boundary conditions (all grids also hold u, v, theta_z: the bending problem alone). */
enum { ST_FREE, ST_SS, ST_CLAMPED, ST_CANTILEVER };

/* A plate a x b x t in the xy plane, nx x ny quads (or each split into two CTRIA3), material
 * E nu rho; hard simple supports (w and the rotation along the edge), clamped edges, or the
 * edge x = 0 clamped. Returns the deck text (free with free()). */
static inline char *st_plate(int nx, int ny, double a, double b, double t, int tri, int bc,
                             double E, double nu, double rho) {
  stBuf d = {0};
  st_put(&d, "PARAM,K6ROT,100.\nMAT1,1,%.10g,,%.10g,%.10g\nPSHELL,1,1,%.10g,1,,1\n", E, nu, rho, t);
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) {
      int ex = i == 0 || i == nx, ey = j == 0 || j == ny;
      const char *ps = "126"; /* hard SS: x = const holds w, theta_x; y = const w, theta_y */
      if (bc == ST_SS && (ex || ey)) ps = ex && ey ? "123456" : ex ? "12346" : "12356";
      if ((bc == ST_CLAMPED && (ex || ey)) || (bc == ST_CANTILEVER && i == 0)) ps = "123456";
      st_put(&d, "GRID,%d,,%.12g,%.12g,0.,,%s\n", 1 + i + (nx + 1) * j, a * i / nx, b * j / ny, ps);
    }
  int e = 1;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int g1 = 1 + i + (nx + 1) * j, g2 = g1 + 1, g3 = g2 + nx + 1, g4 = g1 + nx + 1;
      if (!tri) {
        st_put(&d, "CQUAD4,%d,1,%d,%d,%d,%d\n", e++, g1, g2, g3, g4);
      } else if ((i + j) % 2 == 0) { /* alternating diagonals: a symmetric pattern */
        st_put(&d, "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", e, g1, g2, g3, e + 1, g1, g3,
               g4);
        e += 2;
      } else {
        st_put(&d, "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", e, g1, g2, g4, e + 1, g2, g3,
               g4);
        e += 2;
      }
    }
  return d.s;
}

/* The nf lowest frequencies [Hz] of a model (shift s [rad^2/s^2] for free models). */
static inline void st_freqs(const fbFeModel *fe, size_t nf, double shift, double *f) {
  double *lam = malloc(nf * sizeof *lam), *X = malloc(fe->n * nf * sizeof *X);
  assert_non_null(lam);
  assert_non_null(X);
  fbError err;
  fbStatus st = fb_eig_lowest(fe->K, fe->M, fe->n, nf, shift, lam, X, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  for (size_t k = 0; k < nf; k++)
    f[k] = sqrt(fabs(lam[k])) / (2 * 3.14159265358979323846);
  free(lam);
  free(X);
}

#endif
