/* 6-axis linear bushing: stiffness and damping per axis (x y z translation, rx ry rz small
 * rotation) in the bushing frame (the load itself, fr_bushing_load, is inline in
 * vehicle_internal.h). The top mounts are bushings between strut rod and chassis. */
#include "vehicle_internal.h"

frStatus fr_bushing_read(frCfg m, frBushingModel *b, frError *err) {
  frStatus st;
  if ((st = fr_cfg_reals(m, "stiffness", FR_REQUIRED, 6, FR_BOUND_NONNEG, b->k, err))) return st;
  /* the bushing holds its body: no free translation */
  for (int k = 0; k < 3; k++)
    if (!(b->k[k] > 0.0))
      return fr_cfg_error(m, "stiffness", err,
                          "expected translational stiffnesses x y z > 0 N/m (the bushing holds "
                          "its body), found %g N/m along %c",
                          b->k[k], "xyz"[k]);
  return fr_cfg_reals(m, "damping", FR_REQUIRED, 6, FR_BOUND_NONNEG, b->c, err);
}
