/* Settling to static equilibrium: the vehicle at rest on the road under gravity, with ODE's
 * velocity damping on every body, stepped (the stage list) until all relative velocities are
 * below a tolerance; then the damping is removed. The caller sets the speed afterwards. A settle
 * that has not met its tolerance by t_max fails, naming the body that still moves. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vehicle_internal.h"

/* Largest body speed relative to the chassis, and the chassis's own vertical and angular
 * rates (a free-rolling vehicle may creep along x without leaving equilibrium), from the
 * mirrored state; *which gets the body index (FR_BODY_CHASSIS for the chassis's rates). A
 * non-finite speed counts as infinite. */
static double fr_max_speed(const frVehicle *v, int *which) {
  const double *vc = v->d.body[FR_BODY_CHASSIS].lvel, *wc = v->d.body[FR_BODY_CHASSIS].avel;
  double m = fabs(vc[2]);
  for (int j = 0; j < 3; j++)
    m = fmax(m, fabs(wc[j]));
  if (!isfinite(m)) m = INFINITY;
  int w = FR_BODY_CHASSIS;
  for (int k = 1; k < FR_BODY_COUNT; k++) {
    const double *vel = v->d.body[k].lvel;
    for (int j = 0; j < 3; j++) {
      double d = fabs(vel[j] - vc[j]);
      if (!isfinite(d)) d = INFINITY;
      if (d > m) m = d, w = k;
    }
  }
  if (which) *which = w;
  return m;
}

/* What still moves, for the body index of fr_max_speed: "FL lower arm moves at 27.8 m/s
 * relative to the chassis", or the chassis's own rates. */
static void fr_settle_what(int which, double vmax, char *buf, size_t size) {
  char name[64];
  fr_body_name(which, name, sizeof name);
  if (which == FR_BODY_CHASSIS)
    snprintf(buf, size, "the chassis moves at %.3g (vertical speed m/s or angular rate rad/s)",
             vmax);
  else
    snprintf(buf, size, "%s moves at %.3g m/s relative to the chassis", name, vmax);
}

frStatus fr_vehicle_settle(frVehicle *v, const frRoad *road, double h, double t_max, double tol,
                           double *t_used, frError *err) {
  /* about critical damping of the body bounce: a velocity decay rate of 12 1/s; the host's
     own damping settings are restored afterwards */
  double keep[2], settle[2] = {12.0 * h, 12.0 * h};
  fr_vehicle_world_damping(v, settle, keep);
  double t = 0.0;
  frStatus st = FR_OK;
  int quiet_steps = 0;
  while (t < t_max && st == FR_OK) {
    st = fr_vehicle_step(v, road, t, h, err);
    t += h;
    for (int i = 0; i < FR_CORNER_COUNT; i++)
      v->d.c[i].spin_rate *= 1.0 - 12.0 * h;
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
  fr_vehicle_world_damping(v, keep, NULL);
  if (t_used) *t_used = t;
  if (st != FR_OK) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "settling at rest: %.1000s", err->msg);
    memcpy(err->msg, msg, sizeof msg);
  }
  /* the corner results at the settled state (h = 0: at the state itself, not over a step):
     the force stages fill the buffer and the outputs, nothing is applied to the bodies (the
     caller's next step starts afresh) */
  if (st == FR_OK) {
    frStepArgs a = {road, t, 0.0};
    st = fr_stages_mask(v, FR_STAGES_RANGE(FR_STAGE_CLEAR, FR_STAGE_SUSPENSION), &a, err);
    fr_vehicle_commit_road(v); /* the road under the settled wheels, for the driver */
  }
  return st;
}
