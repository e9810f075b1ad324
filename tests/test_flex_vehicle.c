/* Tests of the flexible body in the vehicle (src/vehicle/vehicle_flex.c, src/sim/sim_body.c,
 * src/sim/sim_modes.c) on scenarios/rigid_vs_flex_40kph.yaml, recorded for 1 s (the bar is
 * reached 0.35 s in):
 * - the rigid limit: the body's modal stiffness scaled by 1000 gives the rigid run's rmsi_peak
 *   and a_w within 0.5 % at every point and direction (the elastic modes then lie above 840 Hz);
 * - the flexible run differs from the rigid one at the seats (the body's modes are excited);
 * - the settled state against the full FE deck: the elastic deflection at every point and
 *   mount equals an inertia-relief static solve of the deck under the four settled top-mount
 *   loads within 1 % of the largest (with residual modes; without them it does not), the loads
 *   read from the summary.json of the settled run (body.mounts.<c>.static_force_N and
 *   static_torque_N_m, chassis frame), left and right alike and summing to the chassis weight
 *   less the lower arms' share;
 * - the modal participation's shares of each point sum to 1;
 * - the flat state with the modal coordinates: a vehicle saved mid-run and restored into a
 *   fresh one continues bit for bit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexride/app.h" /* the modes cache of the command line: the body solved once */
#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define TMP_SUMMARY FR_BINARY_DIR "/test_flex_vehicle_tmp"

static frRunResults *run_case(const char *const *ov) {
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frError err;
  fr_error_clear(&err);
  if (fr_app_case_load(SCN, ov, &c, &err) != FR_OK) fail_msg("%s", err.msg);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  if (fr_run_go(r, NULL, NULL, &err) != FR_OK) fail_msg("%s", err.msg);
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_true(res->has_metrics);
  fr_run_free(r);
  fr_case_free(c);
  return res;
}

static double worst_diff(const frRunResults *a, const frRunResults *b, int print) {
  double w = 0.0;
  assert_int_equal(a->npoint, b->npoint);
  for (size_t p = 0; p < a->npoint; p++)
    for (int d = 0; d < 3; d++) {
      const frChannelMetrics *x = &a->point[p].axis[d], *y = &b->point[p].axis[d];
      double e1 = fabs(x->rmsi_peak / y->rmsi_peak - 1), e2 = fabs(x->a_w / y->a_w - 1);
      if (print)
        print_message("%-15s %c rmsi_peak %.5f %.5f (%+.3f %%) a_w %.5f %.5f\n", a->point[p].name,
                      "xyz"[d], x -> rmsi_peak, y -> rmsi_peak,
                      100 * (x->rmsi_peak / y->rmsi_peak - 1), x -> a_w, y -> a_w);
      w = fmax(w, fmax(e1, e2));
    }
  return w;
}

static void test_rigid_limit(void **state) {
  (void)state;
  const char *rig[] = {"duration=1.0", "body.type=rigid", NULL};
  const char *stiff[] = {"duration=1.0", "body.stiffness_scale=1000", NULL};
  const char *flex[] = {"duration=1.0", NULL};
  frRunResults *r = run_case(rig), *s = run_case(stiff), *f = run_case(flex);
  assert_false(r->flexible);
  assert_true(s->flexible && f->flexible);
  double w = worst_diff(s, r, 0);
  print_message("rigid limit (stiffness x 1000): worst rmsi_peak / a_w difference %.3f %%\n",
                100 * w);
  assert_true(w < 0.005);
  /* the flexible body changes the seats' vertical rmsi_peak by more than 5 % */
  double dz = fabs(f->point[0].axis[2].rmsi_peak / r->point[0].axis[2].rmsi_peak - 1);
  print_message("flexible vs rigid, driver seat z rmsi_peak: %+.1f %%\n", 100 * dz);
  assert_true(dz > 0.05);
  /* participation: the shares of each point sum to 1 */
  for (size_t p = 0; p < f->npoint; p++) {
    double sum = 0.0;
    for (size_t k = 0; k < f->nmode; k++)
      sum += f->mode[k].share[p];
    assert_true(fabs(sum - 1.0) < 1e-9);
  }
  assert_true(f->nmode > 20 && f->rigid_coupling < 1e-6);
  fr_run_results_free(r), fr_run_results_free(s), fr_run_results_free(f);
}

/* The case's vehicle built into a world of its own, made flexible. */
typedef struct Rig {
  dWorldID w;
  frVehicle *v;
} Rig;

static void rig_make(const frCase *c, Rig *g) {
  frError err;
  g->w = dWorldCreate();
  dWorldSetGravity(g->w, 0, 0, -9.81);
  assert_int_equal(fr_vehicle_build(fr_case_model(c), g->w, NULL, &g->v, &err), FR_OK);
  assert_int_equal(fr_vehicle_flex_attach(g->v, c->modal, &c->body_opt, &err), FR_OK);
}

static void rig_free(Rig *g) {
  fr_vehicle_destroy(g->v);
  dWorldDestroy(g->w);
}

static void steps(Rig *g, const frCase *c, int n, double *t) {
  frError err;
  for (int i = 0; i < n; i++, *t += 2.5e-4)
    assert_int_equal(fr_vehicle_step(g->v, fr_case_road(c), *t, 2.5e-4, &err), FR_OK);
}

/* The settled run's summary.json (the results written after the settle alone): its
 * body.mounts (a new reference). */
static json_t *settled_mounts(frRun *r, const frCase *c) {
  frRunResults *res = NULL;
  frError err;
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_int_equal(fr_run_results_write(c, res, TMP_SUMMARY, &err), FR_OK);
  fr_run_results_free(res);
  json_error_t je;
  json_t *j = json_load_file(TMP_SUMMARY "/summary.json", 0, &je);
  assert_non_null(j);
  json_t *mounts = json_incref(json_object_get(json_object_get(j, "body"), "mounts"));
  json_decref(j);
  assert_non_null(mounts);
  return mounts;
}

/* After the settle: the elastic deflection of every measurement point and mount against an
 * inertia-relief static solve of the full FE deck under the four settled top-mount loads
 * (ODE side: the bushing's load on the chassis, into the chassis frame), both in the mean
 * axes; the largest difference relative to the largest deflection. */
static double static_check(const char *residual) {
  const char *ov[] = {residual, NULL};
  frCase *c = NULL;
  frRun *r = NULL;
  frError err;
  assert_int_equal(fr_app_case_load(SCN, ov, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  frVehicle *v = fr_run_vehicle(r);
  const frVehicleModel *m = fr_case_model(c);
  int ids[FR_MOUNT_COUNT], out[FR_POINT_MAX + FR_MOUNT_COUNT];
  double loads[6 * FR_MOUNT_COUNT], u[6 * (FR_POINT_MAX + FR_MOUNT_COUNT)];
  dBodyID ch = fr_vehicle_chassis(v);
  json_t *mounts = settled_mounts(r, c);
  double fz = 0.0;
  for (int i = 0; i < FR_MOUNT_COUNT; i++) {
    const frAttachWrench *w = &v->d.c[i].w_mount;
    dVector3 f, t;
    dBodyVectorFromWorld(ch, w->f[0], w->f[1], w->f[2], f);
    dBodyVectorFromWorld(ch, w->t[0], w->t[1], w->t[2], t);
    ids[i] = out[m->npoint + (size_t)i] = m->body.mount[i];
    /* the loads as summary.json states them: the vehicle's own, to the last bit */
    json_t *mj = json_object_get(mounts, fr_corner_name(i));
    for (int k = 0; k < 3; k++) {
      loads[6 * i + k] =
          json_number_value(json_array_get(json_object_get(mj, "static_force_N"), k));
      loads[6 * i + 3 + k] =
          json_number_value(json_array_get(json_object_get(mj, "static_torque_N_m"), k));
      assert_true(loads[6 * i + k] == f[k] && loads[6 * i + 3 + k] == t[k]);
    }
    fz += loads[6 * i + 2];
  }
  /* the load split: left and right alike (1 %), and the four carry the chassis weight but
     the share the lower arms' bushings and the anti-roll bars take (97-100 %; 98.3 %) */
  double weight = m->chassis.mass * 9.81;
  for (int i = 0; i < FR_MOUNT_COUNT; i += 2)
    assert_true(fabs(loads[6 * i + 2] / loads[6 * (i + 1) + 2] - 1.0) < 0.01);
  print_message("settled top-mount loads: sum Fz %.1f N, %.2f %% of the chassis weight %.1f N\n",
                fz, 100 * fz / weight, weight);
  assert_true(fz > 0.97 * weight && fz <= weight);
  json_decref(mounts);
  for (size_t p = 0; p < m->npoint; p++)
    out[p] = m->body.point[p];
  size_t nout = m->npoint + FR_MOUNT_COUNT;
  fbBdfDeck *deck = NULL;
  fbFeModel *fe = NULL;
  fbError fe_err;
  assert_int_equal(fb_bdf_load(m->body.model, &deck, &fe_err), FB_OK);
  fbFeOptions fo = fb_fe_options_default();
  fo.spc_set = 0, fo.ignore_ps = 1;
  assert_int_equal(fb_fe_build(deck, &fo, &fe, &fe_err), FB_OK);
  assert_int_equal(fb_fe_inertia_relief(fe, ids, loads, FR_MOUNT_COUNT, out, nout, u, &fe_err),
                   FB_OK);
  double big = 0.0, worst = 0.0, el[3];
  for (size_t j = 0; j < nout; j++)
    for (int k = 0; k < 3; k++)
      big = fmax(big, fabs(u[6 * j + (size_t)k]));
  for (size_t j = 0; j < nout; j++) {
    if (j < m->npoint)
      assert_int_equal(fr_vehicle_flex_point(v, j, el, NULL, NULL), FR_OK);
    else
      memcpy(el, v->flex.disp + 6 * (j - m->npoint), sizeof el);
    for (int k = 0; k < 3; k++)
      worst = fmax(worst, fabs(el[k] - u[6 * j + (size_t)k]));
  }
  /* q' = 0: settled to the static deflection */
  const fbModalBody *b = fr_vehicle_flex_body(v);
  for (size_t k = 0; k < fb_modal_body_nq(b); k++)
    assert_true(fb_modal_body_qdot(b)[k] == 0.0);
  print_message("settled elastic deflection (%s) against the FE inertia-relief solve: largest "
                "%.1f um, worst difference %.3g %% of it\n",
                residual, 1e6 * big, 100 * worst / big);
  fb_fe_free(fe);
  fb_bdf_free(deck);
  fr_run_free(r);
  fr_case_free(c);
  return worst / big;
}

static void test_static_deflection(void **state) {
  (void)state;
  assert_true(static_check("body.residual=true") < 0.01);
  assert_true(static_check("body.residual=false") > 0.01); /* the residual modes matter */
}

/* body.residual_blocks: one block (the static correction alone) gives fewer residual modes
 * than the default two, and the same static deflection (one block reproduces the dropped
 * modes' static flexibility exactly); 0 is refused naming the key. */
static void test_residual_blocks(void **state) {
  (void)state;
  size_t nres[3] = {0, 0, 0};
  for (int k = 1; k <= 2; k++) {
    char set[64];
    snprintf(set, sizeof set, "body.residual_blocks=%d", k);
    const char *ov[] = {set, NULL};
    frCase *c = NULL;
    frError err;
    assert_int_equal(fr_app_case_load(SCN, ov, &c, &err), FR_OK);
    nres[k] = c->modal->nresidual;
    fr_case_free(c);
  }
  print_message("residual modes: %zu with one block, %zu with two\n", nres[1], nres[2]);
  assert_true(nres[1] > 0 && nres[1] < nres[2]);
  assert_true(static_check("body.residual_blocks=1") < 0.01);
  const char *bad[] = {"body.residual_blocks=0", NULL};
  frCase *c = NULL;
  frError err;
  assert_int_not_equal(fr_app_case_load(SCN, bad, &c, &err), FR_OK);
  assert_non_null(strstr(err.msg, "residual_blocks"));
}

static void test_state_restore(void **state) {
  (void)state;
  frCase *c = NULL;
  frError err;
  assert_int_equal(fr_app_case_load(SCN, NULL, &c, &err), FR_OK);
  Rig a, b;
  rig_make(c, &a);
  rig_make(c, &b);
  double t = 0.0; /* dropped at design onto the road: bounces, the body rings */
  steps(&a, c, 400, &t);
  size_t n = fr_vehicle_state_size(a.v);
  assert_int_equal(n, fr_vehicle_state_size(b.v));
  assert_true(n > fb_modal_body_state_size(fr_vehicle_flex_body(a.v)));
  double *s0 = malloc(n * sizeof *s0), *s1 = malloc(n * sizeof *s1), *s2 = malloc(n * sizeof *s2);
  fr_vehicle_state_save(a.v, s0);
  double t1 = t;
  steps(&a, c, 300, &t);
  fr_vehicle_state_save(a.v, s1);
  assert_int_equal(fr_vehicle_state_restore(b.v, s0, &err), FR_OK);
  steps(&b, c, 300, &t1);
  fr_vehicle_state_save(b.v, s2);
  assert_memory_equal(s1, s2, n * sizeof *s1);
  /* the modal coordinates moved */
  const double *q = fb_modal_body_q(fr_vehicle_flex_body(a.v));
  double qmax = 0.0;
  for (size_t k = 0; k < fb_modal_body_nq(fr_vehicle_flex_body(a.v)); k++)
    qmax = fmax(qmax, fabs(q[k]));
  assert_true(qmax > 1e-6);
  free(s0), free(s1), free(s2);
  rig_free(&a), rig_free(&b);
  fr_case_free(c);
}

int main(void) {
  dInitODE2(0);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_deflection),
      cmocka_unit_test(test_residual_blocks),
      cmocka_unit_test(test_state_restore),
      cmocka_unit_test(test_rigid_limit),
  };
  int rc = cmocka_run_group_tests(tests, NULL, NULL);
  dCloseODE();
  return rc;
}
