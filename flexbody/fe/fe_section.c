/* Beam sections of a body variant: a property's section with its wall thickness scaled by a
 * factor, the PBARL/PBEAML dimensions recomputed through the section library, PBAR/PBEAM and
 * the solid sections scaled as a thin-walled section. */
#include <string.h>
#include <strings.h>

#include "bdf_props.h"
#include "flexbody/fe.h"

/* The thickness DIMs of a PBARL/PBEAML type (0-based, -1 ends); TUBE is handled apart. */
static const int *fb_section_walls(const char *type) {
  static const int box[] = {2, 3, -1}, ibeam[] = {3, 4, 5, -1}, none[] = {-1};
  if (!strcasecmp(type, "BOX") || !strcasecmp(type, "CHAN") || !strcasecmp(type, "T") ||
      !strcasecmp(type, "L"))
    return box;
  if (!strcasecmp(type, "I")) return ibeam;
  return none;
}

/* Thin-walled rule: every property proportional to the wall thickness. */
static void fb_section_linear(const fbBdfBeamProp *p, double f, fbBeamSection *s) {
  s->A = p->A * f, s->I1 = p->I1 * f, s->I2 = p->I2 * f, s->I12 = p->I12 * f, s->J = p->J * f;
  s->K1 = p->K1, s->K2 = p->K2;
}

fbStatus fb_fe_section_scaled(const fbBdfBeamProp *p, double f, fbBeamSection *s, fbError *err) {
  if (!(f > 0) || f > 1e300)
    return fb_error_set(err, FB_ERR_INPUT, "property %d: section factor must be > 0 and finite",
                        p->id);
  int solid = p->ndim == 0 || !strcasecmp(p->section, "ROD") || !strcasecmp(p->section, "BAR") ||
              (!strcasecmp(p->section, "TUBE") && p->dim[1] == 0);
  if (solid) {
    fb_section_linear(p, f, s);
    return FB_OK;
  }
  double d[8];
  memcpy(d, p->dim, sizeof d);
  if (!strcasecmp(p->section, "TUBE")) {
    d[1] = d[0] - f * (d[0] - d[1]); /* the outer radius kept */
    if (!(d[1] > 0))
      return fb_error_set(err, FB_ERR_INPUT,
                          "%s:%d: %s %d: TUBE wall %g times %g does not fit the outer radius "
                          "%g",
                          p->loc.file, p->loc.line, p->is_beam ? "PBEAML" : "PBARL", p->id,
                          p->dim[0] - p->dim[1], f, p->dim[0]);
  }
  for (const int *w = fb_section_walls(p->section); *w >= 0; w++)
    d[*w] *= f;
  fbSection sec;
  const char *why = "";
  if (!fb_section_props(p->section, d, p->ndim, &sec, &why))
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d: %s %d: walls times %g: %s", p->loc.file,
                        p->loc.line, p->is_beam ? "PBEAML" : "PBARL", p->id, f, why);
  s->A = sec.A, s->I1 = sec.I1, s->I2 = sec.I2, s->I12 = sec.I12, s->J = sec.J;
  s->K1 = sec.K1, s->K2 = sec.K2;
  return FB_OK;
}
