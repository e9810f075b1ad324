/* Road feature "iso8608": a random road of ISO 8608 class A-H (or a given G_d(n0)), seeded,
 * synthesised as a sum of sinusoids with random phase at the midpoint frequencies of
 * logarithmic bands: z(x) = sum sqrt(2 G_d(n_i) dn_i) cos(2 pi n_i x + phi_i), left and right
 * tracks with independent phases (or identical ones), sampled at a fixed spacing. */
#include <math.h>
#include <stdlib.h>

#include "flexbody/fb_math.h"
#include "road_internal.h"

#define FR_ISO_N0 0.1 /* reference spatial frequency [cycles/m] */

typedef struct frRoadIso8608 {
  double spacing; /* sample spacing [m] */
  double x;       /* start [m] */
  double fade_in; /* length over which the amplitude rises from 0 [m] (0: none) */
  int identical;  /* 1: the right track uses the left track's phases */
  size_t bands;   /* sinusoids */
  double *band;   /* per band: n_i [cycles/m], amplitude [m] (2 bands) */
  double *phase;  /* phases, left then right [rad] (2 bands) */
} frRoadIso8608;

double fr_iso8608_class_gd(int cls) { return 16e-6 * pow(4.0, cls); }

size_t fr_iso8608_band(const frRoadFeatureSpec *f, size_t i, double *n, double *amplitude) {
  const frRoadIso8608 *p = f->content;
  if (i < p->bands) *n = p->band[2 * i], *amplitude = p->band[2 * i + 1];
  return p->bands;
}

/* splitmix64: a small, portable, seedable generator (same numbers on every platform). */
static unsigned long long fr_splitmix(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

/* The bands of G_d(n0) (n / n0)^-2 over [n_min, n_max] and their seeded phases. */
static frStatus fr_iso_synthesise(frRoadIso8608 *p, double gd0, double n_min, double n_max,
                                  size_t bands, unsigned long seed, frError *err) {
  p->bands = bands;
  p->band = malloc(2 * bands * sizeof *p->band);
  p->phase = malloc(2 * bands * sizeof *p->phase);
  if (!p->band || !p->phase) return fr_error_set(err, FR_ERR_NOMEM, "iso8608: out of memory");
  unsigned long long s = (unsigned long long)seed * 2654435761ULL + 12345ULL;
  double r = pow(n_max / n_min, 1.0 / (double)bands);
  for (size_t i = 0; i < bands; i++) {
    double na = n_min * pow(r, (double)i), nb = na * r, n = 0.5 * (na + nb);
    double gd = gd0 * pow(n / FR_ISO_N0, -2.0);
    p->band[2 * i] = n;
    p->band[2 * i + 1] = sqrt(2.0 * gd * (nb - na));
  }
  for (size_t i = 0; i < 2 * bands; i++)
    p->phase[i] = 2.0 * FB_PI * (double)(fr_splitmix(&s) >> 11) * (1.0 / 9007199254740992.0);
  return FR_OK;
}

static size_t fr_iso_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1, double *out,
                            size_t cap) {
  (void)y;
  const frRoadIso8608 *p = f->content;
  double a = x0 > p->x ? x0 : p->x;
  if (a >= x1) return 0;
  size_t n = (size_t)ceil((x1 - a) / p->spacing) + 1;
  if (!out) return n;
  if (cap < n) return 0;
  for (size_t i = 0; i < n; i++)
    out[i] = a + (double)i * p->spacing;
  return n;
}

static double fr_iso_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y;
  const frRoadIso8608 *p = f->content;
  if (x < p->x) return 0.0;
  size_t bands = p->bands;
  const double *phi = p->phase + (p->identical ? 0 : (size_t)track * bands);
  double z = 0.0;
  for (size_t i = 0; i < bands; i++)
    z += p->band[2 * i + 1] * cos(2.0 * FB_PI * p->band[2 * i] * (x - p->x) + phi[i]);
  double fade = p->fade_in > 0.0 ? (x - p->x) / p->fade_in : 1.0;
  return fade < 1.0 ? z * fade : z;
}

static void fr_iso_free(void *content) {
  frRoadIso8608 *p = content;
  free(p->band);
  free(p->phase);
  free(p);
}

static frStatus fr_iso_read(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const classes[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};
  int cls = 2;
  long seed = 1, bands = 200;
  double gd0 = 0.0, nmin = 0.011, nmax = 2.83;
  frRoadIso8608 *p = fr_road_content_new(f, sizeof *p, err);
  if (!p) return FR_ERR_NOMEM;
  p->spacing = 0.02, p->x = 0.0, p->fade_in = 5.0;
  frStatus st;
  if ((st = fr_cfg_choice(c, "class", FR_OPTIONAL, classes, &cls, err))) return st;
  gd0 = fr_iso8608_class_gd(cls);
  if ((st = fr_cfg_real(c, "gd_n0", FR_OPTIONAL, FR_BOUND_NONNEG, &gd0, err))) return st;
  if ((st = fr_cfg_real(c, "n_min", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 100.0), &nmin, err)))
    return st;
  if ((st = fr_cfg_real(c, "n_max", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 100.0), &nmax, err)))
    return st;
  if (nmax <= nmin)
    return fr_cfg_error(c, "n_max", err, "expected a value > n_min = %g, found %g", nmin, nmax);
  if ((st = fr_cfg_real(c, "spacing", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, 1.0), &p->spacing, err)))
    return st;
  if ((st = fr_cfg_real(c, "x", FR_OPTIONAL, FR_BOUND_ANY, &p->x, err))) return st;
  if ((st = fr_cfg_real(c, "fade_in", FR_OPTIONAL, FR_BOUND_NONNEG, &p->fade_in, err))) return st;
  if ((st = fr_cfg_int(c, "seed", FR_OPTIONAL, 0, 2147483647L, &seed, err))) return st;
  if ((st = fr_cfg_int(c, "bands", FR_OPTIONAL, 1, 10000, &bands, err))) return st;
  if ((st = fr_cfg_bool(c, "identical_tracks", FR_OPTIONAL, &p->identical, err))) return st;
  return fr_iso_synthesise(p, gd0, nmin, nmax, (size_t)bands, (unsigned long)seed, err);
}

const frRoadFeatureOps fr_road_iso8608_ops = {.name = "iso8608",
                                              .read = fr_iso_read,
                                              .height = fr_iso_height,
                                              .breaks = fr_iso_breaks,
                                              .free = fr_iso_free};
