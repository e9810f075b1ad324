/* Step stage "tire": tire forces on the knuckles (which carry the wheels) from the effective
 * road, the wheel spin over the step from the tire's moment about the spin axis, its rolling
 * resistance moment and the drive torque (reaction on the chassis through the driveline).
 * The loads go into the force buffer; the tire's wrench at the wheel centre is kept per
 * corner; the spin and the tire's relaxation at the step's end (what the forces use) into the
 * look-ahead, which the integrate stage commits (the state is not moved here). */
#include <string.h>

#include "vehicle_internal.h"

static void fr_tire_corner(frVehicle *v, int i, double h) {
  const frCornerModel *c = &v->model->corner[i];
  frCornerData *d = &v->d.c[i];
  int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
  frTireIn in;
  memcpy(in.wc, v->d.wheel[i].wc, sizeof in.wc);
  memcpy(in.vwc, v->d.wheel[i].vwc, sizeof in.vwc);
  in.vwc[0] += v->d.ground_speed; /* velocity over the ground */
  in.vwc[2] -= v->d.post_vz[i];   /* rig: over the post's plate (0 off the rig) */
  memcpy(in.spin, v->d.wheel[i].spin, sizeof in.spin);
  const double *wk = v->d.body[kn].avel;
  /* the wheel turns with the knuckle except about its bearing, where its own (absolute)
     spin rate holds: the knuckle's rotation about the spin axis does not drag the wheel */
  double wks = wk[0] * in.spin[0] + wk[1] * in.spin[1] + wk[2] * in.spin[2];
  for (int k = 0; k < 3; k++)
    in.omega[k] = wk[k] + (d->spin_rate - wks) * in.spin[k];
  in.height = d->out.road_height;
  in.slope = d->out.road_slope;
  frTireOut o;
  if (c->tire.nslice > 1) /* a tire of slices: each slice's road from the contact stage */
    fr_tire_eval_slices(&c->tire, &in, &d->slices, h, &d->tire, &o);
  else
    fr_tire_eval(&c->tire, &in, h, &d->tire, &o);
  /* the tire's moment about the wheel centre: its spin component turns the wheel, the rest
     acts on the knuckle */
  double r[3], m[3];
  fb_sub3(o.point, in.wc, r);
  fb_cross3(r, o.f, m);
  double ms = fb_dot3(m, in.spin);
  frAttachWrench *w = &d->w_tire;
  for (int k = 0; k < 3; k++)
    w->f[k] = o.f[k], w->t[k] = m[k] - ms * in.spin[k], w->p[k] = in.wc[k];
  fr_force_at(v, kn, w->f, w->p);
  fr_torque_add(v, kn, w->t);
  double t = d->next.drive_torque; /* the step's (the control stage's) */
  if (t != 0.0) {
    double tc[3] = {-t * in.spin[0], -t * in.spin[1], -t * in.spin[2]};
    fr_torque_add(v, FR_BODY_CHASSIS, tc);
  }
  d->next.tire = o.next;
  d->next.spin_rate = d->spin_rate + h * (ms + o.m_rr + t) / v->geo.c[i].spin_inertia;
  for (int k = 0; k < 3; k++)
    d->out.tire_force[k] = o.f[k];
  d->out.tire_fz = o.fz;
}

frStatus fr_stage_tire(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    fr_tire_corner(v, i, a->h);
  v->d.next_set |= FR_NEXT_TIRE;
  return FR_OK;
}
