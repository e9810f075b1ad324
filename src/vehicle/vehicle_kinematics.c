/* The kinematics: the vehicle's bodies between ODE and the data. The mirror (each body's
 * pose, rotation and velocity, the world's gravity and the wheels, read from ODE into the
 * data after a world step, a build, a restore or a host's move) and the writes that put
 * bodies where the data says (a restore, a speed set, the static solver's poses). With the
 * apply and world stages (sim_world.c) and the build, the only code that touches ODE. */
#include <string.h>

#include "vehicle_internal.h"

/* The bodies, the world's gravity and the wheels (from the bodies' copies). */
void fr_vehicle_mirror(frVehicle *v) {
  if (v->world) {
    dVector3 g;
    dWorldGetGravity(v->world, g);
    v->d.gravity[0] = g[0], v->d.gravity[1] = g[1], v->d.gravity[2] = g[2];
  }
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    if (!v->body[k]) continue; /* a corner of an axle the model does not have */
    frBodyState *s = &v->d.body[k];
    memcpy(s->pos, v->ode[k].pos, sizeof s->pos);
    memcpy(s->quat, v->ode[k].quat, sizeof s->quat);
    memcpy(s->lvel, v->ode[k].lvel, sizeof s->lvel);
    memcpy(s->avel, v->ode[k].avel, sizeof s->avel);
    memcpy(v->d.rot[k], v->ode[k].rot, sizeof v->d.rot[k]);
  }
  for (int i = 0; i < FR_CORNER_COUNT && v->model; i++) { /* what the stages read of the wheels */
    if (!fr_corner_on(v->model, i)) continue;
    fr_wheel_centre(v, i, v->d.wheel[i].wc, v->d.wheel[i].vwc);
    fr_wheel_axis_left(v, i, v->d.wheel[i].spin);
  }
}

/* ODE normalises a quaternion it is given, which may change its last bits (measured: 1 to 3
 * of the 13 bodies at t = 1.0 s of the bump-bar run, test_vehicle_state), and some saved
 * quaternions have no pre-image within 6 units in the last place of each component (one with
 * q.q = 1 - 2^-52 is scaled by 1 + 2^-52 whatever is handed over). Where the setter does not
 * keep q, the body's own quaternion and rotation matrix (the storage ODE's getters return,
 * valid until the body is destroyed) are written: q exactly, and R from it as ODE's step
 * derives it (dRfromQ). */
static void fr_body_set_quat_exact(dBodyID b, const double q[4]) {
  dBodySetQuaternion(b, q);
  dReal *qb = (dReal *)dBodyGetQuaternion(b);
  if (memcmp(qb, q, 4 * sizeof *q) == 0) return;
  memcpy(qb, q, 4 * sizeof *q);
  dRfromQ((dReal *)dBodyGetRotation(b), qb);
}

void fr_vehicle_bodies_restore(frVehicle *v) {
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    const frBodyState *s = &v->d.body[k];
    dBodyID b = v->body[k];
    if (!b) continue; /* a corner of an axle the model does not have */
    dBodySetPosition(b, s->pos[0], s->pos[1], s->pos[2]);
    fr_body_set_quat_exact(b, s->quat);
    dBodySetLinearVel(b, s->lvel[0], s->lvel[1], s->lvel[2]);
    dBodySetAngularVel(b, s->avel[0], s->avel[1], s->avel[2]);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
  }
}

void fr_body_pose_exact(frVehicle *v, int k, const double pos[3], const double quat[4],
                        const double rot[12]) {
  dBodyID b = v->body[k];
  dBodySetPosition(b, pos[0], pos[1], pos[2]);
  memcpy((dReal *)dBodyGetQuaternion(b), quat, 4 * sizeof *quat);
  memcpy((dReal *)dBodyGetRotation(b), rot, 12 * sizeof *rot);
}

void fr_body_place(frVehicle *v, int k, const double p[3], const double q[4]) {
  dBodySetPosition(v->body[k], p[0], p[1], p[2]);
  dQuaternion dq = {q[0], q[1], q[2], q[3]};
  dBodySetQuaternion(v->body[k], dq);
  dBodySetLinearVel(v->body[k], 0, 0, 0);
  dBodySetAngularVel(v->body[k], 0, 0, 0);
}

void fr_body_vel_set(frVehicle *v, int k, const double lvel[3], const double avel[3]) {
  dBodySetLinearVel(v->body[k], lvel[0], lvel[1], lvel[2]);
  dBodySetAngularVel(v->body[k], avel[0], avel[1], avel[2]);
}

void fr_body_mass_get(const frVehicle *v, int k, double *mass, double I[9]) {
  dMass ms;
  dBodyGetMass(v->body[k], &ms);
  *mass = ms.mass;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      I[3 * a + b] = ms.I[4 * a + b];
}
