/* The double-wishbone template (src/vehicle/corner_double_wishbone.c) on the K&C rig with
 * rigid joints (vehicles/sedan_dw.yaml, both axles) against an independent loop closure
 * written here: the lower and upper arms' angles about their pivot axes and the upright's
 * turn about its kingpin solved by Newton on the closure equations (kingpin length between
 * the two ball joints, tie rod or toe link length, wheel-centre height) from the hard
 * points, over -80..80 mm of parallel travel: camber, toe, caster, KPI to 1e-9 deg, the
 * wheel centre's x and y and the coil-over length to 1e-9 mm. Also the template's own
 * figures: the upper arm named in the body names, the coil-over's range message. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "kc_internal.h"
#include "vehicle_test.h"

#define DEG (M_PI / 180.0)

/* One corner's hard points (vehicle frame) and its design spin axis (outboard). */
typedef struct dwRef {
  double lf[3], lr[3], lb[3]; /* lower arm pivots (front, rear), ball joint */
  double uf[3], ur[3], ub[3]; /* upper arm */
  double ti[3], to[3];        /* tie rod or toe link inner, outer */
  double wc[3], dl[3], du[3]; /* wheel centre, coil-over lower (arm) and upper (body) ends */
  double spin[3];
  int right;
  int dl_upright; /* 1: the coil-over's lower end on the upright (else on the lower arm) */
} dwRef;

static void sub(const double a[3], const double b[3], double o[3]) {
  for (int k = 0; k < 3; k++)
    o[k] = a[k] - b[k];
}
static double dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static double len(const double a[3]) { return sqrt(dot(a, a)); }
static void cross(const double a[3], const double b[3], double o[3]) {
  o[0] = a[1] * b[2] - a[2] * b[1], o[1] = a[2] * b[0] - a[0] * b[2],
  o[2] = a[0] * b[1] - a[1] * b[0];
}
static double dist(const double a[3], const double b[3]) {
  double d[3];
  sub(a, b, d);
  return len(d);
}

/* v turned by angle t about the unit axis a (Rodrigues). */
static void turn(const double a[3], double t, const double v[3], double o[3]) {
  double c = cos(t), s = sin(t), axv[3], ad = dot(a, v);
  cross(a, v, axv);
  for (int k = 0; k < 3; k++)
    o[k] = v[k] * c + axv[k] * s + a[k] * ad * (1.0 - c);
}

/* Point p0 of an arm turned by t about its pivot axis (front f, rear r). */
static void arm(const double f[3], const double r[3], const double p0[3], double t, double o[3]) {
  double a[3], v[3], w[3];
  sub(f, r, a);
  double n = len(a);
  for (int k = 0; k < 3; k++)
    a[k] /= n;
  sub(p0, r, v);
  turn(a, t, v, w);
  for (int k = 0; k < 3; k++)
    o[k] = r[k] + w[k];
}

/* The upright at x = (lower arm angle, upper arm angle, turn about the kingpin): point (vec 0)
 * or vector (vec 1) p0 of its design pose carried to the present one. */
static void upright(const dwRef *g, const double x[3], const double p0[3], int vec, double o[3]) {
  double bl[3], bu[3], k0[3], k[3], ax[3], v[3], v1[3];
  arm(g->lf, g->lr, g->lb, x[0], bl);
  arm(g->uf, g->ur, g->ub, x[1], bu);
  sub(g->ub, g->lb, k0), sub(bu, bl, k);
  double n0 = len(k0), n = len(k);
  for (int j = 0; j < 3; j++)
    k0[j] /= n0, k[j] /= n;
  cross(k0, k, ax); /* the smallest turn taking k0 to k, then x[2] about k */
  double s = len(ax), c = dot(k0, k);
  if (vec)
    memcpy(v, p0, sizeof v);
  else
    sub(p0, g->lb, v);
  if (s > 0.0) {
    for (int j = 0; j < 3; j++)
      ax[j] /= s;
    turn(ax, atan2(s, c), v, v1);
  } else
    memcpy(v1, v, sizeof v1);
  turn(k, x[2], v1, o);
  if (!vec)
    for (int j = 0; j < 3; j++)
      o[j] += bl[j];
}

static void closure(const dwRef *g, double dz, const double x[3], double r[3]) {
  double bl[3], bu[3], t[3], w[3];
  arm(g->lf, g->lr, g->lb, x[0], bl);
  arm(g->uf, g->ur, g->ub, x[1], bu);
  upright(g, x, g->to, 0, t);
  upright(g, x, g->wc, 0, w);
  r[0] = dist(bu, bl) - dist(g->ub, g->lb);
  r[1] = dist(t, g->ti) - dist(g->to, g->ti);
  r[2] = w[2] - (g->wc[2] + dz);
}

/* Newton from x on the closure at travel dz (central-difference Jacobian, Gauss with partial
 * pivoting) to a residual at rounding. */
static void solve(const dwRef *g, double dz, double x[3]) {
  for (int it = 0; it < 60; it++) {
    double r[3], A[3][4];
    closure(g, dz, x, r);
    if (fabs(r[0]) + fabs(r[1]) + fabs(r[2]) < 1e-16) return;
    for (int c = 0; c < 3; c++) {
      double xp[3], xm[3], rp[3], rm[3], h = 1e-6;
      memcpy(xp, x, sizeof xp), memcpy(xm, x, sizeof xm);
      xp[c] += h, xm[c] -= h;
      closure(g, dz, xp, rp), closure(g, dz, xm, rm);
      for (int q = 0; q < 3; q++)
        A[q][c] = (rp[q] - rm[q]) / (2 * h);
    }
    for (int q = 0; q < 3; q++)
      A[q][3] = -r[q];
    for (int c = 0; c < 3; c++) {
      int p = c;
      for (int q = c + 1; q < 3; q++)
        if (fabs(A[q][c]) > fabs(A[p][c])) p = q;
      for (int k = 0; k < 4; k++) {
        double tmp = A[c][k];
        A[c][k] = A[p][k], A[p][k] = tmp;
      }
      for (int q = c + 1; q < 3; q++) {
        double f = A[q][c] / A[c][c];
        for (int k = c; k < 4; k++)
          A[q][k] -= f * A[c][k];
      }
    }
    double d[3];
    for (int c = 2; c >= 0; c--) {
      d[c] = A[c][3];
      for (int k = c + 1; k < 3; k++)
        d[c] -= A[c][k] * d[k];
      d[c] /= A[c][c];
    }
    for (int c = 0; c < 3; c++)
      x[c] += d[c];
    if (fabs(d[0]) + fabs(d[1]) + fabs(d[2]) < 1e-17) return;
  }
}

/* The reference's hard points from the loaded model (the file's values with the axle's
 * offset, the right side mirrored); the spin axis from the file's camber and toe. */
static const double *hp_key(const frCornerModel *c, const char *key) {
  for (int k = 0; k < FR_HP_COUNT; k++)
    if (c->ops->hp_names[k] && !strcmp(c->ops->hp_names[k], key)) return c->hp[k];
  fail_msg("no hard point %s", key);
  return NULL;
}

static void ref_of(const frCornerModel *c, int right, int dl_upright, dwRef *g) {
  static const char *const key[11] = {
      "lca_front",    "lca_rear",     "lca_outer",    "uca_front",    "uca_rear",    "uca_outer",
      "tierod_inner", "tierod_outer", "wheel_centre", "damper_lower", "damper_upper"};
  double *dst[11] = {g->lf, g->lr, g->lb, g->uf, g->ur, g->ub, g->ti, g->to, g->wc, g->dl, g->du};
  for (int k = 0; k < 11; k++)
    memcpy(dst[k], hp_key(c, key[k]), 3 * sizeof(double));
  double v[3] = {tan(c->toe_deg * DEG), 1.0, -tan(c->camber_deg * DEG)}, n = len(v);
  for (int k = 0; k < 3; k++)
    g->spin[k] = v[k] / n;
  if (right) g->spin[1] = -g->spin[1];
  g->right = right;
  g->dl_upright = dl_upright;
}

typedef struct dwOut {
  double camber, toe, caster, kpi, dx, dy, L; /* deg, mm */
} dwOut;

static void ref_out(const dwRef *g, const double x[3], dwOut *o) {
  double s[3], bl[3], bu[3], w[3], pl[3];
  upright(g, x, g->spin, 1, s);
  arm(g->lf, g->lr, g->lb, x[0], bl);
  arm(g->uf, g->ur, g->ub, x[1], bu);
  upright(g, x, g->wc, 0, w);
  if (g->dl_upright)
    upright(g, x, g->dl, 0, pl);
  else
    arm(g->lf, g->lr, g->dl, x[0], pl);
  double m = g->right ? -1.0 : 1.0, kv[3];
  sub(bu, bl, kv);
  o->camber = atan2(-s[2], m * s[1]) / DEG;
  o->toe = atan2(s[0], m * s[1]) / DEG;
  o->caster = atan2(-kv[0], kv[2]) / DEG;
  o->kpi = atan2(-m * kv[1], kv[2]) / DEG;
  o->dx = 1e3 * (w[0] - g->wc[0]);
  o->dy = 1e3 * m * (w[1] - g->wc[1]);
  o->L = 1e3 * dist(pl, g->du);
}

static frVehicleModel *dw_load_set(const char *const *set) {
  frVehicleModel *m = NULL;
  frError err;
  dInitODE2(0);
  frStatus st = fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan_dw.yaml", set, &m, &err);
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  return m;
}

static frVehicleModel *dw_load(void) { return dw_load_set(NULL); }

static const frKcRow *dw_row(const frKcResult *r, int corner, double t) {
  for (size_t j = 0; j < r->nrow; j++)
    if (r->row[j].test == FR_KC_PARALLEL && r->row[j].corner == corner &&
        fabs(r->row[j].travel_mm - t) < 1e-6)
      return &r->row[j];
  fail_msg("no row %d %g", corner, t);
  return NULL;
}

static void dw_vs_closure(const char *const *set) {
  frVehicleModel *m = dw_load_set(set);
  /* the coil-over's travel per wheel travel: on the upright its axis's vertical share, on the
     lower arm well below it */
  for (int i = 0; i < 4; i += 2) {
    const frCornerModel *c = &m->corner[i];
    const double *du = hp_key(c, "damper_upper"), *dl = hp_key(c, "damper_lower");
    double u[3];
    sub(du, dl, u);
    double uz = fabs(u[2]) / len(u);
    if (set && i == 0)
      assert_true(fabs(c->seat_ratio - uz) < 1e-15);
    else
      assert_true(c->seat_ratio < 0.9 * uz);
  }
  frKcOptions o;
  fr_kc_options_default(&o);
  o.axles = 3u, o.tests = 1u << FR_KC_PARALLEL, o.rigid_joints = 1;
  frKcResult *r = NULL;
  frError err;
  frStatus st = fr_kc_run(m, &o, &r, &err);
  if (st != FR_OK) print_error("%s\n", err.msg);
  assert_int_equal(st, FR_OK);
  double worst_deg = 0.0, worst_mm = 0.0, swing[2] = {0, 0};
  for (int i = 0; i < 4; i++) {
    dwRef g;
    ref_of(&m->corner[i], i % 2, set && i < 2, &g);
    for (int dir = -1; dir <= 1; dir += 2) { /* from design outwards, warm started */
      double x[3] = {0, 0, 0};
      for (int t = 0; dir * t <= 80; t += dir) {
        solve(&g, 1e-3 * t, x);
        dwOut e;
        ref_out(&g, x, &e);
        const frKcRow *k = dw_row(r, i, t);
        double d[4] = {k->camber_deg - e.camber, k->toe_deg - e.toe, k->caster_deg - e.caster,
                       k->kpi_deg - e.kpi};
        double l[3] = {k->wc_d_mm[0] - e.dx, k->wc_d_mm[1] - e.dy, k->strut_length_mm - e.L};
        for (int q = 0; q < 4; q++)
          worst_deg = fmax(worst_deg, fabs(d[q]));
        for (int q = 0; q < 3; q++)
          worst_mm = fmax(worst_mm, fabs(l[q]));
        if (t == 80 || t == -80) swing[i / 2] += fabs(e.camber - m->corner[i].camber_deg);
      }
    }
  }
  print_message("double wishbone vs closure: worst %.3g deg, %.3g mm\n", worst_deg, worst_mm);
  assert_true(worst_deg <= 1e-9);
  assert_true(worst_mm <= 1e-9);
  /* the linkage moves: the camber changes over the travel on both axles (not a fixed point) */
  assert_true(swing[0] > 0.1 && swing[1] > 0.1);
  fr_kc_result_free(r);
  fr_vehicle_model_free(m);
  dCloseODE();
}

static void test_parallel_vs_closure(void **state) {
  (void)state;
  dw_vs_closure(NULL);
}

/* The coil-over on the upright (coilover_on: knuckle) at the front: its length follows the
 * upright, the kinematics the same closure. */
static void test_parallel_upright_coilover(void **state) {
  (void)state;
  const char *const set[] = {"front.coilover_on=knuckle",
                             "front.hardpoints.damper_lower=[0.0,0.64,0.05]",
                             "front.coilover.min_length=0.30", NULL};
  dw_vs_closure(set);
}

/* The corner's bodies are the template's: the upper arm in the body names, three per corner. */
static void test_body_names(void **state) {
  (void)state;
  frVehicleModel *m = dw_load();
  char name[64];
  fr_body_name_of(m, fr_body_index(2, FR_ROLE_TPL0), name, sizeof name);
  assert_string_equal(name, "RL upper arm");
  fr_body_name_of(m, fr_body_index(0, FR_ROLE_LCA), name, sizeof name);
  assert_string_equal(name, "FL lower arm");
  assert_int_equal(m->corner[0].ops->nrole, 3);
  assert_true(m->corner[0].steerable && !m->corner[2].steerable);
  assert_string_equal(m->corner[2].link_name, "toe link");
  /* the coil-over on the lower arm: a motion ratio well below a strut's */
  assert_true(m->corner[0].seat_ratio > 0.5 && m->corner[0].seat_ratio < 0.8);
  fr_vehicle_model_free(m);
  dCloseODE();
}

/* A body section on double wishbones couples the body at the coil-overs' chassis ends: each
 * mount node checked against its corner's damper_upper (sedan_dw's are 0.1 m from the deck's
 * mount nodes: refused at the FL mount's mark, naming the hard point). */
static void test_body_mount_at_damper_upper(void **state) {
  (void)state;
  const char *path = FR_BINARY_DIR "/test_kc_dw_body.yaml";
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fprintf(
      f,
      "wheelbase: 2.757\n"
      "front: {corner: %s/vehicles/corners/double_wishbone_front.yaml, offset: [0, 0, 0.3057]}\n"
      "rear: {corner: %s/vehicles/corners/double_wishbone_rear.yaml, offset: [-2.757, 0, "
      "0.3077], driven: true}\n"
      "body: {model: %s/vehicles/sedan_body.bdf, mounts: {FL: 9001, FR: 9002, RL: 9003, RR: "
      "9004}}\n",
      FR_SOURCE_DIR, FR_SOURCE_DIR, FR_SOURCE_DIR);
  fclose(f);
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(path, NULL, &m, &err), FR_ERR_INPUT);
  print_message("%s\n", err.msg);
  assert_non_null(strstr(err.msg, "body.mounts.FL: expected the FL mount node at the corner's "
                                  "damper_upper hard point [0, 0.52, 0.7257] m"));
  assert_non_null(strstr(err.msg, "found node 9001 at [-0.08382, 0.54102, 0.77433] m"));
  remove(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_parallel_vs_closure),
      cmocka_unit_test(test_parallel_upright_coilover),
      cmocka_unit_test(test_body_names),
      cmocka_unit_test(test_body_mount_at_damper_upper),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
