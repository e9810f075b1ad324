/* A flexible body on any ODE body of a host's world: the host's dBodyID carries the body's
 * rigid motion (mass, centre of mass and inertia of the modal model, frame origin at the
 * centre of mass, axes those of the model); the elastic modal coordinates (flexbody's
 * fbModalBody, mean-axis frame) add the deformation u = Phi q. Attachments are linear 6-axis
 * spring-dampers (bushings) between a node of the body and a point of another ODE body, or of
 * the world: their force acts on the other body and, reversed, on the host body in ODE, and
 * through Phi^T on the modal equations, where it depends on q inside the update (stable with
 * stiff bushings on stiff residual modes). Per step of the world: fr_flex_forces adds the
 * attachment forces to the ODE bodies, the host steps its world, fr_flex_advance moves the
 * modal coordinates over the same interval with the other ends' motion linear over it
 * (fr_flex_step does the three). Deformed points (rigid + elastic motion) come out. */
#ifndef FLEXRIDE_FLEX_H
#define FLEXRIDE_FLEX_H

#include <ode/ode.h>
#include <stddef.h>

#include "flexbody/modal.h"
#include "flexbody/modal_body.h"
#include "flexride/flexride.h"
#include "flexride/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A bushing between node `node` of the flexible body and the other body (NULL: the world)
 * at the node's position when the flexible body is made. */
typedef struct frFlexAttach {
  int node;       /* node id of the modal model */
  dBodyID other;  /* the other end's body, or NULL for a point fixed in the world */
  double k[6];    /* stiffness x y z [N/m], rx ry rz [N m/rad], per axis of the frame */
  double c[6];    /* damping [N s/m, N m s/rad] */
  double R[3][3]; /* the bushing frame: rows x y z in the body frame (all zero: the body's) */
} frFlexAttach;

typedef struct frFlexBody frFlexBody;

/* The ODE mass of modal model m (mass, inertia about the centre of mass, in the model's axes)
 * for the host body; FR_ERR_INPUT if m has no positive mass or inertia. */
frStatus fr_flex_mass(const fbModal *m, dMass *mass, frError *err);
/* Make the flexible body on host body `body`, whose pose must be the model's frame moved to
 * the centre of mass (origin at m->mass.cg, as it stands now: the undeformed nodes are placed
 * from it). opt: the modal body options (modes, residual modes, damping, stiffness scale,
 * integrator; its attach and output fields are set here); attachments att (natt), output
 * nodes (npoint ids). m is copied. The host keeps stepping its world itself. */
frStatus fr_flex_make(dBodyID body, const fbModal *m, const fbModalBodyOptions *opt,
                      const frFlexAttach *att, size_t natt, const int *point_ids, size_t npoint,
                      frFlexBody **out, frError *err);
void fr_flex_free(frFlexBody *f);
/* The attachment forces from the current state added to the host and other bodies (a force
 * at each attachment point and a torque, into ODE's force accumulators), and the other
 * ends' motion noted as the step start. */
frStatus fr_flex_forces(frFlexBody *f, frError *err);
/* After the world stepped from t by h: the modal coordinates over [t, t + h]. A non-finite
 * state is FR_ERR_DIVERGED naming the mode and the time. */
frStatus fr_flex_advance(frFlexBody *f, double t, double h, frError *err);
/* fr_flex_forces, dWorldStep(world, h), fr_flex_advance. */
frStatus fr_flex_step(frFlexBody *f, dWorldID world, double t, double h, frError *err);
/* The static deflection under the attachments as they stand (q' = 0): for a settled host. */
frStatus fr_flex_static(frFlexBody *f, frError *err);
/* World position and velocity of output point i (rigid + elastic), and the elastic part
 * alone in the body frame (disp, vel, acc of T1 T2 T3; any may be NULL). */
frStatus fr_flex_point(const frFlexBody *f, size_t i, double pos[3], double vel[3], double u[3],
                       double du[3], double ddu[3]);
/* The wrench of attachment a on the flexible body at the end of the last step, world frame
 * (force [N], moment [N m] about the deformed node). */
frStatus fr_flex_attach_wrench(const frFlexBody *f, size_t a, double force[3], double moment[3]);
/* The modal body (coordinates, frequencies, state save/restore). */
const fbModalBody *fr_flex_modal(const frFlexBody *f);

/* ---- the vehicle's own chassis made flexible ---- */
/* Couple modal model m (the modes of the vehicle's body model: the vehicle file's body
 * section, whose mass properties the chassis already carries) to the chassis of v at its
 * four top mounts (the mount nodes of body.mounts, each top mount bushing's stiffness and
 * damping as the attachment), with output points at body.points; opt: modes, residual modes,
 * damping, stiffness scale, integrator (attachments and outputs are set here). The modal
 * state is part of the vehicle's flat state; stage "body" advances it after each world
 * step, and the body points (fr_vehicle_body_point) become rigid + elastic. */
frStatus fr_vehicle_flex_attach(frVehicle *v, const fbModal *m, const fbModalBodyOptions *opt,
                                frError *err);
/* The modal body of v, or NULL for a rigid chassis. */
const fbModalBody *fr_vehicle_flex_body(const frVehicle *v);
/* Elastic displacement, velocity and acceleration of measurement point p, chassis frame
 * (any may be NULL); FR_ERR_USAGE for a rigid chassis or no such point. */
frStatus fr_vehicle_flex_point(const frVehicle *v, size_t p, double u[3], double du[3],
                               double ddu[3]);
/* While on, each step sets the static deflection under the mounts as they stand instead of
 * integrating (the settle at rest: no ring-down of lightly damped modes). */
void fr_vehicle_flex_settle(frVehicle *v, int on);
/* The static deflection now (q' = 0), from the strut rods' ends as they stand. */
frStatus fr_vehicle_flex_static(frVehicle *v, frError *err);

#ifdef __cplusplus
}
#endif
#endif
