/* Tests of src/sim/sim_step_stability.c: the explicit elements' measure is the stability bound
 * of ODE's semi-implicit Euler step (an oscillator of the sedan's front strut rod stepped that
 * way stays bounded below it and grows above it); the sedan's figures the README states (the
 * front rod at 100 % at 1/650 s, a step that works in multiples of the output rate); on
 * double wishbones the template's elements (the coil-over on the wheel, no rod). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "corner_strut.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan.yaml"
#define SEDAN_DW FR_SOURCE_DIR "/vehicles/sedan_dw.yaml"

static frVehicleModel *fr_load(const char *path) {
  frVehicleModel *m = NULL;
  frError err;
  assert_int_equal(fr_vehicle_model_load(path, NULL, &m, &err), FR_OK);
  return m;
}
static frVehicleModel *fr_sedan(void) { return fr_load(SEDAN); }

/* The step at which the worst measure reaches 1 (bisection) [s]. */
static double fr_bound_step(const frVehicleModel *m) {
  double lo = 1e-5, hi = 1e-2;
  for (int i = 0; i < 60; i++) {
    double h = sqrt(lo * hi);
    frStepWorst w;
    fr_step_worst(m, h, 1000.0, &w);
    if (w.measure < 1.0)
      lo = h;
    else
      hi = h;
  }
  return lo;
}

/* |x| after n semi-implicit Euler steps (v += h a(x, v), then x += h v) from x = 1. */
static double fr_oscillate(double k, double c, double mass, double h, long n) {
  double x = 1.0, v = 0.0, big = 0.0;
  for (long i = 0; i < n; i++) {
    v += h * (-k * x - c * v) / mass;
    x += h * v;
    big = fmax(big, fabs(x));
  }
  return fmax(big, fabs(x));
}

static void test_bound_is_the_integrators(void **state) {
  (void)state;
  frVehicleModel *m = fr_sedan();
  const frCornerModel *cm = &m->corner[0];
  double slope = 0.0; /* the damper curve's steepest segment, taken here from its forces */
  for (double v = -2.0; v < 2.0; v += 1e-3)
    slope = fmax(slope,
                 (fr_damper_force(&cm->damper, v + 1e-4) - fr_damper_force(&cm->damper, v - 1e-4)) /
                     2e-4);
  double k = cm->top_mount.k[2] + cm->spring.rate, c = cm->top_mount.c[2] + slope;
  double hb = fr_bound_step(m);
  frStepWorst w;
  fr_step_worst(m, hb, 1000.0, &w);
  assert_non_null(strstr(w.element, "strut rod on its top mount, spring and damper"));
  double below = fr_oscillate(k, c, cm->body[FR_ROLE_ROD].mass, 0.97 * hb, 20000);
  double above = fr_oscillate(k, c, cm->body[FR_ROLE_ROD].mass, 1.03 * hb, 20000);
  printf("  bound 1/%.1f s: |x| stays %.3g at 0.97 of it, grows to %.3g at 1.03\n", 1.0 / hb, below,
         above);
  assert_true(below <= 1.0 + 1e-12);
  assert_true(above > 1e6);
  fr_vehicle_model_free(m);
}

static void test_sedan_figures(void **state) {
  (void)state;
  frVehicleModel *m = fr_sedan();
  frStepWorst w;
  fr_step_worst(m, 1.0 / 650.0, 650.0, &w);
  assert_true(fabs(w.measure - 1.0) < 0.02);
  assert_string_equal(w.element, "FL strut rod on its top mount, spring and damper (along the "
                                 "strut)");
  fr_step_worst(m, 1.0 / 550.0, 550.0, &w);
  assert_true(w.measure > 1.2);
  assert_true(fabs(w.h_ok - 1.0 / 1100.0) < 1e-15); /* 1/(2 x 550) s: 80 % at most */
  fr_step_worst(m, w.h_ok, 550.0, &w);
  assert_true(w.measure <= FR_STEP_MARGIN);
  fr_step_worst(m, 2.5e-4, 2000.0, &w); /* the default step */
  assert_true(w.measure < 0.2);
  assert_true(fabs(w.h_ok - 5e-4) < 1e-15); /* 1/2000 s already within */
  fr_vehicle_model_free(m);
}

/* The measure of an element of stiffness k, damping c on mass m at step h (the Jury bound of
 * semi-implicit Euler, written again here). */
static double fr_measure(double k, double c, double m, double h) {
  return (2.0 * h * c / m + h * h * k / m) / 4.0;
}

/* On double wishbones there is no strut rod and no top mount: the coil-over joins the body to
 * the lower arm, so its spring and damper act on the wheel and upright through its travel per
 * wheel travel (rates at the wheel: k r^2, c r^2), not on the upper arm. The worst element is
 * the larger of that and the tire, per corner; at 1/650 s (the strut sedan's bound, its rod
 * of 3 kg on 71 kN/m and the damper) the double wishbone is well within. */
static void test_double_wishbone_elements(void **state) {
  (void)state;
  frVehicleModel *m = fr_load(SEDAN_DW);
  const double h = 1.0 / 650.0;
  double worst = 0.0;
  int worst_coil = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *c = &m->corner[i];
    double r = c->seat_ratio, mu = c->knuckle.mass + c->wheel.mass;
    assert_true(r > 0.5 && r < 0.8); /* on the lower arm: well below a strut's 1 */
    double slope = 0.0;              /* the damper's steepest slope, from its forces */
    for (double v = -2.0; v < 2.0; v += 1e-3)
      slope = fmax(slope,
                   (fr_damper_force(&c->damper, v + 1e-4) - fr_damper_force(&c->damper, v - 1e-4)) /
                       2e-4);
    double coil = fr_measure(r * r * c->spring.rate, r * r * slope, mu, h);
    double tire = fr_measure(c->tire.cz, c->tire.kz, mu, h);
    if (coil > worst) worst = coil, worst_coil = 1;
    if (tire > worst) worst = tire, worst_coil = 0;
  }
  frStepWorst w;
  fr_step_worst(m, h, 650.0, &w);
  printf("  double wishbone at 1/650 s: %s at %.1f %% (expected %.1f %%)\n", w.element,
         100.0 * w.measure, 100.0 * worst);
  assert_null(strstr(w.element, "rod"));
  assert_null(strstr(w.element, "top mount"));
  assert_non_null(strstr(w.element, worst_coil ? "coil-over" : "tire"));
  assert_true(fabs(w.measure - worst) < 1e-3 * worst);
  assert_true(w.measure < FR_STEP_MARGIN);
  fr_vehicle_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_bound_is_the_integrators),
      cmocka_unit_test(test_sedan_figures),
      cmocka_unit_test(test_double_wishbone_elements),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
