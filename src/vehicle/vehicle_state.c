/* The vehicle's data as a flat array: the bodies' pose and velocity (mirrored from ODE after
 * each step; the kinematics, vehicle_kinematics.c, moves them between ODE and the data), per corner
 * the spin, drive torque, hold (on or off, and its target), tire relaxation and the last step's
 * road height (not the results: a force evaluation recomputes them), the chassis-to-world hold's
 * pose, the settings and the driver, and a flexible chassis's modal state; saved and restored so
 * that a run continues bit for bit in a freshly built vehicle (the holds' joints made or released
 * to match). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "vehicle_internal.h"

/* A walk over the saved fields, one order for counting, saving and restoring. */
enum { FR_XFER_COUNT, FR_XFER_SAVE, FR_XFER_LOAD };
typedef struct frXfer {
  double *s; /* the array (NULL when counting) */
  size_t n;  /* doubles so far */
  int mode;
} frXfer;

static void fr_xfer(frXfer *x, void *field, size_t bytes) {
  size_t n = bytes / sizeof(double);
  if (x->mode == FR_XFER_SAVE) memcpy(x->s + x->n, field, bytes);
  if (x->mode == FR_XFER_LOAD) memcpy(field, x->s + x->n, bytes);
  x->n += n;
}
#define FR_XFER(x, f) fr_xfer(x, &(f), sizeof(f))

/* The data, and hold_on: 1 per corner whose hold is on (its joint is not data). */
static void fr_data_xfer(frVehicleData *d, double hold_on[FR_CORNER_COUNT], frXfer *x) {
  for (int k = 0; k < FR_BODY_COUNT; k++)
    FR_XFER(x, d->body[k]);
  fr_xfer(x, hold_on, FR_CORNER_COUNT * sizeof *hold_on);
  FR_XFER(x, d->fix_pos);
  FR_XFER(x, d->fix_quat);
  FR_XFER(x, d->fix_rot);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    frCornerData *c = &d->c[i];
    FR_XFER(x, c->hold_z);
    FR_XFER(x, c->spin_rate);
    FR_XFER(x, c->drive_torque);
    FR_XFER(x, c->tire);
    FR_XFER(x, c->road_last);
  }
  FR_XFER(x, d->damper_scale);
  FR_XFER(x, d->ground_speed);
  FR_XFER(x, d->road_shift);
  FR_XFER(x, d->load_force);
  FR_XFER(x, d->load_torque);
  frDriver *r = &d->drive;
  double on = r->on;
  FR_XFER(x, on);
  if (x->mode == FR_XFER_LOAD) r->on = on != 0.0;
  FR_XFER(x, r->v_ref);
  FR_XFER(x, r->kp);
  FR_XFER(x, r->ki);
  FR_XFER(x, r->t_shift);
  FR_XFER(x, r->integral);
  FR_XFER(x, r->torque);
  FR_XFER(x, r->dv_prev);
  FR_XFER(x, r->dv_high);
}

size_t fr_vehicle_state_size(const frVehicle *v) {
  frXfer x = {NULL, 0, FR_XFER_COUNT};
  double on[FR_CORNER_COUNT];
  fr_data_xfer((frVehicleData *)&v->d, on, &x);
  return x.n + fr_flex_state_size(v);
}

void fr_vehicle_state_save(const frVehicle *v, double *state) {
  frXfer x = {state, 0, FR_XFER_SAVE};
  double on[FR_CORNER_COUNT];
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    on[i] = v->j[i].hold != 0;
  fr_data_xfer((frVehicleData *)&v->d, on, &x); /* read only when saving */
  fr_flex_state_save(v, state + x.n);           /* the modal state after the data */
}

/* The holds' joints as the state has them: each corner's servo made or released (its target
   and the chassis pose as restored), and the chassis-to-world joint made again from the pose
   it keeps (the chassis put there for dJointSetFixed, then where the state has it). */
static void fr_holds_restore(frVehicle *v, const double on[FR_CORNER_COUNT]) {
  frVehicleData *d = &v->d, keep = *d;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if ((on[i] != 0.0) != (v->j[i].hold != 0))
      (void)fr_vehicle_corner_hold(v, i, on[i] != 0.0, 0.0, NULL);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    d->c[i].hold_z = keep.c[i].hold_z;
  if (!v->j_fix) return;
  memcpy(d->fix_pos, keep.fix_pos, sizeof d->fix_pos);
  memcpy(d->fix_quat, keep.fix_quat, sizeof d->fix_quat);
  memcpy(d->fix_rot, keep.fix_rot, sizeof d->fix_rot);
  fr_body_pose_exact(v, FR_BODY_CHASSIS, d->fix_pos, d->fix_quat, d->fix_rot);
  fr_vehicle_fix_set(v);
}

/* A state ODE can take: every value finite and every body's quaternion of unit length to
 * 1e-9 (a saved one is within a few units in the last place; ODE's setter asserts on one it
 * cannot normalise, and one far from unit length is no saved state). */
static frStatus fr_vehicle_state_check(const frVehicle *v, const double *state, frError *err) {
  size_t n = fr_vehicle_state_size(v);
  for (size_t j = 0; j < n; j++)
    if (!isfinite(state[j]))
      return fr_error_set(err, FR_ERR_INPUT,
                          "vehicle state: expected finite values, found %g at entry %zu", state[j],
                          j);
  const size_t per = sizeof(frBodyState) / sizeof(double); /* the bodies lead the array */
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const double *q = state + (size_t)k * per + offsetof(frBodyState, quat) / sizeof(double);
    double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (v->body[k] && !(fabs(qq - 1.0) <= 1e-9)) {
      char name[64];
      fr_body_name_of(v->model, k, name, sizeof name);
      return fr_error_set(err, FR_ERR_INPUT,
                          "vehicle state: %s: expected a unit quaternion, found (%g, %g, %g, "
                          "%g)",
                          name, q[0], q[1], q[2], q[3]);
    }
  }
  return FR_OK;
}

frStatus fr_vehicle_state_restore(frVehicle *v, const double *state, frError *err) {
  frStatus st = fr_vehicle_state_check(v, state, err);
  if (st != FR_OK) return st;                    /* the vehicle left as it was */
  frXfer x = {(double *)state, 0, FR_XFER_LOAD}; /* read only when loading */
  double on[FR_CORNER_COUNT];
  fr_data_xfer(&v->d, on, &x);
  fr_holds_restore(v, on);      /* before the poses: it moves the chassis */
  fr_vehicle_bodies_restore(v); /* the bodies as the data has them */
  fr_flex_state_restore(v, state + x.n);
  fr_vehicle_mirror(v); /* the rotations, from the quaternions as ODE holds them */
  return FR_OK;
}
