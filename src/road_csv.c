/* Road feature "measured": a measured profile from a CSV file with columns x, left and right
 * (x ascending; each in m, cm or mm as its "[unit]" says, m without one), added to the road
 * between its first and last x. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/output.h"
#include "vehicle_internal.h"

#define FR_ROAD_CSV_MAX_HEIGHT 1000.0 /* largest measured road height [m] */
#define FR_ROAD_CSV_MAX_X 1e7         /* largest measured road position [m] */

static size_t fr_csv_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                            double *out, size_t cap) {
  (void)y, (void)x0, (void)x1;
  if (!out) return f->mn;
  if (cap < f->mn) return 0;
  memcpy(out, f->mx, f->mn * sizeof *out);
  return f->mn;
}

static double fr_csv_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y;
  const double *z = f->mz + (size_t)track * f->mn;
  if (x <= f->mx[0] || x >= f->mx[f->mn - 1]) return 0.0;
  size_t lo = 0, hi = f->mn - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (f->mx[mid] <= x) lo = mid; else hi = mid;
  }
  double t = (x - f->mx[lo]) / (f->mx[hi] - f->mx[lo]); /* in [0, 1]: no overflow */
  return z[lo] + (z[hi] - z[lo]) * t;
}

/* Metres per unit of column col from its "[unit]": m (or none), cm, mm; 0 with an error at
 * the column's file:line:col for any other. */
static double fr_csv_scale(frCfg c, const frRoadFeatureSpec *f, const frTable *t, int col,
                           frError *err) {
  static const struct {
    const char *unit;
    double m;
  } units[] = {{"", 1.0}, {"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}};
  char u[64];
  fr_table_unit(t, (size_t)col, u, sizeof u);
  for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
    if (!strcmp(u, units[i].unit)) return units[i].m;
  fr_cfg_error(c, "file", err, "%s:%zu:%zu: %s: expected the unit m, cm or mm, found '%s'", f->path,
               t->header_line, t->name_col ? t->name_col[col] : 1, t->names[col], u);
  return 0.0;
}

static frStatus fr_csv_take(frCfg c, frRoadFeatureSpec *f, const frTable *t, frError *err) {
  int cx = fr_table_column(t, "x"), cl = fr_table_column(t, "left"),
      cr = fr_table_column(t, "right");
  if (cx < 0 || cl < 0 || cr < 0)
    return fr_cfg_error(c, "file", err, "expected columns x[m], left[m], right[m] in %s",
                        f->path);
  double sx = fr_csv_scale(c, f, t, cx, err), sl = sx > 0 ? fr_csv_scale(c, f, t, cl, err) : 0,
         sr = sl > 0 ? fr_csv_scale(c, f, t, cr, err) : 0;
  if (!(sr > 0)) return FR_ERR_INPUT;
  if (t->nrow < 2)
    return fr_cfg_error(c, "file", err, "expected at least 2 rows in %s, found %zu", f->path,
                        t->nrow);
  f->mn = t->nrow;
  f->mx = malloc(t->nrow * sizeof *f->mx);
  f->mz = malloc(2 * t->nrow * sizeof *f->mz);
  if (!f->mx || !f->mz) return fr_error_set(err, FR_ERR_NOMEM, "measured road: out of memory");
  for (size_t i = 0; i < t->nrow; i++) {
    f->mx[i] = sx * t->data[i * t->ncol + (size_t)cx];
    f->mz[i] = sl * t->data[i * t->ncol + (size_t)cl];
    f->mz[t->nrow + i] = sr * t->data[i * t->ncol + (size_t)cr];
    if (!(fabs(f->mx[i]) <= FR_ROAD_CSV_MAX_X))
      return fr_cfg_error(c, "file", err, "expected x within +-%g m in %s, found %g at line %zu",
                          FR_ROAD_CSV_MAX_X, f->path, f->mx[i], t->line ? t->line[i] : i + 2);
    for (int k = 0; k < 2; k++) {
      double z = f->mz[(size_t)k * t->nrow + i];
      if (!(fabs(z) <= FR_ROAD_CSV_MAX_HEIGHT)) /* larger heights overflow the interpolation */
        return fr_cfg_error(c, "file", err,
                            "expected %s heights within +-%g m in %s, found %g at line %zu",
                            k ? "right" : "left", FR_ROAD_CSV_MAX_HEIGHT, f->path, z,
                            t->line ? t->line[i] : i + 2);
    }
    if (i > 0 && !(f->mx[i] > f->mx[i - 1]))
      return fr_cfg_error(c, "file", err, "expected x ascending in %s, found %g after %g at row %zu",
                          f->path, f->mx[i], f->mx[i - 1], i + 2);
  }
  return FR_OK;
}

static frStatus fr_csv_load(frCfg c, frRoadFeatureSpec *f, frError *err) {
  frStatus st = fr_cfg_file(c, "file", FR_REQUIRED, f->path, sizeof f->path, err);
  if (st != FR_OK) return st;
  frTable t;
  memset(&t, 0, sizeof t);
  frError e2;
  fr_error_clear(&e2);
  if (fr_csv_read(f->path, &t, &e2) != FR_OK)
    return fr_cfg_error(c, "file", err, "%s", e2.msg);
  st = fr_csv_take(c, f, &t, err);
  fr_table_free(&t);
  return st;
}

const frRoadFeatureOps fr_road_csv_ops = {"measured", fr_csv_breaks, fr_csv_height, fr_csv_load};
