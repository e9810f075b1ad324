/* Driver: constant speed by a PI controller on the body's speed, the drive torque split
 * equally over the driven wheels, a rolling-resistance feed-forward as the integrator's
 * start, and the drive split: the proportional part moved onto the driven wheels' rolling
 * speed above FR_DRIVE_SPLIT_HZ. It runs as the vehicle's control hook (first in the stage
 * list), its state in the vehicle's data; the hook also moves the world frame with the
 * vehicle at the target speed. */
#include "flexride/vehicle.h"
#include "vehicle_internal.h"

/* Corner of the high-pass that moves the speed controller's proportional part from the
 * body onto the driven wheels [Hz]: far below the wheels' fore-aft mode on the lower-arm
 * bushings (20-30 Hz); with the stiff walking-pace gains (kp 20000) the body's speed rings
 * at 4 Hz after the bar with a 2 Hz corner and diverges with 5 Hz, and settles at 1 Hz. */
#define FR_DRIVE_SPLIT_HZ 1.0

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

static int fr_driven_count(const frVehicle *v) {
  int nd = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    nd += v->model->corner[i].driven;
  return nd;
}

/* The driven wheels' mean rolling speed: spin rate times the loaded radius (the wheel
 * centre's height over the last step's effective road), what a speedometer on the
 * transmission output reads. */
static double fr_driver_wheel_speed(const frVehicle *v, int nd) {
  double s = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!v->model->corner[i].driven) continue;
    s += v->d.c[i].spin_rate * (v->d.wheel[i].wc[2] - v->d.c[i].road_last);
  }
  return s / nd;
}

/* The high-pass starts as if the body-to-wheel speed difference had long been the steady one
 * of the feed-forward torque (each driven wheel's share less its own rolling resistance,
 * F_x = T / r_l - f_rr F_z, rolls it at V (1 + F_x / C_kappa)), so the drive slip building up
 * at the start of the run-in passes as a short pulse only. */
static void fr_driver_split_init(frVehicle *v, double t_ff) {
  int nd = fr_driven_count(v);
  double k = 0.0;
  for (int i = 0; i < FR_CORNER_COUNT && nd > 0; i++) {
    if (!v->model->corner[i].driven) continue;
    const frTireParams *tp = &v->model->corner[i].tire;
    double p[3], fz = v->d.c[i].out.tire_fz;
    fr_wheel_centre(v, i, p, NULL);
    double rl = p[2] - v->d.c[i].out.road_height;
    k += (t_ff / nd / rl - tp->f_rr * fz) / tp->c_kappa / nd;
  }
  v->d.drive.dv_prev = -v->d.drive.v_ref * k, v->d.drive.dv_high = 0.0;
}

void fr_driver_start(frVehicle *v, double speed, double t_shift, double kp, double ki) {
  const frVehicleModel *m = v->model;
  double ff = m->corner[0].tire.f_rr * fr_vehicle_model_mass(m) * FR_GRAVITY * m->corner[0].tire.r0;
  frDriver *d = &v->d.drive;
  fr_driver_init(d, speed, kp, ki, ff);
  d->t_shift = t_shift;
  d->on = 1;
  fr_driver_split_init(v, ff);
  fr_vehicle_set_control(v, fr_driver_control, NULL);
}

/* The driver's step on a copy of its states (the look-ahead, v->d.drive_next), its torque
 * as the step's drive torques: the states move only with fr_driver_commit. */
frStatus fr_driver_control(frVehicle *v, double t, double h, void *user, frError *err) {
  (void)user, (void)err;
  if (!v->d.drive.on) return FR_OK;
  frDriver n = v->d.drive;
  int nd = fr_driven_count(v);
  /* the world frame moves with the vehicle at the target speed; the road passes under it */
  fr_vehicle_set_ground(v, n.v_ref, n.v_ref * (t + n.t_shift));
  /* PI speed control on the body's speed, its proportional part moved onto the driven
     wheels' rolling speed above FR_DRIVE_SPLIT_HZ: there the drive torque acts where it is
     measured and only damps the wheel spin. On the body's speed alone, a stiff proportional
     part reaches the body only through the tires and the lower-arm bushings and drives the
     wheels' fore-aft mode on those bushings unstable (at any step). Below it the body's
     speed holds, so the drive slip leaves the equilibrium at speed as it is. */
  double v_body = v->d.body[FR_BODY_CHASSIS].lvel[0] + n.v_ref;
  double T = fr_driver_update(&n, v_body, h);
  if (nd > 0) {
    double dv = v_body - fr_driver_wheel_speed(v, nd);
    double a = 1.0 / (1.0 + FB_TWO_PI * FR_DRIVE_SPLIT_HZ * h);
    n.dv_high = a * (n.dv_high + dv - n.dv_prev);
    n.dv_prev = dv;
    n.torque = T += n.kp * n.dv_high;
  }
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    v->d.c[i].next.drive_torque = v->model->corner[i].driven && nd ? T / nd : 0.0;
  v->d.drive_next = n;
  v->d.next_set |= FR_NEXT_DRIVER;
  return FR_OK;
}

/* The frame at the step's end as the next step's control puts it (the state then describes
 * one time: a force evaluation there leaves it as it is). */
void fr_driver_commit(frVehicle *v, double t_end) {
  frDriver *d = &v->d.drive;
  *d = v->d.drive_next;
  fr_vehicle_set_ground(v, d->v_ref, d->v_ref * (t_end + d->t_shift));
}
