/* Tests of the channel handles of flexride/run.h (src/sim/sim_summary.c, sim_run.c): a
 * channel looked up by name once (in the run and in its results, the same handle), by what it
 * measures (group, element, axis as the registry names them), its values by handle; the
 * registry's naming rule read back from a name (fr_channel_name_axis); the per-corner results
 * and the seat plot's columns sized by the vehicle and found by handle. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/run.h"

#define SCN FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml"

/* The handles of a short bump-bar run: by name in the run and its results, by group, element
 * and axis; every column's description matches its channels.csv name. */
static void test_handles(void **state) {
  (void)state;
  dInitODE2(0);
  dAllocateODEDataForThread(dAllocateMaskAll);
  const char *ov[] = {"duration=0.1", "output.plots=false", NULL};
  frCase *c = NULL;
  frRun *r = NULL;
  frRunResults *res = NULL;
  frError err;
  assert_int_equal(fr_case_load(SCN, ov, &c, &err), FR_OK);
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  long h = fr_run_channel_find(r, "driver_seat_az");
  long fl = fr_run_channel_find(r, "FL_knuckle_az");
  assert_true(h > 0 && fl > 0 && h != fl);
  assert_int_equal(fr_run_channel_find(r, "driver_seat_az[m/s^2]"), -1); /* a name, no unit */
  assert_int_equal(fr_run_channel_find(r, "no_such_channel"), -1);
  assert_int_equal(fr_run_go(r, NULL, NULL, &err), FR_OK);
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_int_equal(fr_results_channel_find(res, "driver_seat_az"), h);
  assert_int_equal(fr_results_channel_find(res, "no_such_channel"), -1);
  const frChannelInfo *ch = &res->chan[h];
  assert_string_equal(ch->group, "points");
  assert_string_equal(ch->unit, "m/s^2");
  assert_int_equal(ch->axis, 2);
  assert_string_equal(res->point[ch->element].name, "driver_seat");
  assert_int_equal(fr_results_channel_of(res, "points", ch->element, 2), h);
  assert_int_equal(fr_results_channel_of(res, "knuckles", 0, 2), fl);
  assert_int_equal(fr_results_channel_of(res, "knuckles", 7, 2), -1);
  assert_int_equal(fr_results_channel_of(res, "time", -1, -1), 0);
  /* values by handle */
  assert_true(res->nrow > 10);
  for (size_t i = 0; i < res->nrow; i++)
    assert_memory_equal(&(double){fr_results_value(res, i, h)}, &res->data[i * res->ncol + h],
                        sizeof(double));
  assert_true(isnan(fr_results_value(res, res->nrow, h)));
  assert_true(isnan(fr_results_value(res, 0, -1)));
  assert_true(isnan(fr_results_value(res, 0, (long)res->ncol)));
  /* each column: "name[unit]" in the header, a group, corner channels of a corner */
  size_t corners = 0;
  for (size_t k = 0; k < res->ncol; k++) {
    char head[128];
    snprintf(head, sizeof head, "%s[%s]", res->chan[k].name, res->chan[k].unit);
    assert_string_equal(head, res->names[k]);
    assert_non_null(res->chan[k].group);
    if (!strcmp(res->chan[k].group, "struts")) {
      assert_true(res->chan[k].element >= 0 && res->chan[k].element < 4);
      corners++;
    }
  }
  assert_true(corners >= 16);
  /* the per-corner results sized by the vehicle: each knuckle's peak is its channels' */
  assert_int_equal(res->ncorner, 4);
  for (size_t q = 0; q < res->ncorner; q++)
    for (int k = 0; k < 3; k++) {
      long hk = fr_results_channel_of(res, "knuckles", (int)q, k);
      double pk = 0.0;
      for (size_t i = 0; i < res->nrow; i++)
        pk = fmax(pk, fabs(fr_results_value(res, i, hk)));
      assert_true(hk > 0 && pk > 0.0 && pk == res->knuckle_peak[q][k]);
    }
  /* the seat plot: points' vertical accelerations, then their longitudinal ones */
  assert_true(res->nplot == 4 && res->plot_col);
  for (size_t i = 0; i < res->nplot; i++) {
    const frChannelInfo *pc = &res->chan[res->plot_col[i]];
    assert_string_equal(pc->group, "points");
    assert_int_equal(pc->axis, i < res->nplot / 2 ? 2 : 0);
  }
  fr_run_results_free(res);
  fr_run_free(r);
  fr_case_free(c);
  dCloseODE();
}

/* The naming rule read back: "<point>_a<axis>" and "<point>.<axis>"; anything else none. */
static void test_name_axis(void **state) {
  (void)state;
  char p[64];
  assert_int_equal(fr_channel_name_axis("driver_seat_az", p, sizeof p), 2);
  assert_string_equal(p, "driver_seat");
  assert_int_equal(fr_channel_name_axis("FL_knuckle_ax", p, sizeof p), 0);
  assert_string_equal(p, "FL_knuckle");
  assert_int_equal(fr_channel_name_axis("seat.y", p, sizeof p), 1);
  assert_string_equal(p, "seat");
  const char *none[] = {"FL_strut_force", "x", "_ax", ".z", "time", "seat_aw", ""};
  for (size_t i = 0; i < sizeof none / sizeof *none; i++) {
    assert_int_equal(fr_channel_name_axis(none[i], p, sizeof p), -1);
    assert_string_equal(p, "");
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_handles),
      cmocka_unit_test(test_name_axis),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
