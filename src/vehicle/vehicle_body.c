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

/* body.mounts: {FL: id, FR: id, RL: id, RR: id}, each at its strut-top hard point. */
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
                          "expected the %s mount node at the corner's strut-top hard point "
                          "[%g, %g, %g] m (body.mount_tol %g m), found node %ld at [%g, %g, %g] "
                          "m, %.4g m away",
                          c, hp[0], hp[1], hp[2], vm->body.mount_tol, id, xyz[0], xyz[1], xyz[2],
                          dist);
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
  for (int i = 0; i < FR_CORNER_COUNT + (int)vm->npoint && st == FR_OK; i++) {
    int id = i < FR_CORNER_COUNT ? r->mount[i] : r->point[i - FR_CORNER_COUNT];
    double xyz[3];
    if (!fr_body_node(&f, id, xyz))
      st = fr_cfg_error(m, "modal", err,
                        "expected shapes at node %d (a mount or point of the body "
                        "section), found none in %s",
                        id, r->modal);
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
  if ((st = fr_cfg_file(m, "model", FR_REQUIRED, r->model, sizeof r->model, err)) ||
      (st = fr_cfg_file(m, "modal", FR_OPTIONAL, r->modal, sizeof r->modal, err)) ||
      (st = fr_cfg_real(m, "mount_tol", FR_OPTIONAL, FR_BOUND_POS, &r->mount_tol, err)))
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
  if (st == FR_OK && r->modal[0]) st = fr_body_modal(m, &b, vm, err);
  if (st == FR_OK && resolved) fr_body_resolved(vm, resolved);
  fb_fe_free(b.fe);
  fb_modal_free(b.mod);
  return st;
}
