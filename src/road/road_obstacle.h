/* A 3-D obstacle on the road (road feature "obstacle"): a convex solid, box, horizontal
 * cylinder or the hull of points, whose height on a road line is the top of the solid along
 * the vertical through (x, y): in closed form (road_obstacle_shape.c) or from libccd's MPR
 * queries of a vertical probe against the solid's support function (road_obstacle_ccd.c).
 * Private to the obstacle files. */
#ifndef FLEXRIDE_ROAD_OBSTACLE_H
#define FLEXRIDE_ROAD_OBSTACLE_H

#include <stddef.h>

#define FR_HULL_POINTS_MAX 32 /* points of a hull */
#define FR_OBSTACLE_EDGE 1e-4 /* ramp across a vertical wall of a solid [m] */

typedef enum { FR_OBSTACLE_BOX, FR_OBSTACLE_CYLINDER, FR_OBSTACLE_HULL } frObstacleShape;
typedef enum { FR_OBSTACLE_EXACT, FR_OBSTACLE_CCD } frObstacleMethod;

typedef struct frRoadObstacle {
  int shape;                    /* frObstacleShape */
  int method;                   /* frObstacleMethod: how the height is found */
  double x, y;                  /* box, cylinder: centre on the road plane [m] */
  double yaw;                   /* box: its length's angle to x; cylinder: its axis's to y [rad] */
  double c, s;                  /* cos, sin of yaw [-] */
  double length, width, height; /* box: along its length and width, height [m]; cylinder:
                                   length along the axis [m] */
  double radius, z;             /* cylinder: radius, axis height above the road [m] */
  size_t np;                    /* hull: points */
  double p[FR_HULL_POINTS_MAX][3]; /* hull: its points [m] (np) */
  size_t nplane;                   /* hull: planes of its upper faces */
  double (*plane)[3];              /* hull: z = a x + b y + c of each, [a, b, c] (nplane) */
  double centre[3];                /* a point inside the solid [m] */
  double zmin, zmax;               /* the solid's range of z [m] */
} frRoadObstacle;

/* The top of the solid along the vertical through (x, y) [m]: *hit 1 and the top, or *hit 0
 * (and 0) where the vertical misses it. Closed form; libccd's probe. */
double fr_obstacle_top_exact(const frRoadObstacle *o, double x, double y, int *hit);
double fr_obstacle_top_ccd(const frRoadObstacle *o, double x, double y, int *hit);
/* The hull's upper faces as planes (o->plane, allocated) and its centre and z range; 0 when
 * out of memory, -1 when the points span no volume. */
int fr_obstacle_hull_prepare(frRoadObstacle *o);
/* The interval [*lo, *hi] of x where the line y lies over the solid's footprint: 1, or 0 if
 * it misses it. */
int fr_obstacle_span(const frRoadObstacle *o, double y, double *lo, double *hi);

#endif
