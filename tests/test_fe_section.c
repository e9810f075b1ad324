/* Tests of flexbody/fe/fe_section.c and the section scaling of fe_assemble.c: a thin tube's
 * wall doubled against the exact annulus and against the thin-walled (linear) rule that PBAR
 * properties follow, a BOX's walls against its formula, PBAR scaled as E scaled (stiffness,
 * not mass), a group's PBARL walls scaled against the deck edited by hand, and the errors. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"

static fbBdfDeck *deck(const char *text) {
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(text, "t.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  return d;
}

static void rel_close(double got, double want, double tol, const char *what) {
  double r = fabs(got - want) / fabs(want);
  if (r > tol) print_message("%s: got %.12g want %.12g (rel %.2e)\n", what, got, want, r);
  assert_true(r <= tol);
}

#define TUBE_DECK                                                                                  \
  "MAT1,1,2.1e11,,0.3,7850.\n"                                                                     \
  "PBARL,1,1,,TUBE\n,0.05,0.049\n"                                                                 \
  "PBAR,2,1,%.9e,%.9e,%.9e,%.9e\n"

/* A tube ro = 50 mm, t = 1 mm, wall times 2: the PBARL rule gives the exact annulus
 * ri = ro - 2 t; the PBAR rule (the same tube's A, I, J times 2) the thin-walled limit, within
 * O(t / ro) of it. */
static void test_thin_tube(void **state) {
  (void)state;
  const double ro = 0.05, t = 0.001, ri = ro - t, f = 2.0, ri2 = ro - f * t;
  double A = FB_PI * (ro * ro - ri * ri), I = FB_PI * (pow(ro, 4) - pow(ri, 4)) / 4.0;
  char text[512];
  snprintf(text, sizeof text, TUBE_DECK, A, I, I, 2 * I);
  fbBdfDeck *d = deck(text);
  fbBeamSection tube, bar;
  fbError err;
  assert_int_equal(fb_fe_section_scaled(&d->props[0], f, &tube, &err), FB_OK);
  assert_int_equal(fb_fe_section_scaled(&d->props[1], f, &bar, &err), FB_OK);
  double A2 = FB_PI * (ro * ro - ri2 * ri2), I2 = FB_PI * (pow(ro, 4) - pow(ri2, 4)) / 4.0;
  rel_close(tube.A, A2, 1e-12, "PBARL TUBE A");
  rel_close(tube.I1, I2, 1e-12, "PBARL TUBE I1");
  rel_close(tube.J, 2 * I2, 1e-12, "PBARL TUBE J");
  rel_close(bar.A, f * A, 1e-9, "PBAR A");
  rel_close(bar.I1, f * I, 1e-9, "PBAR I1");
  rel_close(bar.I2, f * I, 1e-9, "PBAR I2");
  rel_close(bar.J, f * 2 * I, 1e-9, "PBAR J");
  assert_true(bar.A == f * d->props[1].A && bar.J == f * d->props[1].J);
  /* thin-walled rule against the annulus: A off by t / (2 ro), I by 3 t / (2 ro) to first order */
  rel_close(bar.A, tube.A, t / ro, "PBAR A against the exact tube");
  rel_close(bar.I1, tube.I1, 2.0 * t / ro, "PBAR I against the exact tube");
  assert_true(fabs(bar.A / tube.A - 1) > 1e-4); /* the two rules are not the same formula */
  fb_bdf_free(d);
}

/* BOX 80 x 60, walls 2 and 1.5 mm, times 1.5: A = b h - (b - 2 t2)(h - 2 t1). */
static void test_box_walls(void **state) {
  (void)state;
  fbBdfDeck *d = deck("MAT1,1,2.1e11,,0.3,7850.\nPBARL,1,1,,BOX\n,0.08,0.06,0.002,0.0015\n");
  fbBeamSection s;
  fbError err;
  const double b = 0.08, h = 0.06, t1 = 0.003, t2 = 0.00225;
  assert_int_equal(fb_fe_section_scaled(&d->props[0], 1.5, &s, &err), FB_OK);
  rel_close(s.A, b * h - (b - 2 * t2) * (h - 2 * t1), 1e-12, "BOX A");
  rel_close(s.I1, (b * h * h * h - (b - 2 * t2) * pow(h - 2 * t1, 3)) / 12.0, 1e-12, "BOX I1");
  rel_close(s.I2, (h * b * b * b - (h - 2 * t1) * pow(b - 2 * t2, 3)) / 12.0, 1e-12, "BOX I2");
  /* walls that meet in the middle, a factor that is not > 0 */
  assert_int_equal(fb_fe_section_scaled(&d->props[0], 20.0, &s, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.bdf:2: PBARL 1: walls times 20: BOX walls thicker"));
  assert_int_equal(fb_fe_section_scaled(&d->props[0], 0.0, &s, &err), FB_ERR_INPUT);
  assert_int_equal(fb_fe_section_scaled(&d->props[0], INFINITY, &s, &err), FB_ERR_INPUT);
  fb_bdf_free(d);
}

#define FRAME(P2)                                                                                  \
  "MAT1,1,2.1e11,,0.3,7850.\n" P2 "PBARL,1,1,,BOX\n,0.08,0.06,0.002,0.002\n"                       \
  "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.5\n"                      \
  "CBAR,1,1,1,2,0.,0.,1.\n$GROUP TOWER\nCBAR,2,2,2,3,0.,0.,1.\n$END GROUP\n"                       \
  "CBAR,3,1,3,4,0.,0.,1.\n"

static fbFeModel *build(const char *text, const fbFeOptions *o) {
  fbBdfDeck *d = deck(text);
  fbFeModel *fe = NULL;
  fbError err;
  fbStatus st = fb_fe_build(d, o, &fe, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  fb_bdf_free(d);
  return fe;
}

static double max_rel_diff(const double *a, const double *b, size_t n) {
  double dmax = 0, amax = 0;
  for (size_t i = 0; i < n; i++)
    dmax = fmax(dmax, fabs(a[i] - b[i])), amax = fmax(amax, fabs(a[i]));
  return dmax / amax;
}

/* A group's PBARL walls times 1.6 through the options equal the deck with those DIMs edited
 * by hand (K and M), and differ from the original. */
static void test_group_against_edited_deck(void **state) {
  (void)state;
  const char *names[] = {"TOWER"};
  const double f[] = {1.6};
  fbFeOptions o = fb_fe_options_default();
  o.nsection = 1, o.section_group = names, o.section_t = f;
  fbFeModel *scaled = build(FRAME("PBARL,2,1,,BOX\n,0.05,0.05,0.004,0.004\n"), &o);
  fbFeModel *edited = build(FRAME("PBARL,2,1,,BOX\n,0.05,0.05,0.0064,0.0064\n"), NULL);
  fbFeModel *orig = build(FRAME("PBARL,2,1,,BOX\n,0.05,0.05,0.004,0.004\n"), NULL);
  size_t nn = scaled->n * scaled->n;
  assert_true(max_rel_diff(scaled->K, edited->K, nn) < 1e-14);
  assert_true(max_rel_diff(scaled->M, edited->M, nn) < 1e-14);
  assert_true(max_rel_diff(scaled->K, orig->K, nn) > 1e-3);
  assert_true(scaled->mass.mass > orig->mass.mass); /* thicker walls weigh more */
  fb_fe_free(scaled), fb_fe_free(edited), fb_fe_free(orig);
}

/* PBAR section times 3 stiffens as E times 3 (every property linear in t), and adds mass. */
static void test_pbar_as_E(void **state) {
  (void)state;
  const char *names[] = {"TOWER"};
  const double f[] = {3.0};
  fbFeOptions os = fb_fe_options_default(), oe = fb_fe_options_default();
  os.nsection = 1, os.section_group = names, os.section_t = f;
  oe.nscale = 1, oe.scale_group = names, oe.scale_E = f;
  const char *text = FRAME("PBAR,2,1,4.e-4,2.e-7,3.e-7,1.e-7\n");
  fbFeModel *sec = build(text, &os), *e = build(text, &oe), *orig = build(text, NULL);
  size_t nn = sec->n * sec->n;
  assert_true(max_rel_diff(sec->K, e->K, nn) < 1e-14);
  assert_true(max_rel_diff(e->M, orig->M, nn) == 0.0);
  rel_close(sec->mass.mass - orig->mass.mass, 2.0 * 7850.0 * 4.e-4 * 1.0, 1e-12, "added mass");
  fb_fe_free(sec), fb_fe_free(e), fb_fe_free(orig);
}

static void test_errors(void **state) {
  (void)state;
  const char *names[] = {"NOPE"}, *tower[] = {"TOWER"};
  const double f[] = {2.0}, big[] = {10.0};
  fbBdfDeck *d = deck(FRAME("PBARL,2,1,,BOX\n,0.05,0.05,0.004,0.004\n"));
  fbFeOptions o = fb_fe_options_default();
  o.nsection = 1, o.section_group = names, o.section_t = f;
  fbFeModel *fe = NULL;
  fbError err;
  assert_int_equal(fb_fe_build(d, &o, &fe, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "section scaling: no $GROUP named 'NOPE'"));
  o.section_group = tower, o.section_t = big;
  assert_int_equal(fb_fe_build(d, &o, &fe, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "CBAR 2: t.bdf:"));
  assert_non_null(strstr(err.msg, "BOX walls thicker than the box"));
  assert_null(fe);
  fb_bdf_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_thin_tube),
      cmocka_unit_test(test_box_walls),
      cmocka_unit_test(test_group_against_edited_deck),
      cmocka_unit_test(test_pbar_as_E),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
