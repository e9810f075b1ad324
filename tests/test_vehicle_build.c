/* Tests of src/vehicle_build.c with the step stages: the sedan assembled on ODE settles to a
 * static equilibrium whose wheel loads sum to the weight and split front/rear as the centre
 * of mass says; left equals right; the top mount load is returned per mount; a free decay
 * (dampers off) gives body bounce and pitch and wheel hop within 3 % of the linear estimate
 * from the same model (static stiffness from load increments, masses and inertias). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/metrics.h"
#include "vehicle_internal.h"
#include "vehicle_test.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"
#define DT 2.5e-4
#define G 9.81

typedef struct frFix {
  frVehicleModel *m;
  dWorldID w;
  frVehicle *v;
  frRoad *road;
} frFix;

static void fr_fix_make(frFix *f) {
  frError err;
  fr_error_clear(&err);
  dInitODE2(0);
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &f->m, &err), FR_OK);
  f->w = dWorldCreate();
  dWorldSetGravity(f->w, 0, 0, -G);
  assert_int_equal(fr_vehicle_build(f->m, f->w, NULL, &f->v, &err), FR_OK);
  frRoadFeatureSpec flat;
  memset(&flat, 0, sizeof flat);
  flat.ops = &fr_road_flat_ops;
  assert_int_equal(fr_road_build(&flat, 1, 0.75, -20, 20, &f->road, &err), FR_OK);
  double tu;
  assert_int_equal(fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-5, &tu, &err), FR_OK);
}

static void fr_fix_free(frFix *f) {
  fr_road_free(f->road);
  fr_vehicle_destroy(f->v);
  dWorldDestroy(f->w);
  fr_vehicle_model_free(f->m);
  dCloseODE();
}

static void test_static_equilibrium(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  double W = fr_vehicle_model_mass(f.m) * G, sum = 0, front = 0, xf = 0, xr = 0, mx = 0, ms = 0;
  for (int i = 0; i < 4; i++) {
    const frCornerOut *o = fr_vehicle_corner_out(f.v, i);
    double p[3];
    fr_wheel_centre(f.v, i, p, NULL);
    sum += o->tire_fz;
    if (i < 2) front += o->tire_fz, xf += 0.5 * p[0];
    else xr += 0.5 * p[0];
  }
  /* centre of mass of all bodies, from ODE's own mass records */
  dBodyID b[13] = {f.v->chassis};
  for (int i = 0; i < 4; i++) b[1 + 3 * i] = f.v->c[i].lca, b[2 + 3 * i] = f.v->c[i].knuckle, b[3 + 3 * i] = f.v->c[i].rod;
  for (int k = 0; k < 13; k++) {
    dMass dm;
    dBodyGetMass(b[k], &dm);
    mx += dm.mass * dBodyGetPosition(b[k])[0], ms += dm.mass;
  }
  double share_cg = (mx / ms - xr) / (xf - xr);
  printf("  wheel loads sum %.3f N, weight %.3f N (%.2e); front share %.5f, from CG %.5f\n", sum, W,
         sum / W - 1, front / sum, share_cg);
  fr_assert_near(ms, fr_vehicle_model_mass(f.m), 1e-9);
  assert_true(fabs(sum / W - 1.0) < 1e-3);
  assert_true(fabs(front / sum - share_cg) < 1e-3);
  /* symmetric: left equals right */
  fr_assert_near(fr_vehicle_corner_out(f.v, 0)->tire_fz / fr_vehicle_corner_out(f.v, 1)->tire_fz, 1.0, 1e-9);
  /* the top mounts carry the strut loads into the body: vertical sum of the mount forces and
     the lower-arm reactions balance the chassis weight (mounts carry most of it) */
  double mz = 0;
  for (int i = 0; i < 4; i++) mz += fr_vehicle_corner_out(f.v, i)->mount_force[2];
  assert_true(mz > 0.8 * f.m->chassis.mass * G && mz < 1.2 * f.m->chassis.mass * G);
  fr_fix_free(&f);
}

/* Peak frequency of x[n] (fs) in [f0, f1] Hz: zero-padded FFT, parabolic interpolation. */
static double fr_peak(const double *x, size_t n, double fs, double f0, double f1) {
  size_t N = 1;
  while (N < 8 * n) N <<= 1;
  double *pad = calloc(N, sizeof *pad), *re = malloc((N / 2 + 1) * sizeof *re), *im = malloc((N / 2 + 1) * sizeof *im);
  double mean = 0;
  for (size_t i = 0; i < n; i++) mean += x[i] / (double)n;
  for (size_t i = 0; i < n; i++) pad[i] = (x[i] - mean) * (0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)(n - 1)));
  frError err;
  assert_int_equal(fr_fft_real(pad, N, re, im, &err), FR_OK);
  size_t best = 0;
  double bm = -1;
  for (size_t k = 1; k < N / 2; k++) {
    double f = (double)k * fs / (double)N, a = hypot(re[k], im[k]);
    if (f >= f0 && f <= f1 && a > bm) bm = a, best = k;
  }
  double a0 = hypot(re[best - 1], im[best - 1]), a1 = bm, a2 = hypot(re[best + 1], im[best + 1]);
  double d = 0.5 * (a0 - a2) / (a0 - 2 * a1 + a2);
  free(pad), free(re), free(im);
  return ((double)best + d) * fs / (double)N;
}

/* Static heave and pitch compliance of the settled car: chassis CG height and pitch change
 * under a force and a moment at the CG. */
static void fr_wc_rel(frFix *f, double r[3]) {
  double p[3];
  fr_wheel_centre(f->v, 0, p, NULL);
  dVector3 q;
  dBodyGetPosRelPoint(f->v->chassis, p[0], p[1], p[2], q);
  r[0] = q[0], r[1] = q[1], r[2] = q[2];
}

/* Also the front-left wheel centre's path relative to the body under the heave load:
 * slope[2] = dx/dz, dy/dz. */
static void fr_compliance(frFix *f, double K[2][2], double slope[2]) {
  double r0[3], r1[3];
  fr_wc_rel(f, r0);
  const double F = 500.0, M = 500.0;
  double z0 = dBodyGetPosition(f->v->chassis)[2], q0 = dBodyGetRotation(f->v->chassis)[2], C[2][2];
  frError err;
  double tu;
  for (int c = 0; c < 2; c++) {
    double fo[3] = {0, 0, c == 0 ? -F : 0}, to[3] = {0, c == 1 ? M : 0, 0};
    fr_vehicle_set_chassis_load(f->v, fo, to);
    assert_int_equal(fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-6, &tu, &err), FR_OK);
    double dz = dBodyGetPosition(f->v->chassis)[2] - z0, dq = dBodyGetRotation(f->v->chassis)[2] - q0;
    /* coordinates: CG displacement down [m], pitch nose down [rad]; loads: down force,
       nose-down moment */
    C[0][c] = -dz / (c == 0 ? F : M);
    C[1][c] = dq / (c == 0 ? F : M);
    if (c == 0) {
      fr_wc_rel(f, r1);
      slope[0] = (r1[0] - r0[0]) / (r1[2] - r0[2]), slope[1] = (r1[1] - r0[1]) / (r1[2] - r0[2]);
    }
  }
  /* heave and pitch are nearly uncoupled (I_yy close to m a b, similar axle rates) */
  printf("  compliance %.4e %.4e %.4e %.4e\n", C[0][0], C[0][1], C[1][0], C[1][1]);
  assert_true(fabs(C[0][1] * C[1][0]) < 1e-2 * C[0][0] * C[1][1]);
  fr_vehicle_set_chassis_load(f->v, NULL, NULL);
  assert_int_equal(fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-6, &tu, &err), FR_OK);
  double det = C[0][0] * C[1][1] - C[0][1] * C[1][0];
  K[0][0] = C[1][1] / det, K[1][1] = C[0][0] / det, K[0][1] = -C[0][1] / det, K[1][0] = -C[1][0] / det;
}

/* Free decay from the settled state: chassis velocity (down, nose-down rate) and a vertical
 * knuckle kick; records the projection on mode (e0, e1) and the front-left wheel centre
 * height relative to the chassis, every 4th step. Re-settles afterwards. */
static void fr_free_decay(frFix *f, double vdown, double wq, double vk, size_t n, double **sig,
                          double **zk, double e0, double e1) {
  const dReal *vc = dBodyGetLinearVel(f->v->chassis);
  dBodySetLinearVel(f->v->chassis, vc[0], vc[1], vc[2] - vdown);
  dBodySetAngularVel(f->v->chassis, 0, wq, 0);
  for (int i = 0; i < 4; i++) {
    const dReal *vk0 = dBodyGetLinearVel(f->v->c[i].knuckle);
    dBodySetLinearVel(f->v->c[i].knuckle, vk0[0], vk0[1], vk0[2] + vk);
  }
  *sig = malloc(n * sizeof **sig), *zk = malloc(n * sizeof **zk);
  frError err;
  double z0 = dBodyGetPosition(f->v->chassis)[2];
  for (size_t i = 0; i < 4 * n; i++) {
    assert_int_equal(fr_vehicle_step(f->v, f->road, (double)i * DT, DT, &err), FR_OK);
    if (i % 4) continue;
    double p[3], zc = dBodyGetPosition(f->v->chassis)[2];
    fr_wheel_centre(f->v, 0, p, NULL);
    (*sig)[i / 4] = e0 * (z0 - zc) + e1 * dBodyGetRotation(f->v->chassis)[2];
    (*zk)[i / 4] = p[2] - zc;
  }
  double tu;
  fr_vehicle_set_damper_scale(f->v, 1.0);
  assert_int_equal(fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-6, &tu, &err), FR_OK);
  fr_vehicle_set_damper_scale(f->v, 0.0);
}

static void test_free_decay(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  double K[2][2], sl[2] = {0.0, 0.0};
  fr_compliance(&f, K, sl);
  /* sprung mass and pitch inertia: chassis, rods (on the top mounts), half the lower arms */
  const frVehicleModel *m = f.m;
  double ms = m->chassis.mass, Iy = m->chassis.inertia[1];
  for (int i = 0; i < 4; i++) {
    const frCornerModel *c = &m->corner[i];
    double dx = c->rod.cg[0] - m->chassis.cg[0], dz = c->rod.cg[2] - m->chassis.cg[2];
    ms += c->rod.mass + 0.5 * c->lca.mass;
    Iy += c->rod.mass * (dx * dx + dz * dz) + 0.5 * c->lca.mass * dx * dx;
  }
  /* eigenvalues of diag(ms, Iy)^-1 K */
  double a = K[0][0] / ms, d = K[1][1] / Iy, b = K[0][1] / ms, c2 = K[1][0] / Iy;
  double tr = a + d, dt = a * d - b * c2, disc = sqrt(tr * tr / 4 - dt);
  /* wheel hop: wheel rate from the ride rate in series with the tire, unsprung mass of the
     knuckle with its wheel and the lower arm's inertia about its axis at the ball joint */
  double kt = m->corner[0].tire.cz;
  fr_vehicle_set_damper_scale(f.v, 0.0);
  /* mode shapes (down, nose down) of the 2-DOF model; each excited on its own by a
     velocity along it, the knuckles kicked in the first run for the hop */
  double lam[2] = {tr / 2 - disc, tr / 2 + disc}, fm[2], fh = 0.0;
  for (int mode = 0; mode < 2; mode++) {
    double e0 = -b, e1 = a - lam[mode], en = hypot(e0 * 1.0, e1 * 0.5);
    e0 /= en, e1 /= en;
    double *sig = NULL, *zk = NULL;
    size_t n = (size_t)(16.0 / DT) / 4;
    fr_free_decay(&f, 0.03 * e0, 0.03 * e1, mode == 0 ? 0.3 : 0.0, n, &sig, &zk, e0, e1);
    double fs = 1.0 / (4 * DT);
    fm[mode] = fr_peak(sig, n, fs, 0.5, 3.0);
    if (mode == 0) fh = fr_peak(zk, n, fs, 6.0, 25.0);
    free(sig), free(zk);
  }
  double f_lo = sqrt(lam[0]) / (2 * M_PI), f_hi = sqrt(lam[1]) / (2 * M_PI);
  /* hop estimate */
  const frCornerModel *c = &m->corner[0];
  double ax[3], w[3], L = 0, along = 0, r2 = 0;
  for (int k = 0; k < 3; k++) ax[k] = c->hp[FR_HP_LCA_FRONT][k] - c->hp[FR_HP_LCA_REAR][k], L += ax[k] * ax[k];
  L = sqrt(L);
  for (int k = 0; k < 3; k++) ax[k] /= L, w[k] = c->lca.cg[k] - c->hp[FR_HP_LCA_REAR][k], along += ax[k] * w[k];
  for (int k = 0; k < 3; k++) r2 += w[k] * w[k];
  double rcg2 = r2 - along * along, rb2 = 0, alb = 0;
  for (int k = 0; k < 3; k++) w[k] = c->hp[FR_HP_LCA_BALL][k] - c->hp[FR_HP_LCA_REAR][k], alb += ax[k] * w[k], rb2 += w[k] * w[k];
  rb2 -= alb * alb;
  /* the knuckle and wheel move along their inclined path (x, y slopes from the heave test),
     the free-rolling wheel spins up with the recession */
  double r_l = dBodyGetPosition(f.v->c[0].knuckle)[2];
  double mu = (c->knuckle.mass + c->wheel.mass) * (1 + sl[0] * sl[0] + sl[1] * sl[1]) +
              c->lca.mass * rcg2 / rb2 + c->wheel.inertia[1] / (r_l * r_l) * sl[0] * sl[0];
  /* front ride rate per corner from the static heave/pitch stiffness at the front axle */
  double xa = -m->chassis.cg[0]; /* front axle ahead of the CG [m] */
  /* front axle ride rate from K: K00 = Kf + Kr, K01 = Kf a - Kr b */
  double bdist = m->wheelbase - xa;
  double Kfa = (K[0][0] * bdist + K[0][1]) / (xa + bdist);
  double kr = 0.5 * Kfa, kw = 1.0 / (1.0 / kr - 1.0 / kt);
  double f_hop = sqrt((kw + kt) / mu) / (2 * M_PI);
  printf("  body modes: estimate %.4f %.4f Hz, measured %.4f %.4f Hz\n", f_lo, f_hi, fm[0], fm[1]);
  printf("  wheel hop: estimate %.3f Hz (k_w %.0f N/m, m_u %.2f kg, path slopes %.3f %.3f), "
         "measured %.3f Hz\n", f_hop, kw, mu, sl[0], sl[1], fh);
  assert_true(fabs(fm[0] / f_lo - 1) < 0.03);
  assert_true(fabs(fm[1] / f_hi - 1) < 0.03);
  assert_true(fabs(fh / f_hop - 1) < 0.03);
  fr_fix_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_equilibrium),
      cmocka_unit_test(test_free_decay),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
