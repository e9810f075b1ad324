/* Tests of the one-way body.attachments (src/vehicle/vehicle_flex.c, src/sim/sim_suspension.c)
 * on scenarios/rigid_vs_flex_40kph.yaml with vehicles/sedan_flex_links.yaml (the body deck
 * with a grid at each lower-arm pivot, tie rod / toe link inner joint and anti-roll bar link):
 * - the modal body holds the mounts and pivots as bushings and the links' and bars' nodes as
 *   load points, appended after the measurement points;
 * - a known load at the FL tie rod node deflects the body there by Phi_n Kt^-1 Phi_n^T F,
 *   Kt = Omega^2 + sum_a Phi_a^T K_a Phi_a computed here from the modal model and the bushings;
 * - after a step the load at each node is the link's ODE joint reaction on the chassis and the
 *   bar's drop-link force on it (chassis frame);
 * - a lateral push on the FL knuckle, reacted by the tie rod, deflects the body at the tie
 *   rod's node along the rod's load (u . F > 0), which the same vehicle with the one-way
 *   attachments taken away (its load on the rigid chassis alone) does not. */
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

#include <lapacke.h> /* after the headers using I as a name (complex.h defines it) */
#undef I

#include "fr_assert.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define H 2.5e-4    /* step [s] */
#define PUSH 2000.0 /* lateral force on the FL knuckle, outboard [N] */
#define NSTEP 200   /* steps pushed (50 ms) */

static const char *const links[] = {"vehicle=" FR_SOURCE_DIR "/vehicles/sedan_flex_links.yaml",
                                    NULL};

static frStatus push(frVehicle *v, double t, double h, void *user, frError *err) {
  (void)t, (void)h, (void)err;
  fr_force_add(v, fr_body_index(0, FR_ROLE_KNUCKLE), user);
  return FR_OK;
}

typedef struct Rig {
  dWorldID w;
  frVehicle *v;
} Rig;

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

static void run(Rig *g, const frCase *c, const double *F, double *q) {
  frError err;
  fr_vehicle_set_control(g->v, F ? push : NULL, (void *)F);
  double t = 0;
  for (int i = 0; i < NSTEP; i++, t += H)
    if (fr_vehicle_step(g->v, fr_case_road(c), t, H, &err) != FR_OK) fail_msg("%s", err.msg);
  const fbModalBody *b = fr_vehicle_flex_body(g->v);
  memcpy(q, fb_modal_body_q(b), fb_modal_body_nq(b) * sizeof *q);
}

static int case_load(void **state) {
  frCase *c = NULL;
  frError err;
  if (fr_case_load(SCN, links, &c, &err) != FR_OK) {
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

/* The load of v's body.attachments entry at corner c, hard point hp: its index in the loads. */
static size_t load_of(const frVehicle *v, int c, int hp) {
  for (size_t l = 0; l < v->flex.nload; l++) {
    const frBodyAttach *at = &v->model->body.attach[v->flex.load_attach[l]];
    if (at->corner == c && at->hp == hp) return l;
  }
  fail_msg("no load at corner %d hard point %d", c, hp);
  return 0;
}

static void test_layout(void **state) {
  const frCase *c = *state;
  const frBodyRef *b = &fr_case_model(c)->body;
  assert_int_equal(b->nattach, 16);
  assert_int_equal(b->attach[2].hp, FR_HP_LINK_INNER);
  assert_int_equal(b->attach[3].hp, FR_HP_ARB_LINK);
  assert_int_equal(b->attach[10].hp, FR_HP_LINK_INNER); /* RL toe_inner */
  for (size_t a = 0; a < b->nattach; a++)
    assert_true(b->attach[a].dist < 1e-4);
  Rig g;
  rig_make(c, fr_case_model(c), &g);
  const fbModalBody *mb = fr_vehicle_flex_body(g.v);
  assert_int_equal(fb_modal_body_nattach(mb), 12); /* mounts and pivots: bushings */
  assert_int_equal(g.v->flex.nload, 8);
  assert_int_equal(fb_modal_body_npoint(mb), 12 + 4 + 8);
  size_t l = load_of(g.v, 0, FR_HP_LINK_INNER);
  assert_int_equal(g.v->flex.load_point[l], 16); /* after the mounts, pivots and points */
  assert_int_equal(g.v->flex.load_point[load_of(g.v, 3, FR_HP_ARB_LINK)], 23);
  rig_free(&g);
}

/* Kt of body mb (nq x nq, column-major) from the modal model and v's bushings. */
static void kt_direct(const frVehicle *v, const fbModal *m, const fbModalBody *mb, double s,
                      double *Kt) {
  size_t nq = fb_modal_body_nq(mb);
  const frVehicleModel *vm = v->model;
  memset(Kt, 0, nq * nq * sizeof *Kt);
  for (size_t k = 0; k < nq; k++) {
    double w = 2 * M_PI * m->freq_hz[fb_modal_body_mode(mb, k)];
    Kt[k * nq + k] = s * w * w;
  }
  for (size_t a = 0; a < 4 + vm->body.nattach; a++) {
    fbModalAttach at;
    if (a < 4) {
      at.node = vm->body.mount[a];
      fb_modal_attach_axes(&at, (const double(*)[3])v->geo.c[a].R_mount, vm->corner[a].top_mount.k,
                           vm->corner[a].top_mount.c);
    } else {
      const frBodyAttach *ba = &vm->body.attach[a - 4];
      if (ba->hp != FR_HP_LCA_FRONT && ba->hp != FR_HP_LCA_REAR) continue;
      const frBushingModel *bm = &vm->corner[ba->corner].lca_bushing;
      at.node = ba->node;
      fb_modal_attach_axes(&at, (const double(*)[3])v->geo.c[ba->corner].R_lca, bm->k, bm->c);
    }
    size_t n = (size_t)fb_modal_node_index(m, at.node);
    for (size_t i = 0; i < nq; i++)
      for (size_t j = 0; j < nq; j++) {
        double sum = 0;
        for (int p = 0; p < 6; p++)
          for (int r = 0; r < 6; r++)
            sum += fb_modal_phi(m, fb_modal_body_mode(mb, i), n, p) * at.K[p][r] *
                   fb_modal_phi(m, fb_modal_body_mode(mb, j), n, r);
        Kt[j * nq + i] += sum;
      }
  }
}

static void test_static_load(void **state) {
  const frCase *c = *state;
  frError err;
  Rig g;
  rig_make(c, fr_case_model(c), &g);
  frVehicleFlex *f = &g.v->flex;
  size_t l = load_of(g.v, 0, FR_HP_LINK_INNER), p = f->load_point[l];
  const double F[3] = {150.0, -900.0, 60.0}; /* a tie rod's pull, chassis frame [N] */
  double u0[3], u1[3];
  memset(f->load0, 0, sizeof f->load0);
  assert_int_equal(fr_vehicle_flex_static(g.v, &err), FR_OK);
  memcpy(u0, f->disp + 6 * p, sizeof u0);
  memcpy(f->load0 + 6 * p, F, sizeof F);
  assert_int_equal(fr_vehicle_flex_static(g.v, &err), FR_OK);
  memcpy(u1, f->disp + 6 * p, sizeof u1);
  /* Phi_n Kt^-1 Phi_n^T F from the modal model */
  const fbModalBody *mb = fr_vehicle_flex_body(g.v);
  const fbModal *m = c->modal;
  size_t nq = fb_modal_body_nq(mb), n = (size_t)fb_modal_node_index(m, 9301);
  double *Kt = malloc(nq * nq * sizeof *Kt), *x = calloc(nq, sizeof *x);
  lapack_int *piv = malloc(nq * sizeof *piv);
  kt_direct(g.v, m, mb, c->body_opt.stiffness_scale, Kt);
  for (size_t k = 0; k < nq; k++)
    for (int d = 0; d < 3; d++)
      x[k] += fb_modal_phi(m, fb_modal_body_mode(mb, k), n, d) * F[d];
  assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nq, 1, Kt, (lapack_int)nq, piv, x,
                                 (lapack_int)nq),
                   0);
  double e = 0, un = 0, uf = 0;
  for (int d = 0; d < 3; d++) {
    double u = 0;
    for (size_t k = 0; k < nq; k++)
      u += fb_modal_phi(m, fb_modal_body_mode(mb, k), n, d) * x[k];
    double du = u1[d] - u0[d];
    e = fmax(e, fabs(du - u)), un = fmax(un, fabs(u)), uf += du * F[d];
  }
  print_message("FL tie rod node under %g N: deflection %.4e m, error %.2e m\n", 900.0, un, e);
  assert_true(un > 1e-7);
  assert_true(e <= 1e-8 * un);
  assert_true(uf > 0);
  free(Kt), free(x), free(piv);
  rig_free(&g);
}

/* The static settle's loads (the links' multipliers, the bars' forces) are the ODE ones of the
 * first step from rest: the run starts without a jump of the loads. */
static void test_settled_loads(void **state) {
  const frCase *c = *state;
  frError err;
  Rig g;
  rig_make(c, fr_case_model(c), &g);
  frVehicleFlex *f = &g.v->flex;
  double rest[(FR_FLEX_SLOTS + FR_POINT_MAX) * 6];
  memcpy(rest, f->load0, sizeof rest);
  if (fr_vehicle_step(g.v, fr_case_road(c), 0.0, H, &err) != FR_OK) fail_msg("%s", err.msg);
  for (size_t l = 0; l < f->nload; l++) {
    const double *a = rest + 6 * f->load_point[l], *b = f->load0 + 6 * f->load_point[l];
    print_message("load %zu at rest [%.2f %.2f %.2f] N, after a step [%.2f %.2f %.2f] N\n", l, a[0],
                  a[1], a[2], b[0], b[1], b[2]);
    for (int d = 0; d < 3; d++)
      fr_assert_near(a[d], b[d], 0.01 * fb_norm3(b) + 0.5);
  }
  assert_true(fb_norm3(rest + 6 * f->load_point[load_of(g.v, 0, FR_HP_LINK_INNER)]) > 100.0);
  rig_free(&g);
}

/* A saved state (the last step's loads in it) continues bit for bit in a fresh vehicle. */
static void test_state(void **state) {
  const frCase *c = *state;
  frError err;
  Rig a, b;
  rig_make(c, fr_case_model(c), &a), rig_make(c, fr_case_model(c), &b);
  const double F[3] = {0, PUSH, 0};
  fr_vehicle_set_control(a.v, push, (void *)F), fr_vehicle_set_control(b.v, push, (void *)F);
  double t = 0;
  for (int i = 0; i < 20; i++, t += H)
    if (fr_vehicle_step(a.v, fr_case_road(c), t, H, &err) != FR_OK) fail_msg("%s", err.msg);
  size_t n = fr_vehicle_state_size(a.v);
  assert_int_equal(n, fr_vehicle_state_size(b.v));
  double *x = malloc(n * sizeof *x);
  fr_vehicle_state_save(a.v, x);
  assert_int_equal(fr_vehicle_state_restore(b.v, x, &err), FR_OK);
  for (int i = 0; i < 20; i++, t += H) {
    if (fr_vehicle_step(a.v, fr_case_road(c), t, H, &err) != FR_OK) fail_msg("%s", err.msg);
    if (fr_vehicle_step(b.v, fr_case_road(c), t, H, &err) != FR_OK) fail_msg("%s", err.msg);
  }
  const fbModalBody *ma = fr_vehicle_flex_body(a.v), *mb = fr_vehicle_flex_body(b.v);
  assert_memory_equal(fb_modal_body_q(ma), fb_modal_body_q(mb),
                      fb_modal_body_nq(ma) * sizeof(double));
  free(x);
  rig_free(&a), rig_free(&b);
}

static void test_push(void **state) {
  const frCase *c = *state;
  frError err;
  frVehicleModel *none = NULL; /* the same vehicle with the pivots alone */
  assert_int_equal(fr_vehicle_model_variant(fr_case_model(c), 0, 0, &none, &err), FR_OK);
  size_t k = 0;
  for (size_t a = 0; a < none->body.nattach; a++)
    if (none->body.attach[a].hp == FR_HP_LCA_FRONT || none->body.attach[a].hp == FR_HP_LCA_REAR)
      none->body.attach[k++] = none->body.attach[a];
  none->body.nattach = k;
  Rig p0, p1, n0, n1;
  rig_make(c, fr_case_model(c), &p0), rig_make(c, fr_case_model(c), &p1);
  rig_make(c, none, &n0), rig_make(c, none, &n1);
  assert_int_equal(n0.v->flex.nload, 0);
  const fbModalBody *mb = fr_vehicle_flex_body(p1.v);
  size_t nq = fb_modal_body_nq(mb);
  double *q[4];
  for (int i = 0; i < 4; i++)
    q[i] = calloc(nq, sizeof *q[i]);
  const double F[3] = {0, PUSH, 0};
  run(&p0, c, NULL, q[0]), run(&p1, c, F, q[1]);
  run(&n0, c, NULL, q[2]), run(&n1, c, F, q[3]);
  /* the loads after the last step: the link's reaction and the bar's force, chassis frame */
  frVehicleFlex *f = &p1.v->flex;
  size_t lt = load_of(p1.v, 0, FR_HP_LINK_INNER), la = load_of(p1.v, 1, FR_HP_ARB_LINK);
  const double *Lt = f->load0 + 6 * f->load_point[lt], *La = f->load0 + 6 * f->load_point[la];
  const dReal *fb = dJointGetFeedback(p1.v->j[0].link)->f1;
  double fw[3] = {fb[0], fb[1], fb[2]}, fc[3];
  fr_ode_rot_t(p1.v->ode[FR_BODY_CHASSIS].rot, fw, fc);
  for (int d = 0; d < 3; d++)
    fr_assert_near(Lt[d], fc[d], 1e-12 * (1 + fabs(fc[d])));
  fr_assert_near(La[0], 0.0, 0.0);
  fr_assert_near(La[2], p1.v->d.arb_force[0], 0.0); /* FR: +f up */
  /* the push's elastic deflection at the tie rod node, coupled minus not */
  const fbModal *m = c->modal;
  size_t n = (size_t)fb_modal_node_index(m, 9301);
  const double *L0 = p0.v->flex.load0 + 6 * f->load_point[lt];
  double dL[3] = {Lt[0] - L0[0], Lt[1] - L0[1], Lt[2] - L0[2]}; /* the push's share */
  double u[3] = {0, 0, 0}, uf = 0, un = 0, fn = fb_norm3(dL);
  for (size_t j = 0; j < nq; j++)
    for (int d = 0; d < 3; d++)
      u[d] += fb_modal_phi(m, fb_modal_body_mode(mb, j), n, d) *
              ((q[1][j] - q[0][j]) - (q[3][j] - q[2][j]));
  for (int d = 0; d < 3; d++)
    uf += u[d] * dL[d], un += u[d] * u[d];
  un = sqrt(un);
  print_message("FL tie rod load without the push [%.1f %.1f %.1f] N, with [%.1f %.1f %.1f] N\n",
                L0[0], L0[1], L0[2], Lt[0], Lt[1], Lt[2]);
  print_message(
      "FL tie rod load's change %.1f N; its deflection at the node %.3e m, along the load %.3f\n",
      fn, un, uf / (un * fn));
  assert_true(fn > 50.0);
  assert_true(un > 1e-8);
  assert_true(uf > 0.3 * un * fn); /* along the load */
  for (int i = 0; i < 4; i++)
    free(q[i]);
  rig_free(&p0), rig_free(&p1), rig_free(&n0), rig_free(&n1);
  fr_vehicle_model_free(none);
}

int main(void) {
  dInitODE2(0);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layout),        cmocka_unit_test(test_static_load),
      cmocka_unit_test(test_settled_loads), cmocka_unit_test(test_state),
      cmocka_unit_test(test_push),
  };
  int rc = cmocka_run_group_tests(tests, case_load, case_free);
  dCloseODE();
  return rc;
}
