/* Reading a vehicle file: chassis mass properties, the front and rear axles (a corner file
 * each, its offset, anti-roll bar, drive), measurement points; the whole model checked. */
#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehicle_internal.h"

static const char *const fr_corner_names[FR_CORNER_COUNT] = {"FL", "FR", "RL", "RR"};
const char *fr_corner_name(int corner) {
  return corner >= 0 && corner < FR_CORNER_COUNT ? fr_corner_names[corner] : "?";
}

static frStatus fr_axle_read(frCfg root, const char *key, int axle, frVehicleModel *m,
                             json_t *res, frError *err) {
  frCfg a, bar;
  char path[1024];
  double offset[3] = {0, 0, 0};
  int driven = 0;
  frStatus st;
  if ((st = fr_cfg_map(root, key, FR_REQUIRED, &a, err)) ||
      (st = fr_cfg_path(a, "corner", FR_REQUIRED, path, sizeof path, err)) ||
      (st = fr_cfg_reals(a, "offset", FR_REQUIRED, 3, FR_BOUND_ANY, offset, err)) ||
      (st = fr_cfg_bool(a, "driven", FR_OPTIONAL, &driven, err)))
    return st;
  m->arb_on[axle] = fr_cfg_has(a, "anti_roll_bar");
  if (m->arb_on[axle]) {
    if ((st = fr_cfg_map(a, "anti_roll_bar", FR_REQUIRED, &bar, err)) ||
        (st = fr_arb_read(bar, &m->arb[axle], err)))
      return st;
  }
  const char *names[2] = {fr_corner_names[2 * axle], fr_corner_names[2 * axle + 1]};
  void *cres = NULL;
  st = fr_corner_file_load(path, offset, names, &m->corner[2 * axle], &m->corner[2 * axle + 1],
                           &cres, err);
  if (st != FR_OK) return st;
  m->corner[2 * axle].driven = m->corner[2 * axle + 1].driven = driven;
  if (cres) json_object_set_new(res, axle == 0 ? "front_corner" : "rear_corner", cres);
  return FR_OK;
}

static frStatus fr_points_read(frCfg root, frVehicleModel *m, frError *err) {
  static const char *const names[] = {"driver_seat", "rear_seat", "steering_wheel", "floor"};
  frCfg p;
  frStatus st = fr_cfg_map(root, "points", FR_REQUIRED, &p, err);
  if (st != FR_OK) return st;
  m->npoint = 0;
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    frMeasPoint *q = &m->point[m->npoint];
    if ((st = fr_cfg_reals(p, names[i], FR_REQUIRED, 3, FR_BOUND_ANY, q->r, err))) return st;
    snprintf(q->name, sizeof q->name, "%s", names[i]);
    m->npoint++;
  }
  return FR_OK;
}

static frStatus fr_vehicle_doc(frDoc *doc, frVehicleModel *m, json_t *res, frError *err) {
  frCfg root = fr_doc_root(doc), ch;
  frStatus st;
  if ((st = fr_cfg_map(root, "chassis", FR_REQUIRED, &ch, err)) ||
      (st = fr_cfg_real(ch, "mass", FR_REQUIRED, FR_BOUND_POS, &m->chassis.mass, err)) ||
      (st = fr_cfg_reals(ch, "inertia", FR_REQUIRED, 3, FR_BOUND_POS, m->chassis.inertia, err)) ||
      (st = fr_cfg_reals(ch, "cg", FR_REQUIRED, 3, FR_BOUND_ANY, m->chassis.cg, err)) ||
      (st = fr_cfg_real(root, "wheelbase", FR_REQUIRED, FR_BOUND_POS, &m->wheelbase, err)))
    return st;
  char name[128];
  if ((st = fr_cfg_string(root, "name", FR_OPTIONAL, name, sizeof name, err))) return st;
  if ((st = fr_axle_read(root, "front", 0, m, res, err)) ||
      (st = fr_axle_read(root, "rear", 1, m, res, err)))
    return st;
  return fr_points_read(root, m, err);
}

frStatus fr_vehicle_model_load(const char *path, const char *const *overrides,
                               frVehicleModel **out, frError *err) {
  *out = NULL;
  frVehicleModel *m = calloc(1, sizeof *m);
  if (!m) return fr_error_set(err, FR_ERR_NOMEM, "vehicle: out of memory");
  snprintf(m->path, sizeof m->path, "%s", path);
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(path, &doc, err);
  for (size_t i = 0; st == FR_OK && overrides && overrides[i]; i++)
    st = fr_doc_set(doc, overrides[i], err);
  json_t *corners = json_object();
  if (st == FR_OK) st = fr_vehicle_doc(doc, m, corners, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  if (st == FR_OK) {
    json_t *res = fr_doc_resolved_json(doc);
    if (!res) res = json_object();
    json_object_update(res, corners);
    m->resolved = res;
  }
  json_decref(corners);
  fr_doc_free(doc);
  if (st != FR_OK) {
    fr_vehicle_model_free(m);
    return st;
  }
  *out = m;
  return FR_OK;
}

void fr_vehicle_model_free(frVehicleModel *m) {
  if (!m) return;
  if (m->resolved) json_decref(m->resolved);
  free(m);
}

double fr_vehicle_model_mass(const frVehicleModel *m) {
  double s = m->chassis.mass;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &m->corner[i];
    s += c->lca.mass + c->knuckle.mass + c->rod.mass + c->wheel.mass;
  }
  return s;
}

frStatus fr_vehicle_model_set_chassis(frVehicleModel *m, double mass, const double cg[3],
                                      const double inertia[6], frError *err) {
  const double *I = inertia;
  /* positive definite: leading principal minors of [[Ixx Ixy Ixz] [Ixy Iyy Iyz] [Ixz Iyz Izz]] */
  double m1 = I[0], m2 = I[0] * I[1] - I[3] * I[3];
  double m3 = I[0] * (I[1] * I[2] - I[5] * I[5]) - I[3] * (I[3] * I[2] - I[5] * I[4]) +
              I[4] * (I[3] * I[5] - I[1] * I[4]);
  if (!(mass > 0.0) || !(m1 > 0.0) || !(m2 > 0.0) || !(m3 > 0.0))
    return fr_error_set(err, FR_ERR_INPUT,
                        "chassis mass properties: expected mass > 0 and a positive definite "
                        "inertia, found mass %g kg, inertia [%g %g %g %g %g %g] kg m^2",
                        mass, I[0], I[1], I[2], I[3], I[4], I[5]);
  m->chassis.mass = mass;
  for (int k = 0; k < 3; k++) {
    m->chassis.cg[k] = cg[k];
    m->chassis.inertia[k] = I[k];
    m->chassis.products[k] = I[3 + k];
  }
  return FR_OK;
}
