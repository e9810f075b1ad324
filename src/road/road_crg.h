/* OpenCRG road surfaces (ASAM OpenCRG 1.2): the regular u/v grid of elevations read from a
 * .crg file (text LRFI/LDFI or binary KRBI/KDBI data), evaluated by bilinear interpolation,
 * and written back. Internal to the road module (road_crg_read.c, road_crg_write.c). */
#ifndef FLEXRIDE_ROAD_CRG_H
#define FLEXRIDE_ROAD_CRG_H

#include <stddef.h>

#include "flexride/flexride.h"
#include "flexride/road_crg.h"

#define FR_CRG_MAX_BYTES ((size_t)256 << 20) /* largest .crg file read */
#define FR_CRG_MAX_Z 1000.0                  /* largest elevation [m] */
#define FR_CRG_MAX_UV 1e7                    /* largest |u|, |v| [m] */

/* A CRG grid: nu cross sections at u0 + i du, nv long sections at v[j] (ascending, positive
 * left). z holds the elevation with the reference line's slope and banking added; cells the
 * file gave as NaN are filled from the nearest valid cell of their cross section and marked
 * in nan. */
typedef struct frCrgGrid {
  size_t nu, nv;      /* cross sections (rows), long sections (columns) */
  double u0, du;      /* first u, u increment [m] */
  double *v;          /* long section positions [m] (nv) */
  double *z;          /* elevations [m] (nu nv, row i at z + i nv) */
  unsigned char *nan; /* 1 where the file's cell was NaN (nu nv) */
  size_t *row_at;     /* per row: its first line (text) or byte offset (binary) (nu) */
  int binary;         /* 1: row_at holds byte offsets */
  frCrgFormat format; /* the data format read */
} frCrgGrid;

/* Read path into g; errors "path:line: KEY: expected ..., found ..." (text) or "path: byte N:
 * ...": the file's line or byte named. g is zeroed first and freed on failure. */
frStatus fr_crg_read(const char *path, frCrgGrid *g, frError *err);
/* Read a CRG file already in memory (name for the messages). */
frStatus fr_crg_read_buffer(const char *name, const char *buf, size_t size, frCrgGrid *g,
                            frError *err);
void fr_crg_free(frCrgGrid *g);
/* Elevation at (u, v) [m]: bilinear in the cell around (u, v), u and v clamped to the grid
 * (the edge values kept outside, the OpenCRG default border mode). */
double fr_crg_eval(const frCrgGrid *g, double u, double v);
/* The long sections j, j + 1 around v (clamped) and the weight of j + 1 in [0, 1]. */
size_t fr_crg_column(const frCrgGrid *g, double v, double *w);
/* Write g (NaN-free) as a CRG file in format fmt, comment lines in the $CT block (may be
 * NULL); to a temporary file renamed to path, so a failure leaves nothing. */
frStatus fr_crg_write(const char *path, const frCrgGrid *g, frCrgFormat fmt, const char *comment,
                      frError *err);

#endif
