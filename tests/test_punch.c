/* Tests of flexbody/bdf/punch.c: a punch file written from our own modes imports back to the same
 * frequencies and shapes; shapes scaled arbitrarily are mass-normalised again with the FE
 * model; bad and truncated punch files fail with the line. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"

static const char frame[] =
    "PARAM,COUPMASS,1\nMAT1,1,2.1E11,,0.3,7850.\nPBAR,1,1,2.0E-3,8.0E-7,2.0E-6,1.5E-6\n"
    "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.5\n"
    "CBAR,1,1,1,2,0.,0.,1.\nCBAR,2,1,2,3,0.,0.,1.\nCBAR,3,1,3,4,0.,0.,1.\nCBAR,4,1,4,1,0.,0.,1.\n";

static void setup(fbFeModel **fe, fbModal **m) {
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_read_string(frame, "frame.bdf", NULL, &d, &err), FB_OK);
  assert_int_equal(fb_fe_build(d, NULL, fe, &err), FB_OK);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 10;
  assert_int_equal(fb_modes_solve(*fe, &o, m, &err), FB_OK);
  fb_bdf_free(d);
}

static void test_round_trip(void **state) {
  (void)state;
  fbFeModel *fe;
  fbModal *m, *r = NULL;
  setup(&fe, &m);
  char path[1024];
  snprintf(path, sizeof path, "%s/test_punch_a.pch", FR_BINARY_DIR);
  fbError err;
  assert_int_equal(fb_punch_write(path, m, &err), FB_OK);
  assert_int_equal(fb_punch_load(path, 0.5, &r, &err), FB_OK);
  assert_int_equal(r->nrigid, 6);
  assert_int_equal(r->nmode, 10);
  assert_int_equal(r->nnode, 4);
  assert_string_equal(r->method, "punch");
  double emax = 0, fmaxd = 0;
  for (size_t j = 6; j < 16; j++) {
    fmaxd = fmax(fmaxd, fabs(r->freq_hz[j] / m->freq_hz[j] - 1));
    assert_true(r->zeta[j] == m->zeta[j]);
  }
  assert_true(fmaxd < 1e-9);
  for (size_t j = 6; j < 16; j++)
    for (size_t k = 0; k < 4; k++)
      for (int c = 0; c < 6; c++)
        emax = fmax(emax, fabs(fb_modal_phi(r, j, k, c) - fb_modal_phi(m, j, k, c)));
  assert_true(emax < 1e-10);
  print_message("punch round trip, 10 elastic modes: worst frequency difference %.1e, worst shape "
                "difference %.1e\n",
                fmaxd, emax);
  /* scale the punched shapes by 3 (as a MAX-normalised punch would be off): attaching the model
   * restores unit modal mass, coordinates and mass properties */
  for (size_t q = 0; q < 16 * 4 * 6; q++)
    r->phi[q] *= 3.0;
  assert_int_equal(fb_modal_attach_model(r, fe, 1, &err), FB_OK);
  for (size_t j = 6; j < 16; j++)
    for (size_t k = 0; k < 4; k++)
      for (int c = 0; c < 6; c++)
        assert_true(fabs(fb_modal_phi(r, j, k, c) - fb_modal_phi(m, j, k, c)) < 1e-9);
  assert_true(r->xyz[3 * 3 + 2] == 0.5);
  assert_true(r->mass.mass == fe->mass.mass);
  /* with every grid punched the orthogonality residuals are those of solved modes */
  assert_true(r->ortho_mass < 1e-9 && r->ortho_stiff < 1e-9 && r->rigid_coupling < 1e-9);
  fb_modal_free(m);
  fb_modal_free(r);
  fb_fe_free(fe);
}

static void write_text(const char *path, const char *text) {
  FILE *fp = fopen(path, "w");
  assert_non_null(fp);
  fputs(text, fp);
  fclose(fp);
}

static void expect_error(const char *path, const char *text, const char *needle) {
  write_text(path, text);
  fbModal *m = NULL;
  fbError err;
  assert_int_equal(fb_punch_load(path, 0.5, &m, &err), FB_ERR_INPUT);
  assert_null(m);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
}

static void test_bad_punch(void **state) {
  (void)state;
  char path[1024];
  snprintf(path, sizeof path, "%s/test_punch_bad.pch", FR_BINARY_DIR);
  const char *head = "$TITLE   = x\n$EIGENVALUE =  1.0000000E+04  MODE =     1\n";
  char t[2048];
  snprintf(t, sizeof t, "%s         1       G      1.0E+00      0.0E+00      0.0E+00\n", head);
  expect_error(path, t, ":4:1: grid 1: expected a -CONT- line, found the end of the file");
  snprintf(t, sizeof t, "%s         1       G      1.0E+00      zz      0.0E+00\n", head);
  expect_error(path, t, ":3:38: grid 1: expected a real number (T2), found 'zz'");
  snprintf(t, sizeof t,
           "%s         1       G      1.0E+00      0.0E+00      0.0E+00\n"
           "-CONT-                 0.0E+00      0.0E+00      0.0E+00\n"
           "         2       G      1.0E+00      0.0E+00      0.0E+00\n"
           "-CONT-                 0.0E+00      0.0E+00      0.0E+00\n"
           "$EIGENVALUE =  2.0000000E+04  MODE =     2\n"
           "         1       G      1.0E+00      0.0E+00      0.0E+00\n"
           "-CONT-                 0.0E+00      0.0E+00      0.0E+00\n",
           head);
  expect_error(path, t,
               ":10:1: mode 2: expected 2 grids as in mode 1, found the end of the file after 1");
  snprintf(t, sizeof t, "%s         1       G      1.0E+00      0.0E+00      1.0x+00\n", head);
  expect_error(path, t, ":3:51: grid 1: expected a real number (T3), found '1.0x+00'");
  snprintf(t, sizeof t, "%s         1       G      1.0E+00      0.0E+00\n", head);
  expect_error(path, t, ":3:45: grid 1: expected a real number (T3), found the end of the line");
  snprintf(t, sizeof t, "%s         1       S      1.0E+00      0.0E+00      0.0E+00\n", head);
  expect_error(path, t, ":3:18: grid 1: expected 'G' (a grid point), found 'S'");
  snprintf(t, sizeof t,
           "%s         1       G      1.0E+00      0.0E+00      0.0E+00\n"
           "-CONT-                 0.0E+00      0.0E+00      0.0E+00       4 x\n",
           head);
  expect_error(path, t, ":4:66: grid 1: expected the end of the line or a sequence number");
  char longl[700];
  memset(longl, ' ', sizeof longl);
  memcpy(longl + 600, "0.0\n", 5);
  snprintf(t, sizeof t, "%s%s", head, longl);
  expect_error(path, t, ":3:1: punch: expected a line of at most 510 characters");
  expect_error(path, "$TITLE = nothing\n",
               ":2:1: punch: expected a $EIGENVALUE line, found the end of the file");
  snprintf(t, sizeof t, "$EIGENVALUE =  1.0E+04  MODE =     3\n");
  expect_error(path, t, ":1:1: mode 1: expected '$EIGENVALUE = value MODE = next mode number'");
  /* a negative eigenvalue beyond a rigid mode's round-off (0.5 Hz: 9.87 rad^2/s^2), an
   * elastic mode out of order, a shape value no mode has */
  const char *g1 = "         1       G      1.0E+00      0.0E+00      0.0E+00\n"
                   "-CONT-                 0.0E+00      0.0E+00      0.0E+00\n";
  snprintf(t, sizeof t, "$EIGENVALUE = -3.5000000E+04  MODE =     1\n%s", g1);
  expect_error(path, t,
               ":1:15: mode 1: expected an eigenvalue >= -9.87 (a rigid-body mode's round-off: "
               "|f| below 0.5 Hz), found '-3.5000000E+04'");
  snprintf(t, sizeof t, "$EIGENVALUE = -9.0E+00  MODE =     1\n%s", g1);
  write_text(path, t);
  fbModal *m = NULL;
  fbError err;
  assert_int_equal(fb_punch_load(path, 0.5, &m, &err), FB_OK); /* round-off: a rigid mode */
  assert_int_equal(m->nrigid, 1);
  fb_modal_free(m);
  snprintf(t, sizeof t, "$EIGENVALUE = 2.0E+04 MODE = 1\n%s$EIGENVALUE = 1.0E+00 MODE = 2\n%s", g1,
           g1);
  expect_error(path, t,
               ":4:15: mode 2: expected eigenvalues in ascending order (mode 1: "
               "2.0000000000E+04), found '1.0E+00'");
  snprintf(t, sizeof t,
           "%s         1       G      1.0E+00      9.99E+99      0.0E+00\n"
           "-CONT-                 0.0E+00      0.0E+00      0.0E+00\n",
           head);
  expect_error(path, t,
               ":3:38: grid 1: expected a shape value (T2) within +-1e+12, found '9.99E+99'");
  /* a file over the read limit is refused before it is read (a sparse file: no disk used) */
  write_text(path, "");
  assert_int_equal(truncate(path, (off_t)FB_READ_MAX_MODAL + (1 << 20)), 0);
  assert_int_equal(fb_punch_load(path, 0.5, &m, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "test_punch_bad.pch: expected a punch file of at most 512 MiB, "
                                  "found 513.0 MiB"));
  remove(path);
}

/* Shape values with 3-digit exponents: a negative one fills its 18 columns at 10 decimals
 * and was written joined to the field before it ("G-1.0408555558E-115"), so the punch did not
 * read back; both signs, tiny values and values up to the reader's 1e12 bound round-trip to 1e-9.
 */
static void test_wide_exponents(void **state) {
  (void)state;
  fbFeModel *fe;
  fbModal *m, *r = NULL;
  setup(&fe, &m);
  const double v[6] = {-1.0408555558e-115, 2.5e-200, -2.5e+11, 9.99e+11, -3e-308, 0.0};
  for (int c = 0; c < 6; c++)
    m->phi[(6 * m->nnode + 1) * 6 + (size_t)c] = v[c];
  char path[1024];
  snprintf(path, sizeof path, "%s/test_punch_wide.pch", FR_BINARY_DIR);
  fbError err;
  assert_int_equal(fb_punch_write(path, m, &err), FB_OK);
  if (fb_punch_load(path, 0.5, &r, &err) != FB_OK) fail_msg("%s", err.msg);
  for (int c = 0; c < 6; c++) {
    double got = fb_modal_phi(r, 6, 1, c);
    assert_true(fabs(got - v[c]) <= 1e-9 * fabs(v[c]));
  }
  remove(path);
  fb_modal_free(r);
  fb_modal_free(m);
  fb_fe_free(fe);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_bad_punch),
      cmocka_unit_test(test_wide_exponents),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
