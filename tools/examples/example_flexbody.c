/* Example: a flexible body in a program's own ODE world. The sedan's body (its modal file:
 * mass properties, 20 elastic modes, shapes at the mounts and the seats) is an ODE body plus
 * the flexible body of flexride/flex.h, standing on a four-post rig: four kinematic pads,
 * each holding a top-mount node through a 6-axis bushing. The body settles under gravity, then
 * the front pads shake at 12 Hz (1 mm) and the program reports the driver seat's vertical
 * acceleration, rigid and elastic, and checks what it sees: the static sag is the weight over
 * the four bushings' vertical rate (the mean-axis frame leaves the elastic part alone under
 * gravity), the body deforms under the shaking, nothing diverges.
 * Usage: example_flexbody MODAL.fbm; exit 0 when the checks hold. */
#include <math.h>
#include <stdio.h>

#include "flexbody/fb_math.h"
#include "flexride/flex.h"

#define H 2.5e-4     /* step [s] */
#define KZ 4e5       /* bushing rates: translation [N/m] */
#define KROT 2e3     /*   rotation [N m/rad] */
#define CZ 3e3       /* damping, translation [N s/m] */
#define F_SHAKE 12.0 /* [Hz] */
#define A_SHAKE 1e-3 /* [m] */
#define T_SETTLE 2.0 /* [s] */
#define T_SHAKE 1.0  /* [s] */

static const int mounts[4] = {9001, 9002, 9003, 9004};
static const int seat[1] = {9101};

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s MODAL.fbm\n", argv[0]);
    return 2;
  }
  if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
    fprintf(stderr, "example_flexbody: the ODE library could not be initialised\n");
    return 1;
  }
  frError err;
  fr_error_clear(&err);
  fbError fe;
  fbModal *m = NULL;
  if (fb_modal_file_load(argv[1], &m, &fe) != FB_OK) {
    fprintf(stderr, "example_flexbody: %s\n", fe.msg);
    return 2;
  }
  dWorldID world = dWorldCreate();
  dWorldSetGravity(world, 0, 0, -FR_GRAVITY);
  /* the host's body: the modal model's mass at its centre of mass */
  dBodyID body = dBodyCreate(world);
  dMass dm;
  int rc = 1;
  frFlexBody *flex = NULL;
  if (fr_flex_mass(m, &dm, &err) != FR_OK) goto fail;
  dBodySetMass(body, &dm);
  dBodySetPosition(body, m->mass.cg[0], m->mass.cg[1], m->mass.cg[2]);
  /* the rig: a kinematic pad under each mount, a bushing from the pad to the mount node */
  dBodyID pad[4];
  frFlexAttach att[4] = {{0}};
  for (int a = 0; a < 4; a++) {
    long i = fb_modal_node_index(m, mounts[a]);
    if (i < 0) {
      fr_error_set(&err, FR_ERR_INPUT, "%s: no node %d", argv[1], mounts[a]);
      goto fail;
    }
    pad[a] = dBodyCreate(world);
    dBodySetKinematic(pad[a]);
    dBodySetPosition(pad[a], m->xyz[3 * i], m->xyz[3 * i + 1], m->xyz[3 * i + 2]);
    att[a].node = mounts[a], att[a].other = pad[a];
    for (int k = 0; k < 3; k++)
      att[a].k[k] = KZ, att[a].k[3 + k] = KROT, att[a].c[k] = CZ;
  }
  fbModalBodyOptions opt = fb_modal_body_options_default();
  if (fr_flex_make(body, m, &opt, att, 4, seat, 1, &flex, &err) != FR_OK) goto fail;
  /* settle under gravity, then shake the front pads */
  long n_settle = lround(T_SETTLE / H), n_shake = lround(T_SHAKE / H);
  double z0 = dBodyGetPosition(body)[2], sag = 0.0, acc_peak = 0.0, el_peak = 0.0, vz_prev = 0.0;
  for (long k = 0; k < n_settle + n_shake; k++) {
    double t = (double)k * H;
    if (k == n_settle) sag = z0 - dBodyGetPosition(body)[2];
    if (k >= n_settle) /* the pads' velocity at the middle of the step */
      for (int a = 0; a < 2; a++)
        dBodySetLinearVel(pad[a], 0, 0,
                          A_SHAKE * FB_TWO_PI * F_SHAKE *
                              cos(FB_TWO_PI * F_SHAKE * (t + 0.5 * H - T_SETTLE)));
    if (fr_flex_step(flex, world, t, H, &err) != FR_OK) goto fail;
    double pos[3], vel[3], u[3], du[3], ddu[3];
    fr_flex_point(flex, 0, pos, vel, u, du, ddu);
    if (k > n_settle) {
      acc_peak = fmax(acc_peak, fabs((vel[2] - vz_prev) / H));
      el_peak = fmax(el_peak, fabs(ddu[2]));
    }
    vz_prev = vel[2];
  }
  double sag_ref = dm.mass * FR_GRAVITY / (4.0 * KZ);
  printf("static sag %.4f mm (weight over the four vertical rates %.4f mm)\n", 1e3 * sag,
         1e3 * sag_ref);
  printf("front pads at %.0f Hz, %.1f mm: driver seat vertical acceleration peak %.3f m/s^2, "
         "of which elastic %.3f m/s^2 (%zu modal coordinates)\n",
         F_SHAKE, 1e3 * A_SHAKE, acc_peak, el_peak, fb_modal_body_nq(fr_flex_modal(flex)));
  rc = (fabs(sag / sag_ref - 1.0) < 0.02 && el_peak > 1e-3 && acc_peak < 100.0) ? 0 : 1;
  if (rc) fprintf(stderr, "example_flexbody: a check failed\n");
  goto done;
fail:
  fprintf(stderr, "example_flexbody: %s\n", err.msg);
  rc = fr_status_exit_code(err.status);
done:
  fr_flex_free(flex);
  dWorldDestroy(world);
  fb_modal_free(m);
  dCloseODE();
  return rc;
}
