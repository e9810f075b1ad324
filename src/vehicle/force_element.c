/* Force elements behind their table of operations: the registry of every implementation, the
 * choice by "model:", the readers of each kind (its common keys, then the implementation's),
 * the derivatives' central-difference fallback, and the ownership of the parameters. */
#include <stdlib.h>
#include <string.h>

#include "vehicle_internal.h"

const frForceOps *const fr_force_models[] = {
    &fr_spring_linear_ops, &fr_spring_curve_ops,   &fr_spring_progressive_ops, &fr_damper_table_ops,
    &fr_stop_poly_ops,     &fr_bushing_linear_ops, &fr_arb_torsion_ops,        NULL};

#define FR_FORCE_MODELS_MAX 16

const frForceOps *fr_force_ops_find(int kind, const char *name) {
  for (size_t i = 0; fr_force_models[i]; i++)
    if (fr_force_models[i]->kind == kind && (!name || strcmp(fr_force_models[i]->name, name) == 0))
      return fr_force_models[i];
  return NULL;
}

frStatus fr_force_elem_read(frCfg m, int kind, const char *dflt, void *elem, frForceElem *e,
                            frError *err) {
  const char *names[FR_FORCE_MODELS_MAX + 1];
  const frForceOps *ops[FR_FORCE_MODELS_MAX];
  int n = 0, pick = 0;
  for (size_t i = 0; fr_force_models[i] && n < FR_FORCE_MODELS_MAX; i++)
    if (fr_force_models[i]->kind == kind) {
      if (dflt && strcmp(fr_force_models[i]->name, dflt) == 0) pick = n;
      ops[n] = fr_force_models[i], names[n++] = fr_force_models[i]->name;
    }
  names[n] = NULL;
  /* read only where given: the resolved values of a file without it stay as they were */
  frStatus st = FR_OK;
  if (fr_cfg_has(m, "model") && (st = fr_cfg_choice(m, "model", FR_REQUIRED, names, &pick, err)))
    return st;
  e->p = calloc(1, ops[pick]->size ? ops[pick]->size : 1);
  if (!e->p) return fr_error_set(err, FR_ERR_NOMEM, "force element: out of memory");
  e->ops = ops[pick];
  if ((st = e->ops->read(m, elem, e->p, err))) return st;
  return e->ops->check ? e->ops->check(m, e->p, err) : FR_OK;
}

void fr_force_deriv_central(const frForceElem *e, const double *x, const double *v, double *dfdx,
                            double *dfdv) {
  int n = e->ops->dim;
  double xp[6], vp[6], fp[6], fm[6];
  for (int j = 0; j < n; j++)
    xp[j] = x[j], vp[j] = v[j];
  for (int j = 0; j < 2 * n; j++) {
    double *q = j < n ? &xp[j] : &vp[j - n];
    double q0 = *q, h = (j < n ? FR_FORCE_DX : FR_FORCE_DV) * (1.0 + (q0 < 0 ? -q0 : q0));
    *q = q0 + h;
    e->ops->force(e->p, xp, vp, fp);
    *q = q0 - h;
    e->ops->force(e->p, xp, vp, fm);
    *q = q0;
    double *d = j < n ? dfdx : dfdv;
    for (int i = 0; i < n; i++)
      d[i * n + j % n] = (fp[i] - fm[i]) / (2.0 * h);
  }
}

void fr_force_deriv(const frForceElem *e, const double *x, const double *v, double *dfdx,
                    double *dfdv) {
  if (e->ops->deriv)
    e->ops->deriv(e->p, x, v, dfdx, dfdv);
  else
    fr_force_deriv_central(e, x, v, dfdx, dfdv);
}

frStatus fr_force_elem_copy(frForceElem *e, frError *err) {
  if (!e->p) return FR_OK;
  void *p = malloc(e->ops->size ? e->ops->size : 1);
  if (!p) {
    e->p = NULL, e->ops = NULL;
    return fr_error_set(err, FR_ERR_NOMEM, "force element: out of memory");
  }
  memcpy(p, e->p, e->ops->size);
  e->p = p;
  return FR_OK;
}

void fr_force_elem_free(frForceElem *e) {
  free(e->p);
  e->p = NULL, e->ops = NULL;
}

/* The elements a corner holds. */
static int fr_corner_elems(frCornerModel *c, frForceElem *e[6]) {
  e[0] = &c->spring.e, e[1] = &c->damper.e, e[2] = &c->bump.e, e[3] = &c->rebound.e;
  e[4] = &c->top_mount.e, e[5] = &c->lca_bushing.e;
  return 6;
}

frStatus fr_corner_forces_copy(frCornerModel *c, frError *err) {
  frForceElem *e[6];
  int n = fr_corner_elems(c, e);
  frStatus st = FR_OK;
  /* every element copied or emptied, so c never shares what another holds */
  for (int i = 0; i < n; i++) {
    if (st == FR_OK)
      st = fr_force_elem_copy(e[i], err);
    else
      e[i]->p = NULL, e[i]->ops = NULL;
  }
  /* and the tire's contact parameters */
  if (st == FR_OK) return fr_tire_params_copy(&c->tire, err);
  c->tire.contact = NULL;
  return st;
}

void fr_corner_forces_free(frCornerModel *c) {
  frForceElem *e[6];
  int n = fr_corner_elems(c, e);
  for (int i = 0; i < n; i++)
    fr_force_elem_free(e[i]);
  fr_tire_params_free(&c->tire);
}

frStatus fr_vehicle_forces_copy(frVehicleModel *m, frError *err) {
  frStatus st = FR_OK, s;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if ((s = fr_corner_forces_copy(&m->corner[i], err)) && st == FR_OK) st = s;
  for (int a = 0; a < 2; a++)
    if ((s = fr_force_elem_copy(&m->arb[a].e, err)) && st == FR_OK) st = s;
  return st;
}

void fr_vehicle_forces_free(frVehicleModel *m) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    fr_corner_forces_free(&m->corner[i]);
  for (int a = 0; a < 2; a++)
    fr_force_elem_free(&m->arb[a].e);
}

/* ---- the readers of each kind: common keys, then the implementation ---- */
frStatus fr_spring_read(frCfg m, frSpringModel *s, frError *err) {
  frStatus st;
  s->preload = 0.0, s->rate = 0.0;
  if ((st = fr_cfg_real(m, "free_length", FR_REQUIRED, FR_BOUND_POS, &s->free_length, err)))
    return st;
  if ((st = fr_cfg_real(m, "preload", FR_OPTIONAL, FR_BOUND_ANY, &s->preload, err))) return st;
  const char *dflt = fr_cfg_has(m, "curve") ? "curve" : "linear";
  return fr_force_elem_read(m, FR_FORCE_SPRING, dflt, s, &s->e, err);
}

frStatus fr_damper_read(frCfg m, frDamperModel *d, frError *err) {
  d->slope_max = 0.0;
  return fr_force_elem_read(m, FR_FORCE_DAMPER, NULL, d, &d->e, err);
}

frStatus fr_stop_read(frCfg m, frStopModel *s, frError *err) {
  frStatus st;
  if ((st = fr_cfg_real(m, "clearance", FR_REQUIRED, FR_BOUND_NONNEG, &s->clearance, err)))
    return st;
  return fr_force_elem_read(m, FR_FORCE_STOP, NULL, s, &s->e, err);
}

frStatus fr_bushing_read(frCfg m, frBushingModel *b, frError *err) {
  return fr_force_elem_read(m, FR_FORCE_BUSHING, NULL, b, &b->e, err);
}

frStatus fr_arb_read(frCfg m, frArbModel *a, frError *err) {
  return fr_force_elem_read(m, FR_FORCE_ARB, NULL, a, &a->e, err);
}
