/* CBUSH and PBUSH: the generalized spring element's fields read with located errors, and its
 * resolution once the coordinate systems are known: PBUSH K1..K6, the grids, the element axes
 * (from CID, or from GA->GB and the orientation vector as for CBAR) and the spring point. */
#include <math.h>
#include <string.h>
#include <strings.h>

#include "bdf_internal.h"
#include "flexbody/fb_math.h"

#define FB_TRY(x)                                                                                  \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

/* Coincident grids: NASTRAN's limit on the GA-GB distance under which CID must be given. */
#define FB_BUSH_ZERO_LENGTH 1e-4

static fbStatus fb_bush_blank_from(const fbBdfCard *c, size_t from, fbError *err) {
  for (size_t i = from; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  return FB_OK;
}

/* CBUSH EID PID GA GB GO/X1 X2 X3 CID / S OCID S1 S2 S3. */
fbStatus fb_bdf_card_cbush(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->bushes, &p->cap_bush, d->nbush, sizeof *d->bushes, err))
    return err->status;
  fbBdfBush *b = &d->bushes[d->nbush];
  memset(b, 0, sizeof *b);
  FB_TRY(fb_bdf_int(c, 1, "EID", 0, 0, &b->id, err));
  if (b->id <= 0) return fb_bdf_field_error(c, 1, "EID", "a positive integer", err);
  FB_TRY(fb_bdf_int(c, 2, "PID", 1, b->id, &b->pid, err));
  b->at_pid[0] = c->nf > 2 ? c->line[2] : c->line0, b->at_pid[1] = c->nf > 2 ? c->col[2] : 1;
  FB_TRY(fb_bdf_int(c, 3, "GA", 0, 0, &b->ga, err));
  FB_TRY(fb_bdf_int(c, 4, "GB", 1, 0, &b->gb, err));
  if (b->gb == b->ga) return fb_bdf_field_error(c, 4, "GB", "a grid other than GA or blank", err);
  if (fb_bdf_is_int(c, 5) && fb_bdf_blank(c, 6) && fb_bdf_blank(c, 7)) {
    FB_TRY(fb_bdf_int(c, 5, "G0", 0, 0, &b->g0, err));
    if (b->g0 <= 0 || b->g0 == b->ga || b->g0 == b->gb)
      return fb_bdf_field_error(c, 5, "G0", "a grid other than GA and GB", err);
  } else if (!fb_bdf_blank(c, 5) || !fb_bdf_blank(c, 6) || !fb_bdf_blank(c, 7)) {
    b->has_v = 1;
    for (int k = 0; k < 3; k++)
      FB_TRY(fb_bdf_real(c, 5 + (size_t)k, "X", 1, 0.0, &b->v[k], err));
  }
  FB_TRY(fb_bdf_int(c, 8, "CID", 1, -1, &b->cid, err));
  if (b->cid < -1) return fb_bdf_field_error(c, 8, "CID", "a system id >= 0 or blank", err);
  FB_TRY(fb_bdf_real(c, 9, "S", 1, 0.5, &b->s, err));
  if (!(b->s >= 0 && b->s <= 1)) return fb_bdf_field_error(c, 9, "S", "a location in [0, 1]", err);
  int ocid;
  FB_TRY(fb_bdf_int(c, 10, "OCID", 1, -1, &ocid, err));
  if (ocid != -1)
    return fb_bdf_field_error(c, 10, "OCID", "-1 or blank (offsets S1-S3 unsupported)", err);
  for (size_t i = 11; i < 14; i++)
    if (!fb_bdf_blank(c, i))
      return fb_bdf_field_error(c, i, "S1-S3", "blank (offsets unsupported)", err);
  FB_TRY(fb_bush_blank_from(c, 14, err));
  b->loc = (fbBdfLoc){c->file, c->line0};
  b->col = c->col[0];
  d->nbush++;
  return FB_OK;
}

/* One PBUSH line j: a flag (K, B, GE, RCV) in field 3 and its values in fields 4-9. */
static fbStatus fb_pbush_line(const fbBdfCard *c, size_t j, fbBdfPbush *e, fbError *err) {
  size_t f = 2 + 8 * j;
  if (j > 0 && !fb_bdf_blank(c, f - 1)) return fb_bdf_field_error(c, f - 1, "unused", "blank", err);
  int empty = 1;
  for (size_t i = f; i < f + 7; i++)
    empty &= fb_bdf_blank(c, i);
  if (empty) return FB_OK;
  const char *flag = fb_bdf_blank(c, f) ? "" : c->f[f];
  double *dst = !strcasecmp(flag, "K") ? e->k : !strcasecmp(flag, "B") ? e->b : NULL;
  if (!strcasecmp(flag, "GE")) dst = e->ge;
  if (!dst && strcasecmp(flag, "RCV"))
    return fb_bdf_field_error(c, f, "flag", "K, B, GE or RCV (M and others unsupported)", err);
  static const char *const name[] = {"K1-K6", "B1-B6", "GE1-GE6", "SA-ET"};
  int w = dst == e->k ? 0 : dst == e->b ? 1 : dst == e->ge ? 2 : 3;
  for (size_t i = 0; i < 6; i++) {
    double v;
    FB_TRY(fb_bdf_real(c, f + 1 + i, name[w], 1, 0.0, &v, err));
    if (w < 2 && !(v >= 0 && v < 1e300))
      return fb_bdf_field_error(c, f + 1 + i, name[w], "a finite value >= 0", err);
    if (dst) dst[i] = v;
  }
  if (w == 2 && fb_bdf_blank(c, f + 2)) /* GE1 alone applies to all six */
    for (int i = 1; i < 6; i++)
      e->ge[i] = e->ge[0];
  return FB_OK;
}

/* PBUSH PID "K" K1..K6 / "B" B1..B6 / "GE" GE1..GE6 / "RCV" SA ST EA ET. */
fbStatus fb_bdf_card_pbush(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfDeck *d = p->deck;
  if (!fb_bdf_grow((void **)&d->pbushes, &p->cap_pbush, d->npbush, sizeof *d->pbushes, err))
    return err->status;
  fbBdfPbush *e = &d->pbushes[d->npbush];
  memset(e, 0, sizeof *e);
  FB_TRY(fb_bdf_int(c, 1, "PID", 0, 0, &e->id, err));
  if (e->id <= 0) return fb_bdf_field_error(c, 1, "PID", "a positive integer", err);
  for (size_t j = 0; 8 * j + 2 < c->nf; j++)
    FB_TRY(fb_pbush_line(c, j, e, err));
  for (size_t i = 0; i < d->npbush; i++)
    if (d->pbushes[i].id == e->id)
      return fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: PBUSH %d defined twice (also %s:%d)",
                          c->file, c->line0, c->col[0], e->id, d->pbushes[i].loc.file,
                          d->pbushes[i].loc.line);
  e->loc = (fbBdfLoc){c->file, c->line0};
  d->npbush++;
  return FB_OK;
}

static const fbBdfGrid *fb_bush_grid(const fbBdfDeck *d, const fbBdfBush *b, int id,
                                     const char *what, fbError *err) {
  long g = fb_bdf_grid_index(d, id);
  if (g < 0)
    fb_error_set(err, FB_ERR_INPUT, "%s:%d:%d: CBUSH %d %s: grid %d is not defined", b->loc.file,
                 b->loc.line, b->col, b->id, what, id);
  return g < 0 ? NULL : &d->grids[g];
}

/* Element axes without CID: x along GA->GB, y in the plane of x and v, z = x cross y. */
static fbStatus fb_bush_axes_v(const fbBdfDeck *d, fbBdfBush *b, const double *xa, const double *dx,
                               double len, fbError *err) {
  double v[3];
  memcpy(v, b->v, sizeof v);
  if (b->g0) {
    const fbBdfGrid *g0 = fb_bush_grid(d, b, b->g0, "G0", err);
    if (!g0) return err->status;
    for (int k = 0; k < 3; k++)
      v[k] = g0->x[k] - xa[k];
  } else if (!b->has_v) {
    return fb_error_set(
        err, FB_ERR_INPUT,
        "%s:%d:%d: CBUSH %d: expected an orientation (X1-X3, G0 or CID), found none", b->loc.file,
        b->loc.line, b->col, b->id);
  }
  double *x = b->axes[0], *y = b->axes[1], *z = b->axes[2];
  for (int k = 0; k < 3; k++)
    x[k] = dx[k] / len;
  double vx = fb_dot3(v, x);
  for (int k = 0; k < 3; k++)
    y[k] = v[k] - vx * x[k];
  double ny = sqrt(fb_dot3(y, y));
  if (!(ny > 1e-8 * sqrt(fb_dot3(v, v))) || !(ny > 0))
    return fb_error_set(
        err, FB_ERR_INPUT,
        "%s:%d:%d: CBUSH %d: expected an orientation vector not parallel to GA->GB, "
        "found one along it",
        b->loc.file, b->loc.line, b->col, b->id);
  for (int k = 0; k < 3; k++)
    y[k] /= ny;
  z[0] = x[1] * y[2] - x[2] * y[1];
  z[1] = x[2] * y[0] - x[0] * y[2];
  z[2] = x[0] * y[1] - x[1] * y[0];
  return FB_OK;
}

/* Resolve one CBUSH: grids, property, axes (CID: the system's directions at GA), the point. */
static fbStatus fb_bush_resolve(fbBdfDeck *d, fbBdfBush *b, fbError *err) {
  const fbBdfGrid *ga = fb_bush_grid(d, b, b->ga, "GA", err), *gb = NULL;
  if (!ga) return err->status;
  if (b->gb && !(gb = fb_bush_grid(d, b, b->gb, "GB", err))) return err->status;
  size_t j = 0;
  while (j < d->npbush && d->pbushes[j].id != b->pid)
    j++;
  if (j == d->npbush)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: CBUSH %d field 3 (PID): expected a PBUSH, "
                        "found PBUSH %d not defined",
                        b->loc.file, b->at_pid[0], b->at_pid[1], b->id, b->pid);
  memcpy(b->k, d->pbushes[j].k, sizeof b->k);
  double dx[3] = {0, 0, 0};
  for (int k = 0; gb && k < 3; k++)
    dx[k] = gb->x[k] - ga->x[k];
  double len = sqrt(fb_dot3(dx, dx));
  for (int k = 0; k < 3; k++)
    b->at[k] = ga->x[k] + b->s * dx[k];
  if (b->has_v) { /* X1-X3 in GA's CD frame */
    double w[3];
    for (int k = 0; k < 3; k++)
      w[k] =
          b->v[0] * ga->cd_axes[0][k] + b->v[1] * ga->cd_axes[1][k] + b->v[2] * ga->cd_axes[2][k];
    memcpy(b->v, w, sizeof w);
  }
  if (b->cid == 0) {
    memset(b->axes, 0, sizeof b->axes);
    for (int k = 0; k < 3; k++)
      b->axes[k][k] = 1.0;
    return FB_OK;
  }
  if (b->cid > 0) {
    long ci = fb_bdf_coord_index(d, b->cid);
    if (ci < 0)
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d:%d: CBUSH %d field 9 (CID): expected a defined "
                          "coordinate system, found %d",
                          b->loc.file, b->loc.line, b->col, b->id, b->cid);
    fb_bdf_coord_axes_at(&d->coords[ci], ga->x, b->axes);
    return FB_OK;
  }
  if (!gb || len < FB_BUSH_ZERO_LENGTH)
    return fb_error_set(err, FB_ERR_INPUT,
                        "%s:%d:%d: CBUSH %d field 9 (CID): expected a coordinate system for a "
                        "%s CBUSH, found blank",
                        b->loc.file, b->loc.line, b->col, b->id, gb ? "zero-length" : "grounded");
  return fb_bush_axes_v(d, b, ga->x, dx, len, err);
}

fbStatus fb_bdf_bush_finish(fbBdfDeck *d, fbError *err) {
  for (size_t i = 0; i < d->nbush; i++)
    FB_TRY(fb_bush_resolve(d, &d->bushes[i], err));
  return FB_OK;
}
