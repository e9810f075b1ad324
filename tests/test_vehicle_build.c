/* Tests of src/vehicle/vehicle_build.c with the step stages: the sedan assembled on ODE settles to
 * a static equilibrium whose wheel loads sum to the weight and split front/rear as the centre of
 * mass says; left equals right; the top mount load is returned per mount; a free decay (dampers
 * off) gives body bounce and pitch and front and rear wheel hop within 3 % of the linear estimate
 * formed from the vehicle data alone: wheel rates from spring, top mount and the motion ratio of a
 * rigid-joint kinematics solve of the hard points (checked against the kc-definitions.md table),
 * tire rates and lateral scrub, masses and inertias (with the wheels' fore-aft motion along their
 * paths). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "corner_strut.h"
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
  assert_int_equal(fr_road_feature_parse("{type: flat}", NULL, &flat, &err), FR_OK);
  assert_int_equal(fr_road_build(&flat, 1, 0.75, -20, 20, &f->road, &err), FR_OK);
  fr_road_specs_free(&flat, 1);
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
    if (i < 2)
      front += o->tire_fz, xf += 0.5 * p[0];
    else
      xr += 0.5 * p[0];
  }
  /* centre of mass of all bodies, from ODE's own mass records */
  const dBodyID *b = f.v->body;
  for (int k = 0; k < 13; k++) {
    dMass dm;
    dBodyGetMass(b[k], &dm);
    mx += dm.mass * dBodyGetPosition(b[k])[0], ms += dm.mass;
  }
  double share_cg = (mx / ms - xr) / (xf - xr);
  printf("  wheel loads sum %.3f N, weight %.3f N (%.2e); front share %.5f, from CG %.5f\n", sum, W,
         sum / W - 1, front / sum, share_cg);
  fr_assert_near(ms, fr_vehicle_model_mass(f.m), 1e-9);
  /* settling leaves no forces pending on the bodies for the caller's next step */
  for (int k = 0; k < 13; k++) {
    const dReal *F = dBodyGetForce(b[k]), *T = dBodyGetTorque(b[k]);
    for (int j = 0; j < 3; j++)
      assert_true(F[j] == 0.0 && T[j] == 0.0);
  }
  assert_true(fabs(sum / W - 1.0) < 1e-3);
  assert_true(fabs(front / sum - share_cg) < 1e-3);
  /* symmetric: left equals right */
  fr_assert_near(fr_vehicle_corner_out(f.v, 0)->tire_fz / fr_vehicle_corner_out(f.v, 1)->tire_fz,
                 1.0, 1e-9);
  /* the top mounts carry the strut loads into the body: vertical sum of the mount forces and
     the lower-arm reactions balance the chassis weight (mounts carry most of it) */
  double mz = 0;
  for (int i = 0; i < 4; i++)
    mz += fr_vehicle_corner_out(f.v, i)->mount_force[2];
  assert_true(mz > 0.8 * f.m->chassis.mass * G && mz < 1.2 * f.m->chassis.mass * G);
  fr_fix_free(&f);
}

/* The wheel spins freely on its bearing: turning the knuckle about the spin axis (wheel
 * centre at rest, wheel spin zero) slips no tire contact, so the tire gives no longitudinal
 * force (with the knuckle's rate dragging the wheel it would be about c_x r w = 300 N). */
static void test_free_bearing(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  frVehicle *v = f.v;
  double s[3], pw[3];
  fr_wheel_axis_left(v, 0, s);
  fr_wheel_centre(v, 0, pw, NULL);
  const double w = 1.0; /* rad/s about the spin axis */
  const dReal *pc = dBodyGetPosition(fr_corner_body(v, 0, FR_ROLE_KNUCKLE));
  double r[3] = {pw[0] - pc[0], pw[1] - pc[1], pw[2] - pc[2]};
  /* linear velocity of the knuckle's centre of mass that holds the wheel centre still */
  dBodySetAngularVel(fr_corner_body(v, 0, FR_ROLE_KNUCKLE), w * s[0], w * s[1], w * s[2]);
  dBodySetLinearVel(fr_corner_body(v, 0, FR_ROLE_KNUCKLE), -w * (s[1] * r[2] - s[2] * r[1]),
                    -w * (s[2] * r[0] - s[0] * r[2]), -w * (s[0] * r[1] - s[1] * r[0]));
  fr_vehicle_mirror(v); /* the stages read the data's mirror of the bodies */
  v->d.c[0].spin_rate = 0.0;
  v->d.c[0].tire.ux = v->d.c[0].tire.uy = 0.0;
  double vwc[3];
  fr_wheel_centre(v, 0, pw, vwc);
  fr_assert_near(vwc[0], 0.0, 1e-12);
  frStepArgs a = {f.road, 0.0, 1e-6};
  fr_stage_contact(v, &a, NULL);
  fr_stage_tire(v, &a, NULL);
  const frCornerOut *o = fr_vehicle_corner_out(v, 0);
  printf("  knuckle turning at %.1f rad/s about the spin axis: tire fx %.3g N (Fz %.0f N)\n", w,
         o->tire_force[0], o->tire_fz);
  assert_true(fabs(o->tire_force[0]) < 1.0);
  fr_fix_free(&f);
}

/* Peak frequency of x[n] (fs) in [f0, f1] Hz: zero-padded FFT, parabolic interpolation. */
static double fr_peak(const double *x, size_t n, double fs, double f0, double f1) {
  size_t N = 1;
  while (N < 8 * n)
    N <<= 1;
  double *pad = calloc(N, sizeof *pad), *re = malloc((N / 2 + 1) * sizeof *re),
         *im = malloc((N / 2 + 1) * sizeof *im);
  double mean = 0;
  for (size_t i = 0; i < n; i++)
    mean += x[i] / (double)n;
  for (size_t i = 0; i < n; i++)
    pad[i] = (x[i] - mean) * (0.5 - 0.5 * cos(2 * M_PI * (double)i / (double)(n - 1)));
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
  dBodyGetPosRelPoint(fr_vehicle_chassis(f->v), p[0], p[1], p[2], q);
  r[0] = q[0], r[1] = q[1], r[2] = q[2];
}

/* Also the front-left wheel centre's path relative to the body under the heave load:
 * slope[2] = dx/dz, dy/dz. */
static void fr_compliance(frFix *f, double K[2][2], double slope[2]) {
  double r0[3], r1[3];
  fr_wc_rel(f, r0);
  const double F = 500.0, M = 500.0;
  double z0 = dBodyGetPosition(fr_vehicle_chassis(f->v))[2],
         q0 = dBodyGetRotation(fr_vehicle_chassis(f->v))[2], C[2][2];
  frError err;
  double tu;
  for (int c = 0; c < 2; c++) {
    double fo[3] = {0, 0, c == 0 ? -F : 0}, to[3] = {0, c == 1 ? M : 0, 0};
    fr_vehicle_set_chassis_load(f->v, fo, to);
    frStatus sst = fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-5, &tu, &err);
    if (sst != FR_OK) printf("  %s\n", err.msg);
    assert_int_equal(sst, FR_OK);
    double dz = dBodyGetPosition(fr_vehicle_chassis(f->v))[2] - z0,
           dq = dBodyGetRotation(fr_vehicle_chassis(f->v))[2] - q0;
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
  K[0][0] = C[1][1] / det, K[1][1] = C[0][0] / det, K[0][1] = -C[0][1] / det,
  K[1][0] = -C[1][0] / det;
}

/* Free decay from the settled state: chassis velocity (down, nose-down rate) and a vertical
 * knuckle kick; records the projection e0 (CG down) + e1 (pitch) and the front-left and
 * rear-left wheel-centre heights relative to the chassis, every 4th step. Re-settles
 * afterwards. */
static void fr_free_decay(frFix *f, double vdown, double wq, double vk, size_t n, double **sig,
                          double **zk, double **zr, double e0, double e1) {
  const dReal *vc = dBodyGetLinearVel(fr_vehicle_chassis(f->v));
  dBodySetLinearVel(fr_vehicle_chassis(f->v), vc[0], vc[1], vc[2] - vdown);
  dBodySetAngularVel(fr_vehicle_chassis(f->v), 0, wq, 0);
  for (int i = 0; i < 4; i++) {
    const dReal *vk0 = dBodyGetLinearVel(fr_corner_body(f->v, i, FR_ROLE_KNUCKLE));
    dBodySetLinearVel(fr_corner_body(f->v, i, FR_ROLE_KNUCKLE), vk0[0], vk0[1], vk0[2] + vk);
  }
  fr_vehicle_sync(f->v); /* the step reads the vehicle's copy of the bodies */
  *sig = malloc(n * sizeof **sig), *zk = malloc(n * sizeof **zk), *zr = malloc(n * sizeof **zr);
  frError err;
  double z0 = dBodyGetPosition(fr_vehicle_chassis(f->v))[2];
  for (size_t i = 0; i < 4 * n; i++) {
    assert_int_equal(fr_vehicle_step(f->v, f->road, (double)i * DT, DT, &err), FR_OK);
    if (i % 4) continue;
    double p[3], zc = dBodyGetPosition(fr_vehicle_chassis(f->v))[2];
    fr_wheel_centre(f->v, 0, p, NULL);
    (*sig)[i / 4] = e0 * (z0 - zc) + e1 * dBodyGetRotation(fr_vehicle_chassis(f->v))[2];
    (*zk)[i / 4] = p[2] - zc;
    fr_wheel_centre(f->v, 2, p, NULL);
    (*zr)[i / 4] = p[2] - zc;
  }
  double tu;
  fr_vehicle_set_damper_scale(f->v, 1.0);
  assert_int_equal(fr_vehicle_settle(f->v, f->road, DT, 20.0, 1e-6, &tu, &err), FR_OK);
  fr_vehicle_set_damper_scale(f->v, 0.0);
}

/* ---- the independent linear estimate, from the vehicle data alone (no ODE) ----
 * Rigid-joint kinematics of one corner with the body fixed: the lower arm turns by th about
 * its pivot axis, the knuckle turns by the rotation vector phi about the ball joint, which
 * rides on the arm; the knuckle's strut axis passes through the strut top, the link keeps its
 * length, and the wheel centre is at dz above design. Newton on (th, phi), numerical Jacobian. */
typedef struct frKin {
  double wc[3];    /* wheel centre [m] */
  double kn_cg_z;  /* height of the knuckle's centre of mass with the wheel's [m] */
  double lca_cg_z; /* height of the lower arm's centre of mass [m] */
  double L;        /* strut length, strut top to the knuckle's strut point [m] */
  double cp[3];    /* knuckle point at the design contact, rl below the wheel centre [m] */
} frKin;

static void fr_rot(const double ax[3], double th, double R[3][3]) {
  double c = cos(th), s = sin(th), t = 1 - c, x = ax[0], y = ax[1], z = ax[2];
  double Rm[3][3] = {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
                     {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
                     {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
  memcpy(R, Rm, sizeof Rm);
}

static void fr_move(double R[3][3], const double from[3], const double to[3], const double p[3],
                    double out[3]) {
  for (int i = 0; i < 3; i++)
    out[i] = to[i] + R[i][0] * (p[0] - from[0]) + R[i][1] * (p[1] - from[1]) +
             R[i][2] * (p[2] - from[2]);
}

static double fr_len(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
              (a[2] - b[2]) * (a[2] - b[2]));
}

static void fr_kin_eval(const frCornerModel *c, const double q[4], double dz, double rl,
                        double res[4], frKin *k) {
  const double(*hp)[3] = (const double(*)[3])c->hp, *pr = hp[FR_HP_LCA_REAR],
        *B0 = hp[FR_HP_LCA_BALL];
  const double *T = hp[FR_HP_STRUT_TOP], *pl = hp[FR_HP_STRUT_LOWER], *W = hp[FR_HP_WHEEL_CENTRE];
  double ax[3], e0[3], u0[3], w0[3], Ra[3][3], Rk[3][3], B[3];
  double la = fr_len(hp[FR_HP_LCA_FRONT], pr), le = fr_len(T, pl), n = 0;
  for (int i = 0; i < 3; i++)
    ax[i] = (hp[FR_HP_LCA_FRONT][i] - pr[i]) / la, e0[i] = (T[i] - pl[i]) / le;
  /* two directions normal to the strut axis */
  double hint[3] = {1, 0, 0}, d = hint[0] * e0[0];
  for (int i = 0; i < 3; i++)
    u0[i] = hint[i] - d * e0[i], n += u0[i] * u0[i];
  for (int i = 0; i < 3; i++)
    u0[i] /= sqrt(n);
  w0[0] = e0[1] * u0[2] - e0[2] * u0[1], w0[1] = e0[2] * u0[0] - e0[0] * u0[2],
  w0[2] = e0[0] * u0[1] - e0[1] * u0[0];
  fr_rot(ax, q[0], Ra);
  double pn = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]), kax[3] = {1, 0, 0};
  if (pn > 0) kax[0] = q[1] / pn, kax[1] = q[2] / pn, kax[2] = q[3] / pn;
  fr_rot(kax, pn, Rk);
  fr_move(Ra, pr, pr, B0, B);
  double pl1[3], u1[3], w1[3], o1[3], w1c[3], zero[3] = {0, 0, 0}, cg[3], cg1[3];
  fr_move(Rk, B0, B, pl, pl1);
  fr_move(Rk, zero, zero, u0, u1);
  fr_move(Rk, zero, zero, w0, w1);
  fr_move(Rk, B0, B, hp[FR_HP_LINK_OUTER], o1);
  fr_move(Rk, B0, B, W, w1c);
  double tp[3] = {T[0] - pl1[0], T[1] - pl1[1], T[2] - pl1[2]};
  res[0] = tp[0] * u1[0] + tp[1] * u1[1] + tp[2] * u1[2];
  res[1] = tp[0] * w1[0] + tp[1] * w1[1] + tp[2] * w1[2];
  res[2] = fr_len(o1, hp[FR_HP_LINK_INNER]) - fr_len(hp[FR_HP_LINK_OUTER], hp[FR_HP_LINK_INNER]);
  res[3] = w1c[2] - W[2] - dz;
  if (!k) return;
  memcpy(k->wc, w1c, sizeof k->wc);
  double c0[3] = {W[0], W[1], W[2] - rl};
  fr_move(Rk, B0, B, c0, k->cp);
  k->L = fr_len(T, pl1);
  double mk = c->knuckle.mass, mw = c->wheel.mass;
  for (int i = 0; i < 3; i++)
    cg[i] = (mk * c->knuckle.cg[i] + mw * c->wheel.cg[i]) / (mk + mw);
  fr_move(Rk, B0, B, cg, cg1);
  k->kn_cg_z = cg1[2];
  fr_move(Ra, pr, pr, c->lca.cg, cg1);
  k->lca_cg_z = cg1[2];
}

/* Solve a 4x4 system A x = b in place (partial pivoting). */
static void fr_solve4(double A[4][4], double b[4]) {
  for (int c = 0; c < 4; c++) {
    int p = c;
    for (int r = c + 1; r < 4; r++)
      if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
    for (int j = 0; j < 4; j++) {
      double t = A[c][j];
      A[c][j] = A[p][j];
      A[p][j] = t;
    }
    double t = b[c];
    b[c] = b[p];
    b[p] = t;
    for (int r = c + 1; r < 4; r++) {
      double f = A[r][c] / A[c][c];
      for (int j = c; j < 4; j++)
        A[r][j] -= f * A[c][j];
      b[r] -= f * b[c];
    }
  }
  for (int c = 3; c >= 0; c--) {
    for (int j = c + 1; j < 4; j++)
      b[c] -= A[c][j] * b[j];
    b[c] /= A[c][c];
  }
}

static void fr_kin(const frCornerModel *c, double dz, double rl, frKin *k) {
  double q[4] = {0, 0, 0, 0}, r[4], r1[4], J[4][4];
  for (int it = 0; it < 50; it++) {
    fr_kin_eval(c, q, dz, rl, r, NULL);
    if (fabs(r[0]) + fabs(r[1]) + fabs(r[2]) + fabs(r[3]) < 1e-14) break;
    for (int j = 0; j < 4; j++) {
      double qj = q[j];
      q[j] += 1e-7;
      fr_kin_eval(c, q, dz, rl, r1, NULL);
      q[j] = qj;
      for (int i = 0; i < 4; i++)
        J[i][j] = (r1[i] - r[i]) / 1e-7;
    }
    for (int i = 0; i < 4; i++)
      r[i] = -r[i];
    fr_solve4(J, r);
    for (int i = 0; i < 4; i++)
      q[i] += r[i];
  }
  fr_kin_eval(c, q, dz, rl, r, k);
  assert_true(fabs(r[0]) + fabs(r[1]) + fabs(r[2]) + fabs(r[3]) < 1e-12);
}

/* One corner's linear rates from its data: the static wheel position z under the tire load N
 * (virtual work: N = F MR + gravity of the knuckle, wheel and arm along their paths), the
 * motion ratio MR = -dL/dz and its change, the wheel rate k MR^2 + F dMR/dz (kc-definitions)
 * with the spring in series with the top mount's axial rate, the wheel-centre path slopes. */
typedef struct frRate {
  double z, mr, dmr, F, kw, slope[2], r_load, scrub;
} frRate;

static double fr_strut_force(const frCornerModel *c, double L) {
  const frSpringModel *s = &c->spring;
  double kt = c->top_mount.k[2], ke = s->rate * kt / (s->rate + kt);
  return ke * (s->free_length + s->preload / s->rate - L);
}

static void fr_rate(const frCornerModel *c, double N, frRate *r) {
  assert_ptr_equal(c->spring.e.ops, &fr_spring_linear_ops);
  const double h = 1e-3, g = G;
  double mku = c->knuckle.mass + c->wheel.mass, z = 0.0, zp = 0.0, gp = 0.0;
  double rl = c->tire.r0 - N / c->tire.cz;
  for (int it = 0; it < 30; it++) {
    frKin a, b, m0;
    fr_kin(c, z - h, rl, &a), fr_kin(c, z, rl, &m0), fr_kin(c, z + h, rl, &b);
    double mr = -(b.L - a.L) / (2 * h);
    double gz = fr_strut_force(c, m0.L) * mr + mku * g * (b.kn_cg_z - a.kn_cg_z) / (2 * h) +
                c->lca.mass * g * (b.lca_cg_z - a.lca_cg_z) / (2 * h) - N;
    if (fabs(gz) < 1e-6) break;
    double dz = it == 0 ? 1e-3 : -gz * (z - zp) / (gz - gp);
    zp = z, gp = gz, z += dz;
  }
  frKin a, b, m0;
  fr_kin(c, z - h, rl, &a), fr_kin(c, z, rl, &m0), fr_kin(c, z + h, rl, &b);
  r->z = z;
  r->mr = -(b.L - a.L) / (2 * h);
  r->dmr = -(b.L - 2 * m0.L + a.L) / (h * h);
  r->F = fr_strut_force(c, m0.L);
  double kt = c->top_mount.k[2], ke = c->spring.rate * kt / (c->spring.rate + kt);
  r->kw = ke * r->mr * r->mr + r->F * r->dmr;
  r->slope[0] = (b.wc[0] - a.wc[0]) / (2 * h), r->slope[1] = (b.wc[1] - a.wc[1]) / (2 * h);
  r->r_load = rl;
  /* the contact scrubs sideways on the tire's lateral spring (at rest: cornering stiffness
     over relaxation length); the free-rolling wheel takes no longitudinal load */
  r->scrub = (b.cp[1] - a.cp[1]) / (2 * h);
  r->kw += c->tire.c_alpha / c->tire.sigma_y * r->scrub * r->scrub;
  /* the stops stay clear at the static position */
  double comp = c->strut_design - m0.L;
  assert_true(comp < c->bump.clearance && -comp < c->rebound.clearance);
}

/* (r_cg / r_ball)^2: the squared distances of the arm's centre of mass and of its ball joint
 * from the arm's pivot axis. */
static double fr_lca_radius_ratio2(const frCornerModel *c) {
  const double(*hp)[3] = (const double(*)[3])c->hp;
  double ax[3], w[3], L = fr_len(hp[FR_HP_LCA_FRONT], hp[FR_HP_LCA_REAR]), al = 0, r2 = 0, alb = 0,
                      rb2 = 0;
  for (int k = 0; k < 3; k++)
    ax[k] = (hp[FR_HP_LCA_FRONT][k] - hp[FR_HP_LCA_REAR][k]) / L;
  for (int k = 0; k < 3; k++)
    w[k] = c->lca.cg[k] - hp[FR_HP_LCA_REAR][k], al += ax[k] * w[k], r2 += w[k] * w[k];
  for (int k = 0; k < 3; k++)
    w[k] = hp[FR_HP_LCA_BALL][k] - hp[FR_HP_LCA_REAR][k], alb += ax[k] * w[k], rb2 += w[k] * w[k];
  return (r2 - al * al) / (rb2 - alb * alb);
}

/* Unsprung mass of a corner moving with its wheel centre: knuckle and wheel along the path
 * (x, y slopes), the arm by its centre's share of the ball joint's radius, the free-rolling
 * wheel's spin inertia with the recession. */
static double fr_unsprung(const frCornerModel *c, const frRate *r) {
  double s2 = r->slope[0] * r->slope[0] + r->slope[1] * r->slope[1];
  return (c->knuckle.mass + c->wheel.mass) * (1 + s2) + c->lca.mass * fr_lca_radius_ratio2(c) +
         c->wheel.inertia[1] / (r->r_load * r->r_load) * r->slope[0] * r->slope[0];
}

/* The arm's share of the sprung mass: (1 - r_cg/r_ball)^2 of its mass. */
static double fr_lca_sprung(const frCornerModel *c) {
  double q = 1 - sqrt(fr_lca_radius_ratio2(c));
  return c->lca.mass * q * q;
}

/* The kinematics solve against the reference table of kc-definitions.md (E90 front, rigid
 * joints): motion ratio 0.9524, 0.9915, 1.0423 and dx -9.95 mm at -40, 0, +40 mm travel. */
static void test_kinematics_reference(void **state) {
  (void)state;
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(SEDAN, NULL, &m, &err), FR_OK);
  const double ref[3][3] = {{-0.04, 0.9524, 9.55}, {0.0, 0.9915, 0.0}, {0.04, 1.0423, -9.95}};
  for (int i = 0; i < 3; i++) {
    frKin a, b, k;
    fr_kin(&m->corner[0], ref[i][0] - 5e-4, 0.3, &a);
    fr_kin(&m->corner[0], ref[i][0] + 5e-4, 0.3, &b);
    fr_kin(&m->corner[0], ref[i][0], 0.3, &k);
    double mr = -(b.L - a.L) / 1e-3, dx = 1e3 * (k.wc[0] - m->corner[0].hp[FR_HP_WHEEL_CENTRE][0]);
    printf("  travel %+.0f mm: MR %.4f (reference %.4f), dx %.2f mm (%.2f)\n", 1e3 * ref[i][0], mr,
           ref[i][1], dx, ref[i][2]);
    fr_assert_near(mr, ref[i][1], 1e-3);
    fr_assert_near(dx, ref[i][2], 0.05);
  }
  fr_vehicle_model_free(m);
}

/* Free decay (dampers off) against the independent linear estimate: per corner the wheel rate
 * from spring, top mount, motion ratio and its change at the static position (the kinematics
 * solve above), in series with the tire; the sprung body in heave and pitch on the four ride
 * rates (2-DOF eigenproblem); wheel hop from wheel rate plus tire rate on the unsprung mass.
 * The simulated static heave stiffness is compared with the estimate as well. */
static void test_free_decay(void **state) {
  (void)state;
  frFix f;
  fr_fix_make(&f);
  const frVehicleModel *m = f.m;
  /* static tire loads by the lever rule on the centre of mass of all bodies (vehicle data) */
  double M = m->chassis.mass, Mx = M * m->chassis.cg[0];
  for (int i = 0; i < 4; i++) {
    const frCornerModel *c = &m->corner[i];
    const frBodyModel *b[4] = {&c->lca, &c->knuckle, &c->body[FR_ROLE_TPL0], &c->wheel};
    for (int k = 0; k < 4; k++)
      M += b[k]->mass, Mx += b[k]->mass * b[k]->cg[0];
  }
  double xf = m->corner[0].hp[FR_HP_WHEEL_CENTRE][0], xr = m->corner[2].hp[FR_HP_WHEEL_CENTRE][0];
  double Nf = 0.5 * M * G * (Mx / M - xr) / (xf - xr), Nr = 0.5 * M * G - Nf;
  frRate rate[2];
  fr_rate(&m->corner[0], Nf, &rate[0]);
  fr_rate(&m->corner[2], Nr, &rate[1]);
  /* sprung body: chassis, strut rods, the arms' sprung share; coordinates (CG down, nose
     down) at the chassis centre of mass */
  double ms = m->chassis.mass, S = 0, Iy = m->chassis.inertia[1], K[2][2] = {{0, 0}, {0, 0}};
  for (int i = 0; i < 4; i++) {
    const frCornerModel *c = &m->corner[i];
    double dx = c->body[FR_ROLE_ROD].cg[0] - m->chassis.cg[0],
           dzr = c->body[FR_ROLE_ROD].cg[2] - m->chassis.cg[2];
    double ml = fr_lca_sprung(c), dxl = c->lca.cg[0] - m->chassis.cg[0];
    ms += c->body[FR_ROLE_ROD].mass + ml;
    S += c->body[FR_ROLE_ROD].mass * dx + ml * dxl;
    Iy += c->body[FR_ROLE_ROD].mass * (dx * dx + dzr * dzr) + ml * dxl * dxl;
    const frRate *r = &rate[i / 2];
    double kr = r->kw * c->tire.cz / (r->kw + c->tire.cz),
           xa = c->hp[FR_HP_WHEEL_CENTRE][0] - m->chassis.cg[0];
    K[0][0] += kr, K[0][1] += kr * xa, K[1][1] += kr * xa * xa;
  }
  K[1][0] = K[0][1];
  double Mm[2][2] = {{ms, S}, {S, Iy}};
  /* the free-rolling wheels follow the body fore and aft: with the wheel held by its tire, a
     wheel centre moves along x by c_z per metre of heave (its path slope) and c_q per radian
     of pitch (its height below the centre of mass, and the path slope over its lever);
     knuckle, wheel and the wheel's spin inertia over the loaded radius move with it, and the
     body's own fore-aft motion (free) takes back the common part */
  double cm[2] = {0, 0}, mx = ms;
  for (int i = 0; i < 4; i++) {
    const frCornerModel *c = &m->corner[i];
    const frRate *r = &rate[i / 2];
    double mu = c->knuckle.mass + c->wheel.mass + c->wheel.inertia[1] / (r->r_load * r->r_load);
    double xa = c->hp[FR_HP_WHEEL_CENTRE][0] - m->chassis.cg[0];
    double za = c->hp[FR_HP_WHEEL_CENTRE][2] - m->chassis.cg[2];
    double cz = r->slope[0], cq = za + r->slope[0] * xa;
    Mm[0][0] += mu * cz * cz, Mm[0][1] += mu * cz * cq, Mm[1][1] += mu * cq * cq;
    cm[0] += mu * cz, cm[1] += mu * cq, mx += mu;
  }
  Mm[0][0] -= cm[0] * cm[0] / mx, Mm[0][1] -= cm[0] * cm[1] / mx, Mm[1][1] -= cm[1] * cm[1] / mx;
  Mm[1][0] = Mm[0][1];
  double qa = Mm[0][0] * Mm[1][1] - Mm[0][1] * Mm[0][1];
  double qb = -(K[0][0] * Mm[1][1] + K[1][1] * Mm[0][0] - 2 * K[0][1] * Mm[0][1]);
  double qc = K[0][0] * K[1][1] - K[0][1] * K[0][1], qd = sqrt(qb * qb - 4 * qa * qc);
  double lam[2] = {(-qb - qd) / (2 * qa), (-qb + qd) / (2 * qa)};
  double f_body[2] = {sqrt(lam[0]) / (2 * M_PI), sqrt(lam[1]) / (2 * M_PI)}, f_hop[2];
  for (int a = 0; a < 2; a++) {
    const frCornerModel *c = &m->corner[2 * a];
    f_hop[a] = sqrt((rate[a].kw + c->tire.cz) / fr_unsprung(c, &rate[a])) / (2 * M_PI);
    printf("  %s: load %.1f N, static travel %.2f mm, MR %.4f, dMR/dz %.3f 1/m, strut %.0f N, "
           "wheel rate %.0f N/m, path slopes %.3f %.3f, scrub %.3f\n",
           a ? "rear" : "front", a ? Nr : Nf, 1e3 * rate[a].z, rate[a].mr, rate[a].dmr, rate[a].F,
           rate[a].kw, rate[a].slope[0], rate[a].slope[1], rate[a].scrub);
  }
  /* the simulation's own static heave stiffness beside the estimate */
  double Ks[2][2], sl[2];
  fr_compliance(&f, Ks, sl);
  printf("  static heave stiffness: simulated %.0f N/m, estimate %.0f N/m; front wheel path "
         "slopes: simulated %.3f %.3f\n",
         Ks[0][0], K[0][0], sl[0], sl[1]);
  assert_true(fabs(Ks[0][0] / K[0][0] - 1) < 0.05);
  assert_true(fabs(sl[0] - rate[0].slope[0]) < 0.01 && fabs(sl[1] - rate[0].slope[1]) < 0.01);
  fr_vehicle_set_damper_scale(f.v, 0.0);
  double fm[2], fh[2] = {0, 0};
  for (int mode = 0; mode < 2; mode++) {
    /* mode shape (down, nose down): (K - lam M) e = 0; excited alone by a velocity along it,
       measured by its modal coordinate (e' M x), the knuckles kicked in the first run */
    double e0 = K[0][1] - lam[mode] * Mm[0][1], e1 = -(K[0][0] - lam[mode] * Mm[0][0]);
    double en = hypot(e0, 0.5 * e1);
    e0 /= en, e1 /= en;
    double p0 = Mm[0][0] * e0 + Mm[0][1] * e1, p1 = Mm[1][0] * e0 + Mm[1][1] * e1;
    double *sig = NULL, *zk = NULL, *zr = NULL;
    size_t n = (size_t)(32.0 / DT) / 4;
    fr_free_decay(&f, 0.03 * e0, 0.03 * e1, mode == 0 ? 0.3 : 0.0, n, &sig, &zk, &zr, p0, p1);
    double fs = 1.0 / (4 * DT);
    fm[mode] = fr_peak(sig, n, fs, 0.5, 3.0);
    if (mode == 0) fh[0] = fr_peak(zk, n, fs, 6.0, 25.0), fh[1] = fr_peak(zr, n, fs, 6.0, 25.0);
    free(sig), free(zk), free(zr);
  }
  printf("  body modes: estimate %.4f %.4f Hz, measured %.4f %.4f Hz (%+.2f %%, %+.2f %%)\n",
         f_body[0], f_body[1], fm[0], fm[1], 100 * (fm[0] / f_body[0] - 1),
         100 * (fm[1] / f_body[1] - 1));
  printf("  wheel hop front, rear: estimate %.3f %.3f Hz, measured %.3f %.3f Hz (%+.2f %%, %+.2f "
         "%%)\n",
         f_hop[0], f_hop[1], fh[0], fh[1], 100 * (fh[0] / f_hop[0] - 1),
         100 * (fh[1] / f_hop[1] - 1));
  assert_true(fabs(fm[0] / f_body[0] - 1) < 0.03);
  assert_true(fabs(fm[1] / f_body[1] - 1) < 0.03);
  assert_true(fabs(fh[0] / f_hop[0] - 1) < 0.03);
  assert_true(fabs(fh[1] / f_hop[1] - 1) < 0.03);
  fr_fix_free(&f);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_equilibrium),
      cmocka_unit_test(test_free_bearing),
      cmocka_unit_test(test_kinematics_reference),
      cmocka_unit_test(test_free_decay),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
