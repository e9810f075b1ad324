/* Example: a program with its own ODE world and loop that embeds the flexride vehicle as a
 * plugin. It loads the sedan and a road, builds the vehicle into its world, lets it settle,
 * drives it at 40 km/h with its own speed controller over the bar, and checks what it sees:
 * wheel loads carry the weight at rest, the speed holds, the bar shows in the tire loads.
 * Usage: example_plugin VEHICLE.yaml ROAD.yaml; exit 0 when the checks hold. */
#include <math.h>
#include <stdio.h>

#include "flexride/vehicle.h"

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s VEHICLE.yaml ROAD.yaml\n", argv[0]);
    return 2;
  }
  frError err;
  fr_error_clear(&err);
  /* the host initialises ODE once, and its data in each thread that steps a world */
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    fprintf(stderr, "example_plugin: the ODE library could not be initialised\n");
    return 1;
  }
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -FR_GRAVITY);
  frVehicleModel *model = NULL;
  frVehicle *car = NULL;
  frRoad *road = NULL;
  int rc = 1;
  if (fr_vehicle_model_load(argv[1], NULL, &model, &err) != FR_OK ||
      fr_road_load_file(argv[2], 0.75, -10.0, 60.0, &road, &err) != FR_OK ||
      fr_vehicle_build(model, world, NULL, &car, &err) != FR_OK) {
    fprintf(stderr, "example_plugin: %s\n", err.msg);
    rc = fr_status_exit_code(err.status);
    goto done;
  }
  const double h = 2.5e-4, v_ref = 40.0 / 3.6;
  double t_settle = 0.0, loads = 0.0, weight = FR_GRAVITY * fr_vehicle_model_mass(model);
  if (fr_vehicle_settle(car, road, h, 20.0, 1e-4, &t_settle, &err) != FR_OK) goto fail;
  for (int i = 0; i < 4; i++)
    loads += fr_vehicle_corner_out(car, i)->tire_fz;
  printf("settled in %.2f s: wheel loads %.1f N, weight %.1f N\n", t_settle, loads, weight);
  /* the host's own loop: a proportional speed controller on the rear wheels, 2 s */
  fr_vehicle_set_speed(car, v_ref);
  double fz_peak = 0.0, v = v_ref;
  for (long k = 0; k < (long)(2.0 / h); k++) {
    v = dBodyGetLinearVel(fr_vehicle_chassis(car))[0];
    double torque = 30.0 + 800.0 * (v_ref - v);
    fr_vehicle_set_drive_torque(car, 2, 0.5 * torque);
    fr_vehicle_set_drive_torque(car, 3, 0.5 * torque);
    if (fr_vehicle_step(car, road, (double)k * h, h, &err) != FR_OK) goto fail;
    fz_peak = fmax(fz_peak, fr_vehicle_corner_out(car, 0)->tire_fz);
  }
  double pos[3], vel[3];
  if (fr_vehicle_body_point(car, 4, pos, vel) != FR_OK) { /* the first measurement point */
    fr_error_set(&err, FR_ERR_USAGE, "the sedan has no measurement point");
    goto fail;
  }
  printf("after 2 s: speed %.3f m/s, front-left tire peak %.0f N, %s at x = %.2f m\n", v, fz_peak,
         fr_vehicle_point_name(car, 0), pos[0]);
  rc = (fabs(loads / weight - 1.0) < 1e-3 && fabs(v / v_ref - 1.0) < 0.02 &&
        fz_peak > 1.2 * loads / 4)
           ? 0
           : 1;
  if (rc) fprintf(stderr, "example_plugin: a check failed\n");
  goto done;
fail:
  fprintf(stderr, "example_plugin: %s\n", err.msg);
  rc = fr_status_exit_code(err.status);
done:
  fr_vehicle_destroy(car);
  fr_road_free(road);
  fr_vehicle_model_free(model);
  dWorldDestroy(world);
  dCloseODE();
  return rc;
}
