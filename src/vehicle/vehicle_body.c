/* The body section of a vehicle file: the body model (a NASTRAN deck, or a modal file),
 * optionally the deck's modes as a modal file, the mount node of each corner and the node
 * of each measurement point. The model gives the chassis's mass properties and the points'
 * positions for every run of the vehicle, rigid or flexible (one source); each mount node
 * must lie at its corner's strut-top hard point. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modal.h"
#include "flexride/output.h"
#include "vehicle_internal.h"

/* The loaded model: a deck's FE model or a modal file (one of them). */
typedef struct frBodyFile {
  fbFeModel *fe;
  fbModal *mod;
} frBodyFile;

static int fr_has_suffix(const char *s, const char *suffix) {
  size_t n = strlen(s), k = strlen(suffix);
  return n >= k && !strcmp(s + n - k, suffix);
}

/* The position of node id in the model; 0 if it has none. */
static int fr_body_node(const frBodyFile *b, int id, double xyz[3]) {
  long i = b->fe ? fb_fe_grid_index(b->fe, id) : fb_modal_node_index(b->mod, id);
  if (i < 0) return 0;
  const double *p = (b->fe ? b->fe->xyz : b->mod->xyz) + 3 * (size_t)i;
  memcpy(xyz, p, 3 * sizeof *p);
  return 1;
}

static frStatus fr_body_load(frCfg m, const char *path, frBodyFile *b, frError *err) {
  fbError fe;
  fb_error_clear(&fe);
  if (fr_has_suffix(path, ".fbm")) {
    if (fb_modal_file_load(path, &b->mod, &fe) != FB_OK) return fr_error_from_fb(err, &fe);
    return FR_OK;
  }
  fbBdfDeck *deck = NULL;
  if (fb_bdf_load(path, &deck, &fe) != FB_OK) return fr_error_from_fb(err, &fe);
  fbFeOptions o = fb_fe_options_default();
  o.spc_set = 0, o.ignore_ps = 1; /* the free body */
  o.dense = 0;                    /* its mass properties and grids only: no dense K and M */
  fbStatus s = fb_fe_build(deck, &o, &b->fe, &fe);
  fb_bdf_free(deck);
  if (s != FB_OK) {
    frStatus st = fr_error_from_fb(err, &fe);
    if (!strchr(err->msg, ':')) return fr_cfg_error(m, "model", err, "%.900s", fe.msg);
    return st;
  }
  return FR_OK;
}

/* The chassis's mass properties from the model's (products: the tensor's off-diagonal
 * entries, as ODE takes them). */
static frStatus fr_body_mass(frCfg m, const frBodyFile *b, frBodyModel *ch, frError *err) {
  const fbMassProps *p = b->fe ? &b->fe->mass : &b->mod->mass;
  double I[6] = {p->I_cg[0][0], p->I_cg[1][1], p->I_cg[2][2],
                 p->I_cg[0][1], p->I_cg[0][2], p->I_cg[1][2]};
  if (!(p->mass > 0.0) || !fr_inertia_valid(I))
    return fr_cfg_error(m, "model", err,
                        "expected a body with mass and a positive definite inertia, found "
                        "%g kg, inertia [%g %g %g %g %g %g] kg m^2",
                        p->mass, I[0], I[1], I[2], I[3], I[4], I[5]);
  ch->mass = p->mass;
  for (int k = 0; k < 3; k++)
    ch->cg[k] = p->cg[k], ch->inertia[k] = I[k], ch->products[k] = I[3 + k];
  return FR_OK;
}

/* body.mounts: {FL: id, FR: id, RL: id, RR: id}, each at its mount hard point
 * (FR_HP_STRUT_TOP: a strut's top mount, a coil-over's chassis end, damper_upper). */
static frStatus fr_body_mounts(frCfg m, const frBodyFile *b, frVehicleModel *vm, frError *err) {
  frCfg mt;
  frStatus st = fr_cfg_map(m, "mounts", FR_REQUIRED, &mt, err);
  for (int i = 0; i < FR_CORNER_COUNT && st == FR_OK; i++) {
    long id = 0;
    const char *c = fr_corner_name(i);
    if ((st = fr_cfg_int(mt, c, FR_REQUIRED, 1, 999999999, &id, err))) break;
    double xyz[3];
    if (!fr_body_node(b, (int)id, xyz))
      return fr_cfg_error(mt, c, err, "expected a node of the body model %s, found %ld",
                          vm->body.model, id);
    const double *hp = vm->corner[i].hp[FR_HP_STRUT_TOP];
    double d[3];
    fb_sub3(xyz, hp, d);
    double dist = fb_norm3(d);
    vm->body.mount[i] = (int)id, vm->body.mount_dist[i] = dist;
    if (!(dist <= vm->body.mount_tol))
      return fr_cfg_error(mt, c, err,
                          "expected the %s mount node at the corner's %s hard point "
                          "[%g, %g, %g] m (body.mount_tol %g m), found node %ld at [%g, %g, %g] "
                          "m, %.4g m away",
                          c, vm->corner[i].ops->hp_names[FR_HP_STRUT_TOP], hp[0], hp[1], hp[2],
                          vm->body.mount_tol, id, xyz[0], xyz[1], xyz[2], dist);
  }
  return st;
}

/* body.points: {name: node id, ...}, the measurement points, in the file's order. */
static frStatus fr_body_points(frCfg m, const frBodyFile *b, frVehicleModel *vm, frError *err) {
  frCfg p;
  frStatus st = fr_cfg_map(m, "points", FR_REQUIRED, &p, err);
  if (st != FR_OK) return st;
  size_t n = fr_cfg_size(p);
  if (n == 0 || n > FR_POINT_MAX)
    return fr_cfg_error(m, "points", err, "expected 1 to %d measurement points, found %zu",
                        FR_POINT_MAX, n);
  vm->npoint = 0;
  for (size_t i = 0; i < n; i++) {
    char key[64];
    if (!fr_cfg_key_at(p, i, key, sizeof key) || strlen(key) >= sizeof vm->point[0].name)
      return fr_cfg_error(m, "points", err, "expected point names of at most %zu characters",
                          sizeof vm->point[0].name - 1);
    if (!fr_name_ok(key)) /* a point names files (compare's plots) and columns */
      return fr_cfg_error(p, key, err, "expected %s, found '%s'", FR_NAME_RULE, key);
    long id = 0;
    if ((st = fr_cfg_int(p, key, FR_REQUIRED, 1, 999999999, &id, err))) return st;
    frMeasPoint *q = &vm->point[vm->npoint];
    if (!fr_body_node(b, (int)id, q->r))
      return fr_cfg_error(p, key, err, "expected a node of the body model %s, found %ld",
                          vm->body.model, id);
    snprintf(q->name, sizeof q->name, "%s", key);
    vm->body.point[vm->npoint++] = (int)id;
  }
  return FR_OK;
}

_Static_assert(FR_CORNER_COUNT + FR_POINT_MAX + FR_ATTACH_MAX <= FR_BODY_NODE_MAX,
               "FR_BODY_NODE_MAX holds every node a vehicle names");

size_t fr_vehicle_model_body_nodes(const frVehicleModel *m, int ids[FR_BODY_NODE_MAX]) {
  const frBodyRef *b = &m->body;
  int all[FR_BODY_NODE_MAX];
  size_t n = 0, k = 0;
  if (!b->on) return 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    all[n++] = b->mount[i];
  for (size_t p = 0; p < m->npoint; p++)
    all[n++] = b->point[p];
  for (size_t a = 0; a < b->nattach; a++)
    all[n++] = b->attach[a].node;
  for (size_t i = 0; i < n; i++) { /* each once, the first place kept */
    size_t j = 0;
    while (j < k && ids[j] != all[i])
      j++;
    if (j == k) ids[k++] = all[i];
  }
  return k;
}

uint64_t fr_vehicle_model_body_checksum(const frVehicleModel *m) {
  return m->body.on ? m->body.checksum : 0;
}

/* Whether hard point hp of corner c may take a body.attachments node: the lower-arm pivots
 * of a corner on bushings (two-way), the tie rod's or toe link's inner joint and the anti-roll
 * bar's chassis point (one-way loads). */
static int fr_attach_allowed(const frCornerModel *c, int hp) {
  return ((hp == FR_HP_LCA_FRONT || hp == FR_HP_LCA_REAR) && c->lca_bushed) ||
         hp == FR_HP_LINK_INNER || hp == FR_HP_ARB_LINK;
}

/* The hard point of corner c a body.attachments key names (FR_HP_*), or -1 with the reason
 * in why. */
static int fr_attach_hp(const frCornerModel *c, const char *key, const char **why) {
  const frCornerOps *o = c->ops;
  int hp = -1;
  for (int k = 0; k < FR_HP_COUNT; k++)
    if (o->hp_names[k] && !strcmp(o->hp_names[k], key)) hp = k;
  *why = NULL;
  if (hp == FR_HP_STRUT_TOP)
    *why = "the strut top is coupled through body.mounts";
  else if ((hp == FR_HP_LCA_FRONT || hp == FR_HP_LCA_REAR) && !c->lca_bushed)
    *why = "the corner's lower arm is on an ideal revolute (no lca_bushings)";
  else if (hp >= 0 && !fr_attach_allowed(c, hp))
    *why = "not a chassis-side hard point";
  else if (hp < 0)
    *why = "not a hard point of the corner";
  return *why ? -1 : hp;
}

/* The hard points of corner c that may take a node, comma-separated, into buf. */
static const char *fr_attach_allowed_list(const frCornerModel *c, char *buf, size_t size) {
  size_t n = 0;
  buf[0] = '\0';
  for (int k = 0; k < FR_HP_COUNT; k++)
    if (c->ops->hp_names[k] && fr_attach_allowed(c, k) && n < size)
      n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", c->ops->hp_names[k]);
  return buf;
}

/* One corner's map of body.attachments: {hard point: node id, ...}. */
static frStatus fr_body_attach_corner(frCfg cm, int c, const frBodyFile *b, frVehicleModel *vm,
                                      frError *err) {
  frBodyRef *r = &vm->body;
  const frCornerModel *cn = &vm->corner[c];
  for (size_t i = 0; i < fr_cfg_size(cm); i++) {
    char key[64] = "";
    const char *why = NULL;
    int hp = fr_cfg_key_at(cm, i, key, sizeof key) ? fr_attach_hp(cn, key, &why) : -1;
    char allowed[160];
    if (hp < 0)
      return fr_cfg_error(cm, key, err,
                          "expected a chassis-side hard point of the %s corner (%s), found "
                          "'%s' (%s)",
                          fr_corner_name(c), fr_attach_allowed_list(cn, allowed, sizeof allowed),
                          key, why ? why : "a long name");
    long id = 0;
    frStatus st = fr_cfg_int(cm, key, FR_REQUIRED, 1, 999999999, &id, err);
    if (st != FR_OK) return st;
    if (r->nattach >= FR_ATTACH_MAX)
      return fr_cfg_error(cm, key, err, "expected at most %d attachments in all, found more",
                          FR_ATTACH_MAX);
    double xyz[3], d[3];
    if (!fr_body_node(b, (int)id, xyz))
      return fr_cfg_error(cm, key, err, "expected a node of the body model %s, found %ld", r->model,
                          id);
    const double *p = cn->hp[hp];
    fb_sub3(xyz, p, d);
    double dist = fb_norm3(d);
    if (!(dist <= r->mount_tol))
      return fr_cfg_error(cm, key, err,
                          "expected the node at the %s %s hard point [%g, %g, %g] m "
                          "(body.mount_tol %g m), found node %ld at [%g, %g, %g] m, %.4g m away",
                          fr_corner_name(c), key, p[0], p[1], p[2], r->mount_tol, id, xyz[0],
                          xyz[1], xyz[2], dist);
    r->attach[r->nattach++] = (frBodyAttach){c, hp, (int)id, dist};
  }
  return FR_OK;
}

/* body.attachments: {CORNER: {hard point: node id, ...}, ...}, optional: chassis-side hard
 * points joined to body nodes, each within body.mount_tol of its hard point. */
static frStatus fr_body_attachments(frCfg m, const frBodyFile *b, frVehicleModel *vm,
                                    frError *err) {
  frCfg a;
  vm->body.nattach = 0;
  frStatus st = fr_cfg_map(m, "attachments", FR_OPTIONAL, &a, err);
  for (size_t i = 0; st == FR_OK && !fr_cfg_is_null(a) && i < fr_cfg_size(a); i++) {
    char key[64] = "";
    int c = -1;
    fr_cfg_key_at(a, i, key, sizeof key);
    for (int k = 0; k < FR_CORNER_COUNT; k++)
      if (!strcmp(key, fr_corner_name(k))) c = k;
    if (c < 0 || !fr_corner_on(vm, c))
      return fr_cfg_error(a, key, err, "expected a corner of the vehicle (%s), found '%s'",
                          vm->axle_on[0] && vm->axle_on[1] ? "FL, FR, RL, RR"
                          : vm->axle_on[0]                 ? "FL, FR"
                                                           : "RL, RR",
                          key);
    frCfg cm;
    st = fr_cfg_map(a, key, FR_REQUIRED, &cm, err);
    if (st == FR_OK) st = fr_body_attach_corner(cm, c, b, vm, err);
  }
  return st;
}

/* body.modal: the deck's modes; the file must come from that deck and hold every node. */
static frStatus fr_body_modal(frCfg m, const frBodyFile *b, frVehicleModel *vm, frError *err) {
  frBodyRef *r = &vm->body;
  frBodyFile f = {NULL, NULL};
  frStatus st = fr_body_load(m, r->modal, &f, err);
  if (st == FR_OK && !f.mod)
    st = fr_cfg_error(m, "modal", err, "expected a modal file (.fbm), found %s", r->modal);
  if (st == FR_OK && b->fe && f.mod->checksum != b->fe->checksum)
    st = fr_cfg_error(m, "modal", err,
                      "expected the modes of body.model %s (deck checksum %016llx), found a modal "
                      "file of deck %016llx",
                      r->model, (unsigned long long)b->fe->checksum,
                      (unsigned long long)f.mod->checksum);
  int ids[FR_BODY_NODE_MAX];
  size_t n = fr_vehicle_model_body_nodes(vm, ids);
  for (size_t i = 0; i < n && st == FR_OK; i++) {
    double xyz[3];
    if (!fr_body_node(&f, ids[i], xyz))
      st = fr_cfg_error(m, "modal", err,
                        "expected shapes at node %d (a mount, point or attachment of the body "
                        "section), found none in %s",
                        ids[i], r->modal);
  }
  if (st == FR_OK) r->rigid_coupling = f.mod->rigid_coupling;
  fb_modal_free(f.mod);
  return st;
}

static void fr_body_resolved(const frVehicleModel *vm, json_t *res) {
  const frBodyModel *c = &vm->chassis;
  json_t *ch = json_pack("{s:f,s:[f,f,f],s:[f,f,f],s:[f,f,f],s:s}", "mass", c->mass, "cg", c->cg[0],
                         c->cg[1], c->cg[2], "inertia", c->inertia[0], c->inertia[1], c->inertia[2],
                         "products", c->products[0], c->products[1], c->products[2], "source",
                         vm->body.model);
  if (ch) json_object_set_new(res, "chassis", ch);
}

frStatus fr_body_section_read(frCfg root, frVehicleModel *vm, void *resolved, frError *err) {
  frBodyRef *r = &vm->body;
  frCfg m;
  frStatus st = fr_cfg_map(root, "body", FR_REQUIRED, &m, err);
  if (st != FR_OK) return st;
  r->on = 1, r->mount_tol = FR_MOUNT_TOL, r->rigid_coupling = -1.0;
  r->dynamic_cutoff_hz = FR_BODY_CUTOFF_HZ;
  r->mount_rotation = FR_MOUNT_ROT_DEFAULT;
  r->step_precision = FR_STEP_PREC_DEFAULT;
  static const char *const rot[] = {"coupled", "rigid", NULL}, *prec[] = {"double", "single", NULL};
  if ((st = fr_cfg_file(m, "model", FR_REQUIRED, r->model, sizeof r->model, err)) ||
      (st = fr_cfg_choice(m, "mount_rotation", FR_OPTIONAL, rot, &r->mount_rotation, err)) ||
      (st = fr_cfg_choice(m, "step_precision", FR_OPTIONAL, prec, &r->step_precision, err)) ||
      (st = fr_cfg_file(m, "modal", FR_OPTIONAL, r->modal, sizeof r->modal, err)) ||
      (st = fr_cfg_real(m, "mount_tol", FR_OPTIONAL, FR_BOUND_POS, &r->mount_tol, err)) ||
      (st = fr_cfg_real(m, "dynamic_cutoff_hz", FR_OPTIONAL, FR_BOUND_NONNEG, &r->dynamic_cutoff_hz,
                        err)))
    return st;
  fr_cfg_mark(m, "model", r->at_model, sizeof r->at_model);
  fr_cfg_mark(m, "modal", r->at_modal, sizeof r->at_modal);
  frBodyFile b = {NULL, NULL};
  st = fr_body_load(m, r->model, &b, err);
  if (st == FR_OK) {
    r->model_fbm = b.mod != NULL;
    r->checksum = b.fe ? b.fe->checksum : b.mod->checksum;
    if (b.mod) r->rigid_coupling = b.mod->rigid_coupling;
    if (b.mod && r->modal[0])
      st = fr_cfg_error(m, "modal", err,
                        "expected no second modal file where body.model is one (%s)", r->model);
  }
  if (st == FR_OK) st = fr_body_mass(m, &b, &vm->chassis, err);
  if (st == FR_OK) st = fr_body_mounts(m, &b, vm, err);
  if (st == FR_OK) st = fr_body_points(m, &b, vm, err);
  if (st == FR_OK) st = fr_body_attachments(m, &b, vm, err);
  if (st == FR_OK && r->modal[0]) st = fr_body_modal(m, &b, vm, err);
  if (st == FR_OK && resolved) fr_body_resolved(vm, resolved);
  fb_fe_free(b.fe);
  fb_modal_free(b.mod);
  return st;
}
