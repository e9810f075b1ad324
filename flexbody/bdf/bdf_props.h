/* Beam section cards (PBAR, PBEAM, PBARL, PBEAML) and the cross-section library that turns
 * PBARL/PBEAML dimensions into section properties. Internal to flexbody. */
#ifndef FLEXBODY_BDF_PROPS_H
#define FLEXBODY_BDF_PROPS_H

#include "bdf_internal.h"

/* Section properties of a PBARL/PBEAML type from its dimensions (see the README for each
 * type's DIMs). Returns 0 and sets *why if the type or dimensions are not valid. */
typedef struct fbSection {
  double A, I1, I2, I12, J; /* area, moments (plane 1 about z, plane 2 about y), product, torsion */
  double K1, K2;            /* shear area factors [-] */
} fbSection;
int fb_section_props(const char *type, const double *dim, int ndim, fbSection *s, const char **why);
/* Number of DIMs of a section type, 0 if unknown. */
int fb_section_ndim(const char *type);

fbStatus fb_card_pbar(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_card_pbeam(fbBdfParse *p, const fbBdfCard *c, fbError *err);
fbStatus fb_card_pbarl(fbBdfParse *p, const fbBdfCard *c, fbError *err);
/* Check property and material references after all cards are read. */
fbStatus fb_bdf_props_finish(fbBdfDeck *d, fbError *err);

#endif
