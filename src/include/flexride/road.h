/* The road of the plugin: per-track height profiles loaded from YAML (the features of a
 * scenario's road list) and read by x. Plain data, no ODE: a host reads road heights without
 * the vehicle or ODE's headers. */
#ifndef FLEXRIDE_ROAD_H
#define FLEXRIDE_ROAD_H

#include <stddef.h>

#include "flexride/flexride.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct frRoad frRoad; /* per-track road profiles (immutable after building) */
typedef struct frRoadFeatureSpec frRoadFeatureSpec;

#define FR_TRACK_LEFT 0
#define FR_TRACK_RIGHT 1

/* Load a road from a YAML file holding a "road:" list of features (as in a scenario file)
 * and build its two tracks at y = +-half_track [m] over [x0, x1] [m]. */
frStatus fr_road_load_file(const char *path, double half_track, double x0, double x1, frRoad **out,
                           frError *err);
/* Height of track (FR_TRACK_LEFT/RIGHT) at x [m] [m]. */
double fr_road_height(const frRoad *road, int track, double x);
/* Lateral position of a track [m]. */
double fr_road_track_y(const frRoad *road, int track);
void fr_road_free(frRoad *road);

#ifdef __cplusplus
}
#endif
#endif
