/* Driver: constant speed by a PI controller on the drive torque, split equally over the
 * driven wheels, with a rolling-resistance feed-forward as the integrator's start. */
#include "flexride/vehicle.h"
#include "sim_internal.h"

void fr_driver_init(frDriver *d, double v_ref, double kp, double ki, double t_ff) {
  d->v_ref = v_ref;
  d->kp = kp;
  d->ki = ki;
  d->integral = ki > 0.0 ? t_ff / ki : 0.0;
  d->torque = t_ff;
}

double fr_driver_update(frDriver *d, double v, double h) {
  double e = d->v_ref - v;
  d->integral += e * h;
  d->torque = d->kp * e + d->ki * d->integral;
  return d->torque;
}
