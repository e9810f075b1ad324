/* Run monitors: after every step of the run, bounds whose breach makes the result meaningless
 * (chassis acceleration, body speeds relative to the chassis, the speed far off its target)
 * stop the run with an error naming the element and the time; events that a ride engineer
 * must know of (wheel lift-off, stop contact, strut bottoming, the speed outside its band)
 * are counted per corner and kind and reported once each, with first and last time. */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_internal.h"

void fr_monitor_init(frMonitor *m, double v_target, double h) {
  memset(m, 0, sizeof *m);
  m->v_target = v_target, m->h = h;
  m->band = fmax(FR_MON_SPEED_BAND_REL * v_target, FR_MON_SPEED_BAND_ABS);
  m->band_fail = fmax(FR_MON_SPEED_FAIL_REL * v_target, FR_MON_SPEED_FAIL_ABS);
}

static void fr_monitor_count(frMonitor *m, int kind, int corner, double t, double amount) {
  frMonCount *c = &m->c[kind][corner];
  if (c->n++ == 0) c->t_first = t, c->worst = amount;
  c->t_last = t;
  c->worst = fmax(c->worst, amount);
}

/* Stop and strut-length events of one corner. */
static void fr_monitor_corner(frMonitor *m, const frVehicle *v, int i, double t) {
  const frCornerModel *cm = &v->model->corner[i];
  const frCornerOut *o = &v->d.c[i].out;
  if (o->tire_fz <= 0.0) fr_monitor_count(m, FR_MON_LIFTOFF, i, t, 0.0);
  if (o->travel > cm->bump.clearance)
    fr_monitor_count(m, FR_MON_BUMP, i, t, o->travel - cm->bump.clearance);
  if (-o->travel > cm->rebound.clearance)
    fr_monitor_count(m, FR_MON_REBOUND, i, t, -o->travel - cm->rebound.clearance);
  if (o->strut_length < cm->strut_min)
    fr_monitor_count(m, FR_MON_BOTTOM, i, t, cm->strut_min - o->strut_length);
  if (o->strut_length > cm->strut_max)
    fr_monitor_count(m, FR_MON_TOP, i, t, o->strut_length - cm->strut_max);
}

/* Bounds on the chassis acceleration and on every body's speed relative to the chassis. */
static frStatus fr_monitor_bounds(frMonitor *m, const frVehicle *v, double t, frError *err) {
  const double *vc = v->d.body[FR_BODY_CHASSIS].lvel; /* the state mirrored after the step */
  if (m->primed) {
    double dv[3] = {vc[0] - m->vc_prev[0], vc[1] - m->vc_prev[1], vc[2] - m->vc_prev[2]};
    double a = fb_norm3(dv) / m->h;
    if (!(a <= FR_MON_ACC_FAIL_G * FR_GRAVITY))
      return fr_error_set(err, FR_ERR_DIVERGED,
                          "chassis acceleration %.3g m/s^2 (%.3g g) at t = %.6f s, beyond the "
                          "%g g bound",
                          a, a / FR_GRAVITY, t, FR_MON_ACC_FAIL_G);
  }
  memcpy(m->vc_prev, vc, sizeof m->vc_prev);
  m->primed = 1;
  for (int k = 1; k < FR_BODY_COUNT; k++) {
    const double *vb = v->d.body[k].lvel;
    double dv[3] = {vb[0] - vc[0], vb[1] - vc[1], vb[2] - vc[2]}, s = fb_norm3(dv);
    if (!(s <= FR_MON_REL_SPEED_FAIL)) {
      char name[64];
      fr_body_name_of(v->model, k, name, sizeof name);
      return fr_error_set(err, FR_ERR_DIVERGED,
                          "%s moves at %.3g m/s relative to the chassis at t = %.6f s, beyond "
                          "the %g m/s bound",
                          name, s, t, FR_MON_REL_SPEED_FAIL);
    }
  }
  return FR_OK;
}

frStatus fr_monitor_step(frMonitor *m, const frVehicle *v, double t, double speed, int recording,
                         frError *err) {
  frStatus st = fr_monitor_bounds(m, v, t, err);
  if (st != FR_OK || !recording) return st;
  double dv = speed - m->v_target;
  if (!(fabs(dv) <= m->band_fail))
    return fr_error_set(err, FR_ERR_DIVERGED,
                        "speed %.3g m/s at t = %.6f s against the target %.4g m/s, more than "
                        "%.3g m/s off: the speed control has lost the vehicle",
                        speed, t, m->v_target, m->band_fail);
  if (fabs(dv) > m->band) fr_monitor_count(m, FR_MON_SPEED, 0, t, fabs(dv));
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    fr_monitor_corner(m, v, i, t);
  return FR_OK;
}

static void fr_monitor_warn(json_t *warn, const char *msg) {
  fr_log(FR_LOG_WARNING, "%s", msg);
  json_array_append_new(warn, json_string(msg));
}

/* One line per corner and kind: what, from when, how often, until when. */
void fr_monitor_report(const frMonitor *m, void *warnings) {
  static const char *const what[FR_MON_COUNT] = {
      "wheel lift-off (tire Fz = 0)",
      "on its bump stop (strut compression beyond the stop clearance, up to %.1f mm into it)",
      "on its rebound stop (strut extension beyond the stop clearance, up to %.1f mm into it)",
      "strut bottomed (spring-seat distance below strut.min_length, by up to %.1f mm)",
      "strut topped out (spring-seat distance above strut.max_length, by up to %.1f mm)",
      "speed outside the band of %.3g m/s about the target (up to %.3g m/s off)"};
  for (int k = 0; k < FR_MON_COUNT; k++)
    for (int i = 0; i < FR_CORNER_COUNT; i++) {
      const frMonCount *c = &m->c[k][i];
      if (c->n == 0) continue;
      char head[256], msg[512];
      if (k == FR_MON_SPEED)
        snprintf(head, sizeof head, what[k], m->band, c->worst);
      else
        snprintf(head, sizeof head, what[k], 1e3 * c->worst);
      snprintf(msg, sizeof msg,
               "%s%s%s from t = %.4f s, %ld steps (%.4g s in all), last at t = %.4f s",
               k == FR_MON_SPEED ? "" : fr_corner_name(i), k == FR_MON_SPEED ? "" : " ", head,
               c->t_first, c->n, (double)c->n * m->h, c->t_last);
      fr_monitor_warn(warnings, msg);
    }
}

/* Static state: a strut resting within FR_MON_STATIC_STOP_GAP of its bump or rebound stop. */
void fr_monitor_static(const frVehicle *v, void *warnings) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frCornerModel *cm = &v->model->corner[i];
    double tr = v->d.c[i].out.travel,
           gap[2] = {cm->bump.clearance - tr, cm->rebound.clearance + tr};
    static const char *const stop[2] = {"bump", "rebound"};
    for (int k = 0; k < 2; k++) {
      if (gap[k] >= FR_MON_STATIC_STOP_GAP) continue;
      char msg[512];
      snprintf(msg, sizeof msg,
               "%s strut at static %.1f mm %s its %s stop (strut compression %.1f mm, stop "
               "clearance %.1f mm; warned below %.0f mm)",
               fr_corner_name(i), 1e3 * fabs(gap[k]), gap[k] >= 0.0 ? "from" : "into", stop[k],
               1e3 * tr, 1e3 * (k == 0 ? cm->bump.clearance : cm->rebound.clearance),
               1e3 * FR_MON_STATIC_STOP_GAP);
      fr_monitor_warn(warnings, msg);
    }
  }
}
