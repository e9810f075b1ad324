/* The plugin flexible body's host side (flex_kinematics.c): the host's ODE bodies read (the
 * kinematics), its mass handed to ODE (flexride/flex.h fr_flex_mass) and the world step; the
 * modal coupling itself (flex_body.c) reads the bodies through these alone. */
#ifndef FR_FLEX_INTERNAL_H
#define FR_FLEX_INTERNAL_H

#include "vehicle_internal.h"

/* A host body's state as ODE holds it (its own storage, valid until the body is destroyed). */
typedef struct frFlexHost {
  const dReal *p; /* centre of mass, world [m] */
  const dReal *R; /* rotation, ODE's 3x4 row-major [-] */
  const dReal *v; /* [m/s] */
  const dReal *w; /* [rad/s] */
} frFlexHost;
/* Body b's state (b not NULL). */
frFlexHost fr_flex_host(dBodyID b);
/* Point local (b's frame) in the world and its velocity. */
void fr_flex_host_point(dBodyID b, const double local[3], double p[3], double v[3]);
/* World point pw in b's frame. */
void fr_flex_host_local(dBodyID b, const double pw[3], double local[3]);
/* dWorldStep over h, its failure an error at time t. */
frStatus fr_flex_world_step(dWorldID world, double t, double h, frError *err);

#endif
