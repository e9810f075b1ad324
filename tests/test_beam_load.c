/* Tests of src/config/beam_load.c: a beam scenario read into the flexbody model with its units
 * (km/h to m/s), the defaults of the forced case and the study, and errors at the mark of
 * the offending key. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/beam_load.h"

static frStatus load(const char *text, frBeamScenario *sc, frError *err) {
  frDoc *doc = NULL;
  frStatus st = fr_doc_read_string("t.yaml", NULL, text, strlen(text), &doc, err);
  if (st == FR_OK) st = fr_beam_read(doc, sc, err);
  fr_doc_free(doc);
  return st;
}

#define BASE                                                                                       \
  "beam:\n  length: 4.0\n  EI: 3.5764e6\n  mass_per_length: 306.6\n"                               \
  "  regions:\n    - {x_a: 0.0, x_b: 0.4, d_EI: 1.0e6, d_m: 10}\n"                                 \
  "suspensions:\n"                                                                                 \
  "  - {x: 0.0, k_s: 31686.5, c_s: 2200, m_u: 76.279, k_t: 237901.2}\n"                            \
  "  - {name: back, x: 4.0, k_s: 40160.0, m_u: 80.405, k_t: 293639.1, c_t: 5}\n"

static void test_read_defaults(void **state) {
  (void)state;
  frBeamScenario sc;
  frError err;
  assert_int_equal(load(BASE, &sc, &err), FR_OK);
  const fbBeamModel *m = &sc.model;
  assert_true(m->L == 4.0 && m->EI == 3.5764e6 && m->m == 306.6);
  assert_int_equal(m->nregion, 1);
  assert_true(m->region[0].x_b == 0.4 && m->region[0].d_EI == 1.0e6 && m->region[0].d_m == 10);
  assert_int_equal(m->nsupport, 2);
  assert_true(m->support[1].c_s == 0.0 && m->support[1].c_t == 5.0);
  assert_string_equal(sc.support_name[0], "front");
  assert_string_equal(sc.support_name[1], "back");
  /* the paper's seats and forced case */
  assert_int_equal(m->npoint, 2);
  assert_true(m->point_x[0] == 2.2 && m->point_x[1] == 2.85);
  assert_string_equal(sc.point_name[0], "driver");
  assert_true(fabs(sc.road.speed - 40.0 / 3.6) < 1e-12);
  assert_true(sc.road.width == 0.01 && sc.road.height == 0.01);
  assert_true(sc.rmsi_window_s == 0.04);
  assert_true(m->zeta[0] == 0.01 && m->zeta[1] == 0.1 && m->zeta[2] == 1.0);
  assert_int_equal(sc.has_study, 0);
  assert_int_equal(sc.study.npos, 9);
  assert_true(fabs(sc.study.length - 0.4) < 1e-12 && sc.study.d_EI == 3.5764e6);
}

static void test_read_forced_study(void **state) {
  (void)state;
  frBeamScenario sc;
  frError err;
  assert_int_equal(load(BASE "forced:\n  speed_kmh: 72\n  impulse: {width: 0.05, height: 0.02}\n"
                             "  modes: 16\n  convergence: [4, 8]\n  newmark: false\n"
                             "study:\n  positions: [0.2, 0.6]\n  scales: [1, 3]\n  length: 0.8\n",
                        &sc, &err),
                   FR_OK);
  assert_true(fabs(sc.road.speed - 20.0) < 1e-12 && sc.road.width == 0.05);
  assert_int_equal(sc.nmode_forced, 16);
  assert_int_equal(sc.nconv, 2);
  assert_int_equal(sc.conv[1], 8);
  assert_int_equal(sc.newmark, 0);
  assert_int_equal(sc.has_study, 1);
  assert_int_equal(sc.study.npos, 2);
  assert_true(sc.study.pos[1] == 0.6 && sc.study.scale[1] == 3.0 && sc.study.length == 0.8);
  assert_int_equal(sc.study.nmode, 16);
}

static void test_errors(void **state) {
  (void)state;
  frBeamScenario sc;
  frError err;
  assert_int_equal(load(BASE "forced:\n  convergence: [4.5]\n", &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.yaml:11:"));
  assert_non_null(strstr(err.msg, "forced.convergence"));
  assert_int_equal(load(BASE "forced:\n  weighting: Wz\n", &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "forced.weighting"));
  assert_int_equal(load(BASE "outputs:\n  - {name: d, x: 4.5}\n", &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.yaml:11:"));
  assert_int_equal(load(BASE "study:\n  lenght: 0.4\n", &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "did you mean 'length'"));
  assert_int_equal(load(BASE "forced:\n  duration: 1e6\n", &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.yaml:11:13: forced.duration: expected a number in (0, 3600]"));
  assert_int_equal(load(BASE "forced:\n  duration: 3000\n  sample_rate: 1e5\n", &sc, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "forced.duration: expected at most 1e8 samples"));
  assert_int_equal(load(BASE "forced:\n  duration: 0.5\n  rmsi_window: 1\n", &sc, &err),
                   FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "forced.rmsi_window: expected a window shorter than the record"));
  /* lists longer than the model holds */
  char text[2048] = BASE "outputs:\n";
  for (int i = 0; i < 9; i++)
    strcat(text, "  - {x: 1.0}\n");
  assert_int_equal(load(text, &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.yaml:11:"));
  assert_non_null(strstr(err.msg, ": outputs: expected at most 8 points, found 9"));
  strcpy(text, "beam:\n  length: 4.0\n  EI: 3.5764e6\n  mass_per_length: 306.6\n  regions:\n");
  for (int i = 0; i < 17; i++)
    strcat(text, "    - {x_a: 0.0, x_b: 0.1}\n");
  assert_int_equal(load(text, &sc, &err), FR_ERR_INPUT);
  assert_non_null(strstr(err.msg, "beam.regions: expected at most 16 regions, found 17"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_read_defaults),
      cmocka_unit_test(test_read_forced_study),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
