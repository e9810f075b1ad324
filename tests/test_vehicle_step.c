/* Tests of src/vehicle/vehicle_step.c: the quasi-static corner hold (body fixed, wheel centre
 * driven) reproduces the rigid-joint kinematics of the BMW E90 front hard points of
 * kc-definitions.md (an independent constraint solve): camber, toe, wheel-centre dx, dy and
 * motion ratio over +-40 mm, with the lower arms on revolutes (the bundled corner files
 * without their lca_bushings) and, looser, on the bundled bushings; the body-point function
 * is the one hook for the top mounts, and a body point id outside the mounts and the
 * measurement points is refused. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"
#define DT 2.5e-4
#define DEG (180.0 / 3.14159265358979323846)

typedef struct frHeld {
  double camber, toe, dx, dy, L; /* deg, deg, mm, mm, m */
} frHeld;

static void fr_hold_at(frVehicle *v, const frRoad *road, double dz, frHeld *o) {
  frError err;
  double tu;
  assert_int_equal(fr_vehicle_corner_hold(v, 0, 1, dz, &err), FR_OK);
  assert_int_equal(fr_vehicle_settle(v, road, DT, 10.0, 1e-7, &tu, &err), FR_OK);
  double s[3], p[3], pt[3], pl[3];
  fr_wheel_axis_left(v, 0, s); /* left wheel: outboard = left */
  fr_wheel_centre(v, 0, p, NULL);
  o->camber = atan2(-s[2], s[1]) * DEG;
  o->toe = atan2(s[0], s[1]) * DEG;
  const double *wc = v->model->corner[0].hp[FR_HP_WHEEL_CENTRE];
  o->dx = 1e3 * (p[0] - wc[0]), o->dy = 1e3 * (p[1] - wc[1]);
  /* strut length between the body's top mount point and the knuckle's lower point */
  fr_vehicle_body_point(v, 0, pt, NULL);
  fr_body_point_world(fr_corner_body(v, 0, FR_ROLE_KNUCKLE), v->geo.c[0].r_seat[1], pl, NULL);
  o->L = sqrt((pt[0] - pl[0]) * (pt[0] - pl[0]) + (pt[1] - pl[1]) * (pt[1] - pl[1]) +
              (pt[2] - pl[2]) * (pt[2] - pl[2]));
}

/* Body fixed, FL wheel centre held at -40, 0, +40 mm: compare with the reference table;
 * tol_abs, tol_change [deg] for angles, tol_mm for dx, dy, tol_mr for the motion ratio. */
static void fr_kinematics(const char *vehicle, double tol_abs, double tol_change, double tol_mm,
                          double tol_mr) {
  frError err;
  dInitODE2(0);
  frVehicleModel *m = NULL;
  assert_int_equal(fr_vehicle_model_load(vehicle, NULL, &m, &err), FR_OK);
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, -9.81);
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  frRoadFeatureSpec f; /* the road out of reach: no tire load */
  assert_int_equal(fr_road_feature_parse("{type: flat, height: -1}", NULL, &f, &err), FR_OK);
  frRoad *road = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -10, 10, &road, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  /* kc-definitions.md, parallel travel, rigid joints: travel, camber, toe, dx, dy, MR */
  const double ref[3][6] = {{-40, -1.4165, 0.9330, 9.55, -0.33, 0.9524},
                            {0, -2.0000, 0.0000, 0, 0, 0.9915},
                            {40, -2.1445, -0.8638, -9.95, -4.41, 1.0423}};
  frHeld design;
  fr_hold_at(v, road, 0.0, &design);
  for (int r = 0; r < 3; r++) {
    double dz = 1e-3 * ref[r][0];
    frHeld a, lo, hi;
    fr_hold_at(v, road, dz, &a);
    fr_hold_at(v, road, dz - 0.5e-3, &lo);
    fr_hold_at(v, road, dz + 0.5e-3, &hi);
    double mr = -(hi.L - lo.L) / 1e-3;
    printf("  travel %+3.0f mm: camber %.4f (%.4f) toe %.4f (%.4f) dx %.2f (%.2f) dy %.2f (%.2f) "
           "MR %.4f (%.4f)\n",
           ref[r][0], a.camber, ref[r][1], a.toe, ref[r][2], a.dx, ref[r][3], a.dy, ref[r][4], mr,
           ref[r][5]);
    fr_assert_near(a.camber, ref[r][1], tol_abs);
    fr_assert_near(a.toe, ref[r][2], tol_abs);
    fr_assert_near(a.camber - design.camber, ref[r][1] - ref[1][1], tol_change);
    fr_assert_near(a.toe - design.toe, ref[r][2] - ref[1][2], tol_change);
    fr_assert_near(a.dx, ref[r][3], tol_mm);
    fr_assert_near(a.dy, ref[r][4], tol_mm);
    fr_assert_near(mr, ref[r][5], tol_mr);
  }
  assert_int_equal(fr_vehicle_corner_hold(v, 0, 0, 0, &err), FR_OK);
  assert_null(v->j_fix);
  fr_road_free(road);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_vehicle_model_free(m);
  dCloseODE();
}

static char *fr_slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  fseek(fp, 0, SEEK_END);
  long n = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  char *s = calloc((size_t)n + 1, 1);
  assert_int_equal(fread(s, 1, (size_t)n, fp), (size_t)n);
  fclose(fp);
  return s;
}

static void fr_write(const char *path, const char *a, const char *b) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(a, fp);
  if (b) fputs(b, fp);
  fclose(fp);
}

/* The mapping "lca_bushings:" of a corner file taken out (the lines from its key to the
 * next top-level key): the lower arm on a revolute. */
static void fr_strip_bushings(char *s) {
  char *a = strstr(s, "\nlca_bushings:");
  assert_non_null(a);
  char *b = a + 1;
  do
    b = strchr(b, '\n') + 1;
  while (*b == ' ' || *b == '#');
  memmove(a + 1, b, strlen(b) + 1);
}

/* The bundled sedan in dir, its lower arms on revolutes (bushed = 0) or as bundled. */
static void fr_sedan_copy(const char *dir, int bushed) {
  char p[512];
  mkdir(dir, 0777);
  snprintf(p, sizeof p, "%s/corners", dir);
  mkdir(p, 0777);
  const char *names[2] = {"macpherson_front.yaml", "strut_rear.yaml"};
  char *veh = fr_slurp(SEDAN);
  snprintf(p, sizeof p, "%s/sedan.yaml", dir);
  fr_write(p, veh, NULL);
  free(veh);
  for (int k = 0; k < 2; k++) {
    snprintf(p, sizeof p, FR_SOURCE_DIR "/vehicles/corners/%s", names[k]);
    char *c = fr_slurp(p);
    if (!bushed) fr_strip_bushings(c);
    snprintf(p, sizeof p, "%s/corners/%s", dir, names[k]);
    fr_write(p, c, NULL);
    free(c);
  }
}

static void test_corner_hold_kinematics(void **state) {
  (void)state;
  /* the bundled sedan with its lower arms on revolutes: the top mount bushing's compliance
     under the static loads is the only difference from rigid joints, 0.04 deg at most in
     absolute angles, 0.015 deg in their change with travel */
  fr_sedan_copy(FR_BINARY_DIR "/tests/rigid_sedan", 0);
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(
      fr_vehicle_model_load(FR_BINARY_DIR "/tests/rigid_sedan/sedan.yaml", NULL, &m, &err), FR_OK);
  assert_false(m->corner[0].lca_bushed);
  fr_vehicle_model_free(m);
  fr_kinematics(FR_BINARY_DIR "/tests/rigid_sedan/sedan.yaml", 0.05, 0.015, 0.1, 0.002);
}

static void test_lca_bushings(void **state) {
  (void)state;
  /* the bundled sedan, its lower arms on two rubber bushings each: their compliance adds to
     the top mount's, the wheel centre moving fore and aft by a few tenths of a millimetre on
     the 0.6 kN/mm axial rates under the strut's loads (the rigid-pivot check above is the
     exact one) */
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    assert_true(m->corner[i].lca_bushed);
  fr_vehicle_model_free(m);
  fr_kinematics(SEDAN, 0.1, 0.03, 0.8, 0.005);
}

/* A body-point function that lifts the front-left top mount by 1 mm (a flexible body would
 * add Phi q here). */
static void fr_lifted(const frVehicle *v, int id, const double r0[3], double pos[3], double vel[3],
                      void *user) {
  fr_vehicle_rigid_point(v, id, r0, pos, vel, user);
  if (id == 0) pos[2] += *(const double *)user;
}

static void test_body_point_hook(void **state) {
  (void)state;
  frError err;
  dInitODE2(0);
  frVehicleModel *m = NULL;
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  dWorldID w = dWorldCreate();
  dWorldSetGravity(w, 0, 0, -9.81);
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(m, w, NULL, &v, &err), FR_OK);
  frRoadFeatureSpec f;
  assert_int_equal(fr_road_feature_parse("{type: flat}", NULL, &f, &err), FR_OK);
  frRoad *road = NULL;
  assert_int_equal(fr_road_build(&f, 1, 0.75, -10, 10, &road, &err), FR_OK);
  fr_road_specs_free(&f, 1);
  double tu, lift = 1e-3;
  assert_int_equal(fr_vehicle_settle(v, road, DT, 10.0, 1e-6, &tu, &err), FR_OK);
  double p0[3], p1[3];
  assert_int_equal(fr_vehicle_body_point(v, 0, p0, NULL), FR_OK);
  /* ids outside the mounts and measurement points are refused, the outputs untouched */
  int last = FR_MOUNT_COUNT + (int)fr_vehicle_point_count(v) - 1;
  double q[3] = {7, 7, 7}, qv[3] = {7, 7, 7};
  assert_int_equal(fr_vehicle_body_point(v, last, q, qv), FR_OK);
  assert_true(q[0] != 7.0 && qv[0] != 7.0);
  for (int k = 0; k < 3; k++)
    q[k] = qv[k] = 7.0;
  assert_int_equal(fr_vehicle_body_point(v, last + 1, q, qv), FR_ERR_USAGE);
  assert_int_equal(fr_vehicle_body_point(v, -1, q, qv), FR_ERR_USAGE);
  for (int k = 0; k < 3; k++)
    assert_true(q[k] == 7.0 && qv[k] == 7.0);
  fr_vehicle_set_body_point_fn(v, fr_lifted, &lift);
  fr_vehicle_body_point(v, 0, p1, NULL);
  fr_assert_near(p1[2] - p0[2], lift, 1e-15);
  fr_vehicle_set_body_point_fn(v, NULL, NULL); /* back to rigid */
  fr_vehicle_body_point(v, 0, p1, NULL);
  fr_assert_near(p1[2], p0[2], 0.0);
  fr_vehicle_set_body_point_fn(v, fr_lifted, &lift);
  /* one step: the mount sees the rod 1 mm low, the axial bushing pulls it up (and the body
     down) by about k_z 1 mm along the strut */
  double fz0 = fr_vehicle_corner_out(v, 0)->mount_force[2];
  assert_int_equal(fr_vehicle_step(v, road, 0, DT, &err), FR_OK);
  double dfz = fr_vehicle_corner_out(v, 0)->mount_force[2] - fz0;
  const frBushingModel *b = &m->corner[0].top_mount;
  printf("  top mount lifted 1 mm: body-side vertical load change %.1f N (k_z %.0f N/m)\n", dfz,
         b->k[2]);
  assert_true(dfz < -0.8 * b->k[2] * lift && dfz > -1.2 * b->k[0] * lift);
  fr_road_free(road);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  fr_vehicle_model_free(m);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_corner_hold_kinematics),
      cmocka_unit_test(test_lca_bushings),
      cmocka_unit_test(test_body_point_hook),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
