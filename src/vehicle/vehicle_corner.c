/* Reading a corner file (template, left-side hard points, bodies, force elements, tire) into
 * the left and right corners of an axle: hard points mirrored y -> -y unless a right side is
 * given, and the geometry checked so an impossible corner names itself and the joint. */
#include <math.h>
#include <string.h>

#include "vehicle_internal.h"

/* The registry: each template's ops (its corner_*.c), one line each, in the order of the
 * template key's choices. */
#define FR_CORNER_TEMPLATES(X)                                                                     \
  X(macpherson)                                                                                    \
  X(strut_rear)                                                                                    \
  X(double_wishbone)
#define FR_CORNER_DECLARE(t) extern const frCornerOps fr_corner_##t##_ops;
#define FR_CORNER_ENTRY(t) &fr_corner_##t##_ops,
FR_CORNER_TEMPLATES(FR_CORNER_DECLARE)
const frCornerOps *const fr_corner_types[] = {FR_CORNER_TEMPLATES(FR_CORNER_ENTRY) NULL};

const frCornerOps *fr_corner_ops_find(const char *name) {
  for (size_t i = 0; fr_corner_types[i]; i++)
    if (!strcmp(fr_corner_types[i]->name, name)) return fr_corner_types[i];
  return NULL;
}

double fr_dist(const double a[3], const double b[3]) {
  double d[3];
  fb_sub3(a, b, d);
  return fb_norm3(d);
}

static frStatus fr_body_read(frCfg m, const char *key, frBodyModel *b, frError *err) {
  frCfg c;
  frStatus st = fr_cfg_map(m, key, FR_REQUIRED, &c, err);
  if (st == FR_OK) st = fr_cfg_real(c, "mass", FR_REQUIRED, FR_BOUND_POS, &b->mass, err);
  if (st == FR_OK) st = fr_cfg_reals(c, "inertia", FR_REQUIRED, 3, FR_BOUND_POS, b->inertia, err);
  if (st == FR_OK) st = fr_inertia_check(c, "inertia", b->inertia, err);
  if (st == FR_OK && fr_cfg_has(c, "cg"))
    st = fr_cfg_reals(c, "cg", FR_REQUIRED, 3, FR_BOUND_ANY, b->cg, err);
  else
    b->cg[0] = NAN;
  return st;
}

static frStatus fr_hp_read(frCfg m, const frCornerOps *ops, double hp[FR_HP_COUNT][3],
                           frError *err) {
  for (int k = 0; k < FR_HP_COUNT; k++) {
    if (!ops->hp_names[k]) continue;
    frStatus st = fr_cfg_reals(m, ops->hp_names[k], FR_REQUIRED, 3, FR_BOUND_ANY, hp[k], err);
    if (st != FR_OK) return st;
  }
  return FR_OK;
}

/* The right corner from the left: mirrored y -> -y (hard points unless given, centres of
 * mass, spin axis). */
static void fr_corner_mirror(const frCornerModel *l, frCornerModel *r, int have_right) {
  double keep[FR_HP_COUNT][3];
  memcpy(keep, r->hp, sizeof keep);
  *r = *l;
  r->side = -1;
  if (have_right)
    memcpy(r->hp, keep, sizeof keep);
  else
    for (int k = 0; k < FR_HP_COUNT; k++)
      r->hp[k][1] = -l->hp[k][1];
  for (int i = 0; i < FR_ROLE_MAX; i++)
    r->body[i].cg[1] = -r->body[i].cg[1];
  r->wheel.cg[1] = -r->wheel.cg[1];
  r->spin[1] = -l->spin[1];
}

/* Spin axis (outboard) of the left wheel from camber and toe (kc-definitions: camber =
 * atan2(-s_z, s_y), toe = atan2(s_x, s_y)). */
static void fr_spin_axis(double camber_deg, double toe_deg, double s[3]) {
  double v[3] = {tan(toe_deg * FB_DEG), 1.0, -tan(camber_deg * FB_DEG)};
  double n = fb_norm3(v);
  for (int k = 0; k < 3; k++)
    s[k] = v[k] / n;
}

frStatus fr_corner_check_common(frCfg hpm, const frCornerModel *c, const char *name,
                                const frCornerCheckIn *in, int kp_top, frError *err) {
  const frCornerOps *o = c->ops;
  const double(*hp)[3] = c->hp;
  double ax[3], w[3], n = fr_dist(hp[FR_HP_LCA_FRONT], hp[FR_HP_LCA_REAR]);
  if (n < 1e-3)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_LCA_REAR], err,
                        "corner %s, joint lower arm pivots: expected two distinct pivots, found "
                        "%g m apart",
                        name, n);
  for (int k = 0; k < 3; k++) {
    ax[k] = (hp[FR_HP_LCA_FRONT][k] - hp[FR_HP_LCA_REAR][k]) / n;
    w[k] = hp[FR_HP_LCA_BALL][k] - hp[FR_HP_LCA_REAR][k];
  }
  double along = fb_dot3(ax, w);
  double r = sqrt(fabs(fb_dot3(w, w) - along * along));
  if (r < 0.05)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_LCA_BALL], err,
                        "corner %s, joint ball joint: expected at least 0.05 m off the lower "
                        "arm axis, found %g m",
                        name, r);
  if (in->lca_radius > 0.0 && fabs(r - in->lca_radius) > 1e-3)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_LCA_BALL], err,
                        "corner %s, joint ball joint: expected on the lower arm radius %g m, "
                        "found %g m from its axis",
                        name, in->lca_radius, r);
  double ll = fr_dist(hp[FR_HP_LINK_INNER], hp[FR_HP_LINK_OUTER]), link_length = in->link_length;
  if (ll < 0.02 || (link_length > 0.0 && fabs(ll - link_length) > 1e-3))
    return fr_cfg_error(hpm, o->hp_names[FR_HP_LINK_OUTER], err,
                        "corner %s, joint %s: expected a link length %g m, found %g m", name,
                        c->link_name, link_length > 0.0 ? link_length : 0.02, ll);
  /* the link holds the knuckle's turning about the kingpin axis (lower ball joint to its
     upper point) only with a lever about it: the moment arm of a force along the link */
  double kp[3], ul[3], rb[3], kn = fr_dist(hp[kp_top], hp[FR_HP_LCA_BALL]);
  for (int k = 0; k < 3; k++) {
    kp[k] = (hp[kp_top][k] - hp[FR_HP_LCA_BALL][k]) / kn;
    ul[k] = (hp[FR_HP_LINK_OUTER][k] - hp[FR_HP_LINK_INNER][k]) / ll;
    rb[k] = hp[FR_HP_LINK_OUTER][k] - hp[FR_HP_LCA_BALL][k];
  }
  double arm =
      fabs(kp[0] * (rb[1] * ul[2] - rb[2] * ul[1]) + kp[1] * (rb[2] * ul[0] - rb[0] * ul[2]) +
           kp[2] * (rb[0] * ul[1] - rb[1] * ul[0]));
  if (arm < 0.02)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_LINK_OUTER], err,
                        "corner %s, joint %s: expected a lever of at least 0.02 m about the "
                        "kingpin axis (%s to %s), found %g m",
                        name, c->link_name, o->hp_names[FR_HP_LCA_BALL], o->hp_names[kp_top], arm);
  if (fabs(hp[FR_HP_WHEEL_CENTRE][1]) <= fabs(hp[FR_HP_LCA_BALL][1]))
    return fr_cfg_error(hpm, o->hp_names[FR_HP_WHEEL_CENTRE], err,
                        "corner %s, joint wheel bearing: expected outboard of the ball joint, "
                        "found |y| = %g m",
                        name, fabs(hp[FR_HP_WHEEL_CENTRE][1]));
  return FR_OK;
}

/* A coil spring pushes: at the design seat distance it must be compressed (free length and
 * preload against the installed length), else the corner would hang on its stops. */
static frStatus fr_spring_installed_check(frCfg sp, const frCornerModel *c, const char *name,
                                          frError *err) {
  double f = fr_spring_force(&c->spring, c->strut_design);
  if (f > 0.0) return FR_OK;
  return fr_cfg_error(sp, "free_length", err,
                      "corner %s: expected a spring compressed at the design seat distance "
                      "%g m (free length %g m, preload %g N), found a force of %g N",
                      name, c->strut_design, c->spring.free_length, c->spring.preload, f);
}

/* Everything but the hard points: bodies, force elements, strut range, tire. */
static frStatus fr_corner_parts(frCfg root, frCornerModel *c, double *lca_radius,
                                double *link_length, int given[4], frError *err) {
  frCfg m;
  frStatus st;
  if ((st = fr_cfg_real(root, "camber", FR_OPTIONAL, FR_BOUND_RANGE(-10, 10), &c->camber_deg,
                        err)) ||
      (st = fr_cfg_real(root, "toe", FR_OPTIONAL, FR_BOUND_RANGE(-10, 10), &c->toe_deg, err)))
    return st;
  fr_spin_axis(c->camber_deg, c->toe_deg, c->spin);
  if ((st = fr_cfg_map(root, "bodies", FR_REQUIRED, &m, err))) return st;
  frBodyModel *b[4] = {&c->body[0], &c->body[1], &c->body[2], &c->wheel};
  const char *bn[4] = {c->ops->body_keys[0], c->ops->body_keys[1], c->ops->body_keys[2], "wheel"};
  for (int i = 0; i < 4; i++) {
    if ((st = fr_body_read(m, bn[i], b[i], err))) return st;
    given[i] = !isnan(b[i]->cg[0]);
  }
  frCfg lca;
  if ((st = fr_cfg_map(m, "lca", FR_REQUIRED, &lca, err))) return st;
  if ((st = fr_cfg_real(lca, "radius", FR_OPTIONAL, FR_BOUND_NONNEG, lca_radius, err))) return st;
  if ((st = fr_cfg_real(root, "link_length", FR_OPTIONAL, FR_BOUND_NONNEG, link_length, err)))
    return st;
  struct {
    const char *key;
    int kind;
    void *dst;
  } parts[] = {{"spring", 0, &c->spring},
               {"damper", 1, &c->damper},
               {"bump_stop", 2, &c->bump},
               {"rebound_stop", 2, &c->rebound},
               {"tire", 4, &c->tire}};
  for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++) {
    if ((st = fr_cfg_map(root, parts[i].key, FR_REQUIRED, &m, err))) return st;
    switch (parts[i].kind) {
    case 0:
      st = fr_spring_read(m, parts[i].dst, err);
      break;
    case 1:
      st = fr_damper_read(m, parts[i].dst, err);
      break;
    case 2:
      st = fr_stop_read(m, parts[i].dst, err);
      break;
    default:
      st = fr_tire_read(m, parts[i].dst, err);
      break;
    }
    if (st != FR_OK) return st;
  }
  if ((st = fr_cfg_map(root, "spring", FR_REQUIRED, &m, err))) return st;
  fr_cfg_mark(m, fr_cfg_has(m, "curve") ? "curve" : "rate", c->at_rate, sizeof c->at_rate);
  fr_cfg_mark(m, "preload", c->at_preload, sizeof c->at_preload);
  fr_cfg_mark(m, "free_length", c->at_free, sizeof c->at_free);
  if ((st = fr_cfg_map(root, "tire", FR_REQUIRED, &m, err))) return st;
  fr_cfg_mark(m, "vertical_stiffness", c->at_tire_k, sizeof c->at_tire_k);
  c->lca_bushed = fr_cfg_has(root, "lca_bushings");
  if (c->lca_bushed && ((st = fr_cfg_map(root, "lca_bushings", FR_REQUIRED, &m, err)) ||
                        (st = fr_bushing_read(m, &c->lca_bushing, err))))
    return st;
  if ((st = c->ops->read(root, c, err))) return st;
  if ((st = fr_cfg_map(root, c->ops->unit_key, FR_REQUIRED, &m, err)) ||
      (st = fr_cfg_real(m, "min_length", FR_REQUIRED, FR_BOUND_POS, &c->strut_min, err)) ||
      (st = fr_cfg_real(m, "max_length", FR_REQUIRED, FR_BOUND_POS, &c->strut_max, err)))
    return st;
  if (c->strut_max <= c->strut_min)
    return fr_cfg_error(m, "max_length", err, "expected > min_length = %g m, found %g",
                        c->strut_min, c->strut_max);
  return FR_OK;
}

static frStatus fr_corner_doc(frDoc *doc, const double offset[3], const char *names[2],
                              frCornerModel *l, frCornerModel *r, frError *err) {
  frCfg root = fr_doc_root(doc), hpm, hpr;
  const char *tnames[8];
  size_t nt = 0;
  for (; fr_corner_types[nt] && nt < 7; nt++)
    tnames[nt] = fr_corner_types[nt]->name;
  tnames[nt] = NULL;
  int t = 0, given[4];
  frCornerCheckIn in = {0.0, 0.0};
  frStatus st = fr_cfg_choice(root, "template", FR_REQUIRED, tnames, &t, err);
  if (st) return st;
  memset(l, 0, sizeof *l);
  l->ops = fr_corner_types[t];
  l->steerable = l->ops->steerable, l->link_name = l->ops->link_name;
  l->side = 1;
  if ((st = fr_cfg_map(root, "hardpoints", FR_REQUIRED, &hpm, err)) ||
      (st = fr_hp_read(hpm, l->ops, l->hp, err)))
    return st;
  if ((st = fr_corner_parts(root, l, &in.lca_radius, &in.link_length, given, err))) return st;
  int have_right = fr_cfg_has(root, "hardpoints_right");
  if (have_right) {
    if ((st = fr_cfg_map(root, "hardpoints_right", FR_REQUIRED, &hpr, err)) ||
        (st = fr_hp_read(hpr, l->ops, r->hp, err)))
      return st;
  }
  for (int k = 0; k < FR_HP_COUNT; k++)
    for (int j = 0; j < 3; j++) {
      l->hp[k][j] += offset[j];
      if (have_right) r->hp[k][j] += offset[j];
    }
  int cg_given[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4; i++)
    cg_given[i] = given[i];
  frBodyModel *lb[4] = {&l->body[0], &l->body[1], &l->body[2], &l->wheel};
  for (int i = 0; i < 4; i++)
    if (given[i])
      for (int j = 0; j < 3; j++)
        lb[i]->cg[j] += offset[j];
  l->ops->derive(l, cg_given);
  fr_corner_mirror(l, r, have_right);
  if ((st = fr_corner_forces_copy(r, err))) return st;
  if (have_right) l->ops->derive(r, (int[4]){0, 0, 0, 0});
  l->strut_design = fr_dist(l->hp[FR_HP_STRUT_TOP], l->hp[FR_HP_STRUT_LOWER]);
  r->strut_design = fr_dist(r->hp[FR_HP_STRUT_TOP], r->hp[FR_HP_STRUT_LOWER]);
  if ((st = l->ops->check(hpm, l, names[0], &in, err)) ||
      (st = l->ops->check(have_right ? hpr : hpm, r, names[1], &in, err)))
    return st;
  frCfg sp;
  if ((st = fr_cfg_map(root, "spring", FR_REQUIRED, &sp, err))) return st;
  if ((st = fr_spring_installed_check(sp, l, names[0], err))) return st;
  return fr_spring_installed_check(sp, r, names[1], err);
}

frStatus fr_corner_file_load(const char *path, const char *const *overrides, size_t skip,
                             const double offset[3], const char *names[2], frCornerModel *left,
                             frCornerModel *right, void **resolved, frError *err) {
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(path, &doc, err);
  for (size_t i = 0; st == FR_OK && overrides && overrides[i]; i++)
    st = fr_doc_set_at(doc, overrides[i], skip, err);
  if (st == FR_OK) st = fr_corner_doc(doc, offset, names, left, right, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  if (st == FR_OK && resolved) *resolved = fr_doc_resolved_json(doc);
  fr_doc_free(doc);
  return st;
}
