/* 6-axis linear bushing ("linear", the default): stiffness and damping per axis (x y z
 * translation, rx ry rz small rotation) in the bushing frame, f = -(K d + C w). The top
 * mounts are bushings between strut rod and chassis. */
#include <stdlib.h>
#include <string.h>

#include "vehicle_internal.h"

typedef struct frBushingLinear {
  double k[6]; /* stiffness x y z [N/m], rx ry rz [N m/rad] */
  double c[6]; /* damping x y z [N s/m], rx ry rz [N m s/rad] */
} frBushingLinear;

static frStatus fr_bushing_linear_read(frCfg m, void *elem, void *p, frError *err) {
  frBushingLinear *b = p;
  frBushingModel *e = elem;
  frStatus st;
  if ((st = fr_cfg_reals(m, "stiffness", FR_REQUIRED, 6, FR_BOUND_NONNEG, b->k, err))) return st;
  /* the bushing holds its body: no free translation */
  for (int k = 0; k < 3; k++)
    if (!(b->k[k] > 0.0))
      return fr_cfg_error(m, "stiffness", err,
                          "expected translational stiffnesses x y z > 0 N/m (the bushing holds "
                          "its body), found %g N/m along %c",
                          b->k[k], "xyz"[k]);
  st = fr_cfg_reals(m, "damping", FR_REQUIRED, 6, FR_BOUND_NONNEG, b->c, err);
  memcpy(e->k, b->k, sizeof e->k);
  memcpy(e->c, b->c, sizeof e->c);
  return st;
}

static void fr_bushing_linear_force(const void *p, const double *d, const double *w, double *f) {
  const frBushingLinear *b = p;
  for (int k = 0; k < 6; k++)
    f[k] = -(b->k[k] * d[k] + b->c[k] * w[k]);
}

static void fr_bushing_linear_deriv(const void *p, const double *d, const double *w, double *dfdx,
                                    double *dfdv) {
  const frBushingLinear *b = p;
  (void)d, (void)w;
  for (int i = 0; i < 36; i++)
    dfdx[i] = dfdv[i] = 0.0;
  for (int k = 0; k < 6; k++)
    dfdx[7 * k] = -b->k[k], dfdv[7 * k] = -b->c[k];
}

const frForceOps fr_bushing_linear_ops = {.name = "linear",
                                          .kind = FR_FORCE_BUSHING,
                                          .dim = 6,
                                          .size = sizeof(frBushingLinear),
                                          .read = fr_bushing_linear_read,
                                          .force = fr_bushing_linear_force,
                                          .deriv = fr_bushing_linear_deriv};

frStatus fr_bushing_linear_set(frBushingModel *b, frError *err) {
  frBushingLinear *p = malloc(sizeof *p);
  if (!p) return fr_error_set(err, FR_ERR_NOMEM, "bushing: out of memory");
  memcpy(p->k, b->k, sizeof p->k);
  memcpy(p->c, b->c, sizeof p->c);
  fr_force_elem_free(&b->e);
  b->e.ops = &fr_bushing_linear_ops, b->e.p = p;
  return FR_OK;
}
