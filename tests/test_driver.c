/* Tests of src/sim/driver.c: the PI speed controller on a first-order plant m dv/dt = T/r - F,
 * against the closed-loop solution: it holds the speed exactly when the feed-forward
 * matches the resistance; a step in resistance follows the analytic second-order error and
 * leaves no steady error. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "sim_internal.h"
#include "vehicle_test.h"

static void test_feed_forward(void **state) {
  (void)state;
  frDriver d;
  const double m = 1600, r = 0.3, F = 200, h = 1e-3;
  fr_driver_init(&d, 10.0, 400.0, 2000.0, F * r);
  double v = 10.0;
  for (int i = 0; i < 5000; i++)
    v += h * (fr_driver_update(&d, v, h) / r - F) / m;
  fr_assert_near(v, 10.0, 1e-12);
  fr_assert_near(d.torque, F * r, 1e-9);
}

static void test_disturbance(void **state) {
  (void)state;
  frDriver d;
  const double m = 1600, r = 0.3, h = 1e-5, kp = 400, ki = 2000, F = 300.0;
  fr_driver_init(&d, 10.0, kp, ki, 0.0);
  /* closed loop on E = integral of the error: E'' + kp/(m r) E' + ki/(m r) E = F/m, so the
     error is e(t) = (F r / ki) (wn / sqrt(1 - z^2)) exp(-z wn t) sin(wd t) */
  double wn = sqrt(ki / (m * r)), z = kp / (m * r) / (2 * wn), wd = wn * sqrt(1 - z * z), v = 10.0;
  for (int i = 1; i <= 200000; i++) {
    v += h * (fr_driver_update(&d, v, h) / r - F) / m;
    double t = i * h;
    if (i % 50000 == 0) {
      double e = F * r / ki * wn / sqrt(1 - z * z) * exp(-z * wn * t) * sin(wd * t);
      fr_assert_near(10.0 - v, e, 1e-4 * F * r / ki * wn + 1e-9);
    }
  }
  for (int i = 0; i < 3000000; i++)
    v += h * (fr_driver_update(&d, v, h) / r - F) / m;
  /* 32 s: the envelope has decayed to 1.6e-6 of its start */
  fr_assert_near(v, 10.0, 2e-7);
  fr_assert_near(d.torque, F * r, 1e-3);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_feed_forward),
      cmocka_unit_test(test_disturbance),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
