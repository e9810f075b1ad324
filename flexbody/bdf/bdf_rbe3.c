/* The RBE3 card (interpolation element): EID, REFGRID, REFC, then groups of a weight WTi, its
 * components Ci and its grids Gi,j. The UM fields (user-chosen dependent DOFs) are refused. */
#include <stdlib.h>
#include <string.h>

#include "bdf_internal.h"

#define FB_TRY3(x)                                                                                 \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

/* The weight groups from field 5 on: a real starts a group, integers after its Ci are grids. */
static fbStatus fb_rbe3_groups(const fbBdfCard *c, fbBdfRbe3 *r, fbError *err) {
  double wt = 0;
  int comp = 0, ngrid_in_group = 0;
  size_t wt_at = 0;
  for (size_t i = 5; i < c->nf; i++) {
    if (fb_bdf_blank(c, i)) continue;
    if (!strcmp(c->f[i], "UM") || !strcmp(c->f[i], "ALPHA"))
      return fb_bdf_field_error(c, i, "UM", "WTi, Ci and grids (UM and ALPHA are not supported)",
                                err);
    if (comp && fb_bdf_is_int(c, i)) { /* a grid of the open group */
      FB_TRY3(fb_bdf_int(c, i, "G", 0, 0, &r->grid[r->nind], err));
      if (r->grid[r->nind] <= 0) return fb_bdf_field_error(c, i, "G", "a grid id > 0", err);
      if (r->grid[r->nind] == r->refgrid)
        return fb_bdf_field_error(c, i, "G", "an independent grid other than REFGRID", err);
      r->at_grid[r->nind] = fb_bdf_at(c, i);
      r->comp[r->nind] = comp, r->wt[r->nind] = wt, r->nind++, ngrid_in_group++;
      continue;
    }
    if (comp && !ngrid_in_group)
      return fb_bdf_field_error(c, i, "G", "an independent grid after Ci", err);
    if (!fb_bdf_parse_real(c->f[i], &wt) || !(wt > 0) || wt != wt || wt > 1e300)
      return fb_bdf_field_error(c, i, "WT", "a weight > 0", err);
    wt_at = ++i;
    FB_TRY3(fb_bdf_dofs(c, i, "C", 0, &comp, err));
    ngrid_in_group = 0;
  }
  if (comp && !ngrid_in_group)
    return fb_bdf_field_error(c, wt_at + 1, "G", "an independent grid after Ci", err);
  if (r->nind == 0)
    return fb_bdf_field_error(c, 5, "WT1", "a weight, components and independent grids", err);
  return FB_OK;
}

fbStatus fb_bdf_card_rbe3(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->rbe3s, &p->cap_rbe3, d->nrbe3, sizeof *d->rbe3s, err))
    return err->status;
  fbBdfRbe3 *r = &d->rbe3s[d->nrbe3];
  memset(r, 0, sizeof *r);
  r->grid = calloc(c->nf + 1, sizeof *r->grid);
  r->comp = calloc(c->nf + 1, sizeof *r->comp);
  r->wt = calloc(c->nf + 1, sizeof *r->wt);
  r->at_grid = calloc(c->nf + 1, sizeof *r->at_grid);
  d->nrbe3++; /* owned by the deck from here, so it is freed on error */
  if (!r->grid || !r->comp || !r->wt || !r->at_grid)
    return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  r->loc.file = c->file, r->loc.line = c->line0;
  FB_TRY3(fb_bdf_int(c, 1, "EID", 0, 0, &r->id, err));
  FB_TRY3(fb_bdf_int(c, 3, "REFGRID", 0, 0, &r->refgrid, err));
  r->at_ref = fb_bdf_at(c, 3);
  FB_TRY3(fb_bdf_dofs(c, 4, "REFC", 0, &r->refc, err));
  FB_TRY3(fb_rbe3_groups(c, r, err));
  return FB_OK;
}

fbStatus fb_bdf_rbe3_finish(const fbBdfDeck *d, fbError *err) {
  for (size_t i = 0; i < d->nrbe3; i++) {
    const fbBdfRbe3 *r = &d->rbe3s[i];
    for (int k = -1; k < r->nind; k++) {
      int g = k < 0 ? r->refgrid : r->grid[k];
      if (fb_bdf_grid_index(d, g) < 0)
        return fb_bdf_undefined(r->loc.file, k < 0 ? r->at_ref : r->at_grid[k], "RBE3", r->id,
                                k < 0 ? "REFGRID" : "G", "GRID", g, err);
    }
  }
  return FB_OK;
}
