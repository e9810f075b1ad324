/* Road feature "measured": a measured profile from a CSV file with columns x, left and right
 * (x ascending; each in m, cm or mm as its "[unit]" says, m without one), added to the road
 * between its first and last x. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"
#include "road_internal.h"

#define FR_ROAD_CSV_MAX_HEIGHT 1000.0 /* largest measured road height [m] */
#define FR_ROAD_CSV_MAX_X 1e7         /* largest measured road position [m] */

typedef struct frRoadCsv {
  char path[1024]; /* profile file */
  size_t n;        /* points */
  double *x;       /* positions [m] (n) */
  double *z;       /* heights [m] (2 n: left, right) */
} frRoadCsv;

static size_t fr_csv_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1, double *out,
                            size_t cap) {
  (void)y, (void)x0, (void)x1;
  const frRoadCsv *p = f->content;
  if (!out) return p->n;
  if (cap < p->n) return 0;
  memcpy(out, p->x, p->n * sizeof *out);
  return p->n;
}

static double fr_csv_height(const frRoadFeatureSpec *f, double x, double y, int track) {
  (void)y;
  const frRoadCsv *p = f->content;
  const double *z = p->z + (size_t)track * p->n;
  if (x <= p->x[0] || x >= p->x[p->n - 1]) return 0.0;
  size_t lo = 0, hi = p->n - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (p->x[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  double t = (x - p->x[lo]) / (p->x[hi] - p->x[lo]); /* in [0, 1]: no overflow */
  return z[lo] + (z[hi] - z[lo]) * t;
}

static void fr_csv_free(void *content) {
  frRoadCsv *p = content;
  free(p->x);
  free(p->z);
  free(p);
}

/* Metres per unit of column col from its "[unit]": m (or none), cm, mm; 0 with an error at
 * the column's file:line:col for any other. */
static double fr_csv_scale(frCfg c, const frRoadCsv *f, const frTable *t, int col, frError *err) {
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

static frStatus fr_csv_take(frCfg c, frRoadCsv *f, const frTable *t, frError *err) {
  int cx = fr_table_column(t, "x"), cl = fr_table_column(t, "left"),
      cr = fr_table_column(t, "right");
  if (cx < 0 || cl < 0 || cr < 0)
    return fr_cfg_error(c, "file", err, "expected columns x[m], left[m], right[m] in %s", f->path);
  double sx = fr_csv_scale(c, f, t, cx, err), sl = sx > 0 ? fr_csv_scale(c, f, t, cl, err) : 0,
         sr = sl > 0 ? fr_csv_scale(c, f, t, cr, err) : 0;
  if (!(sr > 0)) return FR_ERR_INPUT;
  if (t->nrow < 2)
    return fr_cfg_error(c, "file", err, "expected at least 2 rows in %s, found %zu", f->path,
                        t->nrow);
  f->n = t->nrow;
  f->x = malloc(t->nrow * sizeof *f->x);
  f->z = malloc(2 * t->nrow * sizeof *f->z);
  if (!f->x || !f->z) return fr_error_set(err, FR_ERR_NOMEM, "measured road: out of memory");
  for (size_t i = 0; i < t->nrow; i++) {
    f->x[i] = sx * t->data[i * t->ncol + (size_t)cx];
    f->z[i] = sl * t->data[i * t->ncol + (size_t)cl];
    f->z[t->nrow + i] = sr * t->data[i * t->ncol + (size_t)cr];
    if (!(fabs(f->x[i]) <= FR_ROAD_CSV_MAX_X))
      return fr_cfg_error(c, "file", err, "expected x within +-%g m in %s, found %g at line %zu",
                          FR_ROAD_CSV_MAX_X, f->path, f->x[i], t->line ? t->line[i] : i + 2);
    for (int k = 0; k < 2; k++) {
      double z = f->z[(size_t)k * t->nrow + i];
      if (!(fabs(z) <= FR_ROAD_CSV_MAX_HEIGHT)) /* larger heights overflow the interpolation */
        return fr_cfg_error(
            c, "file", err, "expected %s heights within +-%g m in %s, found %g at line %zu",
            k ? "right" : "left", FR_ROAD_CSV_MAX_HEIGHT, f->path, z, t->line ? t->line[i] : i + 2);
    }
    if (i > 0 && !(f->x[i] > f->x[i - 1]))
      return fr_cfg_error(c, "file", err,
                          "expected x ascending in %s, found %g after %g at row %zu", f->path,
                          f->x[i], f->x[i - 1], i + 2);
  }
  return FR_OK;
}

static frStatus fr_csv_read(frCfg c, frRoadFeatureSpec *spec, frError *err) {
  frRoadCsv *f = fr_road_content_new(spec, sizeof *f, err);
  if (!f) return FR_ERR_NOMEM;
  frStatus st = fr_cfg_file(c, "file", FR_REQUIRED, f->path, sizeof f->path, err);
  if (st != FR_OK) return st;
  frTable t;
  memset(&t, 0, sizeof t);
  frError e2;
  fr_error_clear(&e2);
  if (fr_csv_load_host(f->path, &t, NULL, &e2) != FR_OK)
    return fr_cfg_error(c, "file", err, "%s", e2.msg);
  st = fr_csv_take(c, f, &t, err);
  fr_table_free(&t);
  return st;
}

const frRoadFeatureOps fr_road_csv_ops = {.name = "measured",
                                          .read = fr_csv_read,
                                          .height = fr_csv_height,
                                          .breaks = fr_csv_breaks,
                                          .free = fr_csv_free};
