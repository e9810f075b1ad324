/* Settling to static equilibrium: the vehicle at rest on the road under gravity, with ODE's
 * velocity damping on every body, stepped until all relative velocities are below a
 * tolerance; then the damping is removed. The caller sets the speed afterwards. A settle that
 * has not met its tolerance by t_max fails, naming the body that still moves. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vehicle_internal.h"

/* Largest body speed relative to the chassis, and the chassis's own vertical and angular
 * rates (a free-rolling vehicle may creep along x without leaving equilibrium); *which gets
 * the body: 0 the chassis, 1 + 3 corner + (0 lower arm, 1 knuckle, 2 strut rod). A
 * non-finite speed counts as infinite. */
static double fr_max_speed(const frVehicle *v, int *which) {
  const dReal *vc = dBodyGetLinearVel(v->chassis), *wc = dBodyGetAngularVel(v->chassis);
  double m = fabs(vc[2]);
  for (int j = 0; j < 3; j++)
    m = fmax(m, fabs(wc[j]));
  if (!isfinite(m)) m = INFINITY;
  int w = 0;
  dBodyID b[1 + 3 * FR_CORNER_COUNT];
  b[0] = v->chassis;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    b[1 + 3 * i] = v->c[i].lca, b[2 + 3 * i] = v->c[i].knuckle, b[3 + 3 * i] = v->c[i].rod;
  }
  for (size_t k = 1; k < sizeof b / sizeof b[0]; k++) {
    const dReal *vel = dBodyGetLinearVel(b[k]);
    for (int j = 0; j < 3; j++) {
      double d = fabs(vel[j] - vc[j]);
      if (!isfinite(d)) d = INFINITY;
      if (d > m) m = d, w = (int)k;
    }
  }
  if (which) *which = w;
  return m;
}

/* What still moves, for the index of fr_max_speed: "FL lower arm moves at 27.8 m/s relative
 * to the chassis", or the chassis's own rates. */
static void fr_settle_what(int which, double vmax, char *buf, size_t size) {
  static const char *const part[3] = {"lower arm", "knuckle", "strut rod"};
  if (which == 0)
    snprintf(buf, size, "the chassis moves at %.3g (vertical speed m/s or angular rate rad/s)",
             vmax);
  else
    snprintf(buf, size, "%s %s moves at %.3g m/s relative to the chassis",
             fr_corner_name((which - 1) / 3), part[(which - 1) % 3], vmax);
}

frStatus fr_vehicle_settle(frVehicle *v, const frRoad *road, double h, double t_max, double tol,
                           double *t_used, frError *err) {
  /* about critical damping of the body bounce: a velocity decay rate of 12 1/s; the host's
     own damping settings are restored afterwards */
  double lin0 = dWorldGetLinearDamping(v->world), ang0 = dWorldGetAngularDamping(v->world);
  dWorldSetLinearDamping(v->world, 12.0 * h);
  dWorldSetAngularDamping(v->world, 12.0 * h);
  double t = 0.0;
  frStatus st = FR_OK;
  int quiet_steps = 0;
  while (t < t_max && st == FR_OK) {
    st = fr_vehicle_step(v, road, t, h, err);
    t += h;
    for (int i = 0; i < FR_CORNER_COUNT; i++)
      v->c[i].spin_rate *= 1.0 - 12.0 * h;
    quiet_steps = fr_max_speed(v, NULL) < tol ? quiet_steps + 1 : 0;
    if (t > 0.5 && quiet_steps > (int)(0.1 / h)) break;
  }
  if (st == FR_OK && quiet_steps <= (int)(0.1 / h)) {
    int which = 0;
    double vmax = fr_max_speed(v, &which);
    char what[128];
    fr_settle_what(which, vmax, what, sizeof what);
    st = fr_error_set(err, FR_ERR_NUMERIC,
                      "not settled within %g s: %s at t = %.6f s (solver.settle_tol %g for 0.1 s)",
                      t_max, what, t, tol);
  }
  dWorldSetLinearDamping(v->world, lin0);
  dWorldSetAngularDamping(v->world, ang0);
  if (t_used) *t_used = t;
  if (st != FR_OK) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "settling at rest: %.1000s", err->msg);
    memcpy(err->msg, msg, sizeof msg);
  }
  /* the corner results at the settled state; the forces this adds to the bodies are taken
     off again, so the caller's next step does not apply them twice */
  if (st == FR_OK) {
    fr_vehicle_forces(v, road, t, 0.0, err);
    dBodyID b[1 + 3 * FR_CORNER_COUNT];
    b[0] = v->chassis;
    for (int i = 0; i < FR_CORNER_COUNT; i++)
      b[1 + 3 * i] = v->c[i].lca, b[2 + 3 * i] = v->c[i].knuckle, b[3 + 3 * i] = v->c[i].rod;
    for (size_t k = 0; k < sizeof b / sizeof b[0]; k++) {
      dBodySetForce(b[k], 0, 0, 0);
      dBodySetTorque(b[k], 0, 0, 0);
    }
  }
  return st;
}
