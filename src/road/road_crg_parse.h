/* The OpenCRG reader's working state, shared by its header part (road_crg_read.c) and its
 * data part (road_crg_data.c). */
#ifndef FLEXRIDE_ROAD_CRG_PARSE_H
#define FLEXRIDE_ROAD_CRG_PARSE_H

#include "road_crg.h"

#define FR_CRG_MAX_CHANNELS 4096 /* channels of one file */

/* $ROAD_CRG keys read (others are passed over). */
enum {
  FR_CRGK_START_U,
  FR_CRGK_END_U,
  FR_CRGK_INC,
  FR_CRGK_V_RIGHT,
  FR_CRGK_V_LEFT,
  FR_CRGK_V_INC,
  FR_CRGK_START_S,
  FR_CRGK_END_S,
  FR_CRGK_START_B,
  FR_CRGK_END_B,
  FR_CRGK_START_PHI,
  FR_CRGK_N
};
enum { FR_CRGS_NONE, FR_CRGS_SKIP, FR_CRGS_ROAD, FR_CRGS_KD }; /* header sections */
/* Channel kinds: a long section (elevation), slope, banking, u, anything else (not used). */
enum { FR_CRGCH_OTHER, FR_CRGCH_Z, FR_CRGCH_SLOPE, FR_CRGCH_BANK, FR_CRGCH_U };

typedef struct frCrgKey {
  double value; /* as given */
  size_t line;  /* its line, 0 if absent */
} frCrgKey;

typedef struct frCrgChannel {
  int kind;    /* FR_CRGCH_* */
  double v;    /* a long section's v [m] (NaN until known for the numbered form) */
  long index;  /* the numbered form's section number (1-based), 0 for "at v = X" */
  size_t line; /* its D: line */
} frCrgChannel;

typedef struct frCrgParse {
  const char *path, *buf; /* file name, contents */
  size_t size;            /* bytes */
  frCrgKey key[FR_CRGK_N];
  frCrgFormat format;        /* #: (KRBI when absent, as the standard says) */
  size_t format_line;        /* its line, 0 if absent */
  size_t road_line, kd_line; /* the sections' lines, 0 if absent */
  frCrgChannel ch[FR_CRG_MAX_CHANNELS];
  size_t nch;
  size_t data_at, data_line; /* the data's first byte and line */
} frCrgParse;

const char *fr_crg_key_name(int k);
int fr_crg_number(const char *text, double *out);
/* The header up to the "$$$$" line into p. */
frStatus fr_crg_header(frCrgParse *p, frError *err);

#endif
