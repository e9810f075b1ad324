/* The step against the model. Before the run: each explicit force element's stability bound
 * at solver.dt (a warning near it). In the run-in: the measurement points' vertical
 * acceleration at the step's Nyquist rate on the flat road before the first feature (a
 * settled vehicle there is quiet; a step beyond an element's bound rings there), a failure
 * naming the element and a step that works. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_internal.h"

/* An element of stiffness k [N/m] and damping c [N s/m] on a mass m [kg], its load taken at
 * the step's start (ODE's semi-implicit Euler): z^2 - (2 - a - b) z + (1 - a) with a = h c/m,
 * b = h^2 k/m; the Jury conditions give a < 2 and 2 a + b < 4. The measure is (2 a + b) / 4:
 * stable below 1. */
static double fr_step_measure(double k, double c, double m, double h) {
  return (2.0 * h * c / m + h * h * k / m) / 4.0;
}

/* The explicit elements of a corner: the template's (its spring-damper unit and top mount,
 * corner_*.c), then the wheel and knuckle on the tire. The lower-arm bushings have their
 * implicit share (sim_suspension.c) and are not bounded by the step in this way. */
static int fr_step_elems(const frCornerModel *cm, int rigid_joints, frStepElem e[]) {
  int n = cm->ops->step_elems(cm, rigid_joints, e);
  e[n++] = (frStepElem){"wheel on its tire", cm->tire.cz, cm->tire.kz,
                        cm->wheel.mass + cm->knuckle.mass};
  return n;
}

void fr_step_worst(const frVehicleModel *m, double h, double rate, frStepWorst *out) {
  static const char *const corner[FR_CORNER_COUNT] = {"FL", "FR", "RL", "RR"};
  memset(out, 0, sizeof *out);
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(m, i)) continue;
    frStepElem e[FR_STEP_ELEM_MAX + 1];
    int n = fr_step_elems(&m->corner[i], m->rigid_joints, e);
    for (int j = 0; j < n; j++) {
      double r = fr_step_measure(e[j].k, e[j].c, e[j].m, h);
      if (r <= out->measure) continue;
      out->measure = r;
      snprintf(out->element, sizeof out->element, "%s %s", corner[i], e[j].what);
      /* the largest step 1/(n rate) (an output.rate that divides it) within the margin */
      long div = 1;
      while (div < 1000000 &&
             fr_step_measure(e[j].k, e[j].c, e[j].m, 1.0 / (div * rate)) > FR_STEP_MARGIN)
        div++;
      out->h_ok = 1.0 / ((double)div * rate);
    }
  }
}

void fr_step_warn(const frVehicleModel *m, double h, double rate, void *warnings) {
  frStepWorst w;
  fr_step_worst(m, h, rate, &w);
  if (w.measure <= FR_STEP_MARGIN) return;
  char msg[512];
  snprintf(msg, sizeof msg,
           "solver.dt = %.6g s is %s the explicit step's stability bound of the %s (%.0f %% of "
           "it, warned above %.0f %%): a step of at most %.6g s (1/%.0f s) keeps it within",
           h, w.measure > 1.0 ? "beyond" : "near", w.element, 100.0 * w.measure,
           100.0 * FR_STEP_MARGIN, w.h_ok, 1.0 / w.h_ok);
  fr_log(FR_LOG_WARNING, "%s", msg);
  json_array_append_new(warnings, json_string(msg));
}

void fr_quiet_init(frQuiet *q, double h, double run_in) {
  memset(q, 0, sizeof *q);
  q->h = h, q->t_from = -0.5 * run_in;
}

/* After a run-in step ending at t: the Nyquist part of each point's vertical acceleration
 * (half its change over the step: gain 1 at the Nyquist rate, h omega / 2 below), summed
 * while every wheel is on the flat road (road height 0) since the run-in began. */
void fr_quiet_step(frQuiet *q, const frVehicle *v, double t) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_vehicle_corner_out(v, i)->road_height != 0.0) q->off_flat = 1;
  size_t np = fr_vehicle_point_count(v);
  for (size_t i = 0; i < np && i < FR_POINT_MAX; i++) {
    double pos[3], vel[3];
    fr_vehicle_body_point(v, FR_MOUNT_COUNT + (int)i, pos, vel);
    double a = (vel[2] - q->vz[i]) / q->h, d = 0.5 * (a - q->az[i]);
    if (q->primed >= 2 && !q->off_flat && t > q->t_from) q->sum2[i] += d * d;
    q->vz[i] = vel[2], q->az[i] = a;
  }
  if (q->primed >= 2 && !q->off_flat && t > q->t_from) q->n++;
  if (q->primed < 2) q->primed++;
}

frStatus fr_quiet_check(const frQuiet *q, const frVehicle *v, double rate, frError *err) {
  if (q->n < FR_QUIET_MIN_STEPS) return FR_OK;
  size_t worst = 0, np = fr_vehicle_point_count(v);
  double rms = 0.0;
  for (size_t i = 0; i < np && i < FR_POINT_MAX; i++) {
    double r = sqrt(q->sum2[i] / (double)q->n);
    if (r > rms) rms = r, worst = i;
  }
  if (rms <= FR_QUIET_NYQ) return FR_OK;
  frStepWorst w;
  fr_step_worst(v->model, q->h, rate, &w);
  return fr_error_set(
      err, FR_ERR_DIVERGED,
      "solver.dt = %.6g s is too large: in the run-in on the flat road (t = %.4g to 0 s) the "
      "%s's vertical acceleration rings at the step's Nyquist rate %.4g Hz (%.3g m/s^2 rms, "
      "bound %g); the element nearest its explicit step's bound is the %s (%.0f %% of it): "
      "use a step of at most %.6g s (solver.dt=%.17g)",
      q->h, q->t_from, fr_vehicle_point_name(v, worst), 0.5 / q->h, rms, FR_QUIET_NYQ, w.element,
      100.0 * w.measure, w.h_ok, w.h_ok);
}
