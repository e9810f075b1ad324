/* Tests of body.attachments in the flexible vehicle (src/vehicle/vehicle_body.c,
 * vehicle_flex.c, src/sim/sim_suspension.c) on scenarios/rigid_vs_flex_40kph.yaml with
 * vehicles/sedan_flex_pivots.yaml (the body deck with a grid at each lower-arm pivot):
 * - the node set of the vehicle (mounts, points, attachments) is the case's modal model's;
 * - a fore-aft push on the FL lower arm loads the body's modes through the pivot bushings:
 *   the modal body's wrench at the FL pivot nodes is the pivot bushings' load on the chassis
 *   (the same law, one step apart), the pivot nodes deflect, and the push's modal response
 *   differs from that of the same vehicle with its attachments taken away, in which the
 *   pivots load the rigid chassis alone;
 * - without attachments the modal body holds the four mounts alone (the coupling of before). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#include "flex_rig.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define H 2.5e-4    /* step [s] */
#define PUSH 2000.0 /* fore-aft force on the FL lower arm [N] */
#define NSTEP 200   /* steps pushed (50 ms) */

static const char *const pivots[] = {"vehicle=" FR_SOURCE_DIR "/vehicles/sedan_flex_pivots.yaml",
                                     NULL};

/* The control hook: PUSH forward on the FL lower arm at its centre of mass. */
static frStatus push(frVehicle *v, double t, double h, void *user, frError *err) {
  (void)t, (void)h, (void)err;
  const double *F = user;
  fr_force_add(v, fr_body_index(0, FR_ROLE_LCA), F);
  return FR_OK;
}

/* n steps pushed (F NULL: not) from t = 0; q copied out (nq). */
static void run(Rig *g, const frCase *c, const double *F, double *q) {
  rig_steps(g, c, F ? push : NULL, (void *)F, NSTEP, H, q);
}

static int case_load(void **state) { return rig_case_load(state, SCN, pivots); }

static void test_node_set(void **state) {
  const frCase *c = *state;
  int ids[FR_BODY_NODE_MAX];
  size_t n = fr_vehicle_model_body_nodes(fr_case_model(c), ids);
  assert_int_equal(n, 4 + 4 + 8);
  assert_int_equal(ids[0], 9001);
  assert_int_equal(ids[8], 9201); /* FL lca_front, after the mounts and points */
  assert_int_equal(ids[15], 9208);
  assert_int_equal(c->modal->nnode, n);
  for (size_t k = 0; k < n; k++)
    assert_int_equal(c->modal->node_id[k], ids[k]);
  const frBodyRef *b = &fr_case_model(c)->body;
  assert_int_equal(b->nattach, 8);
  assert_int_equal(b->attach[1].corner, 0);
  assert_int_equal(b->attach[1].hp, FR_HP_LCA_REAR);
  assert_true(b->attach[1].dist < 1e-4);
}

static void test_pivot_push(void **state) {
  const frCase *c = *state;
  frError err;
  frVehicleModel *none = NULL; /* the same vehicle, its attachments taken away */
  assert_int_equal(fr_vehicle_model_variant(fr_case_model(c), 0, 0, &none, &err), FR_OK);
  none->body.nattach = 0;
  Rig p, n0, p1, n1;
  rig_make(c, fr_case_model(c), &p), rig_make(c, fr_case_model(c), &p1);
  rig_make(c, none, &n0), rig_make(c, none, &n1);
  assert_int_equal(fb_modal_body_nattach(fr_vehicle_flex_body(p.v)), 12);
  assert_int_equal(fb_modal_body_nattach(fr_vehicle_flex_body(n0.v)), 4);
  size_t nq = fb_modal_body_nq(fr_vehicle_flex_body(p.v));
  double *q[4];
  for (int k = 0; k < 4; k++)
    q[k] = calloc(nq, sizeof *q[k]);
  const double F[3] = {PUSH, 0, 0};
  run(&p, c, NULL, q[0]), run(&p1, c, F, q[1]);
  run(&n0, c, NULL, q[2]), run(&n1, c, F, q[3]);
  /* the FL pivots' load on the body: the modal body's wrench there against the bushings'
     load on the chassis (world; the chassis at rest, nearly level) */
  const double *wm = fb_modal_body_wrench(fr_vehicle_flex_body(p1.v));
  const frCornerData *d = &p1.v->d.c[0];
  double fx_modal = wm[6 * 4] + wm[6 * 5], fx_rigid = d->w_lca[0].f[0] + d->w_lca[1].f[0];
  print_message("FL pivots' fore-aft load on the body: modal %.2f N, chassis %.2f N (push %g N)\n",
                fx_modal, fx_rigid, PUSH);
  assert_true(fabs(fx_modal) > 0.3 * PUSH);
  assert_true(fabs(fx_modal - fx_rigid) < 0.02 * fabs(fx_rigid));
  /* the pivot nodes deflect fore-aft */
  assert_true(fabs(p1.v->flex.disp[6 * 4] - p.v->flex.disp[6 * 4]) > 1e-7);
  /* the push's modal response with and without the pivots coupled */
  double dp = 0, dn = 0, diff = 0;
  for (size_t k = 0; k < nq; k++) {
    double a = q[1][k] - q[0][k], b = q[3][k] - q[2][k];
    dp = fmax(dp, fabs(a)), dn = fmax(dn, fabs(b)), diff = fmax(diff, fabs(a - b));
  }
  print_message("push's largest modal response: pivots coupled %.3e, not %.3e, difference %.3e "
                "sqrt(kg) m\n",
                dp, dn, diff);
  assert_true(diff > 5 * dn); /* the arm's fore-aft load reaches the body at its pivots */
  for (int k = 0; k < 4; k++)
    free(q[k]);
  rig_free(&p), rig_free(&p1), rig_free(&n0), rig_free(&n1);
  fr_vehicle_model_free(none);
}

int main(void) {
  dInitODE2(0);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_node_set),
      cmocka_unit_test(test_pivot_push),
  };
  int rc = cmocka_run_group_tests(tests, case_load, case_free);
  dCloseODE();
  return rc;
}
