/* Spectra: complex FFT of any length (iterative radix 2; Bluestein's chirp-z for other
 * lengths), real FFT, and the Welch power spectral density (Hann window, 50 % overlap,
 * one-sided). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/metrics.h"

static int fr_is_pow2(size_t n) { return n && !(n & (n - 1)); }

/* Twiddles cos, sin(2 pi j / n), j < n/2, computed directly per index (no recurrence), so
 * the error does not grow with n. NULL if out of memory. */
static double *fr_twiddles(size_t n) {
  size_t h = n / 2 ? n / 2 : 1;
  double *w = malloc(2 * h * sizeof *w);
  if (!w) return NULL;
  for (size_t j = 0; j < h; j++) {
    w[2 * j] = cos(2.0 * FB_PI * (double)j / (double)n);
    w[2 * j + 1] = sin(2.0 * FB_PI * (double)j / (double)n);
  }
  return w;
}

/* In-place radix-2 FFT of length n (power of two), sign -1 forward, +1 inverse, with the
 * twiddle table tw of fr_twiddles(n). */
static void fr_fft_pow2(double *re, double *im, size_t n, int sign, const double *tw) {
  for (size_t i = 1, j = 0; i < n; i++) { /* bit reversal */
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j];
      re[j] = t;
      t = im[i];
      im[i] = im[j];
      im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    size_t h = len >> 1, stride = n / len;
    for (size_t s = 0; s < n; s += len)
      for (size_t k = 0; k < h; k++) {
        double wr = tw[2 * k * stride], wi = sign * tw[2 * k * stride + 1];
        size_t a = s + k, b = a + h;
        double xr = re[b] * wr - im[b] * wi, xi = re[b] * wi + im[b] * wr;
        re[b] = re[a] - xr;
        im[b] = im[a] - xi;
        re[a] += xr;
        im[a] += xi;
      }
  }
}

/* Bluestein: X[k] = conj(c_k) sum_j (x_j conj(c_j)) c_(k-j), c_j = exp(i pi j^2 / n) (for the
 * forward sign), as a circular convolution of power-of-two length m >= 2n - 1. j^2 is reduced
 * mod 2n in integers so the chirp angle stays exact for long records. */
static frStatus fr_fft_bluestein(double *re, double *im, size_t n, int sign, frError *err) {
  size_t m = 1;
  while (m < 2 * n - 1)
    m <<= 1;
  double *buf = calloc(6 * m, sizeof *buf), *tw = fr_twiddles(m);
  if (!buf || !tw) {
    free(buf);
    free(tw);
    return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
  }
  double *cr = buf, *ci = buf + m, *ar = buf + 2 * m, *ai = buf + 3 * m, *br = buf + 4 * m,
         *bi = buf + 5 * m;
  for (size_t j = 0; j < n; j++) {
    uint64_t j2 = ((uint64_t)j * (uint64_t)j) % (2 * (uint64_t)n);
    double ang = -sign * FB_PI * (double)j2 / (double)n;
    cr[j] = cos(ang);
    ci[j] = sin(ang);
  }
  for (size_t j = 0; j < n; j++) { /* a = x conj(c), b = c circularly symmetric */
    ar[j] = re[j] * cr[j] + im[j] * ci[j];
    ai[j] = im[j] * cr[j] - re[j] * ci[j];
    br[j] = cr[j];
    bi[j] = ci[j];
    if (j) {
      br[m - j] = cr[j];
      bi[m - j] = ci[j];
    }
  }
  fr_fft_pow2(ar, ai, m, -1, tw);
  fr_fft_pow2(br, bi, m, -1, tw);
  for (size_t k = 0; k < m; k++) {
    double r = ar[k] * br[k] - ai[k] * bi[k], i = ar[k] * bi[k] + ai[k] * br[k];
    ar[k] = r;
    ai[k] = i;
  }
  fr_fft_pow2(ar, ai, m, +1, tw);
  for (size_t k = 0; k < n; k++) {
    double r = ar[k] / (double)m, i = ai[k] / (double)m;
    re[k] = r * cr[k] + i * ci[k];
    im[k] = i * cr[k] - r * ci[k];
  }
  free(buf);
  free(tw);
  return FR_OK;
}

frStatus fr_fft_complex(double *re, double *im, size_t n, int sign, frError *err) {
  if (n == 0) return fr_error_set(err, FR_ERR_INPUT, "FFT: expected a length >= 1, found 0");
  if (sign != -1 && sign != 1)
    return fr_error_set(err, FR_ERR_INTERNAL, "FFT: sign must be -1 or +1, found %d", sign);
  if (fr_is_pow2(n)) {
    double *tw = fr_twiddles(n);
    if (!tw) return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
    fr_fft_pow2(re, im, n, sign, tw);
    free(tw);
    return FR_OK;
  }
  return fr_fft_bluestein(re, im, n, sign, err);
}

/* Real FFT of even length n from one complex FFT of length m = n/2: z_j = x_2j + i x_2j+1,
 * E_k = (Z_k + conj Z_(m-k)) / 2, O_k = (Z_k - conj Z_(m-k)) / 2i, X_k = E_k + w^k O_k with
 * w = exp(-2 pi i / n), k = 0 .. m. */
static frStatus fr_fft_real_even(const double *x, size_t n, double *re, double *im, frError *err) {
  size_t m = n / 2;
  double *buf = malloc(2 * m * sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
  double *zr = buf, *zi = buf + m;
  for (size_t j = 0; j < m; j++) {
    zr[j] = x[2 * j];
    zi[j] = x[2 * j + 1];
  }
  frStatus st = fr_fft_complex(zr, zi, m, -1, err);
  for (size_t k = 0; st == FR_OK && k <= m; k++) {
    size_t a = k % m, b = (m - k) % m;
    double er = 0.5 * (zr[a] + zr[b]), ei = 0.5 * (zi[a] - zi[b]);
    double or_ = 0.5 * (zi[a] + zi[b]), oi = -0.5 * (zr[a] - zr[b]);
    double ang = -2.0 * FB_PI * (double)k / (double)n, c = cos(ang), sn = sin(ang);
    re[k] = er + c * or_ - sn * oi;
    im[k] = ei + c * oi + sn * or_;
  }
  free(buf);
  if (st == FR_OK) im[0] = im[m] = 0; /* exactly real for a real input */
  return st;
}

frStatus fr_fft_real(const double *x, size_t n, double *re, double *im, frError *err) {
  if (n == 0) return fr_error_set(err, FR_ERR_INPUT, "FFT: expected a length >= 1, found 0");
  if (n % 2 == 0) return fr_fft_real_even(x, n, re, im, err);
  double *buf = malloc(2 * n * sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
  double *br = buf, *bi = buf + n;
  memcpy(br, x, n * sizeof *br);
  memset(bi, 0, n * sizeof *bi);
  frStatus st = fr_fft_complex(br, bi, n, -1, err);
  if (st == FR_OK) {
    memcpy(re, br, (n / 2 + 1) * sizeof *re);
    memcpy(im, bi, (n / 2 + 1) * sizeof *im);
    im[0] = 0; /* exactly real for a real input */
  }
  free(buf);
  return st;
}

/* Welch's method: segments of nseg samples every nseg/2, each times the periodic Hann window
 * w_j = (1 - cos(2 pi j / nseg)) / 2, PSD_k = c sum_seg |X_k|^2 with
 * c = 2 / (fs sum w^2 nseg_count) (not doubled at DC and, for even nseg, at Nyquist), so that
 * sum_k PSD_k fs/nseg is the mean square of the signal. */
frStatus fr_psd_welch(const double *x, size_t n, double fs, size_t nseg, double *f, double *psd,
                      frError *err) {
  if (!(fs > 0)) return fr_error_set(err, FR_ERR_INPUT, "PSD: expected fs > 0, found %g", fs);
  if (nseg < 2 || nseg > n)
    return fr_error_set(err, FR_ERR_INPUT, "PSD: expected 2 <= segment <= %zu samples, found %zu",
                        n, nseg);
  size_t nb = nseg / 2 + 1, step = nseg / 2, nsegs = (n - nseg) / step + 1;
  double *buf = malloc((3 * nseg + 2 * nb) * sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "PSD: out of memory");
  double *w = buf, *seg = buf + nseg, *re = buf + 2 * nseg, *im = re + nb;
  double u = 0;
  for (size_t j = 0; j < nseg; j++) {
    w[j] = 0.5 * (1 - cos(2 * FB_PI * (double)j / (double)nseg));
    u += w[j] * w[j];
  }
  for (size_t k = 0; k < nb; k++)
    psd[k] = 0;
  frStatus st = FR_OK;
  for (size_t s = 0; s < nsegs && st == FR_OK; s++) {
    for (size_t j = 0; j < nseg; j++)
      seg[j] = x[s * step + j] * w[j];
    st = fr_fft_real(seg, nseg, re, im, err);
    for (size_t k = 0; st == FR_OK && k < nb; k++)
      psd[k] += re[k] * re[k] + im[k] * im[k];
  }
  for (size_t k = 0; k < nb; k++) {
    int single = k == 0 || (nseg % 2 == 0 && k == nseg / 2);
    psd[k] *= (single ? 1.0 : 2.0) / (fs * u * (double)nsegs);
    f[k] = (double)k * fs / (double)nseg;
  }
  free(buf);
  return st;
}
