/* Tests of src/vehicle/vehicle_load.c and src/vehicle/vehicle_corner.c: the bundled sedan loads
 * with the right masses and mirrored hard points; bad input (negative mass, missing hard point, an
 * unassemblable corner, an unknown key) is an input error naming file:line:col, the key,
 * and for geometry the corner and the joint. */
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

#include <jansson.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"

static char *fr_slurp(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *s = calloc((size_t)n + 1, 1);
  assert_int_equal(fread(s, 1, (size_t)n, f), (size_t)n);
  fclose(f);
  return s;
}

/* A copy of the sedan whose front corner file has `from` replaced by `to`. */
static void fr_bad_sedan(const char *from, const char *to, char *vehicle_path, size_t size) {
  const char *dir = FR_BINARY_DIR "/tests/bad_sedan";
  mkdir(dir, 0777);
  char p[1024];
  snprintf(p, sizeof p, "%s/corners", dir);
  mkdir(p, 0777);
  char *veh = fr_slurp(SEDAN),
       *front = fr_slurp(FR_SOURCE_DIR "/vehicles/corners/macpherson_front.yaml");
  char *rear = fr_slurp(FR_SOURCE_DIR "/vehicles/corners/strut_rear.yaml");
  char *at = strstr(front, from);
  assert_non_null(at);
  snprintf(p, sizeof p, "%s/corners/macpherson_front.yaml", dir);
  FILE *f = fopen(p, "w");
  fwrite(front, 1, (size_t)(at - front), f);
  fputs(to, f);
  fputs(at + strlen(from), f);
  fclose(f);
  snprintf(p, sizeof p, "%s/corners/strut_rear.yaml", dir);
  f = fopen(p, "w");
  fputs(rear, f);
  fclose(f);
  snprintf(vehicle_path, size, "%s/sedan.yaml", dir);
  f = fopen(vehicle_path, "w");
  fputs(veh, f);
  fclose(f);
  free(veh), free(front), free(rear);
}

static void test_sedan(void **state) {
  (void)state;
  frVehicleModel *m = NULL;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  fr_assert_near(m->chassis.mass, 1442.1, 1e-12);
  double unsprung = 2 * (2.72 + 25.97 + 3.0 + 18.0) + 2 * (3.5 + 20.0 + 3.0 + 15.4);
  fr_assert_near(fr_vehicle_model_mass(m), 1442.1 + unsprung, 1e-9);
  /* right corners mirror the left: y -> -y, the front set offset to the wheel-centre height */
  for (int k = 0; k < FR_HP_COUNT; k++) {
    fr_assert_near(m->corner[1].hp[k][1], -m->corner[0].hp[k][1], 0);
    fr_assert_near(m->corner[1].hp[k][2], m->corner[0].hp[k][2], 0);
  }
  fr_assert_near(m->corner[0].hp[FR_HP_STRUT_TOP][2], 0.46863 + 0.3057, 1e-12);
  fr_assert_near(m->corner[2].hp[FR_HP_WHEEL_CENTRE][0], -2.757, 1e-12);
  assert_string_equal(m->corner[0].ops->name, "macpherson");
  assert_string_equal(m->corner[3].ops->name, "strut_rear");
  assert_int_equal(m->corner[2].driven, 1);
  assert_int_equal(m->corner[0].driven, 0);
  /* camber -2 deg: the spin axis rises outboard, atan2(-s_z, s_y) = -2 deg on both sides */
  fr_assert_near(atan2(-m->corner[0].spin[2], m->corner[0].spin[1]) * 180 / 3.14159265358979, -2.0,
                 1e-9);
  fr_assert_near(atan2(-m->corner[1].spin[2], -m->corner[1].spin[1]) * 180 / 3.14159265358979, -2.0,
                 1e-9);
  assert_int_equal(m->npoint, 4);
  assert_string_equal(m->point[0].name, "driver_seat");
  fr_vehicle_model_free(m);
}

static void fr_expect_error(const char *path, const char *const *ov, const char *a, const char *b,
                            const char *c) {
  frVehicleModel *m = NULL;
  frError err;
  fr_error_clear(&err);
  assert_int_equal(fr_vehicle_model_load(path, ov, &m, &err), FR_ERR_INPUT);
  assert_null(m);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, a));
  if (b) assert_non_null(strstr(err.msg, b));
  if (c) assert_non_null(strstr(err.msg, c));
}

static void test_negative_mass(void **state) {
  (void)state;
  const char *ov[] = {"chassis.mass=-5", NULL};
  fr_expect_error(SEDAN, ov, "chassis.mass", "-5", NULL);
  char p[1024];
  fr_bad_sedan("knuckle: {mass: 25.97", "knuckle: {mass: -25.97", p, sizeof p);
  fr_expect_error(p, NULL, "macpherson_front.yaml:27:19", "bodies.knuckle.mass", NULL);
}

static void test_missing_hard_point(void **state) {
  (void)state;
  char p[1024];
  fr_bad_sedan("  lca_ball: [0.02794, 0.66294, -0.10414]\n", "", p, sizeof p);
  fr_expect_error(p, NULL, "macpherson_front.yaml:", "hardpoints.lca_ball", NULL);
}

static void test_unassemblable(void **state) {
  (void)state;
  char p[1024];
  /* a strut longer than its travel allows */
  fr_bad_sedan("strut_top: [-0.08382, 0.54102, 0.46863]", "strut_top: [-0.08382, 0.54102, 0.66863]",
               p, sizeof p);
  fr_expect_error(p, NULL, "hardpoints.strut_top", "corner FL", "joint strut");
  /* a ball joint off the stated arm radius */
  fr_bad_sedan("  lca: {mass: 2.72,", "  lca: {radius: 0.25, mass: 2.72,", p, sizeof p);
  fr_expect_error(p, NULL, "hardpoints.lca_ball", "corner FL", "joint ball joint");
  /* a tie rod whose stated length the hard points do not give */
  fr_bad_sedan("template: macpherson\n", "template: macpherson\nlink_length: 0.30\n", p, sizeof p);
  fr_expect_error(p, NULL, "hardpoints.tierod_outer", "corner FL", "tie rod");
  /* a tie rod pointing through the kingpin axis cannot hold the steering */
  fr_bad_sedan("tierod_outer: [-0.2, 0.574803759, -0.00127]",
               "tierod_outer: [0.005588, 0.638556, 0.010414]", p, sizeof p);
  fr_expect_error(p, NULL, "hardpoints.tierod_outer", "corner FL", "kingpin axis");
}

/* Whole-vehicle and physical-range checks, each at the key's file:line:col. */
static void test_physical_checks(void **state) {
  (void)state;
  /* a wheelbase the axle offsets do not give names both offsets */
  const char *wb[] = {"wheelbase=3.5", NULL};
  fr_expect_error(SEDAN, wb,
                  "--set:1:11: wheelbase: expected the distance of the front and rear "
                  "wheel centres, 2.757 m",
                  "front.offset (" SEDAN ":13:12)", "rear.offset (" SEDAN ":18:12)");
  const char *seat[] = {"points.driver_seat=[-1.35, 98, 0.45]", NULL};
  fr_expect_error(SEDAN, seat, "--set:1:20: points.driver_seat: expected a point on the vehicle",
                  "found [-1.35, 98, 0.45] m", NULL);
  const char *cg[] = {"chassis.cg=[-1.371, 0, -0.5]", NULL};
  fr_expect_error(SEDAN, cg, "chassis.cg: expected a point on the vehicle", NULL, NULL);
  const char *tri[] = {"chassis.inertia=[572, 2487, 4000]", NULL};
  fr_expect_error(SEDAN, tri,
                  "--set:1:17: chassis.inertia: expected principal moments of a real "
                  "body",
                  "[572, 2487, 4000]", NULL);
  char p[1024];
  fr_bad_sedan("inertia: [0.35, 0.30", "inertia: [0.95, 0.30", p, sizeof p);
  fr_expect_error(p, NULL, "macpherson_front.yaml:27:", "bodies.knuckle.inertia",
                  "expected principal moments");
  /* a spring shorter than its seat distance at design */
  fr_bad_sedan("free_length: 0.6037", "free_length: 0.45", p, sizeof p);
  fr_expect_error(p, NULL,
                  "macpherson_front.yaml:32:16: spring.free_length: corner FL: "
                  "expected a spring compressed at the design seat distance",
                  NULL, NULL);
  fr_bad_sedan("stiffness: [3.0e6, 3.0e6, 1.0e6,", "stiffness: [3.0e6, 3.0e6, 0,", p, sizeof p);
  fr_expect_error(p, NULL, "macpherson_front.yaml:41:", "top_mount.stiffness",
                  "expected translational stiffnesses x y z > 0 N/m");
  fr_bad_sedan("rate: 29770", "curve: [[0, 0], [0.1, 3000], [0.2, 2000]]", p, sizeof p);
  fr_expect_error(p, NULL, "macpherson_front.yaml:31:", "spring.curve",
                  "expected the force rising with deflection (row 3)");
}

static void test_copy_with_chassis(void **state) {
  (void)state;
  frVehicleModel *m = NULL, *c = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  double cg[3] = {-1.4, 0.0, 0.5}, I[6] = {600, 2500, 2800, 0, 30, 0};
  double before = fr_vehicle_model_mass(m), mass0 = m->chassis.mass;
  assert_int_equal(fr_vehicle_model_copy_with_chassis(m, 1500.0, cg, I, &c, &err), FR_OK);
  fr_assert_near(fr_vehicle_model_mass(c) - before, 1500.0 - 1442.1, 1e-9);
  fr_assert_near(c->chassis.products[1], 30.0, 0);
  /* the copy's resolved values state its chassis; the loaded model's keep the file's */
  json_t *rc = json_object_get(c->resolved, "chassis"),
         *rm = json_object_get(m->resolved, "chassis");
  fr_assert_near(json_real_value(json_object_get(rc, "mass")), 1500.0, 0);
  fr_assert_near(json_real_value(json_array_get(json_object_get(rc, "cg"), 0)), -1.4, 0);
  fr_assert_near(json_real_value(json_array_get(json_object_get(rc, "products"), 1)), 30.0, 0);
  fr_assert_near(json_number_value(json_object_get(rm, "mass")), 1442.1, 0);
  /* the loaded model is left as it was */
  fr_assert_near(m->chassis.mass, mass0, 0);
  fr_assert_near(fr_vehicle_model_mass(m), before, 0);
  frVehicleModel *bad_out = m;
  double bad[6] = {600, 2500, 2800, 0, 3000, 0}; /* Ixz too large: not positive definite */
  assert_int_equal(fr_vehicle_model_copy_with_chassis(m, 1500.0, cg, bad, &bad_out, &err),
                   FR_ERR_INPUT);
  assert_null(bad_out);
  assert_non_null(strstr(err.msg, "positive definite"));
  /* positive definite, but Ixx + Iyy < Izz: no body has it */
  double flat[6] = {600, 2500, 3200, 0, 0, 0};
  assert_int_equal(fr_vehicle_model_copy_with_chassis(m, 1500.0, cg, flat, &bad_out, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "triangle inequality"));
  /* ODE takes the products of inertia */
  dInitODE2(0);
  dWorldID w = dWorldCreate();
  frVehicle *v = NULL;
  assert_int_equal(fr_vehicle_build(c, w, NULL, &v, &err), FR_OK);
  dMass dm;
  dBodyGetMass(fr_vehicle_chassis(v), &dm);
  fr_assert_near(dm.mass, 1500.0, 0);
  fr_assert_near(dm.I[2], 30.0, 1e-12); /* row 0, column 2: Ixz */
  fr_assert_near(dBodyGetPosition(fr_vehicle_chassis(v))[0], -1.4, 1e-15);
  fr_vehicle_destroy(v);
  dWorldDestroy(w);
  dCloseODE();
  fr_vehicle_model_free(c);
  fr_vehicle_model_free(m);
}

static void test_unknown_key(void **state) {
  (void)state;
  const char *ov[] = {"chassis.mas=5", NULL};
  fr_expect_error(SEDAN, ov, "chassis.mas", "mass", NULL);
}

/* Every registered corner template fills its ops table as the shared code calls it: each op
 * present, its bodies within the role slots (the common two first), every common hard point
 * named (the shared build, the checks and K&C read them) and its own in distinct keys, and
 * on a bundled vehicle its explicit elements for the step bound within FR_STEP_ELEM_MAX,
 * each with a name, a mass and finite rates. */
static void test_corner_templates_conform(void **state) {
  (void)state;
  static const char *const vehicles[] = {"sedan.yaml", "sedan_dw.yaml", NULL};
  frVehicleModel *vm[2] = {NULL, NULL};
  frError err;
  for (int k = 0; vehicles[k]; k++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/vehicles/%s", FR_SOURCE_DIR, vehicles[k]);
    assert_int_equal(fr_vehicle_model_load(path, NULL, &vm[k], &err), FR_OK);
  }
  size_t n = 0;
  for (; fr_corner_types[n]; n++) {
    const frCornerOps *o = fr_corner_types[n];
    assert_ptr_equal(fr_corner_ops_find(o->name), o);
    assert_true(o->read && o->derive && o->check && o->build && o->joints && o->forces &&
                o->step_elems);
    assert_true(o->nrole >= FR_ROLE_TPL0 && o->nrole <= FR_ROLE_MAX);
    for (int r = 0; r < o->nrole; r++)
      assert_true(o->role_names[r] && o->body_keys[r]);
    assert_non_null(o->link_name);
    assert_non_null(o->unit_key);
    for (int h = 0; h < FR_HP_COUNT; h++) {
      if (h < FR_HP_TPL0) assert_non_null(o->hp_names[h]);
      for (int j = 0; j < h && o->hp_names[h]; j++)
        assert_true(!o->hp_names[j] || strcmp(o->hp_names[j], o->hp_names[h]));
    }
    int used = 0;
    for (int k = 0; k < 2; k++)
      for (int i = 0; i < FR_CORNER_COUNT; i++) {
        const frCornerModel *c = &vm[k]->corner[i];
        if (c->ops != o) continue;
        for (int rigid = 0; rigid < 2; rigid++) {
          frStepElem e[FR_STEP_ELEM_MAX];
          int ne = o->step_elems(c, rigid, e);
          assert_true(ne >= 0 && ne <= FR_STEP_ELEM_MAX);
          for (int j = 0; j < ne; j++)
            assert_true(e[j].what && e[j].m > 0.0 && isfinite(e[j].k) && isfinite(e[j].c) &&
                        e[j].k >= 0.0 && e[j].c >= 0.0);
        }
        used = 1;
      }
    assert_true(used); /* each template on a bundled vehicle */
  }
  assert_true(n >= 3);
  fr_vehicle_model_free(vm[0]);
  fr_vehicle_model_free(vm[1]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sedan),
      cmocka_unit_test(test_corner_templates_conform),
      cmocka_unit_test(test_negative_mass),
      cmocka_unit_test(test_missing_hard_point),
      cmocka_unit_test(test_unassemblable),
      cmocka_unit_test(test_unknown_key),
      cmocka_unit_test(test_copy_with_chassis),
      cmocka_unit_test(test_physical_checks),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
