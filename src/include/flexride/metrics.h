/* Ride-comfort metrics: ISO 2631-1 / ISO 8041 frequency weightings (and Wb of BS 6841),
 * weighted RMS, running RMS, MTVV, VDV, crest factor, the paper's RMSI, total value with
 * k-factors, Annex C comfort bands, and spectra (real FFT of any length, Welch PSD). */
#ifndef FLEXRIDE_METRICS_H
#define FLEXRIDE_METRICS_H

#include <stddef.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Frequency weightings: none, ISO 2631-1 Wk Wd Wc We Wj Wf, BS 6841 Wb. */
typedef enum frWeighting {
  FR_W_NONE,
  FR_W_K,
  FR_W_D,
  FR_W_C,
  FR_W_E,
  FR_W_J,
  FR_W_F,
  FR_W_B
} frWeighting;
#define FR_W_COUNT 8

/* Metrics of one channel. */
typedef struct frChannelMetrics {
  double a_w;          /* weighted RMS [m/s^2] */
  double vdv;          /* vibration dose value [m/s^1.75] */
  double mtvv;         /* max transient vibration value, linear running RMS tau=1 s [m/s^2] */
  double mtvv_exp;     /* same with exponential running RMS [m/s^2] */
  double crest_factor; /* max|a_w(t)| / a_w [-] */
  double rmsi_peak;    /* peak of RMSI (paper Eq. 10), full windows only [m/s^2] */
  double rmsi_mean;    /* mean of RMSI, full windows only (fb_rmsi_stats) [m/s^2] */
  double peak;         /* max |a| of the unweighted signal [m/s^2] */
  const char *comfort; /* ISO 2631-1 Annex C comfort band of a_w (static string) */
} frChannelMetrics;

/* Largest magnitude of a sample the metrics take [signal unit]: VDV sums fourth powers, the
 * PSD squares scaled by the segment length, and the weighting filters overshoot a step, so
 * |a| < 1e60 keeps a^4 (1e240) and its sums over any record (a 256 MiB CSV holds fewer than
 * 1e9 samples) far below the largest double (1.8e308); a larger value is refused, as a
 * non-finite one is: no metric is ever inf or 0 for want of range. */
#define FR_METRICS_MAX_ABS 1e60

/* Parse a weighting name ("Wk", "wk", "k", "none"); FR_ERR_INPUT if unknown. */
frStatus fr_weighting_parse(const char *name, frWeighting *w);
/* "Wk", ..., "none". */
const char *fr_weighting_name(frWeighting w);
/* Magnitude |W(j 2 pi f)| of the analog definition (ISO 2631-1 Annex A) at f [Hz] [-]. */
double fr_weighting_analog(frWeighting w, double f);
/* Magnitude of the digital realisation used by fr_weighting_apply at f [Hz] for a signal
 * sampled at fs [Hz], from its z-domain transfer function [-]. */
double fr_weighting_digital(frWeighting w, double f, double fs);

/* The rate rule: the upper edge of w's frequency band [Hz] (ISO 2631-1: 80 Hz for Wk, Wd,
 * Wc, We, Wj, and Wb of BS 6841; 0.5 Hz for Wf; none: the whole-body band's 80 Hz), and the
 * lowest sample rate that carries it [Hz]: the edge at FR_W_BAND_FS of the rate, the highest
 * frequency to which the realisation is measured within 0.003 dB of the analog weighting at
 * its lowest measured rate (80 Hz at fs = 500 Hz, metrics_weighting.c). */
#define FR_W_BAND_FS 0.16
double fr_weighting_band_hi(frWeighting w);
double fr_weighting_rate_min(frWeighting w);

/* Apply weighting w to a[n] sampled at fs [Hz] into out[n] (out may equal a). */
frStatus fr_weighting_apply(frWeighting w, const double *a, size_t n, double fs, double *out,
                            frError *err);

/* Full metric set of one uniformly sampled channel a[n] at fs [Hz]: weights it with w (RMSI is
 * computed on the UNWEIGHTED signal, as the paper does); rmsi_window_s <= 0 means 0.04 s.
 * The filters start at rest and the signal is taken as zero before a[0], so for a record
 * shorter than the 1 s running-RMS window MTVV stays below a_w. FR_ERR_INPUT for n < 2, a bad
 * fs or a sample not finite or of magnitude FR_METRICS_MAX_ABS or more (the message names its
 * index and time). */
frStatus fr_metrics_channel(const double *a, size_t n, double fs, frWeighting w,
                            double rmsi_window_s, frChannelMetrics *out, frError *err);
/* Same on an already weighted signal aw[n] (rmsi from the unweighted a[n], may be aw). */
frStatus fr_metrics_weighted(const double *a, const double *aw, size_t n, double fs,
                             double rmsi_window_s, frChannelMetrics *out, frError *err);

/* The record's time histories the metrics of a part of it read (each over the whole record,
 * n samples): the linear and exponential running RMS of the weighted signal with tau 1 s
 * [m/s^2] and the RMSI of the unweighted one [m/s^2]. */
typedef struct frMetricsHistory {
  const double *rms_lin; /* fr_running_rms_linear(aw, tau 1 s) (n) */
  const double *rms_exp; /* fr_running_rms_exp(aw, tau 1 s) (n) */
  const double *rmsi;    /* fr_rmsi(a, rmsi_window_s) (n) */
} frMetricsHistory;
/* Metrics of the part [i0, i1) of a record a[n] (weighted aw[n], both of the whole record,
 * the filters run from its start): a_w, VDV, crest factor and peak of the part alone; MTVV
 * from the running RMS of the whole record at the part's samples (the history before i0
 * carried in, as a meter running through the record reads it); RMSI peak and mean over the
 * part's samples whose RMSI window lies whole inside the record (over all of the part's
 * samples where none does). hist (may be NULL): those histories when the caller has them,
 * else computed here. i0 0 and i1 n: fr_metrics_weighted. FR_ERR_INPUT for an empty part or
 * one past the record, and as fr_metrics_weighted. */
frStatus fr_metrics_window(const double *a, const double *aw, size_t n, double fs, size_t i0,
                           size_t i1, double rmsi_window_s, const frMetricsHistory *hist,
                           frChannelMetrics *out, frError *err);

/* ISO 2631-1 6.2.1 and 6.3: when the basic evaluation (a_w) may underestimate a channel's
 * effect. Crest factor above 9: the basic method may underestimate (6.2.1); MTVV / a_w above
 * 1.5 or VDV / (a_w T^1/4) above 1.75: report MTVV or VDV as well as a_w (6.3.3). */
#define FR_ISO_CREST_MAX 9.0
#define FR_ISO_MTVV_RATIO_MAX 1.5
#define FR_ISO_VDV_RATIO_MAX 1.75
typedef struct frIsoCheck {
  double mtvv_ratio; /* MTVV / a_w [-] (0 where a_w is 0) */
  double vdv_ratio;  /* VDV / (a_w T^1/4) [-] (0 where a_w is 0) */
  int crest_high;    /* 1: crest factor > FR_ISO_CREST_MAX */
  int report_mtvv;   /* 1: mtvv_ratio > FR_ISO_MTVV_RATIO_MAX */
  int report_vdv;    /* 1: vdv_ratio > FR_ISO_VDV_RATIO_MAX */
} frIsoCheck;
/* The checks of the metrics m of a record (or part of one) of duration_s [s]; none where a_w
 * is 0 (no vibration). */
frIsoCheck fr_metrics_iso_check(const frChannelMetrics *m, double duration_s);

/* RMSI time history (paper Eq. 10, centred window, window in seconds) into rmsi[n]. */
frStatus fr_rmsi(const double *a, size_t n, double fs, double window_s, double *rmsi, frError *err);
/* Running RMS with integration time tau [s] (ISO 2631-1 6.3.3) into out[n]:
 * linear = trailing window of length tau, exponential = first-order smoothing of a^2. */
frStatus fr_running_rms_linear(const double *a, size_t n, double fs, double tau, double *out,
                               frError *err);
frStatus fr_running_rms_exp(const double *a, size_t n, double fs, double tau, double *out,
                            frError *err);
/* RMS [m/s^2] and VDV [m/s^1.75] of a[n] at fs [Hz]. */
double fr_rms(const double *a, size_t n);
double fr_vdv(const double *a, size_t n, double fs);

/* Total value a_v = sqrt(kx^2 ax^2 + ky^2 ay^2 + kz^2 az^2) (ISO 2631-1 Eq. 9) [m/s^2]. */
double fr_total_value(const double aw[3], const double k[3]);
/* ISO 2631-1 Annex C comfort band of an a_w or a_v [m/s^2] (static string; the bands
 * overlap, the text names both where they do). */
const char *fr_comfort_band(double a_w);

/* Real FFT of x[n], any n >= 1 (radix 2, Bluestein otherwise): re[k], im[k] for
 * k = 0 .. n/2 (n/2+1 values), X[k] = sum x[j] exp(-2 pi i j k / n). */
frStatus fr_fft_real(const double *x, size_t n, double *re, double *im, frError *err);
/* The same for many signals of one length n: a plan (twiddles, chirp, scratch) made once;
 * fr_fft_real_run gives the same bits as fr_fft_real. A plan is used by one thread at a time. */
typedef struct frFftPlan frFftPlan;
frStatus fr_fft_plan_make(size_t n, frFftPlan **out, frError *err);
void fr_fft_real_run(frFftPlan *p, const double *x, double *re, double *im);
/* Two real signals x and y of the plan's length at once: for an odd length one complex
 * transform of x + i y, split by symmetry (half the work of two; each spectrum within a few
 * units of rounding of the larger one's scale of its own transform), for an even length the
 * two transforms of fr_fft_real_run. */
void fr_fft_real_pair_run(frFftPlan *p, const double *x, const double *y, double *xre, double *xim,
                          double *yre, double *yim);
void fr_fft_plan_free(frFftPlan *p);
/* Complex DFT in place of (re, im)[n], sign -1 forward, +1 inverse (unscaled). */
frStatus fr_fft_complex(double *re, double *im, size_t n, int sign, frError *err);
/* Welch PSD of x[n] at fs [Hz]: Hann window of nseg samples (nseg <= n), 50 % overlap,
 * one-sided, [(unit)^2/Hz] into psd[nseg/2+1] at f[k] = k fs / nseg [Hz]. */
frStatus fr_psd_welch(const double *x, size_t n, double fs, size_t nseg, double *f, double *psd,
                      frError *err);
/* The Welch segment [samples] of a record of n samples at fs [Hz]: round(segment_s fs) when
 * segment_s > 0, else the smallest power of two of at least 4 s (8 samples at least), halved
 * until the record holds at least 3 segments (50 % overlap); at least 2, at most n. */
size_t fr_psd_segment(size_t n, double fs, double segment_s);
/* Welch PSD (fr_psd_welch) of x[n] weighted with w (fr_weighting_apply, filters from rest)
 * [(unit)^2/Hz] into psd[nseg/2+1] at f[nseg/2+1] [Hz]. */
frStatus fr_psd_weighted(const double *x, size_t n, double fs, frWeighting w, size_t nseg,
                         double *f, double *psd, frError *err);

/* H1 estimate of the frequency response from x[n] to each of ny outputs y[j][n] at fs [Hz]
 * (spectrum.c): Welch segments of nseg samples, their starts spread evenly from 0 to n - nseg
 * at most step apart (overlap at least 1 - step / nseg, the record's end covered), periodic
 * Hann windows; H = G_xy / G_xx into hre, him and the coherence |G_xy|^2 / (G_xx
 * G_yy) into coh [j * nb + k], at f[k] = k fs / nseg, nb = nseg / 2 + 1 (0 where G_xx = 0). */
frStatus fr_h1_welch(const double *x, const double *const *y, size_t ny, size_t n, double fs,
                     size_t nseg, size_t step, double *f, double *hre, double *him, double *coh,
                     frError *err);

#ifdef __cplusplus
}
#endif
#endif
