/* Settling to static equilibrium: the vehicle at rest on the road under gravity, with ODE's
 * velocity damping on every body, stepped until the chassis and wheel velocities are below a
 * tolerance; then the damping is removed. The caller sets the speed afterwards. */
#include <math.h>

#include "vehicle_internal.h"

static double fr_max_speed(const frVehicle *v) {
  double m = 0.0;
  dBodyID b[1 + 4 * FR_CORNER_COUNT];
  b[0] = v->chassis;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    b[1 + 4 * i] = v->c[i].lca, b[2 + 4 * i] = v->c[i].knuckle;
    b[3 + 4 * i] = v->c[i].rod, b[4 + 4 * i] = v->c[i].wheel;
  }
  for (size_t k = 0; k < sizeof b / sizeof b[0]; k++) {
    const dReal *vel = dBodyGetLinearVel(b[k]);
    for (int j = 0; j < 3; j++) m = fmax(m, fabs(vel[j]));
  }
  return m;
}

frStatus fr_vehicle_settle(frVehicle *v, const frRoad *road, double h, double t_max, double tol,
                           double *t_used, frError *err) {
  dWorldSetLinearDamping(v->world, 0.02);
  dWorldSetAngularDamping(v->world, 0.02);
  double t = 0.0;
  frStatus st = FR_OK;
  int quiet_steps = 0;
  while (t < t_max && st == FR_OK) {
    st = fr_vehicle_step(v, road, t, h, err);
    t += h;
    quiet_steps = fr_max_speed(v) < tol ? quiet_steps + 1 : 0;
    if (t > 0.5 && quiet_steps > (int)(0.1 / h)) break;
  }
  dWorldSetLinearDamping(v->world, 0.0);
  dWorldSetAngularDamping(v->world, 0.0);
  if (t_used) *t_used = t;
  if (st == FR_OK) fr_vehicle_forces(v, road, t, 0.0, err);
  return st;
}
