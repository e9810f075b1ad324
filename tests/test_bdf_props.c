/* Tests of flexbody/bdf/bdf_props.c: PBARL/PBEAML sections against hand formulas (ROD as NASTRAN
 * echoes it, TUBE, BAR, BOX, I, CHAN, T, L), PBAR/PBEAM fields and defaults, located errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <string.h>
#include <cmocka.h>

#include "bdf_props.h"
#include "flexbody/bdf.h"

#define FB_PI 3.14159265358979323846

static void close_to(double got, double want, double tol) {
  if (fabs(got - want) > tol * fabs(want)) print_message("got %.10g want %.10g\n", got, want);
  assert_true(fabs(got - want) <= tol * fabs(want));
}

static void test_sections(void **state) {
  (void)state;
  fbSection s;
  const char *why = "";
  double rod[1] = {1.0};
  assert_true(fb_section_props("ROD", rod, 1, &s, &why));
  close_to(s.A, 3.1416, 1e-4); /* NASTRAN's echo of the reference deck */
  close_to(s.I1, 0.7854, 1e-4);
  close_to(s.J, 1.5708, 1e-4);
  assert_true(s.K1 == 0.9 && s.K2 == 0.9);
  double tube[2] = {0.05, 0.04};
  assert_true(fb_section_props("TUBE", tube, 2, &s, &why));
  close_to(s.I2, FB_PI * (pow(0.05, 4) - pow(0.04, 4)) / 4, 1e-12);
  double sq[2] = {0.04, 0.04};
  assert_true(fb_section_props("BAR", sq, 2, &s, &why));
  close_to(s.J, 0.1406 * pow(0.04, 4), 3e-3); /* square: Timoshenko-Goodier 0.1406 a^4 */
  double bar[2] = {0.02, 0.05};               /* width along z, height along y */
  assert_true(fb_section_props("BAR", bar, 2, &s, &why));
  close_to(s.I1, 0.02 * pow(0.05, 3) / 12, 1e-12);
  close_to(s.I2, 0.05 * pow(0.02, 3) / 12, 1e-12);
  double box[4] = {0.1, 0.2, 0.01, 0.005};
  assert_true(fb_section_props("BOX", box, 4, &s, &why));
  close_to(s.A, 0.0038, 1e-12);
  close_to(s.I1, (0.1 * 0.008 - 0.09 * pow(0.18, 3)) / 12, 1e-12);
  close_to(s.I2, (0.2 * 0.001 - 0.18 * pow(0.09, 3)) / 12, 1e-12);
  close_to(s.J, 4 * pow(0.095 * 0.19, 2) / 95.0, 1e-12); /* Bredt */
  assert_true(fabs(s.I12) < 1e-18);
  double ib[6] = {0.3, 0.15, 0.15, 0.01, 0.02, 0.02};
  assert_true(fb_section_props("I", ib, 6, &s, &why));
  close_to(s.A, 0.0086, 1e-12);
  close_to(s.I1, (0.15 * 0.027 - 0.14 * pow(0.26, 3)) / 12, 1e-12);
  close_to(s.I2, 2 * 0.02 * pow(0.15, 3) / 12 + 0.26 * pow(0.01, 3) / 12, 1e-12);
  /* channel: web of full height h (along y), flanges of width b along z; centroid off the web */
  {
    const double b = 0.08, h = 0.2, tw = 0.006, tf = 0.01;
    double ch[4] = {b, h, tw, tf};
    assert_true(fb_section_props("CHAN", ch, 4, &s, &why));
    double A = 2 * b * tf + (h - 2 * tf) * tw;
    double zc = (2 * b * tf * b / 2 + (h - 2 * tf) * tw * tw / 2) / A; /* from the web's back */
    close_to(s.A, A, 1e-12);
    close_to(s.I1, b * pow(h, 3) / 12 - (b - tw) * pow(h - 2 * tf, 3) / 12, 1e-12);
    close_to(s.I2,
             2 * (tf * pow(b, 3) / 12 + b * tf * pow(b / 2 - zc, 2)) +
                 (h - 2 * tf) * pow(tw, 3) / 12 + (h - 2 * tf) * tw * pow(tw / 2 - zc, 2),
             1e-12);
    assert_true(fabs(s.I12) < 1e-18);
  }
  /* tee: flange b x tf on top, web tw below it; total height h; centroid off the flange */
  {
    const double b = 0.12, h = 0.15, tf = 0.012, tw = 0.008;
    double te[4] = {b, h, tf, tw};
    assert_true(fb_section_props("T", te, 4, &s, &why));
    double A = b * tf + (h - tf) * tw;
    double yc = (b * tf * tf / 2 + (h - tf) * tw * (tf + (h - tf) / 2)) / A; /* from the top */
    close_to(s.A, A, 1e-12);
    close_to(s.I1,
             b * pow(tf, 3) / 12 + b * tf * pow(tf / 2 - yc, 2) + tw * pow(h - tf, 3) / 12 +
                 (h - tf) * tw * pow(tf + (h - tf) / 2 - yc, 2),
             1e-12);
    close_to(s.I2, tf * pow(b, 3) / 12 + (h - tf) * pow(tw, 3) / 12, 1e-12);
    assert_true(fabs(s.I12) < 1e-18);
  }
  /* equal-leg angle: equal moments, a product of inertia, principal values I1 +- |I12| */
  double el[4] = {0.1, 0.1, 0.01, 0.01};
  assert_true(fb_section_props("L", el, 4, &s, &why));
  close_to(s.I1, s.I2, 1e-12);
  assert_true(fabs(s.I12) > 0.3 * s.I1);
  close_to(s.A, 0.0019, 1e-12);
  double thick[4] = {0.1, 0.1, 0.06, 0.01};
  assert_false(fb_section_props("BOX", thick, 4, &s, &why));
  assert_false(fb_section_props("HEXA", thick, 4, &s, &why));
}

static void parse_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(text, "p.bdf", NULL, &d, &err), FB_ERR_INPUT);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

static void test_cards(void **state) {
  (void)state;
  const char *t = "MAT1,1,2.0E11,,0.3,7800.\nPBAR,1,1,1.0,2.0,3.0,4.0,0.5\n,,,,,,,,\n,0.8,0.7,0.1\n"
                  "PBEAM,2,1,1.0,2.0,3.0,,4.0\n,,,,,,,,\n,,,,,2.0\n"
                  "PBEAML,3,1,,BOX\n,0.1,0.2,0.01,0.005,1.5,NO,1.0,0.1\n,0.2,0.01,0.005,1.5\n";
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(t, "p.bdf", NULL, &d, &err);
  if (st) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  assert_int_equal(d->nprop, 3);
  assert_true(d->props[0].K1 == 0.8 && d->props[0].K2 == 0.7 && d->props[0].I12 == 0.1);
  assert_true(d->props[0].nsm == 0.5);
  assert_true(d->props[1].K1 == 1.0 && d->props[1].nsi == 2.0); /* PBEAM default K = 1 */
  assert_true(d->props[2].is_beam && d->props[2].nsm == 1.5);
  close_to(d->props[2].A, 0.0038, 1e-12);
  fb_bdf_free(d);
  parse_fails("MAT1,1,2.0E11,,0.3,7800.\nPBEAML,3,1,,BOX\n,0.1,0.2,0.01,0.005,1.5,NO,1.0,0.2\n"
              ",0.2,0.01,0.005\n",
              "p.bdf:3:32: PBEAML field 9 (DIM): expected the end A value");
  parse_fails("PBARL,1,1,,HAT\n,1.0\n", "PBARL field 5 (TYPE): expected ROD, TUBE, BAR, BOX");
  parse_fails("PBAR,1,1,-1.0,2.0,3.0,4.0\n", "PBAR field 4 (A): expected an area > 0");
  parse_fails("PBAR,1,7,1.0,2.0,3.0,4.0\n",
              "p.bdf:1:8: property 1 field 3 (MID): expected a defined MAT1, found 7");
  /* every field with a physical range, named at its own field */
  parse_fails("PBAR,1,1,1.0,2.0,3.0,4.0,-0.5\n",
              "p.bdf:1:26: PBAR field 8 (NSM): expected a mass per length >= 0, found '-0.5'");
  parse_fails("PBAR,1,1,1.0,2.0,3.0,4.0\n,,,,,,,,\n,0.8,-0.7\n",
              "p.bdf:3:6: PBAR field 3 (K2): expected a shear factor >= 0, found '-0.7'");
  parse_fails("PBAR,1,1,1.0,2.0,3.0,-4.0\n", "PBAR field 7 (J): expected a torsion constant > 0");
  parse_fails("PBEAM,2,1,1.0,2.0,3.0,,0.0\n", "PBEAM field 8 (J): expected a torsion constant > 0");
  parse_fails("PBEAM,2,1,1.0,2.0,3.0,,4.0\n,,,,,,,,\n,-1.0\n",
              "p.bdf:3:2: PBEAM field 2 (K1): expected a shear factor >= 0");
  parse_fails("PBEAM,2,1,1.0,2.0,3.0,,4.0\n,,,,,,,,\n,,,,,-2.0\n",
              "PBEAM field 6 (NSI(A)): expected a mass moment of inertia per length >= 0");
  parse_fails("PBARL,1,1,,BOX\n,0.1,-0.2,0.01,0.005\n",
              "p.bdf:2:6: PBARL field 3 (DIM): expected a dimension > 0, found '-0.2'");
  parse_fails("PBARL,1,1,,BOX\n,0.1,0.2,0.01,0.005,-1.\n",
              "PBARL field 6 (NSM): expected a mass per length >= 0");
  parse_fails(
      "PBARL,1,1,,BOX\n,0.1,0.2,0.11,0.005\n",
      "PBARL field 2 (DIM): expected consistent dimensions (here BOX walls thicker than the box");
  parse_fails("PBARL,1,1,,I\n,0.2,0.1,0.1,0.15,0.01,0.01\n",
              "PBARL field 2 (DIM): expected consistent dimensions (here I web thicker than a "
              "flange is wide");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sections),
      cmocka_unit_test(test_cards),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
