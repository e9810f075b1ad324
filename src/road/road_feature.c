/* The generic side of the road feature table: the registry of every type, the optional ops'
 * fallbacks (sampled breaks, position from the extent, free), and the "road:" list read
 * through the table by each item's "type:". */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "road_internal.h"

#define FR_ROAD_TYPES_MAX 32 /* names offered for "type:" */

const frRoadFeatureOps *const fr_road_feature_types[] = {&fr_road_flat_ops,
                                                         &fr_road_bar_ops,
                                                         &fr_road_impulse_ops,
                                                         &fr_road_ramp_ops,
                                                         &fr_road_pothole_ops,
                                                         &fr_road_iso8608_ops,
                                                         &fr_road_csv_ops,
                                                         &fr_road_obstacle_ops,
                                                         &fr_road_kerb_ops,
                                                         &fr_road_crg_ops,
                                                         NULL};

void fr_road_chords(double x_lo, double length, size_t n, double *out) {
  for (size_t i = 0; i <= n; i++)
    out[i] = x_lo + length * (double)i / (double)n;
}

/* Fallback breaks: FR_ROAD_CHORDS chords across the extent, or the road range sampled. */
static size_t fr_sampled_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                                double *out, size_t cap) {
  double lo, len;
  if (f->ops->extent) {
    if (!out) return FR_ROAD_CHORDS + 1;
    if (cap < FR_ROAD_CHORDS + 1 || !f->ops->extent(f, y, &lo, &len)) return 0;
    fr_road_chords(lo, len, FR_ROAD_CHORDS, out);
    return FR_ROAD_CHORDS + 1;
  }
  if (!(x1 > x0)) return 0;
  size_t n = (size_t)ceil((x1 - x0) / FR_ROAD_SPACING) + 1;
  if (!out) return n;
  if (cap < n) return 0;
  for (size_t i = 0; i < n; i++)
    out[i] = x0 + (double)i * FR_ROAD_SPACING;
  return n;
}

size_t fr_road_feature_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                              double *out, size_t cap) {
  if (f->ops->breaks) return f->ops->breaks(f, y, x0, x1, out, cap);
  return fr_sampled_breaks(f, y, x0, x1, out, cap);
}

int fr_road_feature_position(const frRoadFeatureSpec *f, double *x) {
  double len;
  if (f->ops->position) return f->ops->position(f, x);
  return f->ops->extent ? f->ops->extent(f, 0.0, x, &len) : 0;
}

void *fr_road_content_new(frRoadFeatureSpec *f, size_t size, frError *err) {
  f->content = calloc(1, size);
  if (!f->content) fr_error_set(err, FR_ERR_NOMEM, "road %s: out of memory", f->ops->name);
  return f->content;
}

/* One item: its type by name from the registry, then the type's own keys. */
static frStatus fr_road_feature_read(frCfg item, frRoadFeatureSpec *f, frError *err) {
  const char *names[FR_ROAD_TYPES_MAX + 1];
  size_t nt = 0;
  for (; fr_road_feature_types[nt] && nt < FR_ROAD_TYPES_MAX; nt++)
    names[nt] = fr_road_feature_types[nt]->name;
  names[nt] = NULL;
  int type = 0;
  memset(f, 0, sizeof *f);
  frStatus st = fr_cfg_choice(item, "type", FR_REQUIRED, names, &type, err);
  if (st != FR_OK) return st;
  f->ops = fr_road_feature_types[type];
  return f->ops->read(item, f, err);
}

frStatus fr_road_features_read(frCfg seq, size_t n, frRoadFeatureSpec *feat, frError *err) {
  for (size_t i = 0; i < n; i++) {
    frStatus st = fr_road_feature_read(fr_cfg_item(seq, i), &feat[i], err);
    if (st != FR_OK) return st;
  }
  return FR_OK;
}

frStatus fr_road_feature_parse(const char *text, const char *dir, frRoadFeatureSpec *f,
                               frError *err) {
  frDoc *doc = NULL;
  memset(f, 0, sizeof *f);
  frStatus st = fr_doc_read_string("feature", dir, text, strlen(text), &doc, err);
  if (st == FR_OK) st = fr_road_feature_read(fr_doc_root(doc), f, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  fr_doc_free(doc);
  if (st != FR_OK) fr_road_specs_free(f, 1);
  return st;
}

void fr_road_specs_free(frRoadFeatureSpec *feat, size_t n) {
  for (size_t i = 0; i < n; i++) {
    if (feat[i].content && feat[i].ops && feat[i].ops->free)
      feat[i].ops->free(feat[i].content);
    else
      free(feat[i].content);
    feat[i].content = NULL;
  }
}
