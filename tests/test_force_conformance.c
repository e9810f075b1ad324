/* Conformance of every implementation of the force-element table, by iterating over its
 * registry (as SUNDIALS test/unit_tests/nvector does for its vectors): each is reached from
 * YAML by its "model:" name; its force is continuous in deflection and rate; its derivative
 * op (where it has one) equals central differences to DERIV_TOL; the kind's behaviour at zero
 * holds (a spring's force is zero at zero deflection whatever the rate and rises with it, a
 * damper's has the sign of its rate, a stop's is zero before contact and never pulls, a
 * bushing's and a bar's are zero at rest and restoring); a copy of the parameters gives the
 * same forces bit for bit; and its reader refuses bad values at file:line:col. An
 * implementation without a case here fails the test. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <regex.h>
#include <stdio.h>
#include <string.h>

#include "force_test.h"
#include "vehicle_test.h"

#define NSAMPLE 4000
#define STEP 1e-10     /* across which the force is continuous [m, m/s] */
#define JUMP_TOL 1e-3  /* largest force change across 2 STEP [N] (slopes to 5e6 N/m) */
#define DERIV_TOL 1e-6 /* derivative op against central differences, relative to 1 + |df| */
#define NBAD 4

typedef struct frBad {
  const char *yaml;
  const char *key; /* the key the message names */
} frBad;

typedef struct frForceCase {
  int kind;
  const char *name;
  const char *yaml;    /* a representative instance, its model named */
  double x_max, v_max; /* sampled deflections and rates: within +- these */
  frBad bad[NBAD];     /* ended by a NULL yaml */
} frForceCase;

static const frForceCase fr_cases[] = {
    {FR_FORCE_SPRING,
     "linear",
     "{model: linear, free_length: 0.3, preload: 150, rate: 30000}",
     0.1,
     1.0,
     {{"{free_length: 0.3, rate: -1}", "rate"},
      {"{free_length: 0, rate: 30000}", "free_length"},
      {"{free_length: 0.3, rate: 30000, preload: .nan}", "preload"}}},
    {FR_FORCE_SPRING,
     "curve",
     "{model: curve, free_length: 0.3, curve: [[-0.05, -900], [0, 0], [0.04, 1000], [0.1, 4000]]}",
     0.15,
     1.0,
     {{"{free_length: 0.3, curve: [[0, 0], [-0.05, 1000]]}", "curve"},
      {"{free_length: 0.3, curve: [[0, 0], [0.05, -1000]]}", "curve"},
      {"{free_length: 0.3, curve: [[0, 0]]}", "curve"}}},
    {FR_FORCE_SPRING,
     "progressive",
     "{model: progressive, free_length: 0.3, rate: 20000, rate_end: 60000, deflection_end: 0.08}",
     0.12,
     1.0,
     {{"{model: progressive, free_length: 0.3, rate: 2e4, rate_end: 1e4, deflection_end: 0.1}",
       "rate_end"},
      {"{model: progressive, free_length: 0.3, rate: 2e4, rate_end: 6e4, deflection_end: 0}",
       "deflection_end"},
      {"{model: progressive, free_length: 0.3, rate: -2e4, rate_end: 6e4, deflection_end: 0.1}",
       "rate"}}},
    {FR_FORCE_DAMPER,
     "table",
     "{model: table, curve: [[-1, -1200], [-0.1, -400], [0, 0], [0.1, 900], [1, 2500]]}",
     0.1,
     2.0,
     {{"{curve: [[-1, 100], [0, 0], [1, 50]]}", "curve"},
      {"{coefficient: -10}", "coefficient"},
      {"{curve: [[0, 0], [0, 10]]}", "curve"}}},
    {FR_FORCE_STOP,
     "poly",
     "{model: poly, clearance: 0.02, k1: 20000, k3: 5e7, damping: 300}",
     0.06,
     1.0,
     {{"{clearance: 0.02, k1: -1}", "k1"},
      {"{clearance: .nan, k1: 2e4}", "clearance"},
      {"{clearance: 0.02, k1: 2e4, damping: -3}", "damping"}}},
    {FR_FORCE_BUSHING,
     "linear",
     "{model: linear, stiffness: [1e6, 2e6, 3e5, 400, 500, 60], damping: [100, 200, 30, 4, 5, 6]}",
     0.01,
     0.5,
     {{"{stiffness: [1e6, 0, 3e5, 400, 500, 60], damping: [1, 1, 1, 1, 1, 1]}", "stiffness"},
      {"{stiffness: [1e6, 2e6, 3e5, 400, 500, 60], damping: [1, 1, 1, 1, 1]}", "damping"},
      {"{stiffness: [1e6, 2e6, 3e5, 400, 500, -6], damping: [1, 1, 1, 1, 1, 1]}", "stiffness.5"}}},
    {FR_FORCE_ARB,
     "torsion",
     "{model: torsion, stiffness: 9000, damping: 50, arm: 0.25}",
     0.08,
     1.0,
     {{"{stiffness: 9000, arm: 0}", "arm"},
      {"{stiffness: -9000, arm: 0.25}", "stiffness"},
      {"{stiffness: 9000, damping: .inf, arm: 0.25}", "damping"}}},
};
#define NCASE (sizeof fr_cases / sizeof fr_cases[0])

/* The kind's struct, large enough for any. */
typedef union frAnyElem {
  frSpringModel spring;
  frDamperModel damper;
  frStopModel stop;
  frBushingModel bushing;
  frArbModel arb;
} frAnyElem;

static frForceElem *fr_elem_of(frAnyElem *a, int kind) {
  switch (kind) {
  case FR_FORCE_SPRING:
    return &a->spring.e;
  case FR_FORCE_DAMPER:
    return &a->damper.e;
  case FR_FORCE_STOP:
    return &a->stop.e;
  case FR_FORCE_BUSHING:
    return &a->bushing.e;
  default:
    return &a->arb.e;
  }
}

static void fr_assert_message(const char *msg, const char *key) {
  char pattern[256];
  snprintf(pattern, sizeof pattern, "^f\\.yaml:1:[0-9]+: e\\.%s: expected .+",
           key); /* key: a regex */
  regex_t re;
  assert_int_equal(regcomp(&re, pattern, REG_EXTENDED | REG_NOSUB), 0);
  int ok = regexec(&re, msg, 0, NULL, 0) == 0;
  regfree(&re);
  if (!ok) print_error("message '%s' does not match '%s'\n", msg, pattern);
  assert_true(ok);
}

/* Deterministic samples in [-1, 1]. */
static double fr_uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return 2.0 * (double)(*s >> 11) / 9007199254740992.0 - 1.0;
}

static void fr_force(const frForceElem *e, const double *x, const double *v, double *f) {
  e->ops->force(e->p, x, v, f);
}

/* Continuity in each component of x and v at (x, v). */
static void fr_check_continuous(const frForceElem *e, double *x, double *v) {
  int n = e->ops->dim;
  double fp[6], fm[6];
  for (int j = 0; j < 2 * n; j++) {
    double *q = j < n ? &x[j] : &v[j - n], q0 = *q;
    *q = q0 + STEP;
    fr_force(e, x, v, fp);
    *q = q0 - STEP;
    fr_force(e, x, v, fm);
    *q = q0;
    for (int i = 0; i < n; i++)
      fr_assert_near(fp[i], fm[i], JUMP_TOL);
  }
}

static void fr_check_deriv(const frForceElem *e, const double *x, const double *v) {
  int n = e->ops->dim;
  double ax[36], av[36], cx[36], cv[36];
  fr_force_deriv(e, x, v, ax, av);
  fr_force_deriv_central(e, x, v, cx, cv);
  for (int i = 0; i < n * n; i++) {
    assert_true(isfinite(ax[i]) && isfinite(av[i]));
    fr_assert_near(ax[i], cx[i], DERIV_TOL * (1.0 + fabs(ax[i])));
    fr_assert_near(av[i], cv[i], DERIV_TOL * (1.0 + fabs(av[i])));
  }
}

/* The kind's behaviour at zero and its sign. */
static void fr_check_kind(const frForceElem *e, int kind, const double *x, const double *v) {
  int n = e->ops->dim;
  double f[6], g[6], z[6] = {0, 0, 0, 0, 0, 0};
  fr_force(e, x, v, f);
  for (int i = 0; i < n; i++)
    assert_true(isfinite(f[i]));
  if (kind == FR_FORCE_SPRING) {
    fr_force(e, z, v, g);
    assert_true(g[0] == 0.0); /* zero at zero deflection, whatever the rate */
    double xp = x[0] + 1e-3;
    fr_force(e, &xp, v, g);
    assert_true(g[0] > f[0]); /* rising with deflection */
  } else if (kind == FR_FORCE_DAMPER) {
    assert_true(f[0] * v[0] >= 0.0); /* with the sign of its rate */
    fr_force(e, z, v, g);
    assert_true(g[0] == f[0]); /* the deflection plays no part */
  } else if (kind == FR_FORCE_STOP) {
    assert_true(f[0] >= 0.0); /* never pulls */
    if (x[0] <= 0.0) assert_true(f[0] == 0.0);
  } else {
    fr_force(e, z, z, g);
    for (int i = 0; i < n; i++)
      assert_true(g[i] == 0.0); /* zero at rest */
    fr_force(e, x, z, g);
    double w = 0.0;
    for (int i = 0; i < n; i++)
      w += x[i] * g[i];
    assert_true(w <= 0.0); /* restoring */
  }
}

static void fr_check_case(const frForceOps *ops, const frForceCase *c) {
  frAnyElem a, b;
  frError err;
  assert_int_equal(fr_force_test_read(c->kind, c->yaml, &a, sizeof a, &err), FR_OK);
  frForceElem *e = fr_elem_of(&a, c->kind);
  assert_ptr_equal(e->ops, ops); /* reached by its name */
  assert_ptr_equal(fr_force_ops_find(c->kind, ops->name), ops);
  assert_true(ops->dim == (c->kind == FR_FORCE_BUSHING ? 6 : 1));
  /* a copy of its own: another pointer, the same forces bit for bit */
  b = a;
  frForceElem *ec = fr_elem_of(&b, c->kind);
  assert_int_equal(fr_force_elem_copy(ec, &err), FR_OK);
  assert_ptr_not_equal(ec->p, e->p);
  uint64_t seed = 12345;
  for (int k = 0; k < NSAMPLE; k++) {
    double x[6], v[6], f[6], fc[6];
    for (int i = 0; i < ops->dim; i++) {
      double xs = c->kind == FR_FORCE_BUSHING && i >= 3 ? 5.0 : 1.0; /* rotations [rad] */
      x[i] = xs * c->x_max * fr_uniform(&seed), v[i] = c->v_max * fr_uniform(&seed);
    }
    fr_check_continuous(e, x, v);
    if (ops->deriv) fr_check_deriv(e, x, v);
    fr_check_kind(e, c->kind, x, v);
    fr_force(e, x, v, f);
    fr_force(ec, x, v, fc);
    assert_memory_equal(f, fc, ops->dim * sizeof f[0]);
  }
  fr_force_elem_free(ec);
  fr_force_elem_free(e);
  /* bad values, and a model the kind has not */
  for (size_t k = 0; k < NBAD && c->bad[k].yaml; k++) {
    assert_int_equal(fr_force_test_read(c->kind, c->bad[k].yaml, &a, sizeof a, &err), FR_ERR_INPUT);
    fr_assert_message(err.msg, c->bad[k].key);
    fr_force_elem_free(fr_elem_of(&a, c->kind));
  }
  assert_int_equal(fr_force_test_read(c->kind, "{model: nosuch, free_length: 0.3, clearance: 0}",
                                      &a, sizeof a, &err),
                   FR_ERR_INPUT);
  fr_assert_message(err.msg, "model");
  fr_force_elem_free(fr_elem_of(&a, c->kind));
}

static const frForceCase *fr_case(const frForceOps *ops) {
  for (size_t i = 0; i < NCASE; i++)
    if (fr_cases[i].kind == ops->kind && !strcmp(fr_cases[i].name, ops->name)) return &fr_cases[i];
  return NULL;
}

static void test_force_models(void **state) {
  (void)state;
  size_t n = 0;
  int kinds[FR_FORCE_KINDS] = {0};
  for (; fr_force_models[n]; n++) {
    const frForceOps *ops = fr_force_models[n];
    const frForceCase *c = fr_case(ops);
    if (!c) print_error("force element '%s' has no conformance case\n", ops->name);
    assert_non_null(c);
    assert_non_null(ops->read);
    assert_non_null(ops->force);
    printf("force element %d %s%s\n", ops->kind, ops->name, ops->deriv ? " (derivative op)" : "");
    fr_check_case(ops, c);
    kinds[ops->kind]++;
  }
  assert_int_equal(n, NCASE); /* and every case is a registered implementation */
  for (int k = 0; k < FR_FORCE_KINDS; k++)
    assert_true(kinds[k] > 0); /* every kind has a default */
}

/* The central-difference fallback against known derivatives: of a piecewise-linear curve
 * spring inside a segment, its slope. */
static void test_deriv_fallback(void **state) {
  (void)state;
  frSpringModel s;
  frError err;
  assert_int_equal(fr_force_test_read(FR_FORCE_SPRING,
                                      "{free_length: 0.3, curve: [[0, 0], [0.04, 1000], [0.1, "
                                      "4000]]}",
                                      &s, sizeof s, &err),
                   FR_OK);
  assert_null(s.e.ops->deriv);
  double x = 0.07, v = 0.3, k, c;
  fr_force_deriv(&s.e, &x, &v, &k, &c);
  fr_assert_near(k, 3000.0 / 0.06, 1e-4);
  fr_assert_near(c, 0.0, 0);
  fr_force_elem_free(&s.e);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_force_models),
      cmocka_unit_test(test_deriv_fallback),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
