/* Reading a vehicle file: chassis mass properties, the front and rear axles (a corner file
 * each, its offset, anti-roll bar, drive), measurement points; the whole model checked. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehicle_internal.h"

static const char *const fr_corner_names[FR_CORNER_COUNT] = {"FL", "FR", "RL", "RR"};
const char *fr_corner_name(int corner) {
  return corner >= 0 && corner < FR_CORNER_COUNT ? fr_corner_names[corner] : "?";
}

/* The overrides of a vehicle file (each after a key prefix of skip characters): a key
 * front.K or rear.K where K is not one of fr_axle_keys is a key K of that axle's corner file
 * (front.spring.rate=32000). */
typedef struct frVehicleSet {
  const char *const *ov; /* "key=value" strings, NULL-terminated, or NULL */
  size_t skip;           /* characters of key prefix before the vehicle file's keys */
} frVehicleSet;

static const char *const fr_axle_prefix[2] = {"front.", "rear."};
static const char *const fr_axle_keys[] = {"corner", "offset", "anti_roll_bar", "driven"};

/* The axle whose corner file override a is for, or -1 for the vehicle file itself. */
static int fr_set_axle(const char *a, size_t skip) {
  const char *k = a + skip;
  for (int x = 0; x < 2; x++) {
    size_t n = strlen(fr_axle_prefix[x]), len = strcspn(k + n, ".=");
    if (strncmp(k, fr_axle_prefix[x], n) || len == 0) continue;
    for (size_t i = 0; i < sizeof fr_axle_keys / sizeof fr_axle_keys[0]; i++)
      if (strlen(fr_axle_keys[i]) == len && !strncmp(k + n, fr_axle_keys[i], len)) return -1;
    return x;
  }
  return -1;
}

/* The overrides of axle's corner file (NULL-terminated, into a new array), or NULL if none. */
static frStatus fr_axle_set(const frVehicleSet *vs, int axle, const char ***out, frError *err) {
  size_t n = 0, k = 0;
  for (size_t i = 0; vs->ov && vs->ov[i]; i++)
    n += fr_set_axle(vs->ov[i], vs->skip) == axle;
  *out = NULL;
  if (n == 0) return FR_OK;
  const char **l = malloc((n + 1) * sizeof *l);
  if (!l) return fr_error_set(err, FR_ERR_NOMEM, "vehicle: out of memory");
  for (size_t i = 0; vs->ov[i]; i++)
    if (fr_set_axle(vs->ov[i], vs->skip) == axle) l[k++] = vs->ov[i];
  l[k] = NULL;
  *out = l;
  return FR_OK;
}

static frStatus fr_axle_read(frCfg root, const char *key, int axle, const frVehicleSet *vs,
                             frVehicleModel *m, json_t *res, frError *err) {
  frCfg a, bar;
  char path[1024];
  double offset[3] = {0, 0, 0};
  int driven = 0;
  frStatus st;
  if ((st = fr_cfg_map(root, key, FR_REQUIRED, &a, err)) ||
      (st = fr_cfg_file(a, "corner", FR_REQUIRED, path, sizeof path, err)) ||
      (st = fr_cfg_reals(a, "offset", FR_REQUIRED, 3, FR_BOUND_ANY, offset, err)) ||
      (st = fr_cfg_bool(a, "driven", FR_OPTIONAL, &driven, err)))
    return st;
  m->driven_set[axle] = fr_cfg_has(a, "driven");
  fr_cfg_mark(a, "driven", m->driven_at[axle], sizeof m->driven_at[axle]);
  m->arb_on[axle] = fr_cfg_has(a, "anti_roll_bar");
  if (m->arb_on[axle]) {
    if ((st = fr_cfg_map(a, "anti_roll_bar", FR_REQUIRED, &bar, err)) ||
        (st = fr_arb_read(bar, &m->arb[axle], err)))
      return st;
  }
  const char *names[2] = {fr_corner_names[2 * axle], fr_corner_names[2 * axle + 1]};
  void *cres = NULL;
  const char **cov = NULL;
  if ((st = fr_axle_set(vs, axle, &cov, err))) return st;
  st = fr_corner_file_load(path, cov, vs->skip + strlen(fr_axle_prefix[axle]), offset, names,
                           &m->corner[2 * axle], &m->corner[2 * axle + 1], &cres, err);
  free(cov);
  if (st != FR_OK) return st;
  m->corner[2 * axle].driven = m->corner[2 * axle + 1].driven = driven;
  if (cres) json_object_set_new(res, axle == 0 ? "front_corner" : "rear_corner", cres);
  return FR_OK;
}

/* Determinant of the symmetric 3x3 {a00 a11 a22 a01 a02 a12}. */
static double fr_sym_det(const double a[6]) {
  return a[0] * (a[1] * a[2] - a[5] * a[5]) - a[3] * (a[3] * a[2] - a[5] * a[4]) +
         a[4] * (a[3] * a[5] - a[1] * a[4]);
}

int fr_inertia_valid(const double I[6]) {
  for (int k = 0; k < 6; k++)
    if (!isfinite(I[k])) return 0;
  /* positive definite: leading principal minors */
  if (!(I[0] > 0.0) || !(I[0] * I[1] - I[3] * I[3] > 0.0) || !(fr_sym_det(I) > 0.0)) return 0;
  /* the second moment of the mass J = tr(I)/2 1 - I positive semidefinite (all principal
     minors >= 0): the principal moments obey the triangle inequality */
  double h = 0.5 * (I[0] + I[1] + I[2]), tol = 1e-9 * h;
  double J[6] = {h - I[0], h - I[1], h - I[2], -I[3], -I[4], -I[5]};
  if (J[0] < -tol || J[1] < -tol || J[2] < -tol) return 0;
  tol *= h;
  if (J[0] * J[1] - J[3] * J[3] < -tol || J[0] * J[2] - J[4] * J[4] < -tol ||
      J[1] * J[2] - J[5] * J[5] < -tol)
    return 0;
  return fr_sym_det(J) >= -tol * h;
}

frStatus fr_inertia_check(frCfg m, const char *key, const double I[3], frError *err) {
  const double t[6] = {I[0], I[1], I[2], 0.0, 0.0, 0.0};
  if (fr_inertia_valid(t)) return FR_OK;
  return fr_cfg_error(m, key, err,
                      "expected principal moments of a real body (each at most the sum of the "
                      "other two), found [%g, %g, %g] kg m^2",
                      I[0], I[1], I[2]);
}

/* The sane box around the vehicle that body points must lie in: from the rear wheel centres
 * less FR_BOX_MARGIN to the front ones plus it, |y| up to the wheel centres' plus it, z from
 * the ground to FR_BOX_HEIGHT. */
#define FR_BOX_MARGIN 1.5 /* [m] */
#define FR_BOX_HEIGHT 3.0 /* [m] */
static void fr_vehicle_box(const frVehicleModel *m, double lo[3], double hi[3]) {
  double ymax = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    ymax = fmax(ymax, fabs(m->corner[i].hp[FR_HP_WHEEL_CENTRE][1]));
  lo[0] = fmin(m->corner[2].hp[FR_HP_WHEEL_CENTRE][0], m->corner[3].hp[FR_HP_WHEEL_CENTRE][0]) -
          FR_BOX_MARGIN;
  hi[0] = fmax(m->corner[0].hp[FR_HP_WHEEL_CENTRE][0], m->corner[1].hp[FR_HP_WHEEL_CENTRE][0]) +
          FR_BOX_MARGIN;
  lo[1] = -ymax - FR_BOX_MARGIN, hi[1] = ymax + FR_BOX_MARGIN;
  lo[2] = 0.0, hi[2] = FR_BOX_HEIGHT;
}

static frStatus fr_box_check(frCfg m, const char *key, const double lo[3], const double hi[3],
                             const double r[3], frError *err) {
  for (int k = 0; k < 3; k++)
    if (!(r[k] >= lo[k] && r[k] <= hi[k]))
      return fr_cfg_error(m, key, err,
                          "expected a point on the vehicle, within x [%g, %g], y [%g, %g], "
                          "z [%g, %g] m (%g m beyond the wheel centres, ground to roof), found "
                          "[%g, %g, %g] m",
                          lo[0], hi[0], lo[1], hi[1], lo[2], hi[2], FR_BOX_MARGIN, r[0], r[1],
                          r[2]);
  return FR_OK;
}

/* wheelbase against the wheel centres the axle offsets and corner files give. */
static frStatus fr_wheelbase_check(frCfg root, const frVehicleModel *m, frError *err) {
  const double(*fl)[3] = m->corner[0].hp, (*rl)[3] = m->corner[2].hp;
  double wb = fl[FR_HP_WHEEL_CENTRE][0] - rl[FR_HP_WHEEL_CENTRE][0];
  if (fabs(wb - m->wheelbase) <= FR_WHEELBASE_TOL) return FR_OK;
  frCfg f, r;
  char fm[512], rm[512];
  fr_cfg_map(root, "front", FR_REQUIRED, &f, err);
  fr_cfg_map(root, "rear", FR_REQUIRED, &r, err);
  fr_cfg_mark(f, "offset", fm, sizeof fm);
  fr_cfg_mark(r, "offset", rm, sizeof rm);
  return fr_cfg_error(root, "wheelbase", err,
                      "expected the distance of the front and rear wheel centres, %g m from "
                      "front.offset (%s) and rear.offset (%s) with the corner files' "
                      "hardpoints.wheel_centre (tolerance %g m), found %g m",
                      wb, fm, rm, FR_WHEELBASE_TOL, m->wheelbase);
}

/* Whole-vehicle checks: wheelbase, chassis inertia and centre of mass, measurement points. */
static frStatus fr_vehicle_checks(frCfg root, frCfg ch, const frVehicleModel *m, frError *err) {
  frStatus st;
  if ((st = fr_wheelbase_check(root, m, err)) ||
      (st = fr_inertia_check(ch, "inertia", m->chassis.inertia, err)))
    return st;
  double lo[3], hi[3];
  fr_vehicle_box(m, lo, hi);
  if ((st = fr_box_check(ch, "cg", lo, hi, m->chassis.cg, err))) return st;
  frCfg p;
  fr_cfg_map(root, "points", FR_REQUIRED, &p, err);
  for (size_t i = 0; i < m->npoint; i++)
    if ((st = fr_box_check(p, m->point[i].name, lo, hi, m->point[i].r, err))) return st;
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

/* A vehicle with a body section: no chassis or points of its own (the body model gives them). */
static frStatus fr_vehicle_doc_body(frCfg root, frVehicleModel *m, json_t *res, frError *err) {
  static const char *const own[] = {"chassis", "points"};
  for (size_t i = 0; i < 2; i++)
    if (fr_cfg_has(root, own[i]))
      return fr_cfg_error(root, own[i], err,
                          "expected no %s where the vehicle has a body section (the body model "
                          "gives the chassis's mass properties, body.points the measurement "
                          "points)",
                          own[i]);
  frStatus st = fr_body_section_read(root, m, res, err);
  if (st == FR_OK) st = fr_wheelbase_check(root, m, err);
  return st;
}

/* A vehicle of one axle (a K&C vehicle: flexride kc, not a run): no body section, no
 * measurement points needed (read where given), the chassis's inertia checked. */
static frStatus fr_vehicle_doc_axle(frCfg root, frCfg ch, int body, frVehicleModel *m,
                                    frError *err) {
  if (body)
    return fr_cfg_error(root, "body", err,
                        "expected no body section on a vehicle of one axle (%s only)",
                        m->axle_on[0] ? "front" : "rear");
  frStatus st = fr_inertia_check(ch, "inertia", m->chassis.inertia, err);
  if (st == FR_OK && fr_cfg_has(root, "points")) st = fr_points_read(root, m, err);
  return st;
}

static frStatus fr_vehicle_doc(frDoc *doc, const frVehicleSet *vs, frVehicleModel *m, json_t *res,
                               frError *err) {
  frCfg root = fr_doc_root(doc), ch;
  frStatus st;
  int body = fr_cfg_has(root, "body");
  if ((st = fr_cfg_expect_kind(root, "wheelbase", "vehicle file", err))) return st;
  if (!body &&
      ((st = fr_cfg_map(root, "chassis", FR_REQUIRED, &ch, err)) ||
       (st = fr_cfg_real(ch, "mass", FR_REQUIRED, FR_BOUND_POS, &m->chassis.mass, err)) ||
       (st = fr_cfg_reals(ch, "inertia", FR_REQUIRED, 3, FR_BOUND_POS, m->chassis.inertia, err)) ||
       (st = fr_cfg_reals(ch, "cg", FR_REQUIRED, 3, FR_BOUND_ANY, m->chassis.cg, err))))
    return st;
  if (!body) fr_cfg_mark(ch, "mass", m->at_mass, sizeof m->at_mass);
  if ((st = fr_cfg_real(root, "wheelbase", FR_REQUIRED, FR_BOUND_POS, &m->wheelbase, err)))
    return st;
  char name[128] = ""; /* recorded as read even when the optional key is absent */
  if ((st = fr_cfg_string(root, "name", FR_OPTIONAL, name, sizeof name, err))) return st;
  static const char *const axles[2] = {"front", "rear"};
  for (int a = 0; a < 2; a++) {
    m->axle_on[a] = fr_cfg_has(root, axles[a]);
    if (m->axle_on[a] && (st = fr_axle_read(root, axles[a], a, vs, m, res, err))) return st;
  }
  if (!m->axle_on[0] && !m->axle_on[1])
    return fr_cfg_error(root, "front", err, "expected a front or a rear axle, found neither");
  if (!m->axle_on[0] || !m->axle_on[1]) return fr_vehicle_doc_axle(root, ch, body, m, err);
  if (body) return fr_vehicle_doc_body(root, m, res, err);
  if ((st = fr_points_read(root, m, err))) return st;
  return fr_vehicle_checks(root, ch, m, err);
}

frStatus fr_vehicle_model_load(const char *path, const char *const *overrides, frVehicleModel **out,
                               frError *err) {
  return fr_vehicle_model_load_at(path, overrides, 0, out, err);
}

frStatus fr_vehicle_model_load_at(const char *path, const char *const *overrides, size_t skip,
                                  frVehicleModel **out, frError *err) {
  *out = NULL;
  frVehicleModel *m = calloc(1, sizeof *m);
  if (!m) return fr_error_set(err, FR_ERR_NOMEM, "vehicle: out of memory");
  snprintf(m->path, sizeof m->path, "%s", path);
  frDoc *doc = NULL;
  frStatus st = fr_doc_load(path, &doc, err);
  frVehicleSet vs = {overrides, skip};
  for (size_t i = 0; st == FR_OK && overrides && overrides[i]; i++)
    if (fr_set_axle(overrides[i], skip) < 0) st = fr_doc_set_at(doc, overrides[i], skip, err);
  json_t *corners = json_object();
  if (st == FR_OK) st = fr_vehicle_doc(doc, &vs, m, corners, err);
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
  fr_vehicle_forces_free(m);
  free(m);
}

frStatus fr_vehicle_model_variant(const frVehicleModel *m, int rigid_joints, int arb_off,
                                  frVehicleModel **out, frError *err) {
  frVehicleModel *c = malloc(sizeof *c);
  *out = c;
  if (!c) return fr_error_set(err, FR_ERR_NOMEM, "vehicle model: out of memory");
  memcpy(c, m, sizeof *c);
  c->resolved = NULL;
  frStatus st = fr_vehicle_forces_copy(c, err);
  if (st) {
    fr_vehicle_model_free(c);
    *out = NULL;
    return st;
  }
  c->rigid_joints = rigid_joints;
  for (int a = 0; a < 2; a++)
    if (arb_off & (1 << a)) c->arb_on[a] = 0;
  c->resolved = m->resolved ? json_incref(m->resolved) : NULL;
  return FR_OK;
}

double fr_vehicle_model_mass(const frVehicleModel *m) {
  double s = m->chassis.mass;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(m, i)) continue;
    const frCornerModel *c = &m->corner[i];
    s += fr_corner_mass(c);
  }
  return s;
}

frStatus fr_vehicle_model_copy_with_chassis(const frVehicleModel *m, double mass,
                                            const double cg[3], const double inertia[6],
                                            frVehicleModel **out, frError *err) {
  const double *I = inertia;
  *out = NULL;
  if (!(mass > 0.0) || !fr_inertia_valid(I))
    return fr_error_set(err, FR_ERR_INPUT,
                        "chassis mass properties: expected mass > 0 and a positive definite "
                        "inertia whose principal moments obey the triangle inequality, found "
                        "mass %g kg, inertia [%g %g %g %g %g %g] kg m^2",
                        mass, I[0], I[1], I[2], I[3], I[4], I[5]);
  frVehicleModel *c = malloc(sizeof *c);
  if (!c) return fr_error_set(err, FR_ERR_NOMEM, "vehicle model: out of memory");
  memcpy(c, m, sizeof *c);
  c->resolved = NULL;
  frStatus st = fr_vehicle_forces_copy(c, err);
  if (st) {
    fr_vehicle_model_free(c);
    return st;
  }
  c->chassis.mass = mass;
  for (int k = 0; k < 3; k++) {
    c->chassis.cg[k] = cg[k];
    c->chassis.inertia[k] = I[k];
    c->chassis.products[k] = I[3 + k];
  }
  /* its own resolved values: the file's, with the chassis the copy carries (a summary of a
     run on the copy states the mass properties it ran with) */
  c->resolved = m->resolved ? json_deep_copy(m->resolved) : NULL;
  json_t *ch = json_pack("{s:f,s:[f,f,f],s:[f,f,f],s:[f,f,f]}", "mass", mass, "cg", cg[0], cg[1],
                         cg[2], "inertia", I[0], I[1], I[2], "products", I[3], I[4], I[5]);
  if ((m->resolved && !c->resolved) || !ch ||
      (c->resolved && json_object_set_new(c->resolved, "chassis", ch) != 0)) {
    if (ch && !c->resolved) json_decref(ch);
    if (c->resolved) json_decref(c->resolved);
    c->resolved = NULL;
    fr_vehicle_model_free(c);
    return fr_error_set(err, FR_ERR_NOMEM, "vehicle model: out of memory");
  }
  if (!c->resolved) json_decref(ch);
  *out = c;
  return FR_OK;
}
