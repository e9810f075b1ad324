/* A vehicle with a flexible body in its own ODE world, for the tests of the body's coupling
 * (test_flex_attach, test_flex_loads): the case loaded once, the vehicle of a model built, made
 * flexible with the case's modal model and settled at rest, then stepped. */
#ifndef FLEXRIDE_TEST_FLEX_RIG_H
#define FLEXRIDE_TEST_FLEX_RIG_H

#include <string.h>

#include "flexride/flex.h"
#include "flexride/run.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

typedef struct Rig {
  dWorldID w;
  frVehicle *v;
} Rig;

/* The vehicle of model m built and made flexible with c's modal model, settled at rest. */
static void rig_make(const frCase *c, const frVehicleModel *m, Rig *g) {
  frError err;
  g->w = dWorldCreate();
  dWorldSetGravity(g->w, 0, 0, -9.81);
  assert_int_equal(fr_vehicle_build(m, g->w, NULL, &g->v, &err), FR_OK);
  if (fr_vehicle_flex_attach(g->v, c->modal, &c->body_opt, &err) != FR_OK) fail_msg("%s", err.msg);
  frStaticInfo info;
  if (fr_vehicle_settle_static(g->v, fr_case_road(c), &info, &err) != FR_OK)
    fail_msg("%s", err.msg);
}

static void rig_free(Rig *g) {
  fr_vehicle_destroy(g->v);
  dWorldDestroy(g->w);
}

/* n steps of h from t = 0 under control fn (user; NULL: none); q copied out (nq). */
static void rig_steps(Rig *g, const frCase *c, frControlFn fn, void *user, int n, double h,
                      double *q) {
  frError err;
  fr_vehicle_set_control(g->v, fn, user);
  double t = 0;
  for (int i = 0; i < n; i++, t += h)
    if (fr_vehicle_step(g->v, fr_case_road(c), t, h, &err) != FR_OK) fail_msg("%s", err.msg);
  const fbModalBody *b = fr_vehicle_flex_body(g->v);
  memcpy(q, fb_modal_body_q(b), fb_modal_body_nq(b) * sizeof *q);
}

/* The case of scenario scn with sets, loaded once (its modes solved from the deck). */
static int rig_case_load(void **state, const char *scn, const char *const *sets) {
  frCase *c = NULL;
  frError err;
  if (fr_case_load(scn, sets, &c, &err) != FR_OK) {
    print_error("%s\n", err.msg);
    return -1;
  }
  *state = c;
  return 0;
}

static int case_free(void **state) {
  fr_case_free(*state);
  return 0;
}

#endif
