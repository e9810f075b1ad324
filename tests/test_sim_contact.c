/* Tests of src/sim/sim_contact.c: with the point contact model the effective road under each
 * wheel is its own track's height and slope at the wheel centre's x plus the frame's travel
 * (left wheels on the left track, right on the right: a bar under the left side only raises
 * the left wheel), read again after the frame has moved. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"
#define ROAD FR_BINARY_DIR "/tests/sim_contact_road.yaml"

static void test_contact_tracks(void **state) {
  (void)state;
  frError err;
  dInitODE2(0);
  FILE *fp = fopen(ROAD, "w");
  assert_non_null(fp);
  /* a ramp under both tracks, and a wide bar under the rear-left wheel only (y > 0) */
  fputs("road:\n  - {type: ramp, x: -10, length: 40, height: 2}\n"
        "  - {type: bar, x: -2.7, height: 0.05, width: 1.0, y_min: 0.0, y_max: 5.0}\n",
        fp);
  fclose(fp);
  frVehicleModel *m = NULL;
  frRoad *road = NULL;
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    m->corner[i].tire.ops = &fr_tire_point_ops;
  assert_int_equal(fr_road_load_file(ROAD, 0.75, -20.0, 40.0, &road, &err), FR_OK);
  dWorldID w = dWorldCreate();
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  for (int pass = 0; pass < 2; pass++) {
    double shift = pass ? 1.5 : 0.0;
    fr_vehicle_set_ground(v, 0.0, shift);
    frStepArgs a = {road, 0.0, 0.0};
    assert_int_equal(fr_stage_contact(v, &a, &err), FR_OK);
    for (int i = 0; i < FR_CORNER_COUNT; i++) {
      double p[3];
      fr_wheel_centre(v, i, p, NULL);
      int tr = m->corner[i].side > 0 ? FR_TRACK_LEFT : FR_TRACK_RIGHT;
      const frCornerOut *o = fr_vehicle_corner_out(v, i);
      fr_assert_near(o->road_height, fr_road_height(road, tr, p[0] + shift), 1e-12);
      fr_assert_near(o->road_slope, 2.0 / 40.0, 1e-12);
      printf("  shift %.1f m: %s road height %.4f m\n", shift, fr_corner_name(i), o->road_height);
    }
    /* the bar (5 cm) under the rear-left wheel only, at no shift */
    double dz = fr_vehicle_corner_out(v, 2)->road_height - fr_vehicle_corner_out(v, 3)->road_height;
    if (pass == 0) fr_assert_near(dz, 0.05, 1e-12);
  }
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_road_free(road);
  fr_vehicle_model_free(m);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_contact_tracks)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
