/* The paper's RMSI (its Eq. 10) of a sampled signal: the one implementation used by the 1-D
 * beam study in flexbody and by the flexride metrics (fr_rmsi). */
#include "flexbody/fb_signal.h"

#include <math.h>
#include <stdlib.h>

/* A sampled signal: n values a[k * stride]. */
typedef struct fbSig {
  const double *a; /* first sample */
  size_t n;        /* number of samples */
  size_t stride;   /* distance between samples [doubles] */
} fbSig;

/* Squared sample k (clamped to the record) and its central-difference slope (one-sided at
 * the ends), in sample units. */
static double fb_sq(const fbSig *s, long k) {
  if (k < 0) k = 0;
  if (k > (long)s->n - 1) k = (long)s->n - 1;
  double v = s->a[(size_t)k * s->stride];
  return v * v;
}
static double fb_sq_slope(const fbSig *s, long k) {
  long lo = k > 0 ? k - 1 : 0, hi = k < (long)s->n - 1 ? k + 1 : (long)s->n - 1;
  return (fb_sq(s, hi) - fb_sq(s, lo)) / (double)(hi - lo);
}

/* Integral over [k, k+u] (0 <= u <= 1, sample units) of the cubic Hermite (Catmull-Rom)
 * interpolant of a^2 on [k, k+1]: fourth-order accurate, so the window integral does not
 * depend on where the window edges fall between samples. */
static double fb_sq_piece(const fbSig *s, size_t k, double u) {
  double y0 = fb_sq(s, (long)k), y1 = fb_sq(s, (long)k + 1);
  double m0 = fb_sq_slope(s, (long)k), m1 = fb_sq_slope(s, (long)k + 1);
  double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  return y0 * (0.5 * u4 - u3 + u) + m0 * (0.25 * u4 - u3 / 1.5 + 0.5 * u2) + y1 * (-0.5 * u4 + u3) +
         m1 * (0.25 * u4 - u3 / 3.0);
}

/* Integral of the interpolant of a^2 from 0 to t (sample units, 0 <= t <= n-1), from the
 * prefix sums q[k] = integral to sample k. */
static double fb_sq_integral(const fbSig *s, const double *q, double t) {
  size_t k = (size_t)floor(t);
  if (k >= s->n - 1) return q[s->n - 1];
  return q[k] + fb_sq_piece(s, k, t - (double)k);
}

fbStatus fb_rmsi(const double *a, size_t n, size_t stride, double fs, double window_s, double *rmsi,
                 fbError *err) {
  if (!(fs > 0) || !isfinite(fs) || !(window_s > 0) || !isfinite(window_s))
    return fb_error_set(err, FB_ERR_INPUT, "RMSI: expected fs > 0 and a window > 0 s, found %g, %g",
                        fs, window_s);
  if (n < 2)
    return fb_error_set(err, FB_ERR_INPUT, "RMSI: expected at least 2 samples, found %zu", n);
  const fbSig s = {a, n, stride ? stride : 1};
  double *q = fb_calloc(n, sizeof *q, err);
  if (!q) return FB_ERR_NOMEM;
  double c = 0;
  for (size_t k = 0; k + 1 < n; k++) { /* compensated prefix sums */
    double y = fb_sq_piece(&s, k, 1.0) - c, t = q[k] + y;
    c = (t - q[k]) - y;
    q[k + 1] = t;
  }
  double half = 0.5 * window_s * fs, tend = (double)(n - 1);
  for (size_t i = 0; i < n; i++) {
    double lo = fmax(0.0, (double)i - half), hi = fmin(tend, (double)i + half);
    double v = fb_sq_integral(&s, q, hi) - fb_sq_integral(&s, q, lo);
    rmsi[i] = hi > lo && v > 0 ? sqrt(v / (hi - lo)) : 0.0;
  }
  free(q);
  return FB_OK;
}

size_t fb_rmsi_stats(const double *rmsi, size_t n, double fs, double window_s, int cut_ends,
                     double *peak, double *mean) {
  size_t lo = 0, hi = n; /* samples [lo, hi) */
  double half = 0.5 * window_s * fs;
  if (!cut_ends && n > 0 && 2.0 * half <= (double)(n - 1) + 1e-9) {
    lo = (size_t)ceil(half - 1e-9);
    hi = n - lo;
  }
  double pk = 0.0, sum = 0.0;
  for (size_t i = lo; i < hi; i++) {
    if (rmsi[i] > pk) pk = rmsi[i];
    sum += rmsi[i];
  }
  if (peak) *peak = hi > lo ? pk : NAN;
  if (mean) *mean = hi > lo ? sum / (double)(hi - lo) : NAN;
  return hi - lo;
}
