/* Tests of the linearised vehicle (src/linear/linear_vehicle.c, linear_modes.c): the bundled
 * sedan of the bump-bar scenario, dampers off, at rest, against the free decay test_vehicle_build
 * measures in the time domain (body bounce 1.4080 Hz and pitch 1.4658 Hz, wheel hop front
 * 13.399 Hz and rear 16.624 Hz, docs/validation.md); the stiffness and damping differences'
 * two steps agreeing; the heave input's low-frequency limit (the body follows the road); the
 * damped modes' names; the tires' states at rest against the static solver's tires, and
 * rolling; a residual that is not an equilibrium refused naming the body. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "linear_internal.h"
#include "sim_internal.h"
#include "sim_run_internal.h"
/* last: complex.h's I */
#include <complex.h>
#undef I

#define SCN FR_SOURCE_DIR "/scenarios/bump_bar_40kph.yaml"

/* The free decay's figures (test_vehicle_build.c test_free_decay, dampers off) [Hz]. */
#define FD_BOUNCE 1.4080
#define FD_PITCH 1.4658
#define FD_HOP_FRONT 13.399
#define FD_HOP_REAR 16.624

/* The sedan, dampers off: [0] at rest with the tires' states (speed 0: the free decay's
 * case), [1] the static solver's tires (no states), [2] rolling at the scenario's 40 km/h. */
typedef struct LinCase {
  frLinear *l[3];
} LinCase;

static int lin_setup(void **state) {
  dInitODE2(0);
  const char *sets[] = {"damper_scale=0", NULL};
  frCase *c = NULL;
  frError err;
  if (fr_case_load(SCN, sets, &c, &err) != FR_OK) {
    print_error("%s\n", err.msg);
    return -1;
  }
  LinCase *lc = calloc(1, sizeof *lc);
  for (int k = 0; k < 3; k++) {
    frLinearOptions o;
    fr_linear_options_default(&o);
    if (k < 2) o.speed = 0.0;
    o.tire_states = k != 1;
    if (fr_linear_make(c, &o, &lc->l[k], &err) != FR_OK) {
      print_error("%s\n", err.msg);
      return -1;
    }
  }
  fr_case_free(c);
  *state = lc;
  return 0;
}

static int lin_teardown(void **state) {
  LinCase *lc = *state;
  for (int k = 0; k < 3; k++)
    fr_linear_free(lc->l[k]);
  free(lc);
  dCloseODE();
  return 0;
}

/* The first mode named name, or -1. */
static int lin_find(const frLinear *l, const char *name) {
  for (size_t j = 0; j < fr_linear_mode_count(l); j++)
    if (!strcmp(fr_linear_mode_name(l, j), name)) return (int)j;
  return -1;
}

static void test_free_decay_modes(void **state) {
  const frLinear *l = ((LinCase *)*state)->l[0];
  int b = lin_find(l, "bounce"), p = lin_find(l, "pitch");
  int hf = lin_find(l, "front axle hop"), hr = lin_find(l, "rear axle hop");
  assert_true(b >= 0 && p >= 0 && hf >= 0 && hr >= 0);
  const frLinMode *mb = fr_linear_mode(l, (size_t)b), *mp = fr_linear_mode(l, (size_t)p);
  const frLinMode *mf = fr_linear_mode(l, (size_t)hf), *mr = fr_linear_mode(l, (size_t)hr);
  double eb = mb->damped_hz / FD_BOUNCE - 1, ep = mp->damped_hz / FD_PITCH - 1;
  double ef = mf->damped_hz / FD_HOP_FRONT - 1, er = mr->damped_hz / FD_HOP_REAR - 1;
  printf("  %zu coordinates, %zu modes, %ld force evaluations, %.3f s\n", fr_linear_dof(l),
         fr_linear_mode_count(l), l->nevals, l->wall_s);
  printf("  bounce %.4f Hz (free decay %.4f, %+.2f %%), pitch %.4f Hz (%.4f, %+.2f %%)\n",
         mb->damped_hz, FD_BOUNCE, 100 * eb, mp->damped_hz, FD_PITCH, 100 * ep);
  printf("  wheel hop front %.3f Hz (%.3f, %+.2f %%), rear %.3f Hz (%.3f, %+.2f %%)\n",
         mf->damped_hz, FD_HOP_FRONT, 100 * ef, mr->damped_hz, FD_HOP_REAR, 100 * er);
  /* the free decay's peaks from 32 s records of two modes 0.06 Hz apart: within 1 % */
  assert_true(fabs(eb) < 0.01 && fabs(ep) < 0.005);
  assert_true(fabs(ef) < 0.005 && fabs(er) < 0.005);
  /* dampers off: only the bushings and the tires damp the body modes */
  assert_true(mb->zeta < 0.02 && mp->zeta < 0.02);
  /* bounce is mostly the chassis's vertical motion, pitch its pitch */
  assert_true(l->chassis[b][2] > 0.7 && l->chassis[p][4] > 0.7);
}

static void test_steps_agree(void **state) {
  const frLinear *l = ((LinCase *)*state)->l[0];
  printf("  columns between steps h and h/2: stiffness %.2e, damping %.2e; equilibrium "
         "residual %.2e N, %.2e N m\n",
         l->k_diff, l->c_diff, l->f_res, l->m_res);
  assert_true(l->k_diff < 1e-6 && l->c_diff < 1e-6);
  assert_true(l->f_res < 1e-6 && l->m_res < 1e-6);
  /* M symmetric positive; K nearly symmetric (conservative elements, the joints' reactions) */
  size_t n = l->n;
  double asym = 0.0, big = 0.0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      asym = fmax(asym, fabs(l->K[i * n + j] - l->K[j * n + i]));
      big = fmax(big, fabs(l->K[i * n + j]));
      assert_true(fabs(l->M[i * n + j] - l->M[j * n + i]) <= 1e-12 * fabs(l->M[i * n + i]) + 1e-12);
    }
  printf("  K asymmetry %.2e of its largest entry\n", asym / big);
  assert_true(asym < 1e-3 * big);
}

/* All four road inputs in phase at 0.05 Hz, rolling: the chassis at the points follows the
 * road (displacement transmissibility 1). */
static void test_heave_static_limit(void **state) {
  const frLinear *l = ((LinCase *)*state)->l[2];
  size_t n = l->n, nin = (size_t)l->nin;
  double w = 2 * M_PI * 0.05, *X = malloc(2 * n * nin * sizeof *X);
  double *Z = malloc(2 * l->ns * nin * sizeof *Z);
  frError err;
  assert_int_equal(fr_linear_receptance(l, w, X, Z, &err), FR_OK);
  const double complex *x = (const double complex *)X;
  for (size_t p = 0; p < l->npoint; p++) {
    double complex z = 0.0; /* the point's vertical velocity map over i w: displacement */
    for (size_t q = 0; q < n; q++)
      for (size_t c = 0; c < nin; c++)
        z += l->P[(3 * p + 2) * n + q] * x[q * nin + c];
    printf("  %s: heave transmissibility at 0.05 Hz %.5f (phase %.3f deg)\n", l->point_name[p],
           cabs(z), carg(z) * 180 / M_PI);
    assert_true(fabs(cabs(z) - 1.0) < 0.01);
  }
  free(X), free(Z);
}

/* The FRF through the Hessenberg form against a direct solve of (i w I - A) z = B0 + i w B1. */
static void test_receptance_direct(void **state) {
  const frLinear *l = ((LinCase *)*state)->l[2];
  size_t n = l->n, ns = l->ns, nin = (size_t)l->nin;
  double *X = malloc(2 * n * nin * sizeof *X), *Z = malloc(2 * ns * nin * sizeof *Z);
  double *D = malloc(2 * ns * nin * sizeof *D), worst = 0.0;
  frError err;
  const double fhz[5] = {0.5, 1.4, 8.0, 14.0, 80.0};
  for (int k = 0; k < 5; k++) {
    double w = 2 * M_PI * fhz[k];
    assert_int_equal(fr_linear_receptance(l, w, X, Z, &err), FR_OK);
    assert_int_equal(fr_lin_frf_state(ns, l->A, nin, l->B0, l->B1, w, D, &err), FR_OK);
    double big = 0.0, diff = 0.0;
    for (size_t i = 0; i < 2 * n * nin; i++)
      big = fmax(big, fabs(D[i])), diff = fmax(diff, fabs(X[i] - D[i]));
    worst = fmax(worst, diff / big);
  }
  printf("  Hessenberg against direct FRF at 5 frequencies: largest difference %.2e\n", worst);
  /* the rigid fore-aft mode (free rolling) makes i w I - A ill-conditioned at low w */
  assert_true(worst < 1e-6);
  free(X), free(Z), free(D);
}

/* At rest the tires' lateral relaxation state integrates the contact's slip: the same spring
 * as the static solver's tire (taken out of K for the state): the chassis's lateral, roll and
 * yaw modes agree. Rolling, the slip damps them (C_alpha / V). */
static void test_tire_states(void **state) {
  LinCase *lc = *state;
  const char *names[3] = {"roll", "yaw", "pitch"};
  for (int k = 0; k < 3; k++) {
    int a = lin_find(lc->l[0], names[k]), b = lin_find(lc->l[1], names[k]);
    int c = lin_find(lc->l[2], names[k]);
    assert_true(a >= 0 && b >= 0 && c >= 0);
    const frLinMode *ma = fr_linear_mode(lc->l[0], (size_t)a),
                    *mb = fr_linear_mode(lc->l[1], (size_t)b);
    const frLinMode *mc = fr_linear_mode(lc->l[2], (size_t)c);
    printf("  %s: at rest with states %.4f Hz (zeta %.4f), static tires %.4f Hz (%.4f), rolling "
           "%.4f Hz (%.4f)\n",
           names[k], ma->freq_hz, ma->zeta, mb->freq_hz, mb->zeta, mc->freq_hz, mc->zeta);
    assert_true(fabs(ma->freq_hz / mb->freq_hz - 1) < 0.005);
  }
  int y = lin_find(lc->l[2], "yaw");
  assert_true(fr_linear_mode(lc->l[2], (size_t)y)->zeta > 0.3);
  assert_int_equal(lc->l[2]->ns, 2 * lc->l[2]->n + 12);
  assert_int_equal(lc->l[1]->ns, 2 * lc->l[1]->n);
}

/* A host's vehicle settled, then its chassis moved down 0.5 mm: not an equilibrium, refused
 * naming the residual, its body and component; settled again: linearised. */
static void test_not_equilibrium(void **state) {
  (void)state;
  dInitODE2(0);
  frCase *c = NULL;
  frError err;
  assert_int_equal(fr_case_load(SCN, NULL, &c, &err), FR_OK);
  frRun *r = NULL;
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  assert_int_equal(fr_run_settle(r, &err), FR_OK);
  size_t ns = fr_vehicle_state_size(r->veh);
  double *s0 = malloc(ns * sizeof *s0);
  fr_vehicle_state_save(r->veh, s0);
  dBodyID ch = fr_vehicle_chassis(r->veh);
  const dReal *p = dBodyGetPosition(ch);
  dBodySetPosition(ch, p[0], p[1], p[2] - 0.0005);
  fr_vehicle_sync(r->veh);
  frLinear *l = NULL;
  assert_int_equal(fr_linear_vehicle(r->veh, fr_case_road(c), NULL, &l, &err), FR_ERR_NUMERIC);
  assert_null(l);
  printf("  %s\n", err.msg);
  assert_non_null(strstr(err.msg, "linear: the state is not an equilibrium: residual "));
  assert_non_null(strstr(err.msg, "on the chassis (force z"));
  assert_int_equal(fr_vehicle_state_restore(r->veh, s0, &err), FR_OK);
  assert_int_equal(fr_linear_vehicle(r->veh, fr_case_road(c), NULL, &l, &err), FR_OK);
  assert_true(fr_linear_mode_count(l) > 10 && !strcmp(fr_linear_mode_name(l, 0), "bounce"));
  fr_linear_free(l);
  /* the strict check after the solve names the body and component too */
  frLinear f;
  memset(&f, 0, sizeof f);
  f.nb = 2, f.nx = 12;
  snprintf(f.body_name[1], sizeof f.body_name[1], "FL knuckle");
  double res[12] = {0};
  res[8] = 3.5;
  assert_int_equal(fr_linear_check_eq(&f, res, &err), FR_ERR_NUMERIC);
  assert_non_null(strstr(err.msg, "residual 3.5 N on the FL knuckle (force z"));
  free(s0);
  fr_run_free(r);
  fr_case_free(c);
  dCloseODE();
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_free_decay_modes),   cmocka_unit_test(test_steps_agree),
      cmocka_unit_test(test_heave_static_limit), cmocka_unit_test(test_tire_states),
      cmocka_unit_test(test_receptance_direct),
  };
  const struct CMUnitTest alone[] = {cmocka_unit_test(test_not_equilibrium)};
  int f = cmocka_run_group_tests(tests, lin_setup, lin_teardown);
  return f + cmocka_run_group_tests(alone, NULL, NULL);
}
