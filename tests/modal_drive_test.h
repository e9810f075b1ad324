/* Helpers of the tests that drive the built vehicle's coupled body at a mount: the body of a
 * case's vehicle (built in its own ODE world), its response to a sine at the front-left mount
 * in z (a DFT over whole periods) and the relative difference of two complex responses. The
 * includer has cmocka.h, flexride/flex.h, sim_internal.h and vehicle_internal.h included. */
#ifndef FLEXRIDE_TESTS_MODAL_DRIVE_TEST_H
#define FLEXRIDE_TESTS_MODAL_DRIVE_TEST_H

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/modal_body.h"

/* The DFT at f over whole periods after 0.3 s (at least 0.2 s) of the z force of each mount
 * (w: re, im of 4) and the z velocity (vel) and, where acc is not NULL, acceleration (acc, from
 * q'') at mount 0 and the measurement points (re, im of 1 + npoint each), body b driven from
 * rest at mount 0 in z (amplitude 1 mm). */
static inline void mdt_drive(fbModalBody *b, size_t p0, size_t np, double f, double *w, double *vel,
                             double *acc) {
  fbError err;
  double h = 1.25e-4, om = FB_TWO_PI * f, a3[3];
  size_t na6 = 6 * fb_modal_body_nattach(b);
  double *u = calloc(4 * na6, sizeof *u);
  int per = (int)lround(1.0 / (f * h)), i0 = (int)lround(0.3 / h), n = per * (int)ceil(0.2 * f);
  assert_int_equal(fb_modal_body_set(b, 0.0, NULL, NULL, NULL, NULL, NULL, &err), FB_OK);
  memset(w, 0, 8 * sizeof *w), memset(vel, 0, 2 * (1 + np) * sizeof *vel);
  if (acc) memset(acc, 0, 2 * (1 + np) * sizeof *acc);
  for (int i = 0; i < i0 + n; i++) {
    for (int e = 0; e < 2; e++) {
      double t = (i + e) * h;
      u[2 * na6 * (size_t)e + 2] = 1e-3 * sin(om * t);
      u[2 * na6 * (size_t)e + na6 + 2] = 1e-3 * om * cos(om * t);
    }
    fbModalBodyInput in = {u, u + na6, u + 2 * na6, u + 3 * na6, NULL, NULL};
    assert_int_equal(fb_modal_body_step(b, i * h, h, &in, &err), FB_OK);
    if (i + 1 < i0) continue;
    double t = (i + 1) * h, c = cos(om * t), s = -sin(om * t);
    const double *wr = fb_modal_body_wrench(b);
    for (int j = 0; j < 4; j++)
      w[2 * j] += wr[6 * j + 2] * c, w[2 * j + 1] += wr[6 * j + 2] * s;
    for (size_t p = 0; p <= np; p++) {
      double v3[3];
      fb_modal_body_point_motion(b, p ? p0 + p - 1 : 0, NULL, v3, acc ? a3 : NULL);
      vel[2 * p] += v3[2] * c, vel[2 * p + 1] += v3[2] * s;
      if (acc) acc[2 * p] += a3[2] * c, acc[2 * p + 1] += a3[2] * s;
    }
  }
  free(u);
}

/* The largest |x_j - y_j| over the largest |y_j| (n complex values). */
static inline double mdt_cdiff(const double *x, const double *y, size_t n) {
  double d = 0.0, big = 0.0;
  for (size_t j = 0; j < n; j++) {
    d = fmax(d, hypot(x[2 * j] - y[2 * j], x[2 * j + 1] - y[2 * j + 1]));
    big = fmax(big, hypot(y[2 * j], y[2 * j + 1]));
  }
  return d / big;
}

/* A built vehicle in its own world. */
typedef struct mdtRig {
  dWorldID w;
  frVehicle *v;
} mdtRig;

/* The flexible body of case c's vehicle, built into g (freed by mdt_rig_free). */
static inline fbModalBody *mdt_rig_body(const frCase *c, mdtRig *g) {
  frError err;
  g->w = dWorldCreate();
  assert_int_equal(fr_vehicle_build(fr_case_model(c), g->w, NULL, &g->v, &err), FR_OK);
  assert_int_equal(fr_vehicle_flex_attach(g->v, c->modal, &c->body_opt, &err), FR_OK);
  return (fbModalBody *)fr_vehicle_flex_body(g->v);
}

static inline void mdt_rig_free(mdtRig *g) {
  fr_vehicle_destroy(g->v);
  dWorldDestroy(g->w);
}

/* Run case c whole (it is freed) and return its results: a flexible run with its metrics. */
static inline frRunResults *mdt_run(frCase *c) {
  frRun *r = NULL;
  frRunResults *res = NULL;
  frError err;
  assert_int_equal(fr_run_make(c, NULL, &r, &err), FR_OK);
  if (fr_run_go(r, NULL, NULL, &err) != FR_OK) fail_msg("%s", err.msg);
  assert_int_equal(fr_run_results(r, &res, &err), FR_OK);
  assert_true(res->has_metrics && res->flexible);
  fr_run_free(r);
  fr_case_free(c);
  return res;
}

/* The driver and rear seats' a_w and VDV of c within relative tol of f's, every direction
 * (both results freed). */
static inline void mdt_seats_agree(frRunResults *f, frRunResults *c, double tol) {
  assert_int_equal(f->npoint, c->npoint);
  int seats = 0;
  for (size_t p = 0; p < f->npoint; p++) {
    if (strcmp(f->point[p].name, "driver_seat") && strcmp(f->point[p].name, "rear_seat")) continue;
    seats++;
    for (int d = 0; d < 3; d++) {
      const frChannelMetrics *x = &c->point[p].axis[d], *y = &f->point[p].axis[d];
      double ea = x->a_w / y->a_w - 1, ev = x->vdv / y->vdv - 1;
      print_message("%-12s %c a_w %.5f (%+.3f %%) VDV %.5f (%+.3f %%)\n", f->point[p].name,
                    "xyz"[d], y -> a_w, 100 * ea, y -> vdv, 100 * ev);
      assert_true(fabs(ea) < tol && fabs(ev) < tol);
    }
  }
  assert_int_equal(seats, 2);
  fr_run_results_free(f), fr_run_results_free(c);
}

#endif
