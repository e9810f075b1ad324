/* Tests of the deck body's modes cache (src/sim/sim_body.c, src/sim/sim_body_cache.c):
 * - the key differs by the eigen solver asked for (dense, sparse, auto) and by auto's DOF
 *   threshold (the dense and the sparse solver agree to 1e-9 only), and by the nodes kept;
 * - a deck body without group scalings (scenarios/rigid_vs_flex_40kph.yaml, 8 modes) is
 *   solved and stored on the first load, and read from the cache on the second: the FE model
 *   of the body's modes is not built (its log line absent), the modes are the solved ones bit
 *   for bit. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fe.h"
#include "flexbody/modes.h"
#include "flexride/app.h"
#include "flexride/run.h"
#include "sim_internal.h"

#define SCN FR_SOURCE_DIR "/scenarios/rigid_vs_flex_40kph.yaml"
#define CACHE FR_BINARY_DIR "/test_sim_body_cache_tmp"

static void test_key_by_solver(void **state) {
  (void)state;
  frScnBody sb;
  memset(&sb, 0, sizeof sb);
  sb.residual = 1;
  fbFeOptions fo = fb_fe_options_default();
  fbModesOptions mo = fb_modes_options_default();
  const int mounts[4] = {9001, 9002, 9003, 9004};
  uint64_t k[4];
  const fbModesSolver s[3] = {FB_SOLVER_AUTO, FB_SOLVER_DENSE, FB_SOLVER_SPARSE};
  for (int i = 0; i < 3; i++) {
    mo.solver = s[i];
    k[i] = fr_body_variant_checksum(&sb, 42, &fo, &mo, 4000, mounts, 4, 2, mounts, 4);
  }
  mo.solver = FB_SOLVER_AUTO;
  k[3] = fr_body_variant_checksum(&sb, 42, &fo, &mo, 8000, mounts, 4, 2, mounts, 4);
  for (int i = 0; i < 4; i++)
    for (int j = i + 1; j < 4; j++)
      assert_true(k[i] != k[j]);
  /* the threshold is auto's alone: an explicit solver's key does not depend on it */
  mo.solver = FB_SOLVER_SPARSE;
  assert_true(fr_body_variant_checksum(&sb, 42, &fo, &mo, 8000, mounts, 4, 2, mounts, 4) == k[2]);
  /* the nodes of the shapes kept: another set, another key */
  assert_true(fr_body_variant_checksum(&sb, 42, &fo, &mo, 8000, mounts, 4, 2, mounts, 3) != k[2]);
}

typedef struct logCount {
  int fe_built, from_cache;
} logCount;

static void count_log(frLogLevel level, const char *msg, void *user) {
  (void)level;
  logCount *c = user;
  c->fe_built += strstr(msg, "FE model built") != NULL;
  c->from_cache += strstr(msg, "read from the cache") != NULL;
}

/* One case load of the scenario with 8 modes: its log lines counted, its modes kept. */
static frCase *load(logCount *lc) {
  const char *ov[] = {"body.modes=8", NULL};
  frCase *c = NULL;
  frError err;
  fr_error_clear(&err);
  memset(lc, 0, sizeof *lc);
  fr_log_set_handler(count_log, lc);
  frStatus st = fr_app_case_load(SCN, ov, &c, &err);
  fr_log_set_handler(NULL, NULL);
  if (st != FR_OK) fail_msg("%s", err.msg);
  assert_non_null(c->modal);
  return c;
}

static void test_cached_load_skips_fe(void **state) {
  (void)state;
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", CACHE);
  assert_int_equal(system(cmd), 0);
  setenv("FLEXRIDE_CACHE", CACHE, 1);
  logCount a, b;
  frCase *solved = load(&a), *cached = load(&b);
  assert_int_equal(a.fe_built, 1);
  assert_int_equal(a.from_cache, 0);
  assert_false(solved->s.body.from_cache);
  assert_int_equal(b.fe_built, 0); /* the cache hit: no FE model, no solve */
  assert_int_equal(b.from_cache, 1);
  assert_true(cached->s.body.from_cache);
  const fbModal *x = solved->modal, *y = cached->modal;
  assert_int_equal(x->nmode, y->nmode);
  assert_int_equal(x->nresidual, y->nresidual);
  assert_true(x->nresidual > 0);
  assert_int_equal(x->nnode, y->nnode);
  size_t nm = x->nrigid + x->nmode;
  assert_memory_equal(x->freq_hz, y->freq_hz, nm * sizeof *x->freq_hz);
  assert_memory_equal(x->phi, y->phi, nm * x->nnode * 6 * sizeof *x->phi);
  fr_case_free(solved);
  fr_case_free(cached);
  unsetenv("FLEXRIDE_CACHE");
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_key_by_solver),
      cmocka_unit_test(test_cached_load_skips_fe),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
