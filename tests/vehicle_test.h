/* Shared helpers of the vehicle tests: the closeness assertion of fr_assert.h and the fixture
 * of the sedan built in a world of its own on a flat road. Include after <cmocka.h>. */
#ifndef FLEXRIDE_TESTS_VEHICLE_TEST_H
#define FLEXRIDE_TESTS_VEHICLE_TEST_H

#include <math.h>

#include "flexride/vehicle.h"
#include "fr_assert.h"
#include "road_internal.h"

/* The sedan (vehicles/sedan.yaml) built at its design position in a world of its own, and a
 * road of one feature; fr_sedan_fix initialises ODE, fr_sedan_free closes it. */
typedef struct frSedanFix {
  frVehicleModel *m;
  frRoad *road;
  dWorldID w;
  frVehicle *v;
} frSedanFix;

/* road: the feature's YAML (e.g. "{type: flat}") over x in [x0, x1] [m] at half track 0.75 m;
 * g: gravity [m/s^2] along -z (0: none); damping: the world's linear damping [-] (0: none), set
 * before the build since each ODE body takes the world's damping when it is created. */
static inline void fr_sedan_fix(frSedanFix *f, const char *road, double x0, double x1, double g,
                                double damping) {
  frError err;
  dInitODE2(0);
  assert_int_equal(fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &f->m, &err),
                   FR_OK);
  frRoadFeatureSpec feat;
  assert_int_equal(fr_road_feature_parse(road, NULL, &feat, &err), FR_OK);
  assert_int_equal(fr_road_build(&feat, 1, 0.75, x0, x1, &f->road, &err), FR_OK);
  fr_road_specs_free(&feat, 1);
  f->w = dWorldCreate();
  if (g != 0.0) dWorldSetGravity(f->w, 0, 0, -g);
  if (damping != 0.0) dWorldSetLinearDamping(f->w, damping);
  assert_int_equal(fr_vehicle_build(f->m, f->w, NULL, &f->v, &err), FR_OK);
}

static inline void fr_sedan_free(frSedanFix *f) {
  fr_vehicle_destroy(f->v);
  dWorldDestroy(f->w);
  fr_road_free(f->road);
  fr_vehicle_model_free(f->m);
  dCloseODE();
}

#endif
