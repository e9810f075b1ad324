/* The plugin flexible body's host side: the host's ODE bodies read for the coupling (the
 * kinematics), the modal model's mass handed to ODE, the world step of fr_flex_step. With the
 * loads added through fr_ode_add_load (sim_world.c), the flexible body's only ODE calls. */
#include "flex_internal.h"
#include "flexride/flex.h"

frStatus fr_flex_mass(const fbModal *m, dMass *mass, frError *err) {
  const fbMassProps *p = &m->mass;
  if (!(p->mass > 0.0) || !(p->I_cg[0][0] > 0.0) || !(p->I_cg[1][1] > 0.0) ||
      !(p->I_cg[2][2] > 0.0))
    return fr_error_set(err, FR_ERR_INPUT,
                        "flexible body: expected a positive mass and inertia in the modal model, "
                        "found %g kg, Ixx Iyy Izz %g %g %g kg m^2",
                        p->mass, p->I_cg[0][0], p->I_cg[1][1], p->I_cg[2][2]);
  dMassSetZero(mass);
  dMassSetParameters(mass, p->mass, 0, 0, 0, p->I_cg[0][0], p->I_cg[1][1], p->I_cg[2][2],
                     p->I_cg[0][1], p->I_cg[0][2], p->I_cg[1][2]);
  if (!dMassCheck(mass))
    return fr_error_set(err, FR_ERR_INPUT,
                        "flexible body: the modal model's inertia is not positive definite or "
                        "breaks the triangle inequality");
  return FR_OK;
}

frFlexHost fr_flex_host(dBodyID b) {
  frFlexHost h = {dBodyGetPosition(b), dBodyGetRotation(b), dBodyGetLinearVel(b),
                  dBodyGetAngularVel(b)};
  return h;
}

void fr_flex_host_point(dBodyID b, const double local[3], double p[3], double v[3]) {
  dVector3 pw, vw;
  dBodyGetRelPointPos(b, local[0], local[1], local[2], pw);
  dBodyGetRelPointVel(b, local[0], local[1], local[2], vw);
  for (int k = 0; k < 3; k++)
    p[k] = pw[k], v[k] = vw[k];
}

void fr_flex_host_local(dBodyID b, const double pw[3], double local[3]) {
  dVector3 l;
  dBodyGetPosRelPoint(b, pw[0], pw[1], pw[2], l);
  local[0] = l[0], local[1] = l[1], local[2] = l[2];
}

frStatus fr_flex_world_step(dWorldID world, double t, double h, frError *err) {
  if (!dWorldStep(world, h))
    return fr_error_set(err, FR_ERR_SOLVER, "ODE world step failed at t = %.6f s", t);
  return FR_OK;
}
