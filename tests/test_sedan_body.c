/* Tests of vehicles/sedan_body.bdf, the sedan's trimmed body: mass, centre of mass and inertia
 * of the sedan chassis within 1 %, the strut mounts at the corners' strut-top hard points, first
 * elastic modes (torsion, bending) between 25 and 45 Hz and at least seven below 80 Hz, the
 * named strut tower groups and the documented nodes. */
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
#include "flexbody/modes.h"
#include "flexride/vehicle.h"
#include "vehicle_internal.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan_body.bdf"

static void within(double got, double want, double rel, const char *what) {
  double r = fabs(got - want) / fabs(want);
  print_message("%-8s %10.4f (target %10.4f, %+.2f %%)\n", what, got, want, 100 * (got / want - 1));
  assert_true(r <= rel);
}

/* The antisymmetric motion of a mode about the x-z plane (node pairs y -> -y; nodes on the
 * plane count their v): vertical (w_l - w_r) and lateral (v_l + v_r) parts, and the symmetric
 * whole, as squared sums. A torsion mode moves the sides vertically against each other. */
static void antisymmetric_parts(const fbModal *m, size_t j, double *anti_w, double *anti_v,
                                double *anti, double *sym) {
  *anti_w = *anti_v = *anti = *sym = 0;
  for (size_t k = 0; k < m->nnode; k++) {
    const double *p = &m->xyz[3 * k];
    double t[3];
    for (int d = 0; d < 3; d++)
      t[d] = fb_modal_phi(m, j, k, d);
    if (fabs(p[1]) < 1e-4) {
      *anti_v += t[1] * t[1], *anti += t[1] * t[1], *sym += t[0] * t[0] + t[2] * t[2];
      continue;
    }
    if (p[1] < 0) continue;
    size_t r = 0;
    while (r < m->nnode &&
           !(fabs(m->xyz[3 * r] - p[0]) < 1e-4 && fabs(m->xyz[3 * r + 1] + p[1]) < 1e-4 &&
             fabs(m->xyz[3 * r + 2] - p[2]) < 1e-4))
      r++;
    if (r == m->nnode) continue;
    double s[3] = {t[0] + fb_modal_phi(m, j, r, 0), t[1] - fb_modal_phi(m, j, r, 1),
                   t[2] + fb_modal_phi(m, j, r, 2)};
    double a[3] = {t[0] - fb_modal_phi(m, j, r, 0), t[1] + fb_modal_phi(m, j, r, 1),
                   t[2] - fb_modal_phi(m, j, r, 2)};
    *anti_w += a[2] * a[2] / 2, *anti_v += a[1] * a[1] / 2;
    *anti += fb_dot3(a, a) / 2, *sym += fb_dot3(s, s) / 2;
  }
}

static void test_sedan(void **state) {
  (void)state;
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_load(SEDAN, &d, &err), FB_OK);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  /* the targets: the chassis of vehicles/sedan.yaml as the vehicle loader reads it */
  frVehicleModel *vm = NULL;
  frError verr;
  frStatus vst = fr_vehicle_model_load(FR_SOURCE_DIR "/vehicles/sedan.yaml", NULL, &vm, &verr);
  if (vst != FR_OK) print_message("%s\n", verr.msg);
  assert_int_equal(vst, FR_OK);
  const frBodyModel *c = &vm->chassis;
  const fbMassProps *p = &fe->mass;
  within(p->mass, c->mass, 0.01, "mass");
  within(p->cg[0], c->cg[0], 0.01, "cg x");
  within(p->cg[2], c->cg[2], 0.01, "cg z");
  print_message("%-8s %10.4f (target %10.4f, %+.4f m)\n", "cg y", p->cg[1], c->cg[1],
                p->cg[1] - c->cg[1]);
  assert_true(fabs(p->cg[1] - c->cg[1]) < 0.01); /* 1 % of the track */
  within(p->I_cg[0][0], c->inertia[0], 0.01, "Ixx");
  within(p->I_cg[1][1], c->inertia[1], 0.01, "Iyy");
  within(p->I_cg[2][2], c->inertia[2], 0.01, "Izz");
  /* the documented nodes; the strut mounts FL FR RL RR at the corners' strut-top hard points
   * (written with the hard points' digits, so to rounding) */
  static const int ids[8] = {9001, 9002, 9003, 9004, 9101, 9102, 9103, 9104};
  for (int k = 0; k < 8; k++)
    assert_true(fb_fe_grid_index(fe, ids[k]) >= 0);
  for (int k = 0; k < FR_CORNER_COUNT; k++) {
    const double *node = &fe->xyz[3 * fb_fe_grid_index(fe, ids[k])];
    double d[3];
    fb_sub3(node, vm->corner[k].hp[FR_HP_STRUT_TOP], d);
    print_message("mount %d: %.1e m from its strut-top hard point\n", ids[k], fb_norm3(d));
    assert_true(fb_norm3(d) < 1e-9);
  }
  fr_vehicle_model_free(vm);
  static const char *const groups[4] = {"STRUT_FL", "STRUT_FR", "STRUT_RL", "STRUT_RR"};
  for (int g = 0; g < 4; g++) {
    long gi = fb_bdf_group_index(d, groups[g]);
    assert_true(gi >= 0);
    int nb = 0;
    for (size_t e = 0; e < d->nbeam; e++)
      nb += d->beams[e].group == gi;
    assert_true(nb >= 3);
  }
  assert_true(d->nspring >= 3 && d->nrbe2 >= 1); /* engine on CELAS2 mounts through an RBE2 */
  /* modes */
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = 30;
  fbModal *m;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  assert_int_equal(m->nrigid, 6);
  assert_true(m->freq_hz[6 + m->nmode - 1] > 80); /* every mode below 80 Hz is counted */
  double f1 = m->freq_hz[6];
  int below80 = 0, torsion = 0, bending = 0, named_torsion = 0;
  assert_int_equal(fb_modal_describe_keep_fe(m, fe, &err), FB_OK); /* mass-weighted */
  for (size_t j = 6; j < 6 + m->nmode; j++) {
    char desc[64];
    fb_modal_describe(m, j, desc, sizeof desc);
    if (m->freq_hz[j] < 80) below80++;
    /* torsion: an antisymmetric mode whose sides move vertically against each other at
     * least half as much as they sway (the 37 Hz mode couples torsion with lateral bending,
     * 0.94; the lateral bending modes at 26.7 and 41.6 Hz are at 0.07 and 0.38) */
    double aw, av, anti, sym;
    antisymmetric_parts(m, j, &aw, &av, &anti, &sym);
    int twists = m->freq_hz[j] <= 45 && anti > sym && aw >= 0.5 * av;
    torsion += twists;
    named_torsion += twists && strstr(desc, "torsion") != NULL; /* and named so */
    if (m->freq_hz[j] <= 45 && strstr(desc, "vertical bending")) bending++;
    if (m->freq_hz[j] < 80)
      print_message("mode %2zu %7.2f Hz %-20s antisymmetric %3.0f %%, vertical/lateral %.2f\n",
                    j + 1, m->freq_hz[j], desc, 100 * anti / (anti + sym), aw / av);
  }
  assert_true(f1 >= 25.0 && f1 <= 45.0);
  assert_true(below80 >= 7);
  assert_true(torsion >= 1 && bending >= 1 && named_torsion == torsion);
  print_message("first elastic mode %.2f Hz; %d elastic modes below 80 Hz\n", f1, below80);
  fb_modal_free(m);
  fb_fe_free(fe);
  fb_bdf_free(d);
}

/* The bundled modal file was made from the bundled deck (its checksum) and holds its modes. */
static void test_bundled_modal_file(void **state) {
  (void)state;
  fbBdfDeck *d;
  fbError err;
  assert_int_equal(fb_bdf_load(SEDAN, &d, &err), FB_OK);
  fbModal *f;
  assert_int_equal(fb_modal_file_load(FR_SOURCE_DIR "/vehicles/sedan_body.fbm", &f, &err), FB_OK);
  if (f->checksum != d->checksum)
    print_message("vehicles/sedan_body.fbm is stale: regenerate it with flexride modes "
                  "vehicles/sedan_body.bdf --modes 20 --out DIR (DIR/body.fbm)\n");
  assert_true(f->checksum == d->checksum);
  fbFeModel *fe;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_OK);
  fbModesOptions o = fb_modes_options_default();
  o.nmodes = f->nmode;
  fbModal *m;
  assert_int_equal(fb_modes_solve(fe, &o, &m, &err), FB_OK);
  assert_int_equal(f->nrigid, 6);
  for (size_t j = 6; j < 6 + f->nmode; j++)
    assert_true(fabs(f->freq_hz[j] / m->freq_hz[j] - 1) < 1e-9);
  static const int ids[8] = {9001, 9002, 9003, 9004, 9101, 9102, 9103, 9104};
  for (int k = 0; k < 8; k++)
    assert_true(fb_modal_node_index(f, ids[k]) >= 0);
  fb_modal_free(m);
  fb_modal_free(f);
  fb_fe_free(fe);
  fb_bdf_free(d);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_sedan),
                                     cmocka_unit_test(test_bundled_modal_file)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
