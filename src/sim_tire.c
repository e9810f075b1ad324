/* Step stage "tire": tire forces on the wheels from the effective road, and the drive torque
 * on the driven wheels (reaction on the chassis). */
#include "vehicle_internal.h"

void fr_stage_tire(frVehicle *v, double h) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &v->model->corner[i];
    frCornerData *d = &v->c[i];
    frTireIn in;
    const dReal *p = dBodyGetPosition(d->wheel), *vel = dBodyGetLinearVel(d->wheel),
                *w = dBodyGetAngularVel(d->wheel);
    dVector3 ax;
    dJointGetHingeAxis(d->j_wheel, ax);
    for (int k = 0; k < 3; k++) {
      in.wc[k] = p[k];
      in.vwc[k] = vel[k];
      in.omega[k] = w[k];
      in.spin[k] = c->side > 0 ? ax[k] : -ax[k]; /* pointing to the vehicle's left */
    }
    in.height = d->out.road_height;
    in.slope = d->out.road_slope;
    frTireOut o;
    fr_tire_force(&c->tire, &in, h, &d->tire, &o);
    dBodyAddForceAtPos(d->wheel, o.f[0], o.f[1], o.f[2], o.point[0], o.point[1], o.point[2]);
    for (int k = 0; k < 3; k++) d->out.tire_force[k] = o.f[k];
    d->out.tire_fz = o.fz;
    if (d->drive_torque != 0.0) {
      double t = d->drive_torque;
      dBodyAddTorque(d->wheel, t * in.spin[0], t * in.spin[1], t * in.spin[2]);
      dBodyAddTorque(v->chassis, -t * in.spin[0], -t * in.spin[1], -t * in.spin[2]);
    }
  }
}
