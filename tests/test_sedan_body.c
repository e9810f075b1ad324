/* Tests of vehicles/sedan_body.bdf, the sedan's trimmed body: mass, centre of mass and inertia
 * of the sedan chassis within 1 %, first elastic modes (torsion, bending) between 25 and 45 Hz
 * and at least seven below 80 Hz, the named strut tower groups and the documented nodes. */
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
#include "flexbody/modes.h"
#include "flexride/vehicle.h"
#include "vehicle_internal.h"

#define SEDAN FR_SOURCE_DIR "/vehicles/sedan_body.bdf"

static void within(double got, double want, double rel, const char *what) {
  double r = fabs(got - want) / fabs(want);
  print_message("%-8s %10.4f (target %10.4f, %+.2f %%)\n", what, got, want, 100 * (got / want - 1));
  assert_true(r <= rel);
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
  fr_vehicle_model_free(vm);
  /* the documented nodes, where the vehicle expects them */
  static const int ids[8] = {9001, 9002, 9003, 9004, 9101, 9102, 9103, 9104};
  for (int k = 0; k < 8; k++)
    assert_true(fb_fe_grid_index(fe, ids[k]) >= 0);
  const double *fl = &fe->xyz[3 * fb_fe_grid_index(fe, 9001)];
  const double *rr = &fe->xyz[3 * fb_fe_grid_index(fe, 9004)];
  assert_true(fl[0] >= 0.0 && fl[0] <= 0.05 && fabs(fl[1] - 0.56) < 0.02);
  assert_true(fl[2] >= 0.80 && fl[2] <= 0.95);
  assert_true(fabs(rr[0] + 2.757) < 0.01 && fabs(rr[1] + 0.55) < 0.02 && fabs(rr[2] - 0.85) < 0.05);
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
  int below80 = 0, torsion = 0, bending = 0;
  for (size_t j = 6; j < 6 + m->nmode; j++) {
    char desc[64];
    fb_modal_describe(m, j, desc, sizeof desc);
    if (m->freq_hz[j] < 80) below80++;
    if (m->freq_hz[j] <= 45 && strstr(desc, "torsion")) torsion++;
    if (m->freq_hz[j] <= 45 && strstr(desc, "bending")) bending++;
    if (m->freq_hz[j] < 80) print_message("mode %2zu %7.2f Hz %s\n", j + 1, m->freq_hz[j], desc);
  }
  assert_true(f1 >= 25.0 && f1 <= 45.0);
  assert_true(below80 >= 7);
  assert_true(torsion >= 1 && bending >= 1);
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
