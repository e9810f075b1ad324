/* Tests of src/tire/tire_model.c: static load Cz rho, the force normal to an inclined effective
 * road, first-order lateral relaxation against exp(-V t / sigma), the steady cornering force
 * C_alpha tan(alpha), rolling resistance (a moment: a free wheel is retarded by f_rr Fz), the
 * friction limit, the contact length formula. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "vehicle_internal.h"
#include "vehicle_test.h"

static frTireParams fr_params(void) {
  frTireParams p;
  memset(&p, 0, sizeof p);
  p.ops = &fr_tire_point_ops;
  p.r0 = 0.3, p.cz = 200000, p.kz = 0, p.fz_nom = 4000, p.q_ra1 = 0.6715, p.q_ra2 = 0.7308;
  p.c_kappa = 1e5, p.c_alpha = 8e4, p.sigma_x = 0.15, p.sigma_y = 0.4, p.mu = 1.0, p.f_rr = 0.01;
  return p;
}

static frTireIn fr_in(double z, double vx, double vy, double spin_rate) {
  frTireIn in;
  memset(&in, 0, sizeof in);
  in.wc[2] = z;
  in.vwc[0] = vx, in.vwc[1] = vy;
  in.spin[1] = 1.0;
  in.omega[1] = spin_rate;
  return in;
}

static void test_static_and_slope(void **state) {
  (void)state;
  frTireParams p = fr_params();
  frTireState s = {0, 0};
  frTireOut o;
  frTireIn in = fr_in(0.29, 0, 0, 0);
  fr_tire_force(&p, &in, 1e-3, &s, &o);
  fr_assert_near(o.fz, 2000.0, 1e-9);
  fr_assert_near(o.f[2], 2000.0, 1e-9);
  fr_assert_near(o.point[2], 0.0, 1e-12);
  in.slope = 0.2; /* force normal to the effective road: Fx / Fz = -slope */
  fr_tire_force(&p, &in, 1e-3, &s, &o);
  fr_assert_near(o.f[0] / o.f[2], -0.2, 1e-12);
  in.wc[2] = 0.31; /* airborne */
  fr_tire_force(&p, &in, 1e-3, &s, &o);
  fr_assert_near(o.fz, 0.0, 0);
}

static void test_lateral_relaxation(void **state) {
  (void)state;
  frTireParams p = fr_params();
  p.f_rr = 0.0;
  double V = 10.0, alpha = 0.01, h = 1e-5, r = 0.29;
  frTireState s = {0, 0};
  frTireOut o;
  memset(&o, 0, sizeof o);
  frTireIn in = fr_in(r, V, V * tan(alpha), V / r);
  double tau = p.sigma_y / V, steady = -p.c_alpha * tan(alpha);
  int n = (int)llround(tau / h);
  for (int i = 0; i < n; i++)
    fr_tire_force(&p, &in, h, &s, &o);
  /* first-order lag: 1 - e^-1 of the steady linear force after one time constant, through
     the friction limit mu Fz tanh(F / (mu Fz)) */
  double lin = steady * (1.0 - exp(-1.0)), mfz = p.mu * o.fz;
  fr_assert_near(o.fy / (mfz * tanh(lin / mfz)), 1.0, 1e-3);
  for (int i = 0; i < 20 * n; i++)
    fr_tire_force(&p, &in, h, &s, &o);
  double lim = p.mu * o.fz;
  fr_assert_near(o.fy, lim * tanh(steady / lim), 1e-6 * fabs(steady));
}

static void test_rolling_and_friction(void **state) {
  (void)state;
  frTireParams p = fr_params();
  double V = 20.0, r = 0.29, h = 1e-4, I = 1.0;
  frTireState s = {0, 0};
  frTireOut o;
  frTireIn in = fr_in(r, V, 0, V / r);
  /* rolling resistance is a moment -f_rr Fz r_l against the rolling */
  fr_tire_force(&p, &in, h, &s, &o);
  fr_assert_near(o.m_rr, -p.f_rr * o.fz * r * tanh(V / 0.5), 1e-9);
  /* a free wheel (spin inertia I, no drive torque) settles where the longitudinal force
     balances that moment: the road then retards it by f_rr Fz */
  for (int i = 0; i < 200000; i++) {
    fr_tire_force(&p, &in, h, &s, &o);
    in.omega[1] += h * (-r * o.fx + o.m_rr) / I;
  }
  fr_assert_near(o.fx, -p.f_rr * o.fz * tanh(V / 0.5), 1e-6 * o.fz);
  in.omega[1] = 0.0; /* locked wheel: friction-limited */
  for (int i = 0; i < 20000; i++)
    fr_tire_force(&p, &in, h, &s, &o);
  assert_true(fabs(o.fx) <= p.mu * o.fz * (1.0 + 1e-12));
  assert_true(o.fx < -0.99 * p.mu * o.fz);
}

static void test_carcass_damping(void **state) {
  (void)state;
  frTireParams p = fr_params();
  p.c_x = 800.0, p.f_rr = 0.0;
  /* at standstill the contact is a spring C/sigma and the damper in parallel: a constant
     slip velocity V_s gives F = -(C/sigma) V_s t - c V_s */
  double vs = 1e-3, h = 1e-4;
  frTireState s = {0, 0};
  frTireOut o;
  memset(&o, 0, sizeof o);
  frTireIn in =
      fr_in(0.29, 0, 0, -vs / 0.29); /* wheel turning backwards: the patch slides forward */
  int n = 1000;
  for (int i = 0; i < n; i++)
    fr_tire_force(&p, &in, h, &s, &o);
  double t = n * h, k = p.c_kappa / p.sigma_x, lin = -k * vs * t - p.c_x * vs, mfz = p.mu * o.fz;
  fr_assert_near(o.fx, mfz * tanh(lin / mfz), 1e-9 * mfz);
}

static void test_contact_length(void **state) {
  (void)state;
  frTireParams p = fr_params();
  double rho = 0.02, q = rho / p.r0;
  fr_assert_near(fr_tire_half_length(&p, rho), p.r0 * (p.q_ra2 * q + p.q_ra1 * sqrt(q)), 1e-15);
  fr_assert_near(fr_tire_half_length(&p, -0.01), 0.0, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_static_and_slope),     cmocka_unit_test(test_lateral_relaxation),
      cmocka_unit_test(test_rolling_and_friction), cmocka_unit_test(test_carcass_damping),
      cmocka_unit_test(test_contact_length),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
