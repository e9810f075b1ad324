/* Road tracks: the road features of a scenario summed into one piecewise-linear profile per
 * wheel track (left, right), evaluated by position; a road read from its own YAML file. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "road_internal.h"

static int fr_cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

size_t fr_road_segment(const frRoadTrack *t, double x) {
  size_t lo = 0, hi = t->n - 1; /* invariant: x[lo] <= x < x[hi] when inside */
  if (x <= t->x[0]) return 0;
  if (x >= t->x[hi]) return t->n - 2;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (t->x[mid] <= x)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

double fr_track_height(const frRoadTrack *t, double x) {
  size_t i = fr_road_segment(t, x);
  double x0 = t->x[i], x1 = t->x[i + 1];
  if (x <= x0) return t->z[i];
  if (x >= x1) return t->z[i + 1];
  return t->z[i] + (t->z[i + 1] - t->z[i]) * (x - x0) / (x1 - x0);
}

double fr_road_height(const frRoad *road, int track, double x) {
  return fr_track_height(&road->track[track], x);
}

double fr_road_track_y(const frRoad *road, int track) { return road->track[track].y; }

static void fr_track_free(frRoadTrack *t) {
  free(t->x);
  free(t->z);
}

void fr_road_free(frRoad *road) {
  if (!road) return;
  for (int k = 0; k < 2; k++)
    fr_track_free(&road->track[k]);
  for (size_t j = 0; road->line && j < 2 * road->nline; j++)
    fr_track_free(&road->line[j]);
  free(road->line);
  free(road->line_offset);
  free(road);
}

#define FR_LINE_EPS 1e-12 /* offsets this close are one line [m] */

const frRoadTrack *fr_road_line(const frRoad *road, int track, double offset) {
  for (size_t j = 0; j < road->nline; j++)
    if (fabs(road->line_offset[j] - offset) < FR_LINE_EPS) return &road->line[2 * j + track];
  return &road->track[track];
}

/* One track: union of all break points, sorted, deduplicated; heights summed. */
static frStatus fr_track_build(const frRoadFeatureSpec *feat, size_t n, int track, double y,
                               double x0, double x1, frRoadTrack *t, frError *err) {
  size_t cap = 2, used = 0;
  for (size_t i = 0; i < n; i++) { /* a feature not defined along the track (road_crg.c) */
    frStatus st = feat[i].ops->check ? feat[i].ops->check(&feat[i], y, track, x0, x1, err) : FR_OK;
    if (st != FR_OK) return st;
  }
  for (size_t i = 0; i < n; i++)
    cap += fr_road_feature_breaks(&feat[i], y, x0, x1, NULL, 0);
  double *x = malloc(cap * sizeof *x);
  if (!x) return fr_error_set(err, FR_ERR_NOMEM, "road: out of memory (%zu points)", cap);
  x[used++] = x0;
  x[used++] = x1;
  for (size_t i = 0; i < n; i++)
    used += fr_road_feature_breaks(&feat[i], y, x0, x1, x + used, cap - used);
  qsort(x, used, sizeof *x, fr_cmp_double);
  size_t m = 0;
  for (size_t i = 0; i < used; i++) {
    if (x[i] < x0 || x[i] > x1) continue;
    if (m > 0 && x[i] - x[m - 1] < 1e-9) continue;
    x[m++] = x[i];
  }
  double *z = calloc(m, sizeof *z);
  if (!z) {
    free(x);
    return fr_error_set(err, FR_ERR_NOMEM, "road: out of memory (%zu points)", m);
  }
  for (size_t j = 0; j < m; j++)
    for (size_t i = 0; i < n; i++)
      z[j] += feat[i].ops->height(&feat[i], x[j], y, track);
  t->n = m;
  t->x = x;
  t->z = z;
  t->y = y;
  return FR_OK;
}

/* The tracks of one side (the track and its lines) built in a thread of the host's (a random
 * road's synthesis is most of a long run's set-up: the two sides take two cores). */
typedef struct frTrackJob {
  const frRoadFeatureSpec *feat;
  size_t n;
  int track;
  double x0, x1;
  frRoad *road;
  frStatus st;
  frError err;
} frTrackJob;

static void *fr_track_thread(void *arg) {
  frTrackJob *j = arg;
  frRoad *r = j->road;
  double y = r->track[j->track].y;
  j->st = fr_track_build(j->feat, j->n, j->track, y, j->x0, j->x1, &r->track[j->track], &j->err);
  for (size_t i = 0; i < r->nline && j->st == FR_OK; i++)
    j->st = fr_track_build(j->feat, j->n, j->track, y + r->line_offset[i], j->x0, j->x1,
                           &r->line[2 * i + (size_t)j->track], &j->err);
  return NULL;
}

frStatus fr_road_build(const frRoadFeatureSpec *feat, size_t n, double half_track, double x0,
                       double x1, frRoad **out, frError *err) {
  return fr_road_build_lines(feat, n, half_track, NULL, 0, x0, x1, NULL, out, err);
}

frStatus fr_road_build_host(const frRoadFeatureSpec *feat, size_t n, double half_track, double x0,
                            double x1, const frHostOps *host, frRoad **out, frError *err) {
  return fr_road_build_lines(feat, n, half_track, NULL, 0, x0, x1, host, out, err);
}

/* The distinct nonzero offsets as the road's lines (their tracks still empty). */
static frStatus fr_road_lines_new(frRoad *road, const double *offsets, size_t noff, frError *err) {
  if (noff == 0) return FR_OK;
  road->line_offset = malloc(noff * sizeof *road->line_offset);
  road->line = calloc(2 * noff, sizeof *road->line);
  if (!road->line_offset || !road->line)
    return fr_error_set(err, FR_ERR_NOMEM, "road: out of memory (%zu lines)", noff);
  for (size_t i = 0; i < noff; i++) {
    if (!isfinite(offsets[i]))
      return fr_error_set(err, FR_ERR_INPUT, "road: line offset %g m not finite", offsets[i]);
    if (fabs(offsets[i]) < FR_LINE_EPS || fr_road_line(road, 0, offsets[i]) != &road->track[0])
      continue;
    road->line_offset[road->nline++] = offsets[i];
  }
  return FR_OK;
}

frStatus fr_road_build_lines(const frRoadFeatureSpec *feat, size_t n, double half_track,
                             const double *offsets, size_t noff, double x0, double x1,
                             const frHostOps *host, frRoad **out, frError *err) {
  *out = NULL;
  if (!(x1 > x0)) return fr_error_set(err, FR_ERR_INPUT, "road: empty range [%g, %g] m", x0, x1);
  frRoad *road = calloc(1, sizeof *road);
  if (!road) return fr_error_set(err, FR_ERR_NOMEM, "road: out of memory");
  road->track[0].y = half_track, road->track[1].y = -half_track;
  frStatus st = fr_road_lines_new(road, offsets, noff, err);
  if (st != FR_OK) {
    fr_road_free(road);
    return st;
  }
  frTrackJob left = {feat, n, FR_TRACK_LEFT, x0, x1, road, FR_OK, {0}};
  frTrackJob right = {feat, n, FR_TRACK_RIGHT, x0, x1, road, FR_OK, {0}};
  fr_error_clear(&left.err);
  fr_error_clear(&right.err);
  void *th = NULL;
  int threaded = host && host->thread_start && host->thread_join &&
                 host->thread_start(&th, fr_track_thread, &right, host->user) == 0;
  fr_track_thread(&left);
  if (threaded)
    host->thread_join(th, host->user);
  else
    fr_track_thread(&right);
  st = left.st;
  if (st != FR_OK) *err = left.err;
  if (st == FR_OK && right.st != FR_OK) st = right.st, *err = right.err;
  if (st != FR_OK) {
    fr_road_free(road);
    return st;
  }
  *out = road;
  return FR_OK;
}

frStatus fr_road_load_file(const char *path, double half_track, double x0, double x1, frRoad **out,
                           frError *err) {
  *out = NULL;
  frDoc *doc = NULL;
  frCfg seq;
  size_t n = 0;
  frRoadFeatureSpec feat[64];
  memset(feat, 0, sizeof feat);
  frStatus st = fr_doc_load(path, &doc, err);
  if (st == FR_OK) st = fr_cfg_seq(fr_doc_root(doc), "road", FR_REQUIRED, &seq, &n, err);
  if (st == FR_OK && n > 64)
    st = fr_cfg_error(fr_doc_root(doc), "road", err, "expected at most 64 features, found %zu", n);
  if (st == FR_OK) st = fr_road_features_read(seq, n, feat, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  if (st == FR_OK) st = fr_road_build(feat, n, half_track, x0, x1, out, err);
  fr_road_specs_free(feat, n <= 64 ? n : 64);
  fr_doc_free(doc);
  return st;
}
