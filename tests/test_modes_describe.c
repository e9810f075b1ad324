/* Tests of flexbody/modes/modes_describe*.c: a free-free box-section tube of shells, its first
 * vertical and lateral bending and torsion modes named so and at the beam's analytic
 * frequencies; the same tube with a thin roof panel, whose panel mode is named local on the
 * roof; the node masses sum to the deck's mass; the descriptions kept through a cut to a few
 * nodes, and none made from those few; mirror nodes found by the sort; a body of
 * 28,507 nodes (the size of the 1.7e5-DOF shell deck) described in a fraction of a second. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"
#include "modes_describe_internal.h"

/* The tube: width W (y), height H (z), length L (x), wall T, NX elements along x, 2 along
 * each side of the section but 4 on the roof. */
#define TW 0.4
#define TH 0.3
#define TL 6.0
#define TT 0.02
#define TNX 24
#define TE 2.1e11
#define TG 8.0769e10
#define TRHO 7850.0
#define TRING 10 /* nodes per station: 2 elements on the floor and sides, 4 on the roof */

static void ring_point(int i, double *y, double *z) {
  static const double py[TRING] = {-0.5, 0.0, 0.5, 0.5, 0.5, 0.25, 0.0, -0.25, -0.5, -0.5};
  static const double pz[TRING] = {0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0, 0.5};
  *y = py[i] * TW, *z = pz[i] * TH;
}

/* The deck: PSHELL 1 the walls, PSHELL 2 (thickness thin) the roof's middle third; thin 0:
 * the roof as the walls. */
static char *tube_deck(double thin) {
  size_t cap = 1 << 17, k = 0;
  char *s = malloc(cap);
  assert_non_null(s);
  k += (size_t)snprintf(s + k, cap - k, "BEGIN BULK\nMAT1,1,%g,%g,0.3,%g\n", TE, TG, TRHO);
  k += (size_t)snprintf(s + k, cap - k, "PSHELL,1,1,%g,1,,1\nPSHELL,2,1,%g,1,,1\n", TT,
                        thin > 0 ? thin : TT);
  for (int a = 0; a <= TNX; a++)
    for (int i = 0; i < TRING; i++) {
      double y, z;
      ring_point(i, &y, &z);
      k += (size_t)snprintf(s + k, cap - k, "GRID,%d,,%.6f,%.6f,%.6f\n", 100 * a + i + 1,
                            -TL * a / TNX, y, z);
    }
  for (int a = 0; a < TNX; a++)
    for (int i = 0; i < TRING; i++) {
      int j = (i + 1) % TRING, roof = i >= 4 && i < 8 && a >= TNX / 3 && a < 2 * TNX / 3;
      k += (size_t)snprintf(s + k, cap - k, "CQUAD4,%d,%d,%d,%d,%d,%d\n", 100 * a + i + 1,
                            roof ? 2 : 1, 100 * a + i + 1, 100 * a + j + 1, 100 * (a + 1) + j + 1,
                            100 * (a + 1) + i + 1);
    }
  snprintf(s + k, cap - k, "ENDDATA\n");
  return s;
}

static void tube_modes(double thin, size_t nmodes, fbFeModel **fe, fbModal **m) {
  fbError err;
  fb_error_clear(&err);
  char *text = tube_deck(thin);
  fbBdfDeck *d = NULL;
  assert_int_equal(fb_bdf_read_string(text, "tube.bdf", NULL, &d, &err), FB_OK);
  free(text);
  fbFeOptions fo = fb_fe_options_default();
  assert_int_equal(fb_fe_build(d, &fo, fe, &err), FB_OK);
  fb_bdf_free(d);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = nmodes;
  assert_int_equal(fb_modes_solve(*fe, &o, m, &err), FB_OK);
  assert_int_equal((*m)->nrigid, 6);
  assert_int_equal(fb_modal_describe_keep_fe(*m, *fe, &err), FB_OK);
}

/* The first mode whose description is exactly `name`, its frequency. */
static double first_named(const fbModal *m, const char *name) {
  for (size_t j = m->nrigid; j < m->nrigid + m->nmode; j++)
    if (strcmp(m->desc[j], name) == 0) return m->freq_hz[j];
  return -1;
}

/* Free-free Euler-Bernoulli beam's first bending (beta L = 4.7300) and the thin-walled closed
 * section's first torsion (Bredt's J = 4 A^2 t / perimeter, f = sqrt(G J / (rho Ip)) / 2L). */
static void test_tube_global(void **state) {
  (void)state;
  fbFeModel *fe;
  fbModal *m;
  tube_modes(0, 8, &fe, &m);
  double A = 2 * (TW + TH) * TT, Iy = TW * TT * TH * TH / 2 + TT * pow(TH, 3) / 6;
  double Iz = TH * TT * TW * TW / 2 + TT * pow(TW, 3) / 6,
         J = 4 * pow(TW * TH, 2) * TT / (2 * (TW + TH));
  double c = pow(4.7300, 2) / (2 * FB_PI * TL * TL);
  double f_vert = c * sqrt(TE * Iy / (TRHO * A)), f_lat = c * sqrt(TE * Iz / (TRHO * A));
  double f_tors = sqrt(TG * J / (TRHO * (Iy + Iz))) / (2 * TL);
  for (size_t j = 0; j < m->nrigid + m->nmode; j++)
    print_message("mode %2zu %8.2f Hz  %s\n", j + 1, m->freq_hz[j], m->desc[j]);
  double fv = first_named(m, "vertical bending"), fl = first_named(m, "lateral bending");
  double ft = first_named(m, "torsion");
  print_message("first vertical bending %.2f Hz (beam %.2f), lateral %.2f (%.2f), torsion %.2f "
                "(%.2f)\n",
                fv, f_vert, fl, f_lat, ft, f_tors);
  assert_true(fabs(fv / f_vert - 1) < 0.05);
  assert_true(fabs(fl / f_lat - 1) < 0.05);
  assert_true(fabs(ft / f_tors - 1) < 0.12);
  assert_string_equal(m->desc[6], "vertical bending"); /* the lowest elastic mode */
  fbModeShape s;
  fbError err;
  fb_error_clear(&err);
  assert_int_equal(fb_modal_mode_shape(m, NULL, NULL, 6, &s, &err), FB_OK);
  assert_true(s.global > 0.9 && s.part[1] > 0.9 && s.anti < 0.01 && s.paired > 0.99);
  /* a cut to 8 nodes keeps the descriptions; without them, 8 nodes are too few to tell */
  int ids[8] = {1, 3, 5, 7, 1201, 1203, 2401, 2405};
  fbModal *cut = NULL;
  assert_int_equal(fb_modal_subset(m, ids, 8, &cut, &err), FB_OK);
  char d[FB_MODAL_DESC_MAX];
  fb_modal_describe(cut, 6, d, sizeof d);
  assert_string_equal(d, "vertical bending");
  cut->desc[6][0] = '\0';
  fb_modal_describe(cut, 6, d, sizeof d);
  assert_string_equal(d, "elastic");
  fb_modal_free(cut);
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* A 1 mm roof panel in the middle third of the tube: its panel modes come first, local on the
 * roof; the tube's bending follows, still named. The node masses sum to the deck's mass. */
static void test_tube_local_panel(void **state) {
  (void)state;
  fbFeModel *fe;
  fbModal *m;
  tube_modes(0.001, 6, &fe, &m);
  for (size_t j = 0; j < m->nrigid + m->nmode; j++)
    print_message("mode %2zu %8.2f Hz  %s\n", j + 1, m->freq_hz[j], m->desc[j]);
  assert_string_equal(m->desc[6], "local: roof");
  double fv = first_named(m, "vertical bending");
  assert_true(fv > m->freq_hz[6]);
  fbError err;
  fb_error_clear(&err);
  double *mass = malloc(m->nnode * sizeof *mass), *rot = malloc(m->nnode * sizeof *rot), sum = 0;
  assert_int_equal(fb_modal_node_masses(m, fe, mass, rot, &err), FB_OK);
  for (size_t k = 0; k < m->nnode; k++)
    sum += mass[k];
  assert_true(fabs(sum / fe->mass.mass - 1) < 1e-9);
  fbModeShape s;
  assert_int_equal(fb_modal_mode_shape(m, mass, rot, 6, &s, &err), FB_OK);
  print_message("panel mode: global share %.3f, roof %.3f of the energy\n", s.global,
                s.region_share);
  assert_true(s.global < 0.2 && s.region == FB_REGION_ROOF && s.region_share > 0.9);
  free(mass), free(rot);
  fb_modal_free(m);
  fb_fe_free(fe);
}

/* A synthetic body of 28,507 nodes (a grid of rings along x) and 50 modes: the first a pure
 * torsion, the second a vertical bending, the third a local bump on the left side at the rear;
 * every node but those on y = 0 paired with its mirror; described in well under a second. */
#define SN_RING 101
#define SN_X 283
static void test_speed_and_mirror(void **state) {
  (void)state;
  fbError err;
  fb_error_clear(&err);
  size_t n = SN_RING * SN_X + 24, nm = 50;
  fbModal *m = fb_modal_alloc(6, nm, n, &err);
  assert_non_null(m);
  for (size_t k = 0; k < n; k++) {
    size_t a = k / SN_RING, i = k % SN_RING;
    double phi = 2 * FB_PI * (double)i / SN_RING, *p = &m->xyz[3 * k];
    p[0] = a < SN_X ? -4.6 * (double)a / (SN_X - 1) : -1.0 - 0.01 * (double)(k - SN_X * SN_RING);
    p[1] = a < SN_X ? 0.75 * sin(phi) : 0.6, p[2] = a < SN_X ? 0.8 + 0.6 * cos(phi) : 1.3;
    m->node_id[k] = (int)k + 1;
  }
  for (size_t j = 6; j < 6 + nm; j++) {
    m->freq_hz[j] = 20.0 + (double)j;
    for (size_t k = 0; k < n; k++) {
      const double *p = &m->xyz[3 * k];
      double s = sin(FB_PI * p[0] / 4.6), *u = &m->phi[(j * n + k) * 6];
      if (j == 6) /* torsion: rotation s about x through (y, z) = (0, 0.8) */
        u[1] = -s * (p[2] - 0.8), u[2] = s * p[1], u[3] = s;
      else if (j == 7) /* vertical bending */
        u[2] = cos(2 * FB_PI * p[0] / 4.6);
      else if (j == 8 || j > 8) /* local: the left side's rear quarter bulges out */
        u[1] = p[1] > 0.5 && p[0] < -3.8 && p[2] > 0.6 && p[2] < 1.0 ? 1.0 : 0.0;
    }
  }
  fbDescGeom g;
  assert_int_equal(fb_desc_geom_make(m, NULL, NULL, &g), 0);
  size_t paired = 0;
  for (size_t k = 0; k < SN_X * SN_RING; k++) {
    long r = g.mirror[k];
    if (r < 0) continue;
    paired++;
    assert_true(fabs(m->xyz[3 * r] - m->xyz[3 * k]) < 1e-9 &&
                fabs(m->xyz[3 * r + 1] + m->xyz[3 * k + 1]) < 1e-9 && g.mirror[r] == (long)k);
  }
  assert_int_equal(paired, SN_X * (SN_RING - 1)); /* the ring's node on y = 0 has none */
  assert_int_equal(g.mirror[n - 1], -1);          /* the odd nodes off the rings neither */
  fb_desc_geom_free(&g);
  clock_t t0 = clock();
  fb_modal_describe_keep(m);
  double sec = (double)(clock() - t0) / CLOCKS_PER_SEC;
  print_message("%zu nodes, %zu modes described in %.3f s: %s / %s / %s\n", n, nm, sec, m->desc[6],
                m->desc[7], m->desc[8]);
  assert_string_equal(m->desc[6], "torsion");
  assert_string_equal(m->desc[7], "vertical bending");
  assert_string_equal(m->desc[8], "local: rear L");
  assert_string_equal(m->desc[0], "rigid body");
  assert_true(sec < 1.0);
  fb_modal_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tube_global),
      cmocka_unit_test(test_tube_local_panel),
      cmocka_unit_test(test_speed_and_mirror),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
