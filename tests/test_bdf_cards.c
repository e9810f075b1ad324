/* Tests of flexbody/bdf/bdf_cards.c: GRID, CBAR and CBEAM read in free and fixed fields, with their
 * defaults for blank fields and their continuations; MAT1 with blanks and a continuation; the
 * physical range of every card field (MAT1 moduli and density, CONM2 mass and inertia, CELAS2
 * and PELAS stiffness, EIGRL, SPC1 THRU), refused with the card, field and value, and MAT1's
 * rule that two of E, G, NU give the third. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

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

/* GRID: id, position (blank coordinates 0) and PS in free and fixed fields; an unsupported
 * frame, a bad id, coordinate or DOF list, or an extra field on a continuation is refused with
 * the file, line, column, card, field number and name. */
static void test_grid(void **state) {
  (void)state;
  fbBdfDeck *d = parse("GRID,1,,1.,2.,3.,,123\n"
                       "GRID,2\n"
                       /* fixed fields of 8: GRID, ID 7, CP blank, X1 1.5, X2 -2.5, X3 3.+2 */
                       "GRID           7             1.5    -2.5    3.+2\n");
  assert_int_equal(d->ngrid, 3);
  assert_int_equal(d->grids[0].id, 1);
  assert_true(d->grids[0].x[0] == 1.0 && d->grids[0].x[1] == 2.0 && d->grids[0].x[2] == 3.0);
  assert_int_equal(d->grids[0].ps, 123);
  assert_int_equal(d->grids[0].loc.line, 1);
  assert_true(d->grids[1].x[0] == 0.0 && d->grids[1].x[1] == 0.0 && d->grids[1].x[2] == 0.0);
  assert_int_equal(d->grids[1].ps, 0);
  assert_int_equal(d->grids[2].id, 7);
  assert_true(d->grids[2].x[0] == 1.5 && d->grids[2].x[1] == -2.5 && d->grids[2].x[2] == 300.0);
  assert_int_equal(d->grids[2].loc.line, 3);
  fb_bdf_free(d);
  parse_fails("GRID,0,,0.,0.,0.\n",
              "c.bdf:1:6: GRID field 2 (ID): expected a positive integer, found '0'");
  parse_fails("GRID,1,5,0.,0.,0.\n",
              "c.bdf:1:8: GRID 1 field 3 (CP): expected a defined coordinate system, found 5");
  parse_fails("GRID,1,-1,0.,0.,0.\n",
              "c.bdf:1:8: GRID field 3 (CP): expected a system id >= 0 or blank, found '-1'");
  parse_fails("GRID,1,,0.,x,0.\n",
              "c.bdf:1:12: GRID field 5 (X): expected a real number, found 'x'");
  parse_fails("GRID,1,,0.,0.,0.,2\n",
              "c.bdf:1:18: GRID 1 field 7 (CD): expected a defined coordinate system, found 2");
  parse_fails("GRID,1,,0.,0.,0.,,117\n",
              "GRID field 8 (PS): expected DOF digits 1-6, each once, found '117'");
  parse_fails("GRID,1.5,,0.,0.,0.\n", "GRID field 2 (ID): expected an integer, found '1.5'");
  parse_fails("GRID,1,,0.,0.,0.\n,5\n",
              "c.bdf:2:2: GRID field 2 (unused): expected blank, found '5'");
}

/* CBAR / CBEAM: ids (PID blank: the element id), end grids, orientation by a vector or a grid
 * G0, end offsets on the continuation (OFFT GGG); what the reader does not model (pin flags,
 * warping, other offset frames) and inconsistent input are refused by card and field. */
static void test_bar_beam(void **state) {
  (void)state;
  const char *g = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,0.,1.,0.\n"
                  "MAT1,1,2.1e11,,0.3,7850.\nPBAR,20,1,1.e-4,1.e-8,1.e-8,2.e-8\n"
                  "PBAR,11,1,1.e-4,1.e-8,1.e-8,2.e-8\nPBEAM,30,1,1.e-4,1.e-8,1.e-8,0.,2.e-8\n";
  char t[1024];
  snprintf(t, sizeof t,
           "%sCBAR,10,20,1,2,0.,0.,1.\nCBAR,11,,1,2,3\n"
           "CBAR,12,20,1,2,0.,1.,0.,GGG\n,,,0.1,0.2,0.3,-0.4,-0.5,-0.6\n"
           "CBEAM,13,30,2,1,0.,0.,1.\n"
           /* fixed fields, the continuation marked +C1 at the end of the first line */
           "CBAR          14      20       1       2      0.      0.      1.        +C1\n"
           "+C1                          .01\n",
           g);
  fbBdfDeck *d = parse(t);
  assert_int_equal(d->nbeam, 5);
  const fbBdfBeam *b = d->beams;
  assert_true(b[0].id == 10 && b[0].pid == 20 && b[0].ga == 1 && b[0].gb == 2 && !b[0].is_beam);
  assert_true(b[0].g0 == 0 && b[0].v[0] == 0.0 && b[0].v[1] == 0.0 && b[0].v[2] == 1.0);
  assert_true(b[1].pid == 11 && b[1].g0 == 3);
  assert_true(b[2].wa[0] == 0.1 && b[2].wa[1] == 0.2 && b[2].wa[2] == 0.3);
  assert_true(b[2].wb[0] == -0.4 && b[2].wb[1] == -0.5 && b[2].wb[2] == -0.6);
  assert_true(b[3].is_beam && b[3].pid == 30 && b[3].ga == 2 && b[3].gb == 1);
  assert_true(b[4].id == 14 && b[4].v[2] == 1.0 && b[4].wa[0] == 0.01 && b[4].wa[1] == 0.0);
  assert_int_equal(b[4].loc.line, 13);
  fb_bdf_free(d);
  parse_fails("CBAR,,20,1,2,0.,0.,1.\n",
              "c.bdf:1:6: CBAR field 2 (EID): expected an integer, found 'blank'");
  parse_fails("CBAR,15,20,1,1,0.,0.,1.\n",
              "CBAR field 5 (GB): expected a grid other than GA, found '1'");
  parse_fails("CBAR,16,20,1,2,0.,,1.\n", "CBAR field 7 (X): expected a real number, found 'blank'");
  parse_fails("CBAR,17,20,1,2,0.,0.,1.,GOO\n",
              "CBAR field 9 (OFFT): expected GGG or blank (others unsupported), found 'GOO'");
  parse_fails("CBAR,18,20,1,2,0.,0.,1.\n,1\n",
              "c.bdf:2:2: CBAR field 2 (PA): expected blank (pin flags unsupported), found '1'");
  parse_fails("CBAR,19,20,1,2,0.,0.,1.\n,,,0.1,x\n",
              "c.bdf:2:8: CBAR field 5 (WA): expected a real number, found 'x'");
  /* CBAR ends with the offsets; CBEAM's second continuation holds SA and SB */
  parse_fails("CBAR,20,20,1,2,0.,0.,1.\n,,,,,,,,\n,4\n",
              "CBAR field 2 (unused): expected blank, found '4'");
  parse_fails("CBEAM,21,20,1,2,0.,0.,1.\n,,,,,,,,\n,4\n",
              "CBEAM field 2 (SA/SB): expected blank (warping DOF unsupported), found '4'");
}

/* MAT1 with blank fields and a continuation (ST, SC, SS), in free and fixed fields: the
 * blanks take their defaults (G from E and NU, RHO 0) and the continuation is read. */
static void test_mat1_blanks_continuation(void **state) {
  (void)state;
  fbBdfDeck *d = parse("MAT1,1,2.6e11,,0.3\n"
                       "MAT1,2,2.1e11,,0.3,7850.,1.2-5,20.,0.02\n,1.e8,1.e8,1.e8\n"
                       /* fixed: MAT1, MID 3, E 7.+10, G blank, NU .33, RHO 2700. */
                       "MAT1           3   7.+10             .33   2700.\n");
  assert_int_equal(d->nmat, 3);
  assert_true(d->mats[0].id == 1 && d->mats[0].E == 2.6e11 && d->mats[0].rho == 0.0);
  assert_true(fabs(d->mats[0].G / 1e11 - 1.0) < 1e-15); /* E / (2 (1 + NU)) */
  assert_true(d->mats[1].rho == 7850.0);
  assert_true(d->mats[2].id == 3 && d->mats[2].E == 7e10 && d->mats[2].nu == 0.33);
  assert_true(d->mats[2].rho == 2700.0);
  assert_true(fabs(d->mats[2].G - 7e10 / 2.66) < 1e-3);
  fb_bdf_free(d);
  parse_fails("MAT1,2,2.1e11,,0.3,7850.,1.2-5,20.,0.02\n,1.e8,y\n",
              "c.bdf:2:7: MAT1 field 3 (SC): expected a real number, found 'y'");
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
  snprintf(t, sizeof t, "%sCELAS2,1,1.e5,1,3,1,3\n", g);
  parse_fails(t, "c.bdf:2:19: CELAS2 field 6 (G2): expected a grid or component other than G1, "
                 "C1, found '1'");
  snprintf(t, sizeof t, "%sCELAS2,1,1.e5,1,3,1,2\n", g); /* two DOFs of one grid */
  fb_bdf_free(parse(t));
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

/* Warnings the reader logs, counted. */
static int n_warnings;
static char last_warning[1024];
static void count_warning(fbLogLevel level, const char *msg, void *user) {
  (void)user;
  if (level != FB_LOG_WARNING) return;
  n_warnings++;
  snprintf(last_warning, sizeof last_warning, "%s", msg);
}

/* PARAM: WTMASS, COUPMASS, AUTOSPC applied, K6ROT and GRDPNT recorded (NASTRAN's defaults
 * 100 and -1 when absent), output-only PARAMs listed once in one warning, a bad value refused
 * at its field and an unknown PARAM or card refused by name. */
static void test_params(void **state) {
  (void)state;
  fbBdfDeck *d = parse("GRID,1\n");
  assert_true(d->wtmass == 1.0 && d->k6rot == 100.0);
  assert_int_equal(d->grdpnt, -1);
  assert_int_equal(d->autospc, 1);
  assert_int_equal(d->coupmass, 0);
  assert_string_equal(d->ignored_params, "");
  fb_bdf_free(d);
  fb_log_set_handler(count_warning, NULL);
  n_warnings = 0;
  d = parse("GRID,1\nPARAM,WTMASS,0.00259\nPARAM,COUPMASS,1\nPARAM,AUTOSPC,NO\n"
            "PARAM,K6ROT,0.\nPARAM,GRDPNT,1\nPARAM,PRTMAXIM,YES\nPARAM,POST,-1\n"
            "PARAM   PRTMAXIM     YES\nPARAM,OGEOM,NO\nPARAM,AUTOSKIP,YES\nPARAM,NOCOMPS,-1\n"
            "PARAM,MAXRATIO,1.e7\nPARAM,BAILOUT,-1\nPARAM,SNORM,20.\n");
  fb_log_set_handler(NULL, NULL);
  assert_true(d->wtmass == 0.00259 && d->k6rot == 0.0);
  assert_int_equal(d->coupmass, 1);
  assert_int_equal(d->autospc, 0);
  assert_int_equal(d->grdpnt, 1);
  assert_string_equal(d->ignored_params, "PRTMAXIM, POST, OGEOM, AUTOSKIP, NOCOMPS, MAXRATIO, "
                                         "BAILOUT");
  assert_int_equal(n_warnings, 1);
  assert_non_null(strstr(last_warning, "c.bdf: PARAMs that only steer NASTRAN's output, ignored: "
                                       "PRTMAXIM, POST, OGEOM"));
  fb_bdf_free(d);
  parse_fails("PARAM,WTMASS,-1.\n",
              "c.bdf:1:14: PARAM field 3 (V1): expected a factor > 0, found '-1.'");
  parse_fails("PARAM,WTMASS\n", "c.bdf:1:14: PARAM field 3 (V1): expected a real number, found "
                                "'blank'");
  parse_fails("PARAM,COUPMASS,X\n",
              "c.bdf:1:16: PARAM field 3 (V1): expected an integer, found 'X'");
  parse_fails("PARAM,AUTOSPC\n", "PARAM field 3 (V1): expected YES or NO, found 'blank'");
  parse_fails("PARAM,AUTOSPC,MAYBE\n", "c.bdf:1:15: PARAM field 3 (V1): expected YES or NO");
  parse_fails("PARAM,K6ROT,-5.\n", "c.bdf:1:13: PARAM field 3 (V1): expected a factor >= 0");
  parse_fails("PARAM,GRDPNT,-2\n", "c.bdf:1:14: PARAM field 3 (V1): expected a grid id, 0 or -1");
  parse_fails("GRID,1\nPARAM,GRDPNT,7\n",
              "c.bdf:2:14: PARAM GRDPNT field 3 (V1): expected a defined GRID (or 0, -1), found 7");
  parse_fails("PARAM,WTMASS,1.,2.\n", "c.bdf:1:17: PARAM field 4 (unused): expected blank");
  parse_fails("PARAM,LGDISP,1\n", "c.bdf:1:7: PARAM field 2 (N): expected a PARAM that changes K "
                                  "or M (WTMASS, COUPMASS, AUTOSPC, K6ROT, GRDPNT) or one that "
                                  "only steers output (POST, PRTMAXIM, ...), found 'LGDISP'");
  parse_fails("GRID,1\nPCOMP,1,1,0.01\n", "c.bdf:2:1: unsupported bulk data card 'PCOMP'");
}

/* CONM1: the lower triangle by rows over three lines, symmetric; CID other than 0, a mass
 * matrix with a negative eigenvalue, an undefined grid and a 25th field refused. */
static void test_conm1(void **state) {
  (void)state;
  fbBdfDeck *d = parse("GRID,1\nCONM1,7,1,,2.,0.1,3.,,,+\n+,4.,,,,5.,,,0.2\n+,,6.,,,,,,7.\n");
  assert_int_equal(d->nconm1, 1);
  const fbBdfConm1 *m = &d->conm1s[0];
  assert_int_equal(m->id, 7);
  assert_true(m->m[0][0] == 2.0 && m->m[1][1] == 3.0 && m->m[2][2] == 4.0);
  assert_true(m->m[3][3] == 5.0 && m->m[4][4] == 6.0 && m->m[5][5] == 7.0);
  assert_true(m->m[1][0] == 0.1 && m->m[0][1] == 0.1);
  assert_true(m->m[4][2] == 0.2 && m->m[2][4] == 0.2); /* M53 */
  fb_bdf_free(d);
  parse_fails("GRID,1\nCONM1,7,1,2,1.\n",
              "c.bdf:2:11: CONM1 field 4 (CID): expected 0 or blank (others unsupported)");
  parse_fails("GRID,1\nCONM1,7,1,,1.,2.,1.\n",
              "c.bdf:2:1: CONM1 fields M11..M66: expected a positive semi-definite mass matrix");
  parse_fails("GRID,1\nCONM1,7,1,,-1.\n", "CONM1 fields M11..M66: expected a positive semi");
  parse_fails("CONM1,7,3,,1.\n",
              "c.bdf:1:9: CONM1 7 field 3 (G): expected a defined GRID, found 3");
  parse_fails("GRID,1\nCONM1,7,1,,1.\n+,x\n", "c.bdf:3:3: CONM1 field 2 (M33): expected a real");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grid),
      cmocka_unit_test(test_bar_beam),
      cmocka_unit_test(test_mat1_blanks_continuation),
      cmocka_unit_test(test_mat1),
      cmocka_unit_test(test_conm2),
      cmocka_unit_test(test_springs_and_eigrl),
      cmocka_unit_test(test_params),
      cmocka_unit_test(test_conm1),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
