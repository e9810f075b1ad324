/* ISO 2631-1 Annex A / ISO 8041 frequency weightings (Wk Wd Wc We Wj Wf) and Wb of BS 6841:
 * the analog definitions, and their digital realisation.
 *
 * Realisation (chosen by measurement): each analog stage (high-pass, low-pass, a-v
 * transition, upward step) becomes one biquad by the bilinear transform pre-warped at the
 * stage's own corner frequency. Run at fs itself that is 0.51 dB off at 80 Hz for Wk at
 * fs = 500 Hz (0.12 dB at 1 kHz; Wf 3.1 dB at 500 Hz): the warping of everything away from
 * the pre-warp frequency, which no single pre-warp point fixes. So the cascade runs at an
 * internal rate L fs >= FR_W_FS_INTERNAL (16 kHz; L = 1 above it): the input is upsampled
 * by L (zero stuffing, then a linear-phase Kaiser-windowed sinc interpolator of 16 L + 1
 * taps: ripple < 0.0007 dB up to 0.3 fs, stopband below -81 dB from 0.7 fs), filtered, and
 * every L-th sample taken. The interpolated signal is band-limited, so no second anti-alias
 * filter is needed; the interpolator delay (8 input samples) is removed.
 * Measured worst-case magnitude error against the analog definition over 0.5-80 Hz, from the
 * z-domain transfer function of interpolator and cascade, fs = 500 Hz to 50 kHz: 0.0030 dB
 * (Wf, whose three low-pass stages sit far below 80 Hz), 0.0006 dB for the other weightings;
 * from filtered sines 0.0005 dB, their phase within 0.005 deg of the analog filter's. (At an
 * internal 8 kHz Wf was 0.011 dB off: hence 16 kHz.) */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexride/metrics.h"

/* Internal rate below which the signal is oversampled [Hz]. */
#ifndef FR_W_FS_INTERNAL
#define FR_W_FS_INTERNAL 16000.0
#endif
/* Interpolator: half-length in input samples (taps = 2 K L + 1) and Kaiser beta. */
#define FR_W_FIR_K 8
#define FR_W_FIR_BETA 8.0
#define FR_W_MAX_SECTIONS 4

/* Analog stage parameters of one weighting (ISO 2631-1 Table A.2 / ISO 8041 Table 3).
 * A frequency of 0 means the stage (or, for f3, the numerator term) is absent. */
typedef struct frWeightingDef {
  const char *name; /* "Wk" */
  double f1, f2;    /* high-pass and low-pass corners [Hz] (Q = 1/sqrt 2) */
  double f3, f4;    /* a-v transition numerator and denominator corners [Hz] */
  double q4;        /* a-v transition quality factor [-] */
  double f5, q5;    /* upward step numerator corner [Hz], quality [-] */
  double f6, q6;    /* upward step denominator corner [Hz], quality [-] */
  double k;         /* gain [-] */
} frWeightingDef;

static const frWeightingDef fr_w_defs[FR_W_COUNT] = {
    [FR_W_NONE] = {"none", 0, 0, 0, 0, 0, 0, 0, 0, 0, 1},
    [FR_W_K] = {"Wk", 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1},
    [FR_W_D] = {"Wd", 0.4, 100, 2.0, 2.0, 0.63, 0, 0, 0, 0, 1},
    [FR_W_C] = {"Wc", 0.4, 100, 8.0, 8.0, 0.63, 0, 0, 0, 0, 1},
    [FR_W_E] = {"We", 0.4, 100, 1.0, 1.0, 0.63, 0, 0, 0, 0, 1},
    [FR_W_J] = {"Wj", 0.4, 100, 0, 0, 0, 3.75, 0.91, 5.32, 0.91, 1},
    [FR_W_F] = {"Wf", 0.08, 0.63, 0, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1},
    [FR_W_B] = {"Wb", 0.4, 100, 16, 16, 0.55, 2.5, 0.90, 4.0, 0.95, 1.024},
};

double fr_weighting_band_hi(frWeighting w) { return w == FR_W_F ? 0.5 : 80.0; }

double fr_weighting_rate_min(frWeighting w) { return fr_weighting_band_hi(w) / FR_W_BAND_FS; }

/* A second-order section in s: (b2 s^2 + b1 s + b0) / (a2 s^2 + a1 s + a0), and the
 * frequency its bilinear transform is pre-warped at. */
typedef struct frSection {
  double b[3], a[3]; /* coefficients of s^0, s^1, s^2 (analog) or z^0, z^-1, z^-2 (digital) */
  double f_warp;     /* pre-warp frequency [Hz] */
} frSection;

static const double fr_sqrt1_2 = 0.70710678118654752440;

/* The analog stages of w as second-order sections in s; returns their number. */
static int fr_w_sections(frWeighting w, frSection *sec) {
  const frWeightingDef *d = &fr_w_defs[w];
  int n = 0;
  if (w == FR_W_NONE) return 0;
  double w1 = 2 * FB_PI * d->f1, w2 = 2 * FB_PI * d->f2;
  /* high-pass Hh = s^2 / (s^2 + w1/Q1 s + w1^2) */
  sec[n++] = (frSection){{0, 0, 1}, {w1 * w1, w1 / fr_sqrt1_2, 1}, d->f1};
  /* low-pass Hl = w2^2 / (s^2 + w2/Q2 s + w2^2) */
  sec[n++] = (frSection){{w2 * w2, 0, 0}, {w2 * w2, w2 / fr_sqrt1_2, 1}, d->f2};
  if (d->f4 > 0) { /* a-v transition Ht = K (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2) */
    double w4 = 2 * FB_PI * d->f4;
    frSection s = {{d->k, 0, 0}, {1, 1 / (d->q4 * w4), 1 / (w4 * w4)}, d->f4};
    if (d->f3 > 0) s.b[1] = d->k / (2 * FB_PI * d->f3);
    sec[n++] = s;
  }
  if (d->f6 > 0) { /* upward step Hs = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2) */
    double w5 = 2 * FB_PI * d->f5, w6 = 2 * FB_PI * d->f6;
    sec[n++] = (frSection){{w5 * w5, w5 / d->q5, 1}, {w6 * w6, w6 / d->q6, 1}, d->f6};
  }
  /* a gain K without a transition stage (none of the table's weightings) goes on Hl */
  if (d->f4 <= 0 && d->k != 1) sec[1].b[0] *= d->k;
  return n;
}

/* Complex value of a quadratic c0 + c1 x + c2 x^2 at x = (xr, xi). */
static void fr_quad_eval(const double c[3], double xr, double xi, double *re, double *im) {
  double x2r = xr * xr - xi * xi, x2i = 2 * xr * xi;
  *re = c[0] + c[1] * xr + c[2] * x2r;
  *im = c[1] * xi + c[2] * x2i;
}

/* |N(x)/D(x)| of one section at the complex point x. */
static double fr_section_mag(const frSection *s, double xr, double xi) {
  double nr, ni, dr, di;
  fr_quad_eval(s->b, xr, xi, &nr, &ni);
  fr_quad_eval(s->a, xr, xi, &dr, &di);
  return hypot(nr, ni) / hypot(dr, di);
}

double fr_weighting_analog(frWeighting w, double f) {
  if ((int)w < 0 || w >= FR_W_COUNT) return NAN;
  frSection sec[FR_W_MAX_SECTIONS];
  int n = fr_w_sections(w, sec);
  double mag = 1.0;
  for (int i = 0; i < n; i++)
    mag *= fr_section_mag(&sec[i], 0.0, 2 * FB_PI * f);
  return mag;
}

/* Bilinear transform of an analog section at rate fs, pre-warped at s->f_warp (kept below
 * 0.45 fs): s = c (1 - z^-1) / (1 + z^-1), c = wp / tan(wp / (2 fs)). Normalised a[0] = 1. */
static frSection fr_section_bilinear(const frSection *s, double fs) {
  double fw = s->f_warp < 0.45 * fs ? s->f_warp : 0.45 * fs;
  double wp = 2 * FB_PI * fw;
  double c = wp / tan(wp / (2 * fs)), c2 = c * c;
  frSection d = {{0, 0, 0}, {0, 0, 0}, s->f_warp};
  const double *an[2] = {s->b, s->a};
  double *dg[2] = {d.b, d.a};
  for (int k = 0; k < 2; k++) {
    const double *p = an[k];
    dg[k][0] = p[2] * c2 + p[1] * c + p[0];
    dg[k][1] = -2 * p[2] * c2 + 2 * p[0];
    dg[k][2] = p[2] * c2 - p[1] * c + p[0];
  }
  double a0 = d.a[0];
  for (int i = 0; i < 3; i++) {
    d.b[i] /= a0;
    d.a[i] /= a0;
  }
  return d;
}

/* Oversampling factor for input rate fs. */
static int fr_w_factor(double fs) {
  double l = ceil(FR_W_FS_INTERNAL / fs - 1e-9);
  return l < 1 ? 1 : (int)l;
}

/* Modified Bessel function I0 (power series; converges for the betas used here). */
static double fr_bessel_i0(double x) {
  double sum = 1, term = 1, q = 0.25 * x * x;
  for (int k = 1; k < 200 && term > 1e-17 * sum; k++) {
    term *= q / ((double)k * (double)k);
    sum += term;
  }
  return sum;
}

/* Interpolator taps h[2 K L + 1] at rate L fs: Kaiser-windowed sinc, cutoff fs/2, DC gain L. */
static void fr_w_fir(int l, double *h) {
  int half = FR_W_FIR_K * l, ntap = 2 * half + 1;
  double i0b = fr_bessel_i0(FR_W_FIR_BETA);
  for (int j = 0; j < ntap; j++) {
    double t = (double)(j - half) / l; /* in input samples */
    double sinc = t == 0 ? 1.0 : sin(FB_PI * t) / (FB_PI * t);
    double r = (double)(j - half) / half;
    h[j] = sinc * fr_bessel_i0(FR_W_FIR_BETA * sqrt(fmax(0.0, 1 - r * r))) / i0b;
  }
}

/* The digital design of w for input rate fs: sections at the internal rate; returns count. */
static int fr_w_design(frWeighting w, double fs, int l, frSection *dig) {
  frSection sec[FR_W_MAX_SECTIONS];
  int n = fr_w_sections(w, sec);
  for (int i = 0; i < n; i++)
    dig[i] = fr_section_bilinear(&sec[i], fs * l);
  return n;
}

double fr_weighting_digital(frWeighting w, double f, double fs) {
  if ((int)w < 0 || w >= FR_W_COUNT || !(fs > 0)) return NAN;
  if (w == FR_W_NONE) return 1.0;
  int l = fr_w_factor(fs);
  frSection dig[FR_W_MAX_SECTIONS];
  int n = fr_w_design(w, fs, l, dig);
  double th = 2 * FB_PI * f / (fs * l);
  /* sections are polynomials in z^-1 = exp(-j th) */
  double mag = 1.0;
  for (int i = 0; i < n; i++)
    mag *= fr_section_mag(&dig[i], cos(th), -sin(th));
  if (l > 1) { /* interpolator response, linear phase: real amplitude after delay removal */
    int half = FR_W_FIR_K * l;
    double *h = malloc((size_t)(2 * half + 1) * sizeof *h);
    if (!h) return NAN;
    fr_w_fir(l, h);
    double amp = h[half];
    for (int j = 1; j <= half; j++)
      amp += 2 * h[half + j] * cos(th * j);
    free(h);
    mag *= fabs(amp) / l;
  }
  return mag;
}

/* Run the digital sections over one sample (transposed direct form II). */
static double fr_cascade_step(const frSection *dig, int n, double (*z)[2], double x) {
  for (int i = 0; i < n; i++) {
    double y = dig[i].b[0] * x + z[i][0];
    z[i][0] = dig[i].b[1] * x - dig[i].a[1] * y + z[i][1];
    z[i][1] = dig[i].b[2] * x - dig[i].a[2] * y;
    x = y;
  }
  return x;
}

/* Oversampled filtering: x (zero outside 0..n-1) upsampled by l, interpolated with h, run
 * through the cascade; output sample m is taken at high-rate index m l + K l (the
 * interpolator delay), so the result is aligned with the input. The interpolator runs in
 * polyphase form: high-rate sample q l + p is sum_i h[p + i l] x[q - i]. */
static void fr_w_filter_oversampled(const frSection *dig, int nsec, int l, const double *h,
                                    const double *x, size_t n, double *out) {
  double z[FR_W_MAX_SECTIONS][2] = {{0}};
  const long ntap = 2 * FR_W_FIR_K + 1, half = FR_W_FIR_K;
  long qend = (long)n - 1 + half;
  for (long q = 0; q <= qend; q++) {
    int inside = q >= ntap - 1 && q < (long)n; /* every x[q - i] exists: no tests */
    for (long p = 0; p < l; p++) {
      double u = 0;
      if (inside) {
        const double *hp = h + p, *xq = x + q;
        long cnt = p == 0 ? ntap : ntap - 1; /* taps p + i l <= 2 half l */
        for (long i = 0; i < cnt; i++)
          u += hp[i * l] * xq[-i];
      } else {
        for (long i = 0; i < ntap; i++) {
          long j = p + i * l, m = q - i;
          if (j > 2 * half * l || m < 0) break;
          if (m < (long)n) u += h[j] * x[m];
        }
      }
      double y = fr_cascade_step(dig, nsec, z, u);
      if (p == 0 && q >= half) out[q - half] = y;
    }
  }
}

frStatus fr_weighting_apply(frWeighting w, const double *a, size_t n, double fs, double *out,
                            frError *err) {
  if ((int)w < 0 || w >= FR_W_COUNT)
    return fr_error_set(err, FR_ERR_INPUT, "weighting: unknown weighting %d", (int)w);
  if (!(fs > 0) || !isfinite(fs))
    return fr_error_set(err, FR_ERR_INPUT, "weighting: expected a sampling rate > 0 Hz, found %g",
                        fs);
  if (n == 0) return FR_OK;
  if (w == FR_W_NONE) {
    if (out != a) memmove(out, a, n * sizeof *out);
    return FR_OK;
  }
  int l = fr_w_factor(fs);
  frSection dig[FR_W_MAX_SECTIONS];
  int nsec = fr_w_design(w, fs, l, dig);
  if (l == 1) {
    double z[FR_W_MAX_SECTIONS][2] = {{0}};
    for (size_t i = 0; i < n; i++)
      out[i] = fr_cascade_step(dig, nsec, z, a[i]);
    return FR_OK;
  }
  double *x = malloc(n * sizeof *x);
  double *h = malloc((size_t)(2 * FR_W_FIR_K * l + 1) * sizeof *h);
  if (!x || !h) {
    free(x);
    free(h);
    return fr_error_set(err, FR_ERR_NOMEM, "weighting: out of memory for %zu samples", n);
  }
  memcpy(x, a, n * sizeof *x);
  fr_w_fir(l, h);
  fr_w_filter_oversampled(dig, nsec, l, h, x, n, out);
  free(x);
  free(h);
  return FR_OK;
}

frStatus fr_weighting_parse(const char *name, frWeighting *w) {
  if (!name) return FR_ERR_INPUT;
  for (int i = 0; i < FR_W_COUNT; i++) {
    const char *nm = fr_w_defs[i].name;
    int match = 1;
    for (size_t c = 0;; c++) {
      char p = name[c], q = nm[c];
      if (p >= 'A' && p <= 'Z') p = (char)(p - 'A' + 'a');
      if (q >= 'A' && q <= 'Z') q = (char)(q - 'A' + 'a');
      if (p != q) {
        match = 0;
        break;
      }
      if (!p) break;
    }
    /* "k" for "Wk" */
    if (!match && i != FR_W_NONE && name[0] && !name[1] && (name[0] | 0x20) == (nm[1] | 0x20))
      match = 1;
    if (match) {
      *w = (frWeighting)i;
      return FR_OK;
    }
  }
  return FR_ERR_INPUT;
}

const char *fr_weighting_name(frWeighting w) {
  if ((int)w < 0 || w >= FR_W_COUNT) return "unknown";
  return fr_w_defs[w].name;
}
