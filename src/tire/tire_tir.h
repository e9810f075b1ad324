/* Tire property files in the TeimOrbit format (.tir: Magic Formula 5.2/6.x, MF-Swift): the
 * sections and keys read into SI values by the file's [UNITS], the rigid-wheel tire's
 * parameters taken from the standard MF keys, and the structural (rigid ring) parameters
 * kept for the ring model. Internal to the tire module (tire_tir.c, tire_tir_map.c). */
#ifndef FLEXRIDE_TIRE_TIR_H
#define FLEXRIDE_TIRE_TIR_H

#include <stddef.h>

#include "flexride/config.h"
#include "flexride/flexride.h"

#define FR_TIR_MAX_BYTES ((size_t)16 << 20) /* largest .tir file read */

/* The structural parameters of MF-Swift's rigid ring ([INERTIA], [STRUCTURAL], [VERTICAL]),
 * SI; has[] marks those the file gave (FR_TIR_RING_* index). */
enum {
  FR_TIR_BELT_MASS,
  FR_TIR_BELT_IXX,
  FR_TIR_BELT_IYY,
  FR_TIR_LONG_STIFF,
  FR_TIR_LAT_STIFF,
  FR_TIR_YAW_STIFF,
  FR_TIR_FREQ_LONG,
  FR_TIR_FREQ_LAT,
  FR_TIR_FREQ_YAW,
  FR_TIR_FREQ_WINDUP,
  FR_TIR_DAMP_LONG,
  FR_TIR_DAMP_LAT,
  FR_TIR_DAMP_YAW,
  FR_TIR_DAMP_WINDUP,
  FR_TIR_DAMP_RESIDUAL,
  FR_TIR_DAMP_VLOW,
  FR_TIR_RING_N
};
typedef struct frTireRing {
  double v[FR_TIR_RING_N];              /* belt mass [kg], inertias [kg m^2], stiffnesses [N/m,
                                           N m/rad], frequencies [Hz], damping ratios [-] */
  unsigned char has[FR_TIR_RING_N];     /* 1 where the file gave it */
  size_t line[FR_TIR_RING_N];           /* its line */
  size_t inertia_line, structural_line; /* the sections' lines (0: absent) */
  size_t lines;                         /* lines of the file */
  char path[1024];                      /* the .tir file ("" when none was read) */
} frTireRing;
/* The MF-Swift name of ring parameter i ("BELT_MASS", ...). */
const char *fr_tire_ring_key(int i);
/* FR_OK if every ring parameter in need (FR_TIR_RING_N flags, NULL: all) is there; else an
 * input error naming the first missing key and its section at the file. */
frStatus fr_tire_ring_check(const frTireRing *r, const unsigned char *need, frError *err);

/* A .tir file read: every numeric key with its section, SI value and line. */
typedef struct frTirEntry {
  char section[40]; /* without brackets, upper case */
  char key[40];     /* upper case */
  double value;     /* SI by [UNITS] (strings: NaN) */
  size_t line;
} frTirEntry;
typedef struct frTirFile {
  char path[1024];
  size_t n;                /* entries */
  frTirEntry *e;           /* (n) */
  size_t section_line[32]; /* where each known section starts (0: absent), fr_tir_section_index */
  size_t lines;            /* lines of the file */
} frTirFile;

/* Read a .tir file (path) or buffer (name for the messages) into t: "name:line:col: KEY:
 * expected ..., found ..." errors; unknown sections and keys listed in one warning. */
frStatus fr_tir_load(const char *path, frTirFile *t, frError *err);
frStatus fr_tir_read_buffer(const char *name, const char *buf, size_t size, frTirFile *t,
                            frError *err);
void fr_tir_free(frTirFile *t);
/* The entry of key in section (NULL if absent). */
const frTirEntry *fr_tir_get(const frTirFile *t, const char *section, const char *key);
/* The index of a known section name (-1 if unknown). */
int fr_tir_section_index(const char *section);

/* The tire mapping's "file:" key (a .tir file, relative to the mapping's file): when given,
 * the rigid-wheel parameters its MF keys define set into p (tire_tir_map.c states the
 * mapping) and its ring parameters into p's ring; *from_file 1. The mapping's own keys,
 * read after, override them. Errors at the key, the .tir's line named. */
struct frTireParams;
frStatus fr_tire_file_read(frCfg m, struct frTireParams *p, int *from_file, frError *err);

#endif
