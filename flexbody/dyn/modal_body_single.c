/* The eigen-coordinate step's per-step products with their matrices stored in binary32
 * (opt.single_step): the inputs' D (xi1 = F xi0 + D u0) and the attachments' rows of Y
 * (y = Y [xi, u1]), packed in panels of FB_PANEL rows so that each is read once per step, in
 * order, at half the bytes. Every product and sum is in double (a binary32 entry converts to
 * double exactly), each output summed in column order.
 * Bound: each entry is its double rounded to nearest, |a32 - a| <= 2^-24 |a| (6.0e-8), so
 * |dy_i| <= 2^-24 sum_c |A_ic| |x_c| for either product (beside the double sums' own rounding,
 * as in the double step). The propagator F stays in double
 * (modal_body_blocks.c): the stepped eigenvalues and their damping are the double step's, and
 * the error of D is one of the input matrix alone, which the stable blocks filter as they
 * filter the inputs (no growth from step to step). */
#include <string.h>

#include "dyn_internal.h"

size_t fb_blk_panels(size_t nr) { return (nr + FB_PANEL - 1) / FB_PANEL; }

void fb_blk_pack(const double *A, size_t nr, size_t nc, size_t lda, float *P) {
  for (size_t p = 0; p < fb_blk_panels(nr); p++)
    for (size_t c = 0; c < nc; c++)
      for (size_t l = 0; l < FB_PANEL; l++) {
        size_t r = p * FB_PANEL + l;
        P[(p * nc + c) * FB_PANEL + l] = r < nr ? (float)A[r * lda + c] : 0.0f;
      }
}

/* Panel p's rows (the first n of its FB_PANEL) of P x + e o z + f o w + g o v into y (a and
 * dg's arrays at the panel's start; dg NULL: P x alone). */
static void fb_pmv_plain(const float *restrict a, size_t nc, const double *restrict x,
                         const fbBlkDiag *dg, size_t n, double *restrict y) {
  double acc[FB_PANEL] = {0.0};
  for (size_t c = 0; c < nc; c++, a += FB_PANEL)
    for (size_t l = 0; l < FB_PANEL; l++)
      acc[l] += x[c] * (double)a[l];
  for (size_t l = 0; dg && l < FB_PANEL; l++) { /* in the AVX2 path's order */
    acc[l] += dg->e[l] * dg->z[l];
    acc[l] += dg->f[l] * dg->w[l];
    acc[l] += dg->g[l] * dg->v[l];
  }
  memcpy(y, acc, n * sizeof *y);
}

/* x86-64 with AVX2 and FMA (chosen at run time): the same sums in the same order, four rows
 * a vector, each product-sum rounded once (a difference of about 1e-16 relative). */
#if defined(__GNUC__) && defined(__x86_64__) && FB_PANEL == 24
#include <immintrin.h>
#define FB_PMV_AVX2 1
#define FB_FMA4(s, a, b) s = _mm256_fmadd_pd(_mm256_loadu_pd(a), _mm256_loadu_pd(b), s)
__attribute__((target("avx2,fma"))) static void fb_pmv_avx2(const float *restrict a, size_t nc,
                                                            const double *restrict x,
                                                            const fbBlkDiag *dg, size_t n,
                                                            double *restrict y) {
  __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0, s4 = s0, s5 = s0;
#define FB_COL(xc, a)                                                                              \
  s0 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps(a)), s0);                                  \
  s1 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps((a) + 4)), s1);                            \
  s2 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps((a) + 8)), s2);                            \
  s3 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps((a) + 12)), s3);                           \
  s4 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps((a) + 16)), s4);                           \
  s5 = _mm256_fmadd_pd(xc, _mm256_cvtps_pd(_mm_loadu_ps((a) + 20)), s5)
  size_t c = 0; /* FB_PANEL 24: six vectors; two columns a pass, in order */
  for (; c + 1 < nc; c += 2, a += 2 * FB_PANEL) {
    __m256d x0 = _mm256_broadcast_sd(x + c), x1 = _mm256_broadcast_sd(x + c + 1);
    FB_COL(x0, a);
    FB_COL(x1, a + FB_PANEL);
  }
  if (c < nc) {
    __m256d x0 = _mm256_broadcast_sd(x + c);
    FB_COL(x0, a);
  }
#undef FB_COL
  const double *const t[3][2] = {{dg ? dg->e : NULL, dg ? dg->z : NULL},
                                 {dg ? dg->f : NULL, dg ? dg->w : NULL},
                                 {dg ? dg->g : NULL, dg ? dg->v : NULL}};
  for (int i = 0; dg && i < 3; i++) { /* the rows' own terms: e o z, f o w, g o v */
    const double *e = t[i][0], *z = t[i][1];
    FB_FMA4(s0, e, z), FB_FMA4(s1, e + 4, z + 4), FB_FMA4(s2, e + 8, z + 8);
    FB_FMA4(s3, e + 12, z + 12), FB_FMA4(s4, e + 16, z + 16), FB_FMA4(s5, e + 20, z + 20);
  }
  double acc[FB_PANEL];
  _mm256_storeu_pd(acc, s0), _mm256_storeu_pd(acc + 4, s1), _mm256_storeu_pd(acc + 8, s2);
  _mm256_storeu_pd(acc + 12, s3), _mm256_storeu_pd(acc + 16, s4), _mm256_storeu_pd(acc + 20, s5);
  memcpy(y, acc, n * sizeof *y);
}
#else
#define FB_PMV_AVX2 0
#endif

void fb_blk_pmv(const float *P, size_t nr, size_t nc, const double *x, const fbBlkDiag *dg,
                double *y) {
#if FB_PMV_AVX2
  int avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  int avx2 = 0;
#endif
  for (size_t p = 0, np = fb_blk_panels(nr); p < np; p++) {
    const float *a = P + p * nc * FB_PANEL;
    size_t n = nr - p * FB_PANEL < FB_PANEL ? nr - p * FB_PANEL : FB_PANEL, r = p * FB_PANEL;
    fbBlkDiag d, *dp = NULL;
    if (dg)
      d = (fbBlkDiag){dg->e + r, dg->z + r, dg->f + r, dg->w + r, dg->g + r, dg->v + r}, dp = &d;
#if FB_PMV_AVX2
    if (avx2) {
      fb_pmv_avx2(a, nc, x, dp, n, y + r);
      continue;
    }
#endif
    (void)avx2;
    fb_pmv_plain(a, nc, x, dp, n, y + r);
  }
}
