/* Road feature "iso8608": a random road of ISO 8608 class A-H (or a given G_d(n0)), seeded,
 * synthesised as a sum of sinusoids with random phase at the midpoint frequencies of
 * logarithmic bands: z(x) = sum sqrt(2 G_d(n_i) dn_i) cos(2 pi n_i x + phi_i), left and right
 * tracks with independent phases (or identical ones), sampled at a fixed spacing. */
#include <math.h>
#include <stdlib.h>

#include "vehicle_internal.h"

#define FR_PI 3.14159265358979323846
#define FR_ISO_N0 0.1 /* reference spatial frequency [cycles/m] */

/* p: 0 G_d(n0) [m^3], 1 n_min, 2 n_max [cycles/m], 3 sample spacing [m], 4 x start [m],
 *    5 bands, 6 identical tracks (0/1), 7 fade-in length [m]
 * mx: n_i [cycles/m] and amplitudes [m] (2 bands); mz: phases left, right [rad] (2 bands) */

double fr_iso8608_class_gd(int cls) { return 16e-6 * pow(4.0, cls); }

/* splitmix64: a small, portable, seedable generator (same numbers on every platform). */
static unsigned long long fr_splitmix(unsigned long long *s) {
  unsigned long long z = (*s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

frStatus fr_iso8608_init(frRoadFeatureSpec *f, double gd0, double n_min, double n_max,
                         size_t bands, unsigned long seed, frError *err) {
  f->ops = &fr_road_iso8608_ops;
  f->p[0] = gd0, f->p[1] = n_min, f->p[2] = n_max, f->p[5] = (double)bands;
  f->seed = seed;
  f->mx = malloc(2 * bands * sizeof *f->mx);
  f->mz = malloc(2 * bands * sizeof *f->mz);
  if (!f->mx || !f->mz) return fr_error_set(err, FR_ERR_NOMEM, "iso8608: out of memory");
  unsigned long long s = (unsigned long long)seed * 2654435761ULL + 12345ULL;
  double r = pow(n_max / n_min, 1.0 / (double)bands);
  for (size_t i = 0; i < bands; i++) {
    double na = n_min * pow(r, (double)i), nb = na * r, n = 0.5 * (na + nb);
    double gd = gd0 * pow(n / FR_ISO_N0, -2.0);
    f->mx[2 * i] = n;
    f->mx[2 * i + 1] = sqrt(2.0 * gd * (nb - na));
  }
  for (size_t i = 0; i < 2 * bands; i++)
    f->mz[i] = 2.0 * FR_PI * (double)(fr_splitmix(&s) >> 11) * (1.0 / 9007199254740992.0);
  return FR_OK;
}

static size_t fr_iso_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                            double *out, size_t cap) {
  (void)y;
  double a = x0 > f->p[4] ? x0 : f->p[4];
  if (a >= x1) return 0;
  size_t n = (size_t)ceil((x1 - a) / f->p[3]) + 1;
  if (!out) return n;
  if (cap < n) return 0;
  for (size_t i = 0; i < n; i++) out[i] = a + (double)i * f->p[3];
  return n;
}

static double fr_iso_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y;
  if (x < f->p[4]) return 0.0;
  size_t bands = (size_t)f->p[5];
  const double *phi = f->mz + (f->p[6] != 0.0 ? 0 : (size_t)track * bands);
  double z = 0.0;
  for (size_t i = 0; i < bands; i++)
    z += f->mx[2 * i + 1] * cos(2.0 * FR_PI * f->mx[2 * i] * (x - f->p[4]) + phi[i]);
  double fade = f->p[7] > 0.0 ? (x - f->p[4]) / f->p[7] : 1.0;
  return fade < 1.0 ? z * fade : z;
}

static frStatus fr_iso_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  static const char *const classes[] = {"A", "B", "C", "D", "E", "F", "G", "H", NULL};
  int cls = 2, same = 0;
  long seed = 1, bands = 200;
  double gd0 = 0.0, nmin = 0.011, nmax = 2.83;
  f->p[3] = 0.02, f->p[4] = 0.0, f->p[7] = 5.0;
  frStatus st;
  if ((st = fr_cfg_choice(c, "class", FR_OPTIONAL, classes, &cls, err))) return st;
  gd0 = fr_iso8608_class_gd(cls);
  if ((st = fr_cfg_real(c, "gd_n0", FR_OPTIONAL, FR_BOUND_POS, &gd0, err))) return st;
  if ((st = fr_cfg_real(c, "n_min", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 100.0), &nmin, err)))
    return st;
  if ((st = fr_cfg_real(c, "n_max", FR_OPTIONAL, FR_BOUND_RANGE(1e-4, 100.0), &nmax, err)))
    return st;
  if (nmax <= nmin)
    return fr_cfg_error(c, "n_max", err, "expected a value > n_min = %g, found %g", nmin, nmax);
  if ((st = fr_cfg_real(c, "spacing", FR_OPTIONAL, FR_BOUND_RANGE(1e-3, 1.0), &f->p[3], err)))
    return st;
  if ((st = fr_cfg_real(c, "x", FR_OPTIONAL, FR_BOUND_ANY, &f->p[4], err))) return st;
  if ((st = fr_cfg_real(c, "fade_in", FR_OPTIONAL, FR_BOUND_NONNEG, &f->p[7], err))) return st;
  if ((st = fr_cfg_int(c, "seed", FR_OPTIONAL, 0, 2147483647L, &seed, err))) return st;
  if ((st = fr_cfg_int(c, "bands", FR_OPTIONAL, 1, 10000, &bands, err))) return st;
  if ((st = fr_cfg_bool(c, "identical_tracks", FR_OPTIONAL, &same, err))) return st;
  f->p[6] = same;
  return fr_iso8608_init(f, gd0, nmin, nmax, (size_t)bands, (unsigned long)seed, err);
}

const frRoadFeatureOps fr_road_iso8608_ops = {"iso8608", fr_iso_breaks, fr_iso_height,
                                              fr_iso_load};
