/* Beam section cards: PBAR and PBEAM (constant section) read as given, PBARL and PBEAML
 * (ROD, TUBE, BAR, BOX, I, CHAN, T, L) turned into A, I1, I2, I12, J and shear factors. The
 * element axis is taken through the section centroid. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "bdf_props.h"
#include "flexbody/fb_math.h"

#define FB_TRY(x)                                                                                  \
  do {                                                                                             \
    fbStatus st_ = (x);                                                                            \
    if (st_ != FB_OK) return st_;                                                                  \
  } while (0)

static const struct {
  const char *type;
  int ndim;
} fb_sections[] = {{"ROD", 1}, {"TUBE", 2}, {"BAR", 2}, {"BOX", 4},
                   {"I", 6},   {"CHAN", 4}, {"T", 4},   {"L", 4}};

int fb_section_ndim(const char *type) {
  for (size_t i = 0; i < sizeof fb_sections / sizeof fb_sections[0]; i++)
    if (!strcasecmp(type, fb_sections[i].type)) return fb_sections[i].ndim;
  return 0;
}

/* A section made of rectangles: centre (y, z), height along y, width along z. */
typedef struct fbRect {
  double y, z, h, b;
} fbRect;

static void fb_rects(const fbRect *r, int n, fbSection *s) {
  double A = 0, ya = 0, za = 0;
  for (int i = 0; i < n; i++) {
    double a = r[i].h * r[i].b;
    A += a;
    ya += a * r[i].y;
    za += a * r[i].z;
  }
  double yc = ya / A, zc = za / A;
  s->A = A;
  s->I1 = s->I2 = s->I12 = 0;
  for (int i = 0; i < n; i++) {
    double a = r[i].h * r[i].b, dy = r[i].y - yc, dz = r[i].z - zc;
    s->I1 += r[i].b * r[i].h * r[i].h * r[i].h / 12.0 + a * dy * dy;
    s->I2 += r[i].h * r[i].b * r[i].b * r[i].b / 12.0 + a * dz * dz;
    s->I12 += a * dy * dz;
  }
}

/* Saint-Venant torsion constant of a solid rectangle (Roark, a >= b full sides). */
static double fb_rect_J(double h, double b) {
  double a = h > b ? h : b, c = h > b ? b : h, r = c / a;
  return a * c * c * c * (1.0 / 3.0 - 0.21 * r * (1.0 - r * r * r * r / 12.0));
}

/* BOX: DIM1 width (z), DIM2 height (y), DIM3 top/bottom wall, DIM4 side wall thickness. */
static int fb_box(const double *d, fbSection *s, const char **why) {
  double b = d[0], h = d[1], t1 = d[2], t2 = d[3];
  if (2 * t1 >= h || 2 * t2 >= b) return *why = "BOX walls thicker than the box", 0;
  fbRect r[4] = {{h / 2 - t1 / 2, 0, t1, b},
                 {-(h / 2 - t1 / 2), 0, t1, b},
                 {0, b / 2 - t2 / 2, h - 2 * t1, t2},
                 {0, -(b / 2 - t2 / 2), h - 2 * t1, t2}};
  fb_rects(r, 4, s);
  double Am = (b - t2) * (h - t1), ds = 2 * (b - t2) / t1 + 2 * (h - t1) / t2;
  s->J = 4 * Am * Am / ds; /* Bredt */
  s->K1 = 2 * t2 * (h - 2 * t1) / s->A;
  s->K2 = 2 * t1 * b / s->A;
  return 1;
}

/* I: DIM1 height, DIM2/DIM3 bottom/top flange width, DIM4 web, DIM5/DIM6 flange thickness. */
static int fb_ibeam(const double *d, fbSection *s, const char **why) {
  double h = d[0], bb = d[1], bt = d[2], tw = d[3], tb = d[4], tt = d[5], hw = h - tb - tt;
  if (hw <= 0) return *why = "I flanges thicker than the height", 0;
  if (tw > bb || tw > bt) return *why = "I web thicker than a flange is wide", 0;
  fbRect r[3] = {
      {-h / 2 + tb / 2, 0, tb, bb}, {h / 2 - tt / 2, 0, tt, bt}, {(tb - tt) / 2, 0, hw, tw}};
  fb_rects(r, 3, s);
  s->J = (bb * tb * tb * tb + bt * tt * tt * tt + hw * tw * tw * tw) / 3.0;
  s->K1 = hw * tw / s->A;
  s->K2 = (bb * tb + bt * tt) / s->A;
  return 1;
}

/* Open sections of two legs or a web and flanges: CHAN (DIM1 width, DIM2 height, DIM3 web,
 * DIM4 flange thickness), T (DIM1 flange width, DIM2 height, DIM3 flange, DIM4 web
 * thickness), L (DIM1 width, DIM2 height, DIM3 horizontal, DIM4 vertical leg thickness). */
static int fb_open_section(const char *type, const double *d, fbSection *s, const char **why) {
  double b = d[0], h = d[1], t1 = d[2], t2 = d[3];
  fbRect r[3];
  double web, flange; /* wall areas parallel to y and to z */
  if (!strcasecmp(type, "CHAN")) {
    if (t1 >= b || 2 * t2 >= h) return *why = "CHAN walls thicker than the section", 0;
    r[0] = (fbRect){0, -b / 2 + t1 / 2, h, t1};
    r[1] = (fbRect){h / 2 - t2 / 2, t1 / 2, t2, b - t1};
    r[2] = (fbRect){-(h / 2 - t2 / 2), t1 / 2, t2, b - t1};
    fb_rects(r, 3, s);
    s->J = (h * t1 * t1 * t1 + 2 * (b - t1) * t2 * t2 * t2) / 3.0;
    web = h * t1, flange = 2 * (b - t1) * t2;
  } else if (!strcasecmp(type, "T")) {
    if (t1 >= h || t2 >= b) return *why = "T walls thicker than the section", 0;
    r[0] = (fbRect){h / 2 - t1 / 2, 0, t1, b};
    r[1] = (fbRect){-t1 / 2, 0, h - t1, t2};
    fb_rects(r, 2, s);
    s->J = (b * t1 * t1 * t1 + (h - t1) * t2 * t2 * t2) / 3.0;
    web = (h - t1) * t2, flange = b * t1;
  } else if (!strcasecmp(type, "L")) {
    if (t1 >= h || t2 >= b) return *why = "L legs thicker than the section", 0;
    r[0] = (fbRect){-h / 2 + t1 / 2, 0, t1, b};
    r[1] = (fbRect){t1 / 2, -b / 2 + t2 / 2, h - t1, t2};
    fb_rects(r, 2, s);
    s->J = (b * t1 * t1 * t1 + (h - t1) * t2 * t2 * t2) / 3.0;
    web = (h - t1) * t2, flange = b * t1;
  } else {
    return *why = "unknown section type", 0;
  }
  s->K1 = web / s->A;
  s->K2 = flange / s->A;
  return 1;
}

static int fb_thin_walled(const char *type, const double *d, fbSection *s, const char **why) {
  if (!strcasecmp(type, "BOX")) return fb_box(d, s, why);
  if (!strcasecmp(type, "I")) return fb_ibeam(d, s, why);
  return fb_open_section(type, d, s, why);
}

int fb_section_props(const char *type, const double *d, int ndim, fbSection *s, const char **why) {
  memset(s, 0, sizeof *s);
  if (fb_section_ndim(type) == 0) return *why = "unknown section type", 0;
  if (ndim != fb_section_ndim(type)) return *why = "wrong number of dimensions", 0;
  for (int i = 0; i < ndim; i++)
    if (!(d[i] > 0) && !(i == 1 && !strcasecmp(type, "TUBE") && d[i] == 0))
      return *why = "dimensions must be > 0", 0;
  if (!strcasecmp(type, "ROD") || !strcasecmp(type, "TUBE")) {
    double ro = d[0], ri = ndim > 1 ? d[1] : 0.0;
    if (ri >= ro) return *why = "TUBE inner radius >= outer radius", 0;
    s->A = FB_PI * (ro * ro - ri * ri);
    s->I1 = s->I2 = FB_PI * (ro * ro * ro * ro - ri * ri * ri * ri) / 4.0;
    s->J = 2.0 * s->I1;
    s->K1 = s->K2 = ri > 0 ? 0.5 : 0.9; /* NASTRAN's PBARL ROD echo: K1 = K2 = 0.9 */
    return 1;
  }
  if (!strcasecmp(type, "BAR")) { /* DIM1 width along z, DIM2 height along y */
    fbRect r = {0, 0, d[1], d[0]};
    fb_rects(&r, 1, s);
    s->J = fb_rect_J(d[1], d[0]);
    s->K1 = s->K2 = 5.0 / 6.0;
    return 1;
  }
  return fb_thin_walled(type, d, s, why);
}

static fbStatus fb_new_prop(fbBdfParse *p, const fbBdfCard *c, fbBdfBeamProp **out, fbError *err) {
  if (!fb_bdf_grow((void **)&p->deck->props, &p->cap_prop, p->deck->nprop, sizeof *p->deck->props,
                   err))
    return err->status;
  fbBdfBeamProp *b = &p->deck->props[p->deck->nprop];
  memset(b, 0, sizeof *b);
  b->loc.file = c->file;
  b->loc.line = c->line0;
  FB_TRY(fb_bdf_int(c, 1, "PID", 0, 0, &b->id, err));
  FB_TRY(fb_bdf_int(c, 2, "MID", 0, 0, &b->mid, err));
  b->at_mid = fb_bdf_at(c, 2);
  *out = b;
  return FB_OK;
}

/* Section values of PBAR / PBEAM (fields: NSM at insm, K1 at ik; PBEAM has I12 before J). */
static fbStatus fb_prop_check(const fbBdfCard *c, const fbBdfBeamProp *b, size_t insm, size_t ik,
                              fbError *err) {
  size_t ij = b->is_beam ? 7 : 6, i12 = b->is_beam ? 6 : 19;
  if (!(b->A > 0)) return fb_bdf_field_error(c, 3, "A", "an area > 0", err);
  if (!(b->I1 > 0)) return fb_bdf_field_error(c, 4, "I1", "a moment > 0", err);
  if (!(b->I2 > 0)) return fb_bdf_field_error(c, 5, "I2", "a moment > 0", err);
  if (b->I1 * b->I2 <= b->I12 * b->I12)
    return fb_bdf_field_error(c, i12, "I12", "I1*I2 > I12^2", err);
  if (!(b->J > 0)) return fb_bdf_field_error(c, ij, "J", "a torsion constant > 0", err);
  if (!(b->nsm >= 0)) return fb_bdf_field_error(c, insm, "NSM", "a mass per length >= 0", err);
  if (!(b->K1 >= 0)) return fb_bdf_field_error(c, ik, "K1", "a shear factor >= 0", err);
  if (!(b->K2 >= 0)) return fb_bdf_field_error(c, ik + 1, "K2", "a shear factor >= 0", err);
  return FB_OK;
}

/* PBAR PID MID A I1 I2 J NSM / C1..F2 / K1 K2 I12 (K blank: no shear flexibility). */
fbStatus fb_card_pbar(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfBeamProp *b = NULL;
  FB_TRY(fb_new_prop(p, c, &b, err));
  FB_TRY(fb_bdf_real(c, 3, "A", 1, 0.0, &b->A, err));
  FB_TRY(fb_bdf_real(c, 4, "I1", 1, 0.0, &b->I1, err));
  FB_TRY(fb_bdf_real(c, 5, "I2", 1, 0.0, &b->I2, err));
  FB_TRY(fb_bdf_real(c, 6, "J", 1, 0.0, &b->J, err));
  FB_TRY(fb_bdf_real(c, 7, "NSM", 1, 0.0, &b->nsm, err));
  for (size_t i = 9; i < 17; i++) {
    double v;
    FB_TRY(fb_bdf_real(c, i, "C1..F2", 1, 0.0, &v, err));
  }
  FB_TRY(fb_bdf_real(c, 17, "K1", 1, 0.0, &b->K1, err));
  FB_TRY(fb_bdf_real(c, 18, "K2", 1, 0.0, &b->K2, err));
  FB_TRY(fb_bdf_real(c, 19, "I12", 1, 0.0, &b->I12, err));
  for (size_t i = 20; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  FB_TRY(fb_prop_check(c, b, 7, 17, err));
  p->deck->nprop++;
  return FB_OK;
}

static int fb_is_so(const fbBdfCard *c, size_t i) {
  return i < c->nf && (!strcasecmp(c->f[i], "YES") || !strcasecmp(c->f[i], "YESA") ||
                       !strcasecmp(c->f[i], "NO"));
}

static int fb_differs(double a, double b) { return fabs(a - b) > 1e-9 * (fabs(a) + fabs(b)); }

/* PBEAM with a constant section: end A values; later stations must repeat them. */
fbStatus fb_card_pbeam(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfBeamProp *b = NULL;
  FB_TRY(fb_new_prop(p, c, &b, err));
  b->is_beam = 1;
  FB_TRY(fb_bdf_real(c, 3, "A", 0, 0.0, &b->A, err));
  FB_TRY(fb_bdf_real(c, 4, "I1", 1, 0.0, &b->I1, err));
  FB_TRY(fb_bdf_real(c, 5, "I2", 1, 0.0, &b->I2, err));
  FB_TRY(fb_bdf_real(c, 6, "I12", 1, 0.0, &b->I12, err));
  FB_TRY(fb_bdf_real(c, 7, "J", 1, 0.0, &b->J, err));
  FB_TRY(fb_bdf_real(c, 8, "NSM", 1, 0.0, &b->nsm, err));
  size_t i = 17;
  while (fb_is_so(c, i)) {
    double v[6], ref[6] = {b->A, b->I1, b->I2, b->I12, b->J, b->nsm}, x;
    FB_TRY(fb_bdf_real(c, i + 1, "X/XB", 0, 0.0, &x, err));
    for (size_t k = 0; k < 6; k++) {
      FB_TRY(fb_bdf_real(c, i + 2 + k, "A..NSM", 1, ref[k], &v[k], err));
      if (fb_differs(v[k], ref[k]))
        return fb_bdf_field_error(c, i + 2 + k, "station",
                                  "the end A value (tapered "
                                  "PBEAM unsupported)",
                                  err);
    }
    i += strcasecmp(c->f[i], "YES") ? 8 : 16;
  }
  double nsib;
  FB_TRY(fb_bdf_real(c, i, "K1", 1, 1.0, &b->K1, err));
  FB_TRY(fb_bdf_real(c, i + 1, "K2", 1, 1.0, &b->K2, err));
  FB_TRY(fb_bdf_real(c, i + 4, "NSI(A)", 1, 0.0, &b->nsi, err));
  FB_TRY(fb_bdf_real(c, i + 5, "NSI(B)", 1, b->nsi, &nsib, err));
  if (fb_differs(nsib, b->nsi))
    return fb_bdf_field_error(c, i + 5, "NSI(B)", "NSI(A) (tapered PBEAM unsupported)", err);
  for (size_t k = i + 8; k < i + 16 && k < c->nf; k++) {
    double v;
    FB_TRY(fb_bdf_real(c, k, "M/N offsets", 1, 0.0, &v, err));
    if (v != 0.0) return fb_bdf_field_error(c, k, "M/N offsets", "0.0 (unsupported)", err);
  }
  for (size_t k = i + 16; k < c->nf; k++)
    if (!fb_bdf_blank(c, k)) return fb_bdf_field_error(c, k, "unused", "blank", err);
  FB_TRY(fb_prop_check(c, b, 8, i, err));
  if (!(b->nsi >= 0))
    return fb_bdf_field_error(c, i + 4, "NSI(A)", "a mass moment of inertia per length >= 0", err);
  p->deck->nprop++;
  return FB_OK;
}

/* PBARL / PBEAML PID MID GROUP TYPE / DIM1..DIMn NSM [SO X/XB DIM1..DIMn NSM ...]. */
fbStatus fb_card_pbarl(fbBdfParse *p, const fbBdfCard *c, fbError *err) {
  fbBdfBeamProp *b = NULL;
  FB_TRY(fb_new_prop(p, c, &b, err));
  b->is_beam = !strcmp(c->name, "PBEAML");
  int nd = fb_bdf_blank(c, 4) ? 0 : fb_section_ndim(c->f[4]);
  if (!nd) return fb_bdf_field_error(c, 4, "TYPE", "ROD, TUBE, BAR, BOX, I, CHAN, T or L", err);
  snprintf(b->section, sizeof b->section, "%s", c->f[4]);
  double dim[8];
  for (int k = 0; k < nd; k++)
    FB_TRY(fb_bdf_real(c, 9 + (size_t)k, "DIM", 0, 0.0, &dim[k], err));
  for (int k = 0; k < nd; k++) /* TUBE: a solid one has r_in = 0 */
    if (!(dim[k] > 0) && !(k == 1 && !strcasecmp(c->f[4], "TUBE") && dim[k] == 0))
      return fb_bdf_field_error(c, 9 + (size_t)k, "DIM", "a dimension > 0", err);
  FB_TRY(fb_bdf_real(c, 9 + (size_t)nd, "NSM", 1, 0.0, &b->nsm, err));
  if (!(b->nsm >= 0))
    return fb_bdf_field_error(c, 9 + (size_t)nd, "NSM", "a mass per length >= 0", err);
  size_t i = 10 + (size_t)nd;
  while (b->is_beam && i < c->nf && !fb_bdf_blank(c, i)) { /* later stations of a PBEAML */
    if (!fb_is_so(c, i)) return fb_bdf_field_error(c, i, "SO", "YES, YESA or NO", err);
    for (int k = 0; k <= nd; k++) {
      double v, ref = k < nd ? dim[k] : b->nsm;
      FB_TRY(fb_bdf_real(c, i + 2 + (size_t)k, "DIM", 1, ref, &v, err));
      if (fb_differs(v, ref))
        return fb_bdf_field_error(c, i + 2 + (size_t)k, "DIM",
                                  "the end A value (tapered "
                                  "PBEAML unsupported)",
                                  err);
    }
    i += 3 + (size_t)nd;
  }
  for (; i < c->nf; i++)
    if (!fb_bdf_blank(c, i)) return fb_bdf_field_error(c, i, "unused", "blank", err);
  fbSection s;
  const char *why = "";
  if (!fb_section_props(b->section, dim, nd, &s, &why)) {
    char what[128];
    snprintf(what, sizeof what, "consistent dimensions (here %s)", why);
    return fb_bdf_field_error(c, 9, "DIM", what, err);
  }
  b->A = s.A;
  b->I1 = s.I1;
  b->I2 = s.I2;
  b->I12 = s.I12;
  b->J = s.J;
  b->K1 = s.K1;
  b->K2 = s.K2;
  b->ndim = nd;
  memcpy(b->dim, dim, (size_t)nd * sizeof *dim);
  p->deck->nprop++;
  return FB_OK;
}

fbStatus fb_bdf_props_finish(fbBdfDeck *d, fbError *err) {
  for (size_t i = 0; i < d->nprop; i++) {
    for (size_t j = 0; j < i; j++)
      if (d->props[j].id == d->props[i].id)
        return fb_error_set(err, FB_ERR_INPUT, "%s:%d: property %d defined twice",
                            d->props[i].loc.file, d->props[i].loc.line, d->props[i].id);
    size_t m = 0;
    while (m < d->nmat && d->mats[m].id != d->props[i].mid)
      m++;
    if (m == d->nmat)
      return fb_bdf_undefined(d->props[i].loc.file, d->props[i].at_mid, "property", d->props[i].id,
                              "MID", "MAT1", d->props[i].mid, err);
  }
  for (size_t i = 0; i < d->nbeam; i++) {
    size_t j = 0;
    while (j < d->nprop && d->props[j].id != d->beams[i].pid)
      j++;
    if (j == d->nprop)
      return fb_bdf_undefined(d->beams[i].loc.file, d->beams[i].at_pid,
                              d->beams[i].is_beam ? "CBEAM" : "CBAR", d->beams[i].id, "PID",
                              "beam property (PBAR, PBEAM, PBARL, PBEAML)", d->beams[i].pid, err);
  }
  return FB_OK;
}
