/* Tests of flexbody/bdf/bdf_shell.c: PSHELL, CQUAD4 and CTRIA3 read field by field (defaults,
 * THETA/MCID recorded, TFLAG and corner thicknesses, small and large field), references
 * resolved, and each refused field named at file:line:col; the geometry refused by the element
 * (warp, degenerate quads) named with the element and its card. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"

static void parse_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_bdf_read_string(text, "s.bdf", NULL, &d, &err), FB_ERR_INPUT);
  assert_null(d);
  if (!strstr(err.msg, needle)) print_message("message '%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

static fbBdfDeck *parse(const char *text) {
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(text, "s.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return d;
}

#define GRIDS                                                                                      \
  "MAT1,1,2.1+11,,0.3,7800.\nMAT1,2,7.+10,,0.33,2700.\n"                                           \
  "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\n"

/* Defaults (12I/T**3 1, TS/T 0.833333, Z1 Z2 -+T/2), a blank MID3, THETA and MCID, TFLAG 1
 * corner thicknesses relative to T, and the same quad in small fixed field. */
static void test_fields(void **state) {
  (void)state;
  fbBdfDeck *d = parse(GRIDS "PSHELL,7,1,0.02,2\n"
                             "PSHELL,8,1,0.01,1,0.5,1,0.7,3.5\n"
                             "CORD2R,5,,0.,0.,0.,0.,0.,1.,+C\n+C,1.,0.,0.\n"
                             "CQUAD4,10,7,1,2,3,4,30.\n"
                             "CQUAD4,11,8,1,2,3,4,5,,+Q\n+Q,,1,0.5,1.,1.5,2.\n"
                             "CTRIA3,12,8,1,2,3\n"
                             "CTRIA3  13      7       1       3       4       \n"
                             "                        0.01    0.02    0.03\n");
  assert_int_equal(d->npshell, 2);
  const fbBdfPshell *p = &d->pshells[0];
  assert_int_equal(p->mid1, 1);
  assert_int_equal(p->mid2, 2);
  assert_int_equal(p->mid3, 0);
  assert_true(p->bend_ratio == 1.0 && p->ts_ratio == 0.833333 && p->nsm == 0.0);
  assert_true(p->z1 == -0.01 && p->z2 == 0.01);
  p = &d->pshells[1];
  assert_true(p->bend_ratio == 0.5 && p->ts_ratio == 0.7 && p->nsm == 3.5 && p->mid3 == 1);
  assert_int_equal(d->nshell, 4);
  const fbBdfShell *e = &d->shells[0];
  assert_true(e->nn == 4 && e->pid == 7 && e->mcid == -1 && e->theta == 30.0);
  for (int k = 0; k < 4; k++)
    assert_true(e->t[k] == 0.02);
  e = &d->shells[1];
  assert_true(e->mcid == 5 && e->tflag == 1);
  for (int k = 0; k < 4; k++)
    assert_true(fabs(e->t[k] - 0.005 * (k + 1)) < 1e-15);
  e = &d->shells[2];
  assert_true(e->nn == 3 && e->g[2] == 3 && e->t[0] == 0.01);
  e = &d->shells[3];
  assert_true(e->nn == 3 && e->t[0] == 0.01 && e->t[1] == 0.02 && e->t[2] == 0.03);
  fb_bdf_free(d);
}

/* Each refused field named where it is. */
static void test_field_errors(void **state) {
  (void)state;
  parse_fails(GRIDS "PSHELL,7,1,0.,1\n",
              "s.bdf:7:12: PSHELL field 4 (T): expected a thickness > 0");
  parse_fails(GRIDS "PSHELL,7,1,-0.01,1\n", "s.bdf:7:12: PSHELL field 4 (T)");
  parse_fails(GRIDS "PSHELL,7,1,0.01,-1\n",
              "s.bdf:7:17: PSHELL field 5 (MID2): expected a MAT1 id or blank (plane strain");
  parse_fails(GRIDS "PSHELL,7,1,0.01,1,,,,,+P\n+P,,,1\n",
              "s.bdf:8:6: PSHELL field 4 (MID4): expected blank (membrane-bending coupling");
  parse_fails(GRIDS "PSHELL,7,,0.01\n", "PSHELL field 3 (MID1): expected MID1 or MID2");
  parse_fails(GRIDS "PSHELL,7,1,0.01,1,0.\n", "PSHELL field 6 (12I/T**3): expected a ratio > 0");
  parse_fails(GRIDS "PSHELL,7,1,0.01,1,,1,-1.\n", "PSHELL field 8 (TS/T): expected a ratio > 0");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nPSHELL,7,1,0.02\n", "s.bdf:8:1: PSHELL 7 defined twice");
  parse_fails(GRIDS "PSHELL,7,1,0.01,9\nCQUAD4,1,7,1,2,3,4\n",
              "s.bdf:7:17: PSHELL 7 field 5 (MID2): expected a MAT1, found MAT1 9 not defined");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,4,,0.1\n",
              "s.bdf:8:21: CQUAD4 field 9 (ZOFFS): expected 0 or blank (offset shells");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCTRIA3,1,7,1,2,3,,-0.1\n",
              "s.bdf:8:19: CTRIA3 field 8 (ZOFFS)");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,3\n",
              "CQUAD4 field 7 (G4): expected a grid not already on the element");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,9\n",
              "s.bdf:8:18: CQUAD4 1 G4: grid 9 is not defined");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,8,1,2,3,4\n",
              "s.bdf:8:10: CQUAD4 1 field 3 (PID): expected a PSHELL, found PSHELL 8 not defined");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,4,3\n",
              "s.bdf:8: CQUAD4 1 MCID: expected a defined coordinate system, found 3");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,4,,,+Q\n+Q,,2\n",
              "s.bdf:9:5: CQUAD4 field 3 (TFLAG): expected 0, 1 or blank");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,4,,,+Q\n+Q,,,0.01,0.\n",
              "s.bdf:9:11: CQUAD4 field 5 (T2): expected a corner thickness > 0 or blank");
  parse_fails(GRIDS "PSHELL,7,1\nCQUAD4,1,7,1,2,3,4,,,+Q\n+Q,,,0.01,0.01,,0.01\n",
              "s.bdf:8: CQUAD4 1 T3: expected a corner thickness (PSHELL 7 has T blank), found "
              "blank");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,3,7,1,2,3,4\nCTRIA3,2,7,1,2,3\nCTRIA3,3,7,1,3,4\n",
              "s.bdf:10:1: CTRIA3 3: element id already used (CQUAD4 3 at s.bdf:8)");
  parse_fails(GRIDS "PSHELL,7,1,0.01\nCQUAD4,1,7,1,2,3,4,,,+Q\n+Q,x\n",
              "s.bdf:9:4: CQUAD4 field 2 (unused): expected blank");
}

static fbStatus build(const char *text, fbError *err) {
  fbBdfDeck *d = NULL;
  fbStatus st = fb_bdf_read_string(text, "s.bdf", NULL, &d, err);
  assert_int_equal(st, FB_OK);
  fbFeModel *fe = NULL;
  st = fb_fe_build(d, NULL, &fe, err);
  fb_fe_free(fe);
  fb_bdf_free(d);
  return st;
}

static void build_fails(const char *text, const char *needle) {
  fbError err;
  assert_int_equal(build(text, &err), FB_ERR_INPUT);
  if (!strstr(err.msg, needle)) print_message("message '%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

/* Geometry the element refuses: named with the element and its card. */
static void test_geometry_errors(void **state) {
  (void)state;
  const char *p = "MAT1,1,2.1+11,,0.3,7800.\nPSHELL,7,1,0.01,1,,1\n";
  char deck[1024];
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.8\nGRID,4,,0.,1.,0.\n"
           "CQUAD4,5,7,1,2,3,4\n",
           p);
  build_fails(deck, "s.bdf:7: CQUAD4 5: warping coefficient 0.1146 (corner height over the mean "
                    "diagonal) above the limit 0.1");
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.2\nGRID,4,,0.,1.,0.\n"
           "CQUAD4,5,7,1,2,3,4\n",
           p);
  fbError err;
  assert_int_equal(build(deck, &err), FB_OK); /* warp 0.035: tied to the mean plane */
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,0.3,0.3,0.\nGRID,4,,0.,1.,0.\n"
           "CQUAD4,5,7,1,2,3,4\n",
           p);
  build_fails(deck, "s.bdf:7: CQUAD4 5: interior angle at G3 is 223.6 deg (expected between 0 and "
                    "180");
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,2.,0.,0.\nGRID,4,,0.,1.,0.\n"
           "CTRIA3,5,7,1,2,3\nCQUAD4,6,7,1,2,3,4\n",
           p);
  build_fails(deck, "s.bdf:7: CTRIA3 5: collinear grids (zero area)");
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,0.,0.\nGRID,4,,0.,1.,0.\n"
           "CQUAD4,5,7,1,2,3,4\n",
           p);
  build_fails(deck, "s.bdf:7: CQUAD4 5: grids G2 and G3 coincide");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fields),
      cmocka_unit_test(test_field_errors),
      cmocka_unit_test(test_geometry_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
