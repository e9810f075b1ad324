/* The strut templates' shared ops (corner_strut.c): a lower arm with its ball joint to the
 * knuckle, the strut (slider) from the knuckle to the rod, the rod's top mount bushing to the
 * chassis, a tie rod or toe link; corner_macpherson.c and corner_strut_rear.c name them. */
#ifndef FLEXRIDE_CORNER_STRUT_H
#define FLEXRIDE_CORNER_STRUT_H

#include "vehicle_internal.h"

/* The strut rod: the template's own body (the rod slides in the knuckle's tube). */
#define FR_ROLE_ROD FR_ROLE_TPL0

frStatus fr_strut_read(frCfg root, frCornerModel *c, frError *err);
void fr_strut_derive(frCornerModel *c, const int given[4]);
frStatus fr_strut_check(frCfg hpm, const frCornerModel *c, const char *name,
                        const frCornerCheckIn *in, frError *err);
void fr_strut_build(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]);
void fr_strut_joints(frJointSet *s, const frVehicle *v, int i, int ideal);
void fr_strut_forces(frVehicle *v, int i);
int fr_strut_step_elems(const frCornerModel *c, int rigid_joints, frStepElem *e);

#define FR_STRUT_ROLES                                                                             \
  {"lower arm", "knuckle", "strut rod"}, { "lca", "knuckle", "rod" }
#define FR_STRUT_OPS                                                                               \
  fr_strut_read, fr_strut_derive, fr_strut_check, fr_strut_build, fr_strut_joints,                 \
      fr_strut_forces, fr_strut_step_elems, 1

#endif
