/* The rigid vehicle on ODE, as a plugin: load a vehicle model (chassis, four strut corners,
 * force elements, tires) and a road from YAML, build the vehicle into a caller's dWorldID,
 * compute and apply its forces, step (the scripted run is in flexride/run.h).
 * Frames: ISO 8855 (x forward, y left, z up), origin on the ground below the front axle.
 * ODE belongs to the host program: it calls dInitODE2(0) once before any call here (and
 * dCloseODE at the end), and dAllocateODEDataForThread(dAllocateFlagBasicData) in each thread
 * that builds or steps a world; the library never initialises or closes ODE. Runs in
 * different threads are independent when each has its own world with its own threading
 * implementation (dThreadingAllocateSelfThreadedImplementation and
 * dWorldSetStepThreadingImplementation: ODE's built-in default serves every world and crashes
 * when two step at once); fr_run_make makes both. */
#ifndef FLEXRIDE_VEHICLE_H
#define FLEXRIDE_VEHICLE_H

#include <ode/ode.h>
#include <stddef.h>
#include <stdint.h>

#include "flexride/flexride.h"
#include "flexride/road.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- vehicle model (immutable, loaded once) ---- */
typedef struct frVehicleModel frVehicleModel;

/* Load a vehicle file (and the corner files it names). overrides: "key=value" strings applied
 * to the vehicle file, NULL-terminated list or NULL; a key front.K or rear.K whose K is not a
 * key of the axle (corner, offset, anti_roll_bar, driven) is the key K of that axle's corner
 * file ("front.spring.rate=32000" sets both front corners). Errors: file:line:col: key: ... */
frStatus fr_vehicle_model_load(const char *path, const char *const *overrides, frVehicleModel **out,
                               frError *err);
void fr_vehicle_model_free(frVehicleModel *m);
/* A variant of model m with other chassis mass properties (e.g. those of a body FE model, so
 * rigid and flexible runs share them), as a new model in *out (m is left as it is): mass
 * [kg], centre of mass in the vehicle frame [m], inertia matrix about it, diagonal Ixx Iyy Izz
 * then off-diagonal entries Ixy Ixz Iyz [kg m^2]. FR_ERR_INPUT if not positive definite. */
frStatus fr_vehicle_model_copy_with_chassis(const frVehicleModel *m, double mass,
                                            const double cg[3], const double inertia[6],
                                            frVehicleModel **out, frError *err);
/* Total mass of all bodies [kg]. */
double fr_vehicle_model_mass(const frVehicleModel *m);
/* Corner names "FL" "FR" "RL" "RR". */
const char *fr_corner_name(int corner);
/* The nodes of the body model a vehicle couples or measures at: the strut mounts, the
 * measurement points and the body.attachments (each once, in that order), at most
 * FR_BODY_NODE_MAX; the modal files and mode caches of the vehicle hold these nodes. */
#define FR_BODY_NODE_MAX 32
size_t fr_vehicle_model_body_nodes(const frVehicleModel *m, int ids[FR_BODY_NODE_MAX]);
/* The checksum of the vehicle's body deck (FNV-1a 64 of the deck and its INCLUDE files; of a
 * modal file: its source deck's), 0 without a body section. */
uint64_t fr_vehicle_model_body_checksum(const frVehicleModel *m);

/* ---- the vehicle on ODE (mutable) ---- */
typedef struct frVehicle frVehicle;

/* Body points: the top mounts (ids 0..3, corners FL FR RL RR) and the measurement points
 * (ids 4..). The rigid default gives pose o r0; a flexible body replaces it with
 * pose o (r0 + Phi q). r0 is in the chassis body frame (origin at the chassis CG). */
typedef void (*frBodyPointFn)(const frVehicle *v, int id, const double r0[3], double pos[3],
                              double vel[3], void *user);
#define FR_MOUNT_COUNT 4
/* Control hook: called at the start of every fr_vehicle_forces/fr_vehicle_step (time t [s],
 * step h [s]) before any force is computed, to set drive torques, the ground or loads. */
typedef frStatus (*frControlFn)(frVehicle *v, double t, double h, void *user, frError *err);

/* Build the vehicle into world (bodies and joints; gravity is the caller's). The chassis is
 * placed with the vehicle frame on the world frame, displaced by offset[3] (may be NULL). */
frStatus fr_vehicle_build(const frVehicleModel *m, dWorldID world, const double offset[3],
                          frVehicle **out, frError *err);
void fr_vehicle_destroy(frVehicle *v);
dBodyID fr_vehicle_chassis(const frVehicle *v);
void fr_vehicle_set_body_point_fn(frVehicle *v, frBodyPointFn fn, void *user);
/* Number of measurement points and their names (driver_seat, rear_seat, steering_wheel, floor). */
size_t fr_vehicle_point_count(const frVehicle *v);
const char *fr_vehicle_point_name(const frVehicle *v, size_t i);
/* World position and velocity (vel may be NULL) of body point id (mount 0..3 or 4 +
 * measurement index); FR_ERR_USAGE, pos and vel untouched, for any other id. */
frStatus fr_vehicle_body_point(const frVehicle *v, int id, double pos[3], double vel[3]);

/* Install the control hook (NULL: none, the default). */
void fr_vehicle_set_control(frVehicle *v, frControlFn fn, void *user);

/* The vehicle's data (every body's pose and velocity, wheel spins, tire relaxation, drive
 * torques, holds' targets, the driver, the settings) as a flat array of
 * fr_vehicle_state_size(v) doubles. Restored into a vehicle built from the same model with
 * the same offset (in a world with the same settings), stepping continues bit for bit. The
 * corner holds are part of it (their joints made or released to match); the hooks are not
 * (the run's state, flexride/run.h, puts the driver back). A state with a value that is not
 * finite or a body quaternion not of unit length is refused (FR_ERR_INPUT naming it, the
 * vehicle left as it was) before anything reaches ODE. */
size_t fr_vehicle_state_size(const frVehicle *v);
void fr_vehicle_state_save(const frVehicle *v, double *state);
frStatus fr_vehicle_state_restore(frVehicle *v, const double *state, frError *err);

/* Give the vehicle the forward speed v [m/s] over the ground along the chassis x axis: the
 * bodies move at v minus the ground speed, the wheels spin at v over their radius. */
void fr_vehicle_set_speed(frVehicle *v, double speed);
/* A moving world frame: the frame travels forward at ground_speed [m/s] with the vehicle and
 * the road passes under it; road_shift [m] is the distance the frame has travelled (the road
 * is read at world x + road_shift). The run uses it so body velocities stay small, which
 * keeps round-off low; both 0 by default (a world fixed to the ground). */
void fr_vehicle_set_ground(frVehicle *v, double ground_speed, double road_shift);
/* Drive torque per corner [N m] about the wheel spin axis (reaction on the chassis);
 * FR_ERR_USAGE (and nothing set) for a corner outside 0..3. */
frStatus fr_vehicle_set_drive_torque(frVehicle *v, int corner, double torque);
/* A constant load on the chassis at its centre of mass, world frame [N, N m] (for
 * compliance checks); zero by default. */
void fr_vehicle_set_chassis_load(frVehicle *v, const double force[3], const double torque[3]);
/* Scale of all damper forces (1 normal, 0 off), for free-decay checks. */
void fr_vehicle_set_damper_scale(frVehicle *v, double scale);

/* Per-corner results of the last fr_vehicle_forces call. */
typedef struct frCornerOut {
  double tire_force[3];   /* tire force on the wheel, world frame [N] */
  double tire_fz;         /* tire normal load [N] */
  double road_height;     /* effective road height under the wheel [m] */
  double road_slope;      /* effective road slope dz/dx [-] */
  double spring_force;    /* spring force, compression positive [N] */
  double damper_force;    /* damper force, extension positive [N] */
  double stop_force;      /* bump (+) and rebound (-) stop force [N] */
  double strut_force;     /* top mount force along the strut axis, compression + [N] */
  double strut_length;    /* spring seat distance [m] */
  double travel;          /* suspension travel, compression + from design [m] */
  double mount_force[3];  /* top mount force on the chassis (body side), world frame [N] */
  double mount_torque[3]; /* top mount torque on the chassis, world frame [N m] */
} frCornerOut;

/* Compute all force elements and tire forces at time t [s] for a step h [s] and add them to
 * the ODE bodies: the stage list (the bodies read from ODE, control hook, corner holds, road
 * contact, tires, suspension into the vehicle's force buffer, the lower-arm bushings' implicit
 * share for a step of h, then the buffer onto the bodies). The forces use the tires'
 * relaxation over h (h = 0: none); it and the wheel spins over h are kept aside, and no
 * state moves: called twice at one state (at the time the last step ended) it gives the same
 * forces and leaves the vehicle's state as it was (each call adds to ODE's force
 * accumulators). Does not step the world; the host steps it by the same h, then calls
 * fr_vehicle_advance. */
frStatus fr_vehicle_forces(frVehicle *v, const frRoad *road, double t, double h, frError *err);
/* After the host's world step over h from t: the bodies read from ODE, the wheel spins, tire
 * relaxation and driver committed as the last fr_vehicle_forces used them, the bounds checked
 * (FR_ERR_DIVERGED naming the body and the time), a flexible body advanced. */
frStatus fr_vehicle_advance(frVehicle *v, double t, double h, frError *err);
/* The force stages, dWorldStep(world, h) and the commit of fr_vehicle_advance (the stage list
 * once). It reads the bodies as the vehicle last saw them (its last step, the build, a
 * restore, fr_vehicle_set_speed): after setting a body's state in ODE directly, call
 * fr_vehicle_sync first. */
frStatus fr_vehicle_step(frVehicle *v, const frRoad *road, double t, double h, frError *err);
/* The vehicle's copy of its bodies' state read again from ODE. */
void fr_vehicle_sync(frVehicle *v);
/* NULL for a corner outside 0..3. */
const frCornerOut *fr_vehicle_corner_out(const frVehicle *v, int corner);

/* Settle to static equilibrium at rest: steps with velocity damping on every body until all
 * body speeds stay below tol [m/s] for 0.1 s (at most t_max [s]); t_used gets the time. The
 * corner results then hold the static loads. Not settled by t_max: FR_ERR_NUMERIC naming
 * the body that moves fastest, its speed and the time. */
frStatus fr_vehicle_settle(frVehicle *v, const frRoad *road, double h, double t_max, double tol,
                           double *t_used, frError *err);

/* Hold a corner quasi-statically: the chassis fixed to the world and the wheel centre of
 * corner driven to dz [m] above its design height by a one-row vertical servo on the knuckle
 * (it moves freely in x and y); on = 0 releases it (and the chassis once no corner is held).
 * Step (with fr_vehicle_step or fr_vehicle_settle) to reach the new equilibrium. */
frStatus fr_vehicle_corner_hold(frVehicle *v, int corner, int on, double dz, frError *err);

#ifdef __cplusplus
}
#endif
#endif
