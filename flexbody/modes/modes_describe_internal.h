/* The geometry behind a mode's description, made once per modal model: each node's mass and
 * rotary inertia, its slice along x, its mirror node about y = 0 and its body region. */
#ifndef FLEXBODY_MODES_DESCRIBE_INTERNAL_H
#define FLEXBODY_MODES_DESCRIBE_INTERNAL_H

#include <stddef.h>

#include "flexbody/modes.h"

#define FB_DESC_NSLICE 16 /* slices along x of the beam-like fit */

/* The body regions a local mode is named by (a vehicle body in ISO 8855 axes: x forward, y
 * left, z up), from a node's place in the bounding box. */
typedef enum fbDescRegion {
  FB_REGION_ROOF,
  FB_REGION_FLOOR,
  FB_REGION_SILL_L,
  FB_REGION_SILL_R,
  FB_REGION_SIDE_L,
  FB_REGION_SIDE_R,
  FB_REGION_DASH,
  FB_REGION_BULKHEAD,
  FB_REGION_FRONT_L,
  FB_REGION_FRONT_R,
  FB_REGION_FRONT,
  FB_REGION_REAR_L,
  FB_REGION_REAR_R,
  FB_REGION_REAR,
  FB_REGION_COUNT
} fbDescRegion;

typedef struct fbDescGeom {
  size_t n;              /* nodes [-] */
  double *mass;          /* translational mass per node [kg] (n) */
  double *rot;           /* rotary inertia per node and axis [kg m^2] (n) */
  int *slice;            /* slice index 0..FB_DESC_NSLICE-1 (n) */
  long *mirror;          /* mirror node (same x, z, opposite y), -1 none (n) */
  unsigned char *region; /* fbDescRegion (n) */
  double lo[3], hi[3];   /* bounding box [m] */
} fbDescGeom;

/* The geometry of m with node masses mass[n] and rotary inertias rot[n] (NULL: unit masses and
 * rotary inertias of (size/50)^2); 0, or -1 out of memory. */
int fb_desc_geom_make(const fbModal *m, const double *mass, const double *rot, fbDescGeom *g);
void fb_desc_geom_free(fbDescGeom *g);
/* The other side's region of a left or right one, else the region itself. */
int fb_desc_region_mirror(int region);

/* The measures of one mode on g. */
void fb_desc_measure(const fbModal *m, const fbDescGeom *g, size_t mode, fbModeShape *s);

#endif
