/* The .tir reader (tire_tir*.c): the bundled 205/55 R16 file's rigid-wheel parameters by the
 * stated mapping and its ring parameters, [UNITS] conversion of each dimension against hand
 * conversions, the one warning listing unknown sections and keys, the YAML overriding the
 * file, and the refusals (a missing required key at its section's line, a bad number at
 * line:column, a key twice, a key before any section, an unknown unit, a value the mapping
 * cannot use, a missing ring parameter). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "flexride/config.h"
#include "tire_internal.h"
#include "tire_tir.h"

#define DIR FR_BINARY_DIR "/tests"
#define BUNDLED FR_SOURCE_DIR "/vehicles/tires/205_55R16.tir"

static int fr_nwarn;
static char fr_warn[1024];
static void fr_capture(frLogLevel level, const char *msg, void *user) {
  (void)user;
  if (level != FR_LOG_WARNING) return;
  fr_nwarn++;
  snprintf(fr_warn, sizeof fr_warn, "%s", msg);
}

static void fr_write(const char *name, const char *text) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", DIR, name);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* fr_tire_read of the YAML "tire: MAPPING" (file t.yaml in DIR): its status, p filled. */
static frStatus fr_read_tire(const char *mapping, frTireParams *p, frError *err) {
  char text[2048];
  snprintf(text, sizeof text, "tire: %s\n", mapping);
  frDoc *doc = NULL;
  memset(p, 0, sizeof *p);
  frStatus st = fr_doc_read_string("t.yaml", DIR, text, strlen(text), &doc, err);
  frCfg m;
  if (st == FR_OK) st = fr_cfg_map(fr_doc_root(doc), "tire", FR_REQUIRED, &m, err);
  if (st == FR_OK) st = fr_tire_read(m, p, err);
  if (st == FR_OK) st = fr_doc_check_unknown(doc, err);
  if (st == FR_OK) fr_tire_params_free(p);
  fr_doc_free(doc);
  return st;
}

static void fr_near(double got, double want, double rel) {
  if (!(fabs(got - want) <= rel * fabs(want))) print_error("%.17g != %.17g\n", got, want);
  assert_true(fabs(got - want) <= rel * fabs(want));
}

static void fr_has(const char *msg, const char *part) {
  if (!strstr(msg, part)) print_error("message '%s' lacks '%s'\n", msg, part);
  assert_non_null(strstr(msg, part));
}

/* The bundled file: each mapped parameter by the stated formula, the ring's, no warning. */
static void test_tir_bundled(void **state) {
  (void)state;
  frTireParams p;
  frError err;
  fr_nwarn = 0;
  assert_int_equal(fr_read_tire("{file: " BUNDLED "}", &p, &err), FR_OK);
  assert_int_equal(fr_nwarn, 0);
  fr_near(p.r0, 0.316, 1e-15);
  fr_near(p.cz, 230000, 1e-15);
  fr_near(p.kz, 50, 1e-15);
  fr_near(p.width, 0.205, 1e-15);
  fr_near(p.fz_nom, 4000, 1e-15);
  fr_near(p.q_ra1, 0.67, 1e-15);
  fr_near(p.q_ra2, 0.73, 1e-15);
  fr_near(p.c_kappa, 4000 * 22.0, 1e-15);               /* FNOMIN PKX1 */
  double ka = 16.0 * 4000 * sin(2.0 * atan(1.0 / 1.7)); /* |PKY1| FNOMIN sin(.) */
  fr_near(p.c_alpha, ka, 1e-14);
  fr_near(p.sigma_x, 88000.0 / 330000.0, 1e-14); /* c_kappa / C_long */
  fr_near(p.sigma_y, ka / 150000.0, 1e-14);
  fr_near(p.mu, 1.1, 1e-15);
  fr_near(p.f_rr, 0.01, 1e-15);
  assert_int_equal(fr_tire_ring_check(&p.ring, NULL, &err), FR_OK);
  fr_near(p.ring.v[FR_TIR_BELT_MASS], 7.1, 1e-15);
  fr_near(p.ring.v[FR_TIR_FREQ_WINDUP], 40, 1e-15);
  fr_near(p.ring.v[FR_TIR_DAMP_VLOW], 0.001, 1e-15);
  assert_string_equal(fr_tire_ring_key(FR_TIR_YAW_STIFF), "YAW_STIFFNESS");
}

static const char fr_units_tir[] =
    "[MDI_HEADER]\nFILE_TYPE = 'tir'\n[UNITS]\nLENGTH = 'mm'\nFORCE = 'kN'\nANGLE = 'degrees'\n"
    "MASS = 'gram'\nTIME = 'millisecond'\n[DIMENSION]\nUNLOADED_RADIUS = 316 $ mm\n"
    "WIDTH = 205\n[VERTICAL]\nFNOMIN = 4\nVERTICAL_STIFFNESS = 0.23 ! kN/mm\n"
    "VERTICAL_DAMPING = 0.05\n[INERTIA]\nBELT_MASS = 7100\nBELT_IXX = 3.4e8\n[STRUCTURAL]\n"
    "YAW_STIFFNESS = 87.266462599716\nFREQ_LONG = 0.078\nDAMP_LONG = 0.05\n"
    "[INCLINATION_ANGLE_RANGE]\nCAMMIN = -10\n[LONGITUDINAL_COEFFICIENTS]\nPKX1 = 20\n";

/* [UNITS] against hand conversions: mm, kN, degrees, gram, millisecond. */
static void test_tir_units(void **state) {
  (void)state;
  fr_write("units.tir", fr_units_tir);
  frTirFile t;
  frError err;
  assert_int_equal(fr_tir_load(DIR "/units.tir", &t, &err), FR_OK);
  fr_near(fr_tir_get(&t, "DIMENSION", "UNLOADED_RADIUS")->value, 0.316, 1e-15);
  fr_near(fr_tir_get(&t, "VERTICAL", "FNOMIN")->value, 4000, 1e-15);
  fr_near(fr_tir_get(&t, "VERTICAL", "VERTICAL_STIFFNESS")->value, 230000, 1e-15);
  fr_near(fr_tir_get(&t, "VERTICAL", "VERTICAL_DAMPING")->value, 50, 1e-15); /* kN ms/mm */
  fr_near(fr_tir_get(&t, "INERTIA", "BELT_MASS")->value, 7.1, 1e-15);
  fr_near(fr_tir_get(&t, "INERTIA", "BELT_IXX")->value, 0.34, 1e-15);         /* g mm^2 */
  fr_near(fr_tir_get(&t, "STRUCTURAL", "YAW_STIFFNESS")->value, 5000, 1e-12); /* kN mm/deg */
  fr_near(fr_tir_get(&t, "STRUCTURAL", "FREQ_LONG")->value, 78, 1e-15);       /* 1/ms */
  fr_near(fr_tir_get(&t, "STRUCTURAL", "DAMP_LONG")->value, 0.05, 1e-15);     /* ratio */
  fr_near(fr_tir_get(&t, "INCLINATION_ANGLE_RANGE", "CAMMIN")->value, -10 * 0.017453292519943295,
          1e-15);
  fr_near(fr_tir_get(&t, "LONGITUDINAL_COEFFICIENTS", "PKX1")->value, 20, 0); /* MF: as given */
  assert_true(isnan(fr_tir_get(&t, "MDI_HEADER", "FILE_TYPE")->value));
  fr_tir_free(&t);
}

/* Unknown sections and keys: passed over, all listed in one warning. */
static void test_tir_unknown(void **state) {
  (void)state;
  fr_write("unknown.tir", "[DIMENSION]\nUNLOADED_RADIUS = 0.3\nRADIUS_X = 2\n[VERTICAL]\n"
                          "VERTICAL_STIFFNESS = 2e5\n[MY_SECTION]\nA = 1\nB = 2\n[MODEL]\n"
                          "SPEED_MODE = 'fast'\n[LATERAL_COEFFICIENTS]\nPKY1 = -15\nXKY1 = 3\n");
  frTireParams p;
  frError err;
  fr_nwarn = 0;
  assert_int_equal(fr_read_tire("{file: unknown.tir}", &p, &err), FR_OK);
  assert_int_equal(fr_nwarn, 1);
  fr_has(fr_warn, "unknown.tir: 4 unknown sections and keys passed over: [DIMENSION].RADIUS_X, "
                  "[MY_SECTION], [MODEL].SPEED_MODE, [LATERAL_COEFFICIENTS].XKY1");
}

/* The YAML's keys override the file's; the file's fill what the YAML leaves. */
static void test_tir_override(void **state) {
  (void)state;
  frTireParams p;
  frError err;
  assert_int_equal(
      fr_read_tire("{file: " BUNDLED ", vertical_stiffness: 310500, friction: 0.9}", &p, &err),
      FR_OK);
  fr_near(p.cz, 310500, 0);
  fr_near(p.mu, 0.9, 0);
  fr_near(p.r0, 0.316, 1e-15);
  /* without a file r0 and the stiffness stay required */
  assert_int_equal(fr_read_tire("{width: 0.2}", &p, &err), FR_ERR_INPUT);
  fr_has(err.msg, "r0");
}

/* .tir text (head + DIMENSION/VERTICAL minimum + tail) refused through the YAML at its file
 * key, the message holding part. */
static void fr_refused(const char *text, const char *part) {
  fr_write("bad.tir", text);
  frTireParams p;
  frError err;
  assert_int_equal(fr_read_tire("{file: bad.tir}", &p, &err), FR_ERR_INPUT);
  fr_has(err.msg, "t.yaml:1:");
  fr_has(err.msg, "tire.file: ");
  fr_has(err.msg, part);
}

static void test_tir_refused(void **state) {
  (void)state;
  fr_refused("[MDI_HEADER]\n[DIMENSION]\nWIDTH = 0.2\n[VERTICAL]\nVERTICAL_STIFFNESS = 2e5\n",
             "bad.tir:2:1: [DIMENSION].UNLOADED_RADIUS: expected the key, found none");
  fr_refused("[DIMENSION]\nUNLOADED_RADIUS = 0.3\n",
             "bad.tir:2:1: [VERTICAL].VERTICAL_STIFFNESS: expected the key (and its section), "
             "found none");
  fr_refused("[DIMENSION]\nUNLOADED_RADIUS = 0.3x\n",
             "bad.tir:2:19: [DIMENSION].UNLOADED_RADIUS: expected a number or a 'quoted' string, "
             "found '0.3x'");
  fr_refused("[DIMENSION]\nWIDTH = 0.2\nWIDTH = 0.3\n",
             "bad.tir:3:1: [DIMENSION].WIDTH: expected one value, found a second (the first at "
             "line 2)");
  fr_refused("WIDTH = 0.2\n", "bad.tir:1:1: WIDTH: expected a '[SECTION]' before the first key");
  fr_refused("[UNITS]\nLENGTH = 'furlong'\n",
             "bad.tir:2:1: [UNITS].LENGTH: expected a known LENGTH unit (e.g. 'meter'), found "
             "'furlong'");
  fr_refused("[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nVERTICAL_STIFFNESS = 2e5\n"
             "[LONGITUDINAL_COEFFICIENTS]\nPKX1 = 0\n",
             "bad.tir:6:1: [LONGITUDINAL_COEFFICIENTS].PKX1: expected c_kappa = FNOMIN PKX1 LKX > "
             "0, found 0");
  fr_refused("[DIMENSION]\nUNLOADED_RADIUS = -0.3\n", "bad.tir:2:1: [DIMENSION].UNLOADED_RADIUS: "
                                                      "expected a number > 0, found -0.3");
  fr_refused("[DIMENSION]\n[DIMENSION]\n", "bad.tir:2:1: [DIMENSION]: expected the section once");
  fr_refused("[SHAPE]\n1.0 0.0\n", "bad.tir:2:1: [SHAPE]: expected KEY = value, found '1.0'");
  frTireParams p;
  frError err;
  assert_int_equal(fr_read_tire("{file: missing.tir}", &p, &err), FR_ERR_INPUT);
  fr_has(err.msg, "tire.file");
}

/* A ring parameter the file lacks: the ring check names it and its section's line. */
static void test_tir_ring_missing(void **state) {
  (void)state;
  fr_write("ring.tir", "[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\nVERTICAL_STIFFNESS = 2e5\n"
                       "[INERTIA]\nBELT_MASS = 7\nBELT_IXX = 0.3\nBELT_IYY = 0.5\n");
  frTireParams p;
  frError err;
  assert_int_equal(fr_read_tire("{file: ring.tir}", &p, &err), FR_OK);
  unsigned char need[FR_TIR_RING_N] = {0};
  need[FR_TIR_BELT_MASS] = need[FR_TIR_BELT_IYY] = 1;
  assert_int_equal(fr_tire_ring_check(&p.ring, need, &err), FR_OK);
  assert_int_equal(fr_tire_ring_check(&p.ring, NULL, &err), FR_ERR_INPUT);
  fr_has(err.msg, "ring.tir:8:1: [STRUCTURAL].LONGITUDINAL_STIFFNESS: expected the rigid ring's "
                  "parameter (and its section), found none");
}

int main(void) {
  fr_log_set_handler(fr_capture, NULL);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tir_bundled), cmocka_unit_test(test_tir_units),
      cmocka_unit_test(test_tir_unknown), cmocka_unit_test(test_tir_override),
      cmocka_unit_test(test_tir_refused), cmocka_unit_test(test_tir_ring_missing),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
