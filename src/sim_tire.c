/* Step stage "tire": tire forces on the knuckles (which carry the wheels) from the effective
 * road, the wheel spin advanced by the tire's moment about the spin axis, its rolling
 * resistance moment and the drive torque (reaction on the chassis through the driveline). */
#include "vehicle_internal.h"

static void fr_tire_corner(frVehicle *v, int i, double h) {
  const frCornerModel *c = &v->model->corner[i];
  frCornerData *d = &v->c[i];
  frTireIn in;
  fr_wheel_centre(v, i, in.wc, in.vwc);
  in.vwc[0] += v->ground_speed; /* velocity over the ground */
  fr_wheel_axis_left(v, i, in.spin);
  const dReal *wk = dBodyGetAngularVel(d->knuckle);
  /* the wheel turns with the knuckle except about its bearing, where its own (absolute)
     spin rate holds: the knuckle's rotation about the spin axis does not drag the wheel */
  double wks = wk[0] * in.spin[0] + wk[1] * in.spin[1] + wk[2] * in.spin[2];
  for (int k = 0; k < 3; k++) in.omega[k] = wk[k] + (d->spin_rate - wks) * in.spin[k];
  in.height = d->out.road_height;
  in.slope = d->out.road_slope;
  frTireOut o;
  fr_tire_force(&c->tire, &in, h, &d->tire, &o);
  /* the tire's moment about the wheel centre: its spin component turns the wheel, the rest
     acts on the knuckle */
  double r[3], m[3];
  for (int k = 0; k < 3; k++) r[k] = o.point[k] - in.wc[k];
  m[0] = r[1] * o.f[2] - r[2] * o.f[1];
  m[1] = r[2] * o.f[0] - r[0] * o.f[2];
  m[2] = r[0] * o.f[1] - r[1] * o.f[0];
  double ms = m[0] * in.spin[0] + m[1] * in.spin[1] + m[2] * in.spin[2];
  dBodyAddForceAtPos(d->knuckle, o.f[0], o.f[1], o.f[2], in.wc[0], in.wc[1], in.wc[2]);
  dBodyAddTorque(d->knuckle, m[0] - ms * in.spin[0], m[1] - ms * in.spin[1], m[2] - ms * in.spin[2]);
  double t = d->drive_torque;
  if (t != 0.0) dBodyAddTorque(v->chassis, -t * in.spin[0], -t * in.spin[1], -t * in.spin[2]);
  d->spin_rate += h * (ms + o.m_rr + t) / d->spin_inertia;
  for (int k = 0; k < 3; k++) d->out.tire_force[k] = o.f[k];
  d->out.tire_fz = o.fz;
}

void fr_stage_tire(frVehicle *v, double h) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) fr_tire_corner(v, i, h);
}
