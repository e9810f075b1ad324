/* Fuzz target of the K&C rig on vehicle files: the bytes are a vehicle file (its corners from
 * vehicles/corners) or, with a "template" or "hardpoints" key, a corner file placed as the
 * front axle of a one-axle K&C vehicle; a model that loads runs a short K&C test (parallel
 * travel and, by the input's size, rack travel one step either side of design or a lateral
 * load ladder of one step each side; with bushings or rigid joints, by the size's parity). No input
 * may reach an ODE assertion or abort (a crash for the harness); a run ends in success (all rows)
 * or in a status with a message, the rows kept before the failure and none past it. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "flexride/kc.h"
#include "flexride/vehicle.h"
#include "vehicle_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char fz_dir[64], fz_vehicle[128], fz_corner[128], fz_pair[128], fz_corners[128];

static void fz_cleanup(void) {
  unlink(fz_corners);
  unlink(fz_pair);
  rmdir(fz_dir);
}

/* A temporary folder with a link to the bundled corner files and the one-axle vehicle that
 * carries a fuzzed corner file (the bundled e90_front_kc's chassis), made once. */
static void fz_setup(void) {
  if (fz_dir[0]) return;
  snprintf(fz_dir, sizeof fz_dir, "/tmp/flexride_fuzz_kc_XXXXXX");
  if (!mkdtemp(fz_dir)) abort();
  snprintf(fz_vehicle, sizeof fz_vehicle, "%s/fuzz.yaml", fz_dir);
  snprintf(fz_corner, sizeof fz_corner, "%s/fuzz_corner.yaml", fz_dir);
  snprintf(fz_pair, sizeof fz_pair, "%s/pair.yaml", fz_dir);
  snprintf(fz_corners, sizeof fz_corners, "%s/corners", fz_dir);
  if (symlink(FR_SOURCE_DIR "/vehicles/corners", fz_corners) != 0) abort();
  FILE *f = fopen(fz_pair, "w");
  if (!f) abort();
  fputs("name: fuzz_kc\nchassis: {mass: 1442.1, inertia: [572, 2487, 2768], cg: [-1.371, 0, "
        "0.51]}\nwheelbase: 2.757\nfront:\n  corner: fuzz_corner.yaml\n  offset: [0, 0, "
        "0.3057]\n  anti_roll_bar: {stiffness: 9000, arm: 0.5}\n",
        f);
  fclose(f);
  atexit(fz_cleanup);
  dInitODE2(0);
}

/* A status a K&C run may end in, with a message. */
static void check_status(frStatus st, const frError *err) {
  if (st == FR_OK) return;
  if ((st == FR_ERR_INPUT || st == FR_ERR_NUMERIC || st == FR_ERR_USAGE || st == FR_ERR_NOMEM) &&
      err->msg[0])
    return;
  fprintf(stderr, "bad kc status (%s): '%s'\n", fr_status_str(st), err->msg);
  abort();
}

/* One short K&C run of m (rigid joints or bushings; parallel travel, then rack travel or
 * the lateral load as pick says); its rows against the status. */
static void kc_run(const frVehicleModel *m, int rigid, int pick) {
  frKcOptions o;
  fr_kc_options_default(&o);
  int steer = pick && m->axle_on[0] && m->corner[0].ops->steerable;
  o.tests = (1u << FR_KC_PARALLEL) | (1u << (steer ? FR_KC_STEER : FR_KC_LATERAL));
  o.travel[0] = -0.01, o.travel[1] = 0.01, o.travel[2] = 0.01;
  o.rack[0] = -0.005, o.rack[1] = 0.005, o.rack[2] = 0.005;
  o.force = 1000.0, o.load_steps = 1, o.rigid_joints = rigid;
  frKcResult *r = NULL;
  frError err = {0};
  frStatus st = fr_kc_run(m, &o, &r, &err);
  check_status(st, &err);
  if (r && st == FR_OK && r->failed) abort();
  if (r && st != FR_OK && !r->failed && st != FR_ERR_USAGE) abort();
  for (size_t j = 0; r && j < r->nrow; j++)
    if (r->row[j].corner < 0 || r->row[j].corner >= FR_CORNER_COUNT) abort();
  fr_kc_result_free(r);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fz_setup();
  /* a corner file has a template or hard points at its top level (a cheap look) */
  int corner = 0;
  for (size_t i = 0; i + 10 < size && !corner; i++)
    if ((i == 0 || data[i - 1] == '\n') &&
        (!memcmp(data + i, "template:", 9) || !memcmp(data + i, "hardpoints", 10)))
      corner = 1;
  const char *path = corner ? fz_corner : fz_vehicle;
  FILE *f = fopen(path, "wb");
  if (!f) abort();
  fwrite(data, 1, size, f);
  fclose(f);
  frVehicleModel *m = NULL;
  frError err;
  if (fr_vehicle_model_load(corner ? fz_pair : fz_vehicle, NULL, &m, &err) == FR_OK) {
    kc_run(m, (int)(size & 1u), (int)(size >> 1 & 1u)); /* one run an input: twice as many */
  }
  fr_vehicle_model_free(m);
  unlink(path);
  return 0;
}
