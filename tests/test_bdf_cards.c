/* Tests of flexbody/bdf_cards.c: the physical range of every card field (MAT1 moduli and
 * density, CONM2 mass and inertia, CELAS2 and PELAS stiffness, EIGRL, SPC1 THRU), refused with the
 * card, field and value, and MAT1's rule that two of E, G, NU give the third. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "flexbody/bdf.h"

static void parse_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_bdf_read_string(text, "c.bdf", NULL, &d, &err), FB_ERR_INPUT);
  assert_null(d);
  if (!strstr(err.msg, needle)) print_message("message '%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

static fbBdfDeck *parse(const char *text) {
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(text, "c.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("unexpected error: %s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return d;
}

static void test_mat1(void **state) {
  (void)state;
  /* a negative E was taken as blank and rebuilt from G and NU */
  parse_fails("MAT1,1,-2.1e11,8.e10,0.3,7850.\n",
              "c.bdf:1:8: MAT1 field 3 (E): expected a Young's modulus > 0, found '-2.1e11'");
  parse_fails("MAT1,1,0.,8.e10,0.3,7850.\n", "MAT1 field 3 (E): expected a Young's modulus > 0");
  parse_fails("MAT1,1,2.1e11,-8.e10,,7850.\n", "MAT1 field 4 (G): expected a shear modulus > 0");
  parse_fails(
      "MAT1,1,2.1e11,,0.6,7850.\n",
      "c.bdf:1:16: MAT1 field 5 (NU): expected a Poisson's ratio in (-1, 0.5], found '0.6'");
  parse_fails("MAT1,1,2.1e11,,-1.,7850.\n", "MAT1 field 5 (NU): expected a Poisson's ratio");
  parse_fails("MAT1,1,2.1e11,,0.3,-1.\n", "MAT1 field 6 (RHO): expected a density >= 0");
  parse_fails("MAT1,1,,,0.3,7850.\n", "MAT1 field 3 (E): expected E or G");
  parse_fails("MAT1,1,2.1e11,,,7850.\n", "MAT1 field 4 (G): expected a value or NU");
  parse_fails("MAT1,1,,8.e10,,7850.\n", "MAT1 field 3 (E): expected a value or NU");
  parse_fails("MAT1,1,2.1e11,3.e10,,7850.\n", /* NU = 2.5 */
              "MAT1 field 4 (G): expected a shear modulus with NU = E/(2G) - 1 in (-1, 0.5]");
  parse_fails("MAT1,1,2.1e11,,0.3,7850.,x\n", "MAT1 field 7 (A): expected a real number");
  parse_fails("MAT1,1,2.1e11,,0.3,7850.\n,,,,7,9\n",
              "c.bdf:2:7: MAT1 field 6 (unused): expected blank, found '9'");
  /* two of E, G, NU give the third; NASTRAN's reference deck with all of them and GE */
  fbBdfDeck *d =
      parse("MAT1,1,2.0e11,,0.25,7800.\nMAT1,2,,8.e10,0.25\nMAT1,3,2.0e11,8.e10\n"
            "MAT1           23.0000+71.1628+7.29000007.4851-4     0.0             0.0\n");
  assert_int_equal(d->nmat, 4);
  assert_true(fabs(d->mats[0].G - 8e10) < 1e-3);
  assert_true(fabs(d->mats[1].E - 2e11) < 1e-3);
  assert_true(fabs(d->mats[2].nu - 0.25) < 1e-15);
  assert_true(d->mats[3].nu == 0.29);
  fb_bdf_free(d);
}

static void test_conm2(void **state) {
  (void)state;
  const char *g = "GRID,1,,0.,0.,0.\n";
  char t[512];
  snprintf(t, sizeof t, "%sCONM2,1,1,,-5.\n", g);
  parse_fails(t, "c.bdf:2:12: CONM2 field 5 (M): expected a mass >= 0, found '-5.'");
  snprintf(t, sizeof t, "%sCONM2,1,1,,5.\n,-1.,,1.,,,1.\n", g);
  parse_fails(t, "c.bdf:3:2: CONM2 fields I11..I33: expected principal moments of inertia >= 0");
  /* I11 + I22 < I33: no body has it */
  snprintf(t, sizeof t, "%sCONM2,1,1,,5.\n,1.,,1.,,,3.\n", g);
  parse_fails(t, "CONM2 fields I11..I33: expected principal moments of inertia that satisfy the "
                 "triangle inequality");
  /* products that make the tensor indefinite though its diagonal is positive */
  snprintf(t, sizeof t, "%sCONM2,1,1,,5.\n,1.,2.,1.,,,1.\n", g);
  parse_fails(t, "expected principal moments of inertia >= 0 (to 0.0001 of the trace), found "
                 "I11 1, I21 2, I22 1");
  /* a lamina (I33 = I11 + I22) and a thin rod (I11 = 0) are bodies; 5 digits of rounding too */
  snprintf(t, sizeof t,
           "%sCONM2,1,1,,5.\n,1.,,2.,,,3.\nCONM2,2,1,,1.\n,0.,,2.,,,2.\n"
           "CONM2,3,1,,1.\n,1.2345,,2.3456,,,3.5802\n",
           g);
  fbBdfDeck *d = parse(t);
  assert_int_equal(d->nconm2, 3);
  fb_bdf_free(d);
}

static void test_springs_and_eigrl(void **state) {
  (void)state;
  const char *g = "GRID,1,,0.,0.,0.\n";
  char t[512];
  snprintf(t, sizeof t, "%sCELAS2,1,-1.e5,1,3\n", g);
  parse_fails(t, "c.bdf:2:10: CELAS2 field 3 (K): expected a stiffness >= 0, found '-1.e5'");
  snprintf(t, sizeof t, "%sCELAS1,1,2,1,3\nPELAS,2,1.e5,,,3,-4.\n", g);
  parse_fails(t, "c.bdf:3:18: PELAS field 7 (K): expected a stiffness >= 0, found '-4.'");
  parse_fails("EIGRL,1,,,-3\n", "EIGRL field 5 (ND): expected a number of modes >= 0");
  parse_fails("EIGRL,1,100.,10.\n", "EIGRL field 4 (V2): expected a frequency > V1");
  /* a THRU range of 2e8 ids (one entry per id ran out of memory) is one entry */
  fbBdfDeck *dt = parse("SPC1,1,123,1,THRU,200000000\n");
  assert_int_equal(dt->nspc, 1);
  assert_int_equal(dt->spcs[0].grid_thru, 200000000);
  fb_bdf_free(dt);
  fbBdfDeck *d = parse("EIGRL,1,-0.1,200.,20\n"); /* V1 < 0 keeps the rigid modes */
  assert_int_equal(d->eigrls[0].nd, 20);
  fb_bdf_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mat1),
      cmocka_unit_test(test_conm2),
      cmocka_unit_test(test_springs_and_eigrl),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
