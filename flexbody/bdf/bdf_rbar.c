/* The RBAR card (rigid bar): EID GA GB CNA CNB CMA CMB ALPHA / TREF. The six independent
 * components CNA + CNB must determine the bar's rigid motion; CMA and CMB, when both blank,
 * are the rest (MSC QRG, RBAR). Read as the RBE2 it equals when one end holds all six
 * independent components: GN that end, CM the other end's dependent components. */
#include <stdlib.h>
#include <string.h>

#include "bdf_internal.h"

#define FB_TRYR(x)                                                                                 \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

/* Digits 123456 of a DOF list as a bit mask (bit d for digit d), and back. */
static int fb_rbar_mask(int dofs) {
  int m = 0;
  for (; dofs > 0; dofs /= 10)
    m |= 1 << (dofs % 10);
  return m;
}

static int fb_rbar_digits(int mask) {
  int v = 0;
  for (int d = 1; d <= 6; d++)
    if (mask & (1 << d)) v = 10 * v + d;
  return v;
}

static int fb_rbar_count(int mask) {
  int n = 0;
  for (int d = 1; d <= 6; d++)
    n += !!(mask & (1 << d));
  return n;
}

#define FB_RBAR_ALL 0x7e /* digits 1-6 */

/* The component fields: four masks, CMA/CMB defaulted, the split checked. */
static fbStatus fb_rbar_split(const fbBdfCard *c, int m[4], fbError *err) {
  static const char *const what[4] = {"CNA", "CNB", "CMA", "CMB"};
  int v[4];
  for (int k = 0; k < 4; k++) {
    FB_TRYR(fb_bdf_dofs(c, 4 + (size_t)k, what[k], 1, &v[k], err));
    m[k] = fb_rbar_mask(v[k]);
  }
  if (fb_rbar_count(m[0]) + fb_rbar_count(m[1]) != 6)
    return fb_bdf_field_error(c, m[0] ? 4 : 5, m[0] ? "CNA" : "CNB",
                              "six independent components in CNA and CNB together", err);
  for (int k = 2; k < 4; k++)
    if (m[k] & m[k - 2])
      return fb_bdf_field_error(c, 4 + (size_t)k, what[k],
                                k == 2 ? "components not in CNA" : "components not in CNB", err);
  if (!m[2] && !m[3]) /* QRG: both blank, every component not independent is dependent */
    m[2] = FB_RBAR_ALL & ~m[0], m[3] = FB_RBAR_ALL & ~m[1];
  /* one end holding all six: an RBE2 from it; a split between the ends is refused */
  if (!((m[0] == FB_RBAR_ALL && !m[1]) || (m[1] == FB_RBAR_ALL && !m[0])))
    return fb_bdf_field_error(c, 4, "CNA",
                              "123456 with CNB blank, or blank with CNB 123456 (independent "
                              "components split between GA and GB are not supported)",
                              err);
  if (!m[2] && !m[3])
    return fb_bdf_field_error(c, m[0] ? 7 : 6, m[0] ? "CMB" : "CMA", "dependent components", err);
  return FB_OK;
}

fbStatus fb_bdf_card_rbar(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  int id, ga, gb, m[4];
  double alpha, tref;
  FB_TRYR(fb_bdf_int(c, 1, "EID", 0, 0, &id, err));
  if (id <= 0) return fb_bdf_field_error(c, 1, "EID", "a positive integer", err);
  FB_TRYR(fb_bdf_int(c, 2, "GA", 0, 0, &ga, err));
  if (ga <= 0) return fb_bdf_field_error(c, 2, "GA", "a grid id > 0", err);
  FB_TRYR(fb_bdf_int(c, 3, "GB", 0, 0, &gb, err));
  if (gb <= 0 || gb == ga)
    return fb_bdf_field_error(c, 3, "GB", "a grid id > 0 other than GA", err);
  FB_TRYR(fb_rbar_split(c, m, err));
  FB_TRYR(fb_bdf_real(c, 8, "ALPHA", 1, 0.0, &alpha, err));
  FB_TRYR(fb_bdf_real(c, 9, "TREF", 1, 0.0, &tref, err));
  for (size_t i = 10; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  if (!fb_bdf_grow((void **)&d->rbe2s, &p->cap_rbe2, d->nrbe2, sizeof *d->rbe2s, err))
    return err->status;
  fbBdfRbe2 *r = &d->rbe2s[d->nrbe2];
  memset(r, 0, sizeof *r);
  r->dep = calloc(1, sizeof *r->dep);
  r->at_dep = calloc(1, sizeof *r->at_dep);
  d->nrbe2++; /* owned by the deck from here */
  if (!r->dep || !r->at_dep) return fb_error_set(err, FB_ERR_NOMEM, "out of memory");
  int from_a = m[0] == FB_RBAR_ALL;
  r->id = id, r->is_rbar = from_a ? 1 : 2, r->alpha = alpha;
  r->gn = from_a ? ga : gb;
  r->dep[0] = from_a ? gb : ga, r->ndep = 1;
  r->at_gn = fb_bdf_at(c, from_a ? 2 : 3), r->at_dep[0] = fb_bdf_at(c, from_a ? 3 : 2);
  r->cm = fb_rbar_digits(from_a ? m[3] : m[2]);
  r->loc.file = c->file, r->loc.line = c->line0;
  return FB_OK;
}
