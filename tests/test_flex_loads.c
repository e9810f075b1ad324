/* Tests of the one-way body.attachments (src/vehicle/vehicle_flex.c, src/sim/sim_suspension.c)
 * on scenarios/rigid_vs_flex_40kph.yaml with vehicles/sedan_flex_links.yaml (the body deck
 * with a grid at each lower-arm pivot, tie rod / toe link inner joint and anti-roll bar link):
 * - the modal body holds the mounts and pivots as bushings and the links' and bars' nodes as
 *   load points, appended after the measurement points;
 * - a known load at the FL tie rod node deflects the body there by Phi_n Kt^-1 Phi_n^T F,
 *   Kt = Omega^2 + sum_a Phi_a^T K_a Phi_a computed here from the modal model and the bushings;
 * - after a step the load at each node is the link's ODE joint reaction on the chassis and the
 *   bar's drop-link force on it (chassis frame);
 * - a saved state continues bit for bit;
 * - in a run at rest the tie rod's load deflects the body at its node along the load, by
 *   about its static response. */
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

#include "flex_rig.h"
#include "fr_assert.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define H 2.5e-4    /* step [s] */
#define PUSH 2000.0 /* lateral force on the FL knuckle, outboard [N] */
#define NSTEP 200   /* steps of a run (50 ms) */

/* the body's normal modes alone (its residual modes at 24 nodes cost most of the time) */
static const char *const links[] = {"vehicle=" FR_SOURCE_DIR "/vehicles/sedan_flex_links.yaml",
                                    "body.residual=false", NULL};

static frStatus push(frVehicle *v, double t, double h, void *user, frError *err) {
  (void)t, (void)h, (void)err;
  fr_force_add(v, fr_body_index(0, FR_ROLE_KNUCKLE), user);
  return FR_OK;
}

/* n steps pushed (F NULL: not) from t = 0; q copied out (nq). */
static void run(Rig *g, const frCase *c, const double *F, double *q) {
  rig_steps(g, c, F ? push : NULL, (void *)F, NSTEP, H, q);
}

static int case_load(void **state) { return rig_case_load(state, SCN, links); }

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
      double k[6]; /* body.mount_rotation rigid: the mount's rotational rates off the body */
      for (int d = 0; d < 6; d++)
        k[d] = d < 3 || vm->body.mount_rotation != FR_MOUNT_ROT_RIGID ? vm->corner[a].top_mount.k[d]
                                                                      : 0.0;
      at.node = vm->body.mount[a];
      fb_modal_attach_axes(&at, (const double(*)[3])v->geo.c[a].R_mount, k,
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

/* u = Phi_n Kt^-1 Phi_n^T F at node id (translations) from the modal model. */
static void static_response(const frCase *c, const frVehicle *v, int id, const double F[3],
                            double u[3]) {
  const fbModalBody *mb = fr_vehicle_flex_body(v);
  const fbModal *m = c->modal;
  size_t nq = fb_modal_body_nq(mb), n = (size_t)fb_modal_node_index(m, id);
  double *Kt = malloc(nq * nq * sizeof *Kt), *x = calloc(nq, sizeof *x);
  lapack_int *piv = malloc(nq * sizeof *piv);
  kt_direct(v, m, mb, c->body_opt.stiffness_scale, Kt);
  for (size_t k = 0; k < nq; k++)
    for (int d = 0; d < 3; d++)
      x[k] += fb_modal_phi(m, fb_modal_body_mode(mb, k), n, d) * F[d];
  assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)nq, 1, Kt, (lapack_int)nq, piv, x,
                                 (lapack_int)nq),
                   0);
  for (int d = 0; d < 3; d++) {
    u[d] = 0;
    for (size_t k = 0; k < nq; k++)
      u[d] += fb_modal_phi(m, fb_modal_body_mode(mb, k), n, d) * x[k];
  }
  free(Kt), free(x), free(piv);
}

static void test_static_load(void **state) {
  const frCase *c = *state;
  frError err;
  Rig g;
  rig_make(c, fr_case_model(c), &g);
  frVehicleFlex *f = &g.v->flex;
  size_t l = load_of(g.v, 0, FR_HP_LINK_INNER), p = f->load_point[l];
  const double F[3] = {150.0, -900.0, 60.0}; /* a tie rod's pull, chassis frame [N] */
  double u0[3], u1[3], u[3];
  memset(f->load0, 0, sizeof f->load0);
  assert_int_equal(fr_vehicle_flex_static(g.v, &err), FR_OK);
  fb_modal_body_point_motion(f->mb, p, u0, NULL, NULL);
  memcpy(f->load0 + 6 * p, F, sizeof F);
  assert_int_equal(fr_vehicle_flex_static(g.v, &err), FR_OK);
  fb_modal_body_point_motion(f->mb, p, u1, NULL, NULL);
  static_response(c, g.v, 9301, F, u);
  double e = 0, un = 0, uf = 0;
  for (int d = 0; d < 3; d++) {
    double du = u1[d] - u0[d];
    e = fmax(e, fabs(du - u[d])), un = fmax(un, fabs(u[d])), uf += du * F[d];
  }
  print_message("FL tie rod node under %g N: deflection %.4e m, error %.2e m\n", 900.0, un, e);
  assert_true(un > 1e-7);
  assert_true(e <= 1e-8 * un);
  assert_true(uf > 0);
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

/* A run at rest: the body deflects at the FL tie rod's node, beyond what the same vehicle
 * without that node does, by the static response to the rod's load, with its sign (within
 * 25 %: the response here holds the attachments' other ends, the vehicle lets the arms and
 * rods follow the body). */
static void test_rest(void **state) {
  const frCase *c = *state;
  frError err;
  frVehicleModel *none = NULL; /* the same vehicle without the FL tie rod's node */
  assert_int_equal(fr_vehicle_model_variant(fr_case_model(c), 0, 0, &none, &err), FR_OK);
  size_t k = 0;
  for (size_t a = 0; a < none->body.nattach; a++)
    if (none->body.attach[a].corner != 0 || none->body.attach[a].hp != FR_HP_LINK_INNER)
      none->body.attach[k++] = none->body.attach[a];
  none->body.nattach = k;
  Rig p, n0;
  rig_make(c, fr_case_model(c), &p), rig_make(c, none, &n0);
  assert_int_equal(n0.v->flex.nload, 7);
  const fbModalBody *mb = fr_vehicle_flex_body(p.v);
  size_t nq = fb_modal_body_nq(mb);
  double *q[2] = {calloc(nq, sizeof(double)), calloc(nq, sizeof(double))};
  run(&p, c, NULL, q[0]), run(&n0, c, NULL, q[1]);
  const double *L = p.v->flex.load0 + 6 * p.v->flex.load_point[load_of(p.v, 0, FR_HP_LINK_INNER)];
  const fbModal *m = c->modal;
  size_t n = (size_t)fb_modal_node_index(m, 9301);
  double u[3] = {0, 0, 0}, us[3], e[3];
  static_response(c, p.v, 9301, L, us);
  for (size_t j = 0; j < nq; j++)
    for (int d = 0; d < 3; d++)
      u[d] += fb_modal_phi(m, fb_modal_body_mode(mb, j), n, d) * (q[0][j] - q[1][j]);
  fb_sub3(u, us, e);
  print_message("FL tie rod load [%.1f %.1f %.1f] N: deflection at its node [%.3e %.3e %.3e] m, "
                "static response [%.3e %.3e %.3e] m\n",
                L[0], L[1], L[2], u[0], u[1], u[2], us[0], us[1], us[2]);
  assert_true(fb_norm3(L) > 100.0);
  assert_true(fb_dot3(u, L) > 0.95 * fb_norm3(u) * fb_norm3(L)); /* along the load */
  assert_true(fb_norm3(e) < 0.25 * fb_norm3(us));
  free(q[0]), free(q[1]);
  rig_free(&p), rig_free(&n0);
  fr_vehicle_model_free(none);
}

int main(void) {
  dInitODE2(0);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layout),        cmocka_unit_test(test_static_load),
      cmocka_unit_test(test_settled_loads), cmocka_unit_test(test_state),
      cmocka_unit_test(test_rest),
  };
  int rc = cmocka_run_group_tests(tests, case_load, case_free);
  dCloseODE();
  return rc;
}
