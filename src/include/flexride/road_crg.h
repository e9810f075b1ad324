/* OpenCRG output of a road: the two tracks of a built road written as an ASAM OpenCRG file
 * (flexride road export). The reader is the road feature type "crg". */
#ifndef FLEXRIDE_ROAD_CRG_PUBLIC_H
#define FLEXRIDE_ROAD_CRG_PUBLIC_H

#include "flexride/flexride.h"
#include "flexride/road.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The OpenCRG data formats: text with real (10 characters) or double (20 characters) numbers,
 * big-endian binary with 4- or 8-byte numbers. */
typedef enum frCrgFormat { FR_CRG_LRFI, FR_CRG_LDFI, FR_CRG_KRBI, FR_CRG_KDBI } frCrgFormat;

/* The format named (LRFI, LDFI, KRBI, KDBI; any case): 0, or -1 if none. */
int fr_crg_format_parse(const char *name, frCrgFormat *out);
const char *fr_crg_format_name(frCrgFormat f);

/* Write road's two tracks over [x0, x1] [m] sampled every increment [m] as a CRG file: four
 * long sections, each track's profile held over +-margin [m] around its line (v = y -+ margin)
 * and linear between the tracks; the first cross section (u = 0) at the first whole multiple
 * of the increment from x0, into *x_start (may be NULL): read back with {type: crg, x0: it}. */
frStatus fr_road_export_crg(const frRoad *road, double x0, double x1, double increment,
                            double margin, frCrgFormat fmt, const char *path, double *x_start,
                            frError *err);
/* The x range [m] over which road's tracks are defined (both tracks). */
void fr_road_range(const frRoad *road, double *x0, double *x1);

#ifdef __cplusplus
}
#endif
#endif
