/* Road features behind their table of operations (each type's parameters private to its file,
 * road_*.c), the registry of all types, and the piecewise-linear tracks built from them.
 * Not part of the public plugin API. */
#ifndef FLEXRIDE_ROAD_INTERNAL_H
#define FLEXRIDE_ROAD_INTERNAL_H

#include "flexride/config.h"
#include "flexride/host.h"
#include "flexride/road.h"

typedef struct frRoadFeatureOps frRoadFeatureOps;
/* One road feature: its type and that type's own parameters (allocated by its read, freed by
 * fr_road_specs_free; only the type's ops read them). */
struct frRoadFeatureSpec {
  const frRoadFeatureOps *ops; /* feature type */
  void *content;               /* the type's parameter struct (road_<type>.c) */
};

/* A road feature type. height() gives its height on the line y (track: FR_TRACK_LEFT/RIGHT);
 * the road between the x positions of breaks() is taken as linear. Optional ops (NULL) fall
 * back to generic ones (road_feature.c): breaks: sampled (FR_ROAD_CHORDS chords across
 * extent() if given, else every FR_ROAD_SPACING over the road); position: the start of
 * extent() on y = 0 if given, else not located; free: free(content). */
struct frRoadFeatureOps {
  const char *name; /* "type:" in a scenario's road list */
  /* Read the feature's keys from mapping c into a new f->content; file:line:col errors. */
  frStatus (*read)(frCfg c, frRoadFeatureSpec *f, frError *err);
  double (*height)(const frRoadFeatureSpec *f, double x, double y, int track);
  /* x positions [m] where the profile along y bends, for the road range [x0, x1]: with out
     NULL the count needed, else the count written (0 when cap is short). */
  size_t (*breaks)(const frRoadFeatureSpec *f, double y, double x0, double x1, double *out,
                   size_t cap);
  /* 1 and the interval [x_lo, x_lo + length] [m] outside which the feature is level on y;
     0 if it is absent from y. */
  int (*extent)(const frRoadFeatureSpec *f, double y, double *x_lo, double *length);
  /* 1 and the x [m] where the feature sits (as its file gives it); 0 if spread along the road. */
  int (*position)(const frRoadFeatureSpec *f, double *x);
  /* Optional: FR_OK if the feature is defined along the line y of track over [x0, x1] [m],
     else an input error naming the file's place (the road build calls it per track). */
  frStatus (*check)(const frRoadFeatureSpec *f, double y, int track, double x0, double x1,
                    frError *err);
  void (*free)(void *content);
};
extern const frRoadFeatureOps fr_road_flat_ops, fr_road_bar_ops, fr_road_impulse_ops,
    fr_road_ramp_ops, fr_road_pothole_ops, fr_road_iso8608_ops, fr_road_csv_ops,
    fr_road_obstacle_ops, fr_road_kerb_ops, fr_road_crg_ops;
/* Every road feature type, NULL-terminated: the loader and the conformance test use it. */
extern const frRoadFeatureOps *const fr_road_feature_types[];

#define FR_ROAD_CHORDS 32    /* chords of a sampled feature across its extent */
#define FR_ROAD_SPACING 0.02 /* sample spacing of a sampled feature without extent [m] */

/* Through the ops, with the fallbacks above. */
size_t fr_road_feature_breaks(const frRoadFeatureSpec *f, double y, double x0, double x1,
                              double *out, size_t cap);
int fr_road_feature_position(const frRoadFeatureSpec *f, double *x);
/* n + 1 points splitting [x_lo, x_lo + length] into n equal chords (out: n + 1). */
void fr_road_chords(double x_lo, double length, size_t n, double *out);
/* Zeroed parameter struct of size bytes as f->content; NULL with an error when out of memory. */
void *fr_road_content_new(frRoadFeatureSpec *f, size_t size, frError *err);

/* Read a "road:" sequence of features (each chosen by "type:" from the registry). */
frStatus fr_road_features_read(frCfg seq, size_t n, frRoadFeatureSpec *feat, frError *err);
/* One feature from a YAML flow mapping such as "{type: ramp, x: 1, length: 2, height: 0.1}"
 * (files relative to dir, or the working folder when NULL); unknown keys refused. */
frStatus fr_road_feature_parse(const char *text, const char *dir, frRoadFeatureSpec *f,
                               frError *err);
void fr_road_specs_free(frRoadFeatureSpec *feat, size_t n);

/* ISO 8608 helpers (road_iso8608.c): G_d(n0) of class 0..7 (A..H) [m^3]; the synthesised
 * bands of an iso8608 feature (count; n_i [cycles/m] and amplitude [m] of band i). */
double fr_iso8608_class_gd(int cls);
size_t fr_iso8608_band(const frRoadFeatureSpec *f, size_t i, double *n, double *amplitude);

/* Polyline of one track: sorted x and heights. */
typedef struct frRoadTrack {
  size_t n;  /* points */
  double *x; /* positions [m] (n) */
  double *z; /* heights [m] (n) */
  double y;  /* lateral position [m] */
} frRoadTrack;
struct frRoad {
  frRoadTrack track[2]; /* left, right */
  size_t nline;         /* lines beside the tracks, per track (the tires' slices) */
  double *line_offset;  /* their offsets from the track's y, left + [m] (nline) */
  frRoadTrack *line;    /* line j of track k: line[2 j + k] (2 nline) */
};
/* The road line at offset [m] (left +) from track (FR_TRACK_LEFT/RIGHT): the track itself at
 * offset 0, and where the road was built without that line (a 2-D road: the same profile
 * across the tread). */
const frRoadTrack *fr_road_line(const frRoad *road, int track, double offset);
/* fr_road_build_host with lines beside each track at the noff offsets [m] (left +; repeats
 * and 0 dropped) as well: the roads of tires of several slices. */
frStatus fr_road_build_lines(const frRoadFeatureSpec *feat, size_t n, double half_track,
                             const double *offsets, size_t noff, double x0, double x1,
                             const frHostOps *host, frRoad **out, frError *err);
/* Build the two tracks at y = +-half_track over [x0, x1] from features (summed). */
frStatus fr_road_build(const frRoadFeatureSpec *feat, size_t n, double half_track, double x0,
                       double x1, frRoad **out, frError *err);
/* fr_road_build with the two tracks built at once where host (may be NULL) gives a thread. */
frStatus fr_road_build_host(const frRoadFeatureSpec *feat, size_t n, double half_track, double x0,
                            double x1, const frHostOps *host, frRoad **out, frError *err);
/* The road as a VTK file (ParaView): each track with its lines (road_vtk.c); at most
 * FR_ROAD_VTK_LINES lines per track. */
#define FR_ROAD_VTK_LINES 64
frStatus fr_road_vtk_write(const frRoad *road, const char *path, frError *err);
/* First segment index i with x[i+1] > x (clamped to [0, n-2]). */
size_t fr_road_segment(const frRoadTrack *t, double x);
/* Height of a track polyline at x [m] (clamped to its ends). */
double fr_track_height(const frRoadTrack *t, double x);

#endif
