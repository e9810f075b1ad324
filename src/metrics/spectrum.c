/* Spectra: complex FFT of any length (iterative radix 2; Bluestein's chirp-z for other
 * lengths), real FFT (with a plan made once for many transforms of one length), and the
 * Welch power spectral density (Hann window, 50 % overlap, one-sided), its segment rule and
 * the weighted PSD. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/metrics.h"

static int fr_is_pow2(size_t n) { return n && !(n & (n - 1)); }

/* Twiddles cos, sin(2 pi j / n) computed directly per index (no recurrence, so the error does
 * not grow with n), laid out stage by stage as the radix-2 loop reads them: for each stage of
 * length len = 2, 4, ..., n its len/2 twiddles j = k n / len in order (n - 1 pairs in all).
 * NULL if out of memory. */
static double *fr_twiddles(size_t n) {
  double *w = malloc(2 * (n ? n : 1) * sizeof *w);
  if (!w) return NULL;
  size_t o = 0;
  for (size_t len = 2; len <= n; len <<= 1)
    for (size_t k = 0, h = len >> 1, stride = n / len; k < h; k++, o += 2) {
      size_t j = k * stride;
      w[o] = cos(2.0 * FB_PI * (double)j / (double)n);
      w[o + 1] = sin(2.0 * FB_PI * (double)j / (double)n);
    }
  return w;
}

/* In-place radix-2 FFT of length n (power of two), sign -1 forward, +1 inverse, with the
 * twiddle table tw of fr_twiddles(n) (each stage's twiddles contiguous). */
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
  const double *w = tw;
  for (size_t len = 2; len <= n; len <<= 1) {
    size_t h = len >> 1;
    for (size_t s = 0; s < n; s += len) {
      double *ra = re + s, *ia = im + s, *rb = re + s + h, *ib = im + s + h;
      for (size_t k = 0; k < h; k++) {
        double wr = w[2 * k], wi = sign * w[2 * k + 1];
        double xr = rb[k] * wr - ib[k] * wi, xi = rb[k] * wi + ib[k] * wr;
        rb[k] = ra[k] - xr;
        ib[k] = ia[k] - xi;
        ra[k] += xr;
        ia[k] += xi;
      }
    }
    w += 2 * h;
  }
}

/* A complex transform of length n and sign, ready to run: the twiddles, and for a length
 * that is not a power of two Bluestein's chirp and the transform of the symmetric chirp,
 * with scratch space. Made once for many transforms of one length (the metrics of many
 * channels); the arithmetic of a transform is the same as without the plan. */
typedef struct frCplxPlan {
  size_t n, m;     /* length; convolution length (power of two, m >= 2n - 1; n if pow2) */
  int sign;        /* -1 forward, +1 inverse */
  double *tw;      /* twiddles of m */
  double *cr, *ci; /* chirp c_j (n; NULL if n is a power of two) */
  double *br, *bi; /* transform of the symmetric chirp (m) */
  double *ar, *ai; /* scratch (m) */
  double *buf;     /* the block holding cr .. ai */
} frCplxPlan;

static void fr_cplx_plan_free(frCplxPlan *p) {
  free(p->tw);
  free(p->buf);
  memset(p, 0, sizeof *p);
}

/* Bluestein: X[k] = conj(c_k) sum_j (x_j conj(c_j)) c_(k-j), c_j = exp(i pi j^2 / n) (for the
 * forward sign), as a circular convolution of power-of-two length m >= 2n - 1. j^2 is reduced
 * mod 2n in integers so the chirp angle stays exact for long records. */
static frStatus fr_cplx_plan_make(frCplxPlan *p, size_t n, int sign, frError *err) {
  memset(p, 0, sizeof *p);
  p->n = n, p->sign = sign, p->m = n;
  if (!fr_is_pow2(n)) {
    p->m = 1;
    while (p->m < 2 * n - 1)
      p->m <<= 1;
  }
  size_t m = p->m;
  p->tw = fr_twiddles(m);
  if (!fr_is_pow2(n)) p->buf = calloc(6 * m, sizeof *p->buf);
  if (!p->tw || (!fr_is_pow2(n) && !p->buf)) {
    fr_cplx_plan_free(p);
    return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
  }
  if (fr_is_pow2(n)) return FR_OK;
  p->cr = p->buf, p->ci = p->buf + m, p->ar = p->buf + 2 * m, p->ai = p->buf + 3 * m;
  p->br = p->buf + 4 * m, p->bi = p->buf + 5 * m;
  for (size_t j = 0; j < n; j++) {
    uint64_t j2 = ((uint64_t)j * (uint64_t)j) % (2 * (uint64_t)n);
    double ang = -sign * FB_PI * (double)j2 / (double)n;
    p->cr[j] = cos(ang);
    p->ci[j] = sin(ang);
  }
  for (size_t j = 0; j < n; j++) { /* b = c circularly symmetric */
    p->br[j] = p->cr[j];
    p->bi[j] = p->ci[j];
    if (j) {
      p->br[m - j] = p->cr[j];
      p->bi[m - j] = p->ci[j];
    }
  }
  fr_fft_pow2(p->br, p->bi, m, -1, p->tw);
  return FR_OK;
}

/* The transform of re, im (n) in place. */
static void fr_cplx_plan_run(frCplxPlan *p, double *re, double *im) {
  size_t n = p->n, m = p->m;
  if (!p->cr) {
    fr_fft_pow2(re, im, n, p->sign, p->tw);
    return;
  }
  double *ar = p->ar, *ai = p->ai, *br = p->br, *bi = p->bi, *cr = p->cr, *ci = p->ci;
  memset(ar + n, 0, (m - n) * sizeof *ar);
  memset(ai + n, 0, (m - n) * sizeof *ai);
  for (size_t j = 0; j < n; j++) { /* a = x conj(c) */
    ar[j] = re[j] * cr[j] + im[j] * ci[j];
    ai[j] = im[j] * cr[j] - re[j] * ci[j];
  }
  fr_fft_pow2(ar, ai, m, -1, p->tw);
  for (size_t k = 0; k < m; k++) {
    double r = ar[k] * br[k] - ai[k] * bi[k], i = ar[k] * bi[k] + ai[k] * br[k];
    ar[k] = r;
    ai[k] = i;
  }
  fr_fft_pow2(ar, ai, m, +1, p->tw);
  for (size_t k = 0; k < n; k++) {
    double r = ar[k] / (double)m, i = ai[k] / (double)m;
    re[k] = r * cr[k] + i * ci[k];
    im[k] = i * cr[k] - r * ci[k];
  }
}

frStatus fr_fft_complex(double *re, double *im, size_t n, int sign, frError *err) {
  if (n == 0) return fr_error_set(err, FR_ERR_INPUT, "FFT: expected a length >= 1, found 0");
  if (sign != -1 && sign != 1)
    return fr_error_set(err, FR_ERR_INTERNAL, "FFT: sign must be -1 or +1, found %d", sign);
  frCplxPlan p;
  frStatus st = fr_cplx_plan_make(&p, n, sign, err);
  if (st == FR_OK) fr_cplx_plan_run(&p, re, im);
  fr_cplx_plan_free(&p);
  return st;
}

/* A real transform of length n: for even n one complex transform of length n/2 and the
 * rotation w^k (cos, sin of -2 pi k / n, k = 0 .. n/2), else one of length n. */
struct frFftPlan {
  size_t n;        /* length */
  frCplxPlan c;    /* the complex transform */
  double *rot;     /* cos, sin of -2 pi k / n, k = 0 .. n/2 (even n) */
  double *zr, *zi; /* complex input (n/2 or n) */
};

frStatus fr_fft_plan_make(size_t n, frFftPlan **out, frError *err) {
  *out = NULL;
  if (n == 0) return fr_error_set(err, FR_ERR_INPUT, "FFT: expected a length >= 1, found 0");
  frFftPlan *p = calloc(1, sizeof *p);
  size_t m = n % 2 == 0 ? n / 2 : n;
  if (p) p->zr = malloc(2 * m * sizeof *p->zr);
  if (p && n % 2 == 0) p->rot = malloc(2 * (m + 1) * sizeof *p->rot);
  if (!p || !p->zr || (n % 2 == 0 && !p->rot)) {
    fr_fft_plan_free(p);
    return fr_error_set(err, FR_ERR_NOMEM, "FFT: out of memory for length %zu", n);
  }
  p->n = n, p->zi = p->zr + m;
  for (size_t k = 0; p->rot && k <= m; k++) {
    double ang = -2.0 * FB_PI * (double)k / (double)n;
    p->rot[2 * k] = cos(ang), p->rot[2 * k + 1] = sin(ang);
  }
  frStatus st = fr_cplx_plan_make(&p->c, m, -1, err);
  if (st != FR_OK) {
    fr_fft_plan_free(p);
    return st;
  }
  *out = p;
  return FR_OK;
}

void fr_fft_plan_free(frFftPlan *p) {
  if (!p) return;
  fr_cplx_plan_free(&p->c);
  free(p->rot);
  free(p->zr);
  free(p);
}

/* Real FFT of even length n from one complex FFT of length m = n/2: z_j = x_2j + i x_2j+1,
 * E_k = (Z_k + conj Z_(m-k)) / 2, O_k = (Z_k - conj Z_(m-k)) / 2i, X_k = E_k + w^k O_k with
 * w = exp(-2 pi i / n), k = 0 .. m. */
static void fr_fft_real_even(frFftPlan *p, const double *x, double *re, double *im) {
  size_t m = p->n / 2;
  double *zr = p->zr, *zi = p->zi;
  for (size_t j = 0; j < m; j++) {
    zr[j] = x[2 * j];
    zi[j] = x[2 * j + 1];
  }
  fr_cplx_plan_run(&p->c, zr, zi);
  for (size_t k = 0; k <= m; k++) {
    size_t a = k % m, b = (m - k) % m;
    double er = 0.5 * (zr[a] + zr[b]), ei = 0.5 * (zi[a] - zi[b]);
    double or_ = 0.5 * (zi[a] + zi[b]), oi = -0.5 * (zr[a] - zr[b]);
    double c = p->rot[2 * k], sn = p->rot[2 * k + 1];
    re[k] = er + c * or_ - sn * oi;
    im[k] = ei + c * oi + sn * or_;
  }
  im[0] = im[m] = 0; /* exactly real for a real input */
}

void fr_fft_real_run(frFftPlan *p, const double *x, double *re, double *im) {
  size_t n = p->n;
  if (n % 2 == 0) {
    fr_fft_real_even(p, x, re, im);
    return;
  }
  memcpy(p->zr, x, n * sizeof *x);
  memset(p->zi, 0, n * sizeof *p->zi);
  fr_cplx_plan_run(&p->c, p->zr, p->zi);
  memcpy(re, p->zr, (n / 2 + 1) * sizeof *re);
  memcpy(im, p->zi, (n / 2 + 1) * sizeof *im);
  im[0] = 0; /* exactly real for a real input */
}

void fr_fft_real_pair_run(frFftPlan *p, const double *x, const double *y, double *xre, double *xim,
                          double *yre, double *yim) {
  size_t n = p->n;
  if (n % 2 == 0) {
    fr_fft_real_even(p, x, xre, xim);
    fr_fft_real_even(p, y, yre, yim);
    return;
  }
  /* z = x + i y: X_k = (Z_k + conj Z_(n-k)) / 2, Y_k = (Z_k - conj Z_(n-k)) / 2i */
  double *zr = p->zr, *zi = p->zi;
  memcpy(zr, x, n * sizeof *x);
  memcpy(zi, y, n * sizeof *y);
  fr_cplx_plan_run(&p->c, zr, zi);
  for (size_t k = 0; k <= n / 2; k++) {
    size_t b = k ? n - k : 0;
    xre[k] = 0.5 * (zr[k] + zr[b]);
    xim[k] = 0.5 * (zi[k] - zi[b]);
    yre[k] = 0.5 * (zi[k] + zi[b]);
    yim[k] = -0.5 * (zr[k] - zr[b]);
  }
  xim[0] = yim[0] = 0; /* exactly real for a real input */
}

frStatus fr_fft_real(const double *x, size_t n, double *re, double *im, frError *err) {
  frFftPlan *p;
  frStatus st = fr_fft_plan_make(n, &p, err);
  if (st == FR_OK) fr_fft_real_run(p, x, re, im);
  fr_fft_plan_free(p);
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
  frFftPlan *plan;
  frStatus st = fr_fft_plan_make(nseg, &plan, err);
  for (size_t s = 0; s < nsegs && st == FR_OK; s++) {
    for (size_t j = 0; j < nseg; j++)
      seg[j] = x[s * step + j] * w[j];
    fr_fft_real_run(plan, seg, re, im);
    for (size_t k = 0; k < nb; k++)
      psd[k] += re[k] * re[k] + im[k] * im[k];
  }
  fr_fft_plan_free(plan);
  for (size_t k = 0; k < nb; k++) {
    int single = k == 0 || (nseg % 2 == 0 && k == nseg / 2);
    psd[k] *= (single ? 1.0 : 2.0) / (fs * u * (double)nsegs);
    f[k] = (double)k * fs / (double)nseg;
  }
  free(buf);
  return st;
}

size_t fr_psd_segment(size_t n, double fs, double segment_s) {
  size_t seg;
  if (segment_s > 0) {
    seg = (size_t)llround(segment_s * fs);
  } else {
    seg = 8;
    while ((double)seg < 4.0 * fs)
      seg *= 2;
    while (seg > 8 && 2 * n < 4 * seg)
      seg /= 2;
  }
  if (seg < 2) seg = 2;
  return seg > n ? n : seg;
}

frStatus fr_psd_weighted(const double *x, size_t n, double fs, frWeighting w, size_t nseg,
                         double *f, double *psd, frError *err) {
  double *xw = malloc((n ? n : 1) * sizeof *xw);
  if (!xw) return fr_error_set(err, FR_ERR_NOMEM, "PSD: out of memory for %zu samples", n);
  frStatus st = fr_weighting_apply(w, x, n, fs, xw, err);
  if (st == FR_OK) st = fr_psd_welch(xw, n, fs, nseg, f, psd, err);
  free(xw);
  return st;
}

/* H1 estimate (Bendat & Piersol, Random Data, 9.2): Welch segments of x and each y[j]
 * times the periodic Hann window, G_xx = sum |X|^2, G_xy = sum conj(X) Y, G_yy = sum |Y|^2
 * over the segments; H1 = G_xy / G_xx (unbiased by noise on the output), coherence
 * |G_xy|^2 / (G_xx G_yy). */
frStatus fr_h1_welch(const double *x, const double *const *y, size_t ny, size_t n, double fs,
                     size_t nseg, size_t step, double *f, double *hre, double *him, double *coh,
                     frError *err) {
  if (!(fs > 0)) return fr_error_set(err, FR_ERR_INPUT, "H1: expected fs > 0, found %g", fs);
  if (nseg < 2 || nseg > n || step < 1 || step > nseg)
    return fr_error_set(err, FR_ERR_INPUT,
                        "H1: expected 2 <= segment <= %zu samples and 1 <= step <= segment, "
                        "found %zu and %zu",
                        n, nseg, step);
  /* the segments' starts spread evenly from 0 to n - nseg (the record's end covered), at
     most step apart */
  size_t nb = nseg / 2 + 1, nsegs = (n - nseg + step - 1) / step + 1;
  double *buf = calloc(2 * nseg + 4 * nb + 3 * ny * nb, sizeof *buf);
  if (!buf) return fr_error_set(err, FR_ERR_NOMEM, "H1: out of memory");
  double *w = buf, *seg = w + nseg, *xre = seg + nseg, *xim = xre + nb, *yre = xim + nb;
  double *yim = yre + nb, *gre = yim + nb, *gim = gre + ny * nb, *gyy = gim + ny * nb;
  for (size_t j = 0; j < nseg; j++)
    w[j] = 0.5 * (1 - cos(2 * FB_PI * (double)j / (double)nseg));
  double *pxx = calloc(nb, sizeof *pxx);
  frFftPlan *plan = NULL;
  frStatus st = pxx ? fr_fft_plan_make(nseg, &plan, err)
                    : fr_error_set(err, FR_ERR_NOMEM, "H1: out of memory");
  for (size_t s = 0; s < nsegs && st == FR_OK; s++) {
    size_t a =
        nsegs > 1 ? (size_t)llround((double)s * (double)(n - nseg) / (double)(nsegs - 1)) : 0;
    for (size_t j = 0; j < nseg; j++)
      seg[j] = x[a + j] * w[j];
    fr_fft_real_run(plan, seg, xre, xim);
    for (size_t k = 0; k < nb; k++)
      pxx[k] += xre[k] * xre[k] + xim[k] * xim[k];
    for (size_t i = 0; i < ny; i++) {
      for (size_t j = 0; j < nseg; j++)
        seg[j] = y[i][a + j] * w[j];
      fr_fft_real_run(plan, seg, yre, yim);
      for (size_t k = 0; k < nb; k++) {
        gre[i * nb + k] += xre[k] * yre[k] + xim[k] * yim[k];
        gim[i * nb + k] += xre[k] * yim[k] - xim[k] * yre[k];
        gyy[i * nb + k] += yre[k] * yre[k] + yim[k] * yim[k];
      }
    }
  }
  fr_fft_plan_free(plan);
  for (size_t k = 0; k < nb && st == FR_OK; k++) {
    f[k] = (double)k * fs / (double)nseg;
    for (size_t i = 0; i < ny; i++) {
      double a = gre[i * nb + k], b = gim[i * nb + k], d = pxx[k], e = gyy[i * nb + k];
      hre[i * nb + k] = d > 0 ? a / d : 0.0;
      him[i * nb + k] = d > 0 ? b / d : 0.0;
      coh[i * nb + k] = d > 0 && e > 0 ? (a * a + b * b) / (d * e) : 0.0;
    }
  }
  free(pxx);
  free(buf);
  return st;
}
