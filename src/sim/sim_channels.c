/* The channel registry: every output channel of a vehicle as {name, unit, getter, group}, in
 * the order channels.csv lists them; the recorder, the summary and the plots use a channel by
 * its handle (its index here), found once when the run is built. Getters read the vehicle
 * through its functions, and the accelerations the recorder derives at each sample. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/flex.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

static const char *const fr_group_names[FR_CHG_COUNT] = {
    "time", "motion", "points", "knuckles", "wheels", "struts", "tires", "road", "elastic"};

const char *fr_chan_group_name(frChanGroup g) {
  return g >= 0 && g < FR_CHG_COUNT ? fr_group_names[g] : "?";
}

int fr_chan_group_find(const char *name) {
  if (!strcmp(name, "seats")) return FR_CHG_POINTS; /* the measurement points are the seats */
  for (int g = 0; g < FR_CHG_COUNT; g++)
    if (!strcmp(name, fr_group_names[g])) return g;
  return -1;
}

/* Getters: index is the accelerometer or the corner, k the axis. */
static double fr_get_time(const frSample *s, int i, int k) { return (void)i, (void)k, s->t; }
static double fr_get_x(const frSample *s, int i, int k) { return (void)i, (void)k, s->x; }
static double fr_get_speed(const frSample *s, int i, int k) { return (void)i, (void)k, s->speed; }
static double fr_get_torque(const frSample *s, int i, int k) { return (void)i, (void)k, s->torque; }
static double fr_get_acc(const frSample *s, int i, int k) { return s->acc[3 * i + k]; }
static double fr_get_strut(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->strut_force;
}
static double fr_get_spring(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->spring_force;
}
static double fr_get_damper(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->damper_force;
}
static double fr_get_stop(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->stop_force;
}
static double fr_get_fz(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->tire_fz;
}
static double fr_get_tire_force(const frSample *s, int c, int k) {
  return fr_vehicle_corner_out(s->v, c)->tire_force[k];
}
static double fr_get_travel(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->travel;
}
static double fr_get_road(const frSample *s, int c, int k) {
  return (void)k, fr_vehicle_corner_out(s->v, c)->road_height;
}
static double fr_get_wheel_travel(const frSample *s, int c, int k) {
  return (void)k, fr_chan_wheel_travel(s->v, c);
}
static double fr_get_slice_fz(const frSample *s, int c, int k) { /* a tire of slices */
  return s->v->d.c[c].slices.fz[k];
}
static double fr_get_elastic_disp(const frSample *s, int p, int k) {
  double u[3] = {0, 0, 0};
  (void)fr_vehicle_flex_point(s->v, (size_t)p, u, NULL, NULL);
  return u[k];
}

/* The corner channels after the six accelerations, in the file's order. */
typedef struct frCornerChan {
  const char *suffix, *unit;
  frChanGet get;
  int k;
  frChanGroup group;
} frCornerChan;
static const frCornerChan fr_corner_chan[] = {
    {"strut_force", "N", fr_get_strut, 0, FR_CHG_STRUTS},
    {"spring_force", "N", fr_get_spring, 0, FR_CHG_STRUTS},
    {"damper_force", "N", fr_get_damper, 0, FR_CHG_STRUTS},
    {"stop_force", "N", fr_get_stop, 0, FR_CHG_STRUTS},
    {"tire_fz", "N", fr_get_fz, 0, FR_CHG_TIRES},
    {"tire_fx", "N", fr_get_tire_force, 0, FR_CHG_TIRES},
    {"tire_fy", "N", fr_get_tire_force, 1, FR_CHG_TIRES},
    {"travel", "m", fr_get_travel, 0, FR_CHG_STRUTS},
    {"wheel_travel", "m", fr_get_wheel_travel, 0, FR_CHG_WHEELS},
    {"road_height", "m", fr_get_road, 0, FR_CHG_ROAD},
};
#define FR_CORNER_CHAN (sizeof fr_corner_chan / sizeof fr_corner_chan[0])

double fr_chan_wheel_travel(const frVehicle *v, int c) {
  /* wheel centre above its design position, in the chassis frame (bump +) */
  double d[3], q[3]; /* the wheel centre as the mirror has it */
  fb_sub3(v->d.wheel[c].wc, v->d.body[FR_BODY_CHASSIS].pos, d);
  fr_ode_rot_t(v->d.rot[FR_BODY_CHASSIS], d, q);
  return q[2] - v->geo.c[c].r_wc_chassis[2];
}

void fr_chan_knuckle_point(const frVehicle *v, int c, double pos[3], double vel[3]) {
  fr_strut_lower_point(v, c, pos, vel);
}

size_t fr_chan_sensor_count(const frVehicle *v) {
  size_t np = fr_vehicle_point_count(v);
  return np + 2 * FR_CORNER_COUNT + (fr_vehicle_flex_body(v) ? np : 0);
}

static void fr_chan_set(frChannel *c, const char *name, const char *unit, frChanGet get, int i,
                        int k, frChanGroup g) {
  snprintf(c->name, sizeof c->name, "%s", name);
  c->unit = unit, c->get = get, c->index = i, c->k = k, c->group = g;
  c->element = c->axis = -1;
}

/* The three accelerations of accelerometer i (of point or corner `element`) named
   "<prefix>_a{x,y,z}". */
static void fr_chan_acc(frChannel *c, const char *prefix, int i, int element, frChanGroup g) {
  static const char ax[3] = {'x', 'y', 'z'};
  for (int k = 0; k < 3; k++) {
    char name[80];
    snprintf(name, sizeof name, "%s" FR_CHAN_ACC_SEP "%c", prefix, ax[k]);
    fr_chan_set(&c[k], name, "m/s^2", fr_get_acc, i, k, g);
    c[k].element = element, c[k].axis = k;
  }
}

frStatus fr_channels_list(const frVehicle *v, frChannel **out, size_t *n, frError *err) {
  size_t np = fr_vehicle_point_count(v);
  size_t cap = 4 + 9 * np + FR_CORNER_COUNT * (6 + FR_CORNER_CHAN + FR_TIRE_SLICES_MAX), j = 0;
  frChannel *c = calloc(cap, sizeof *c);
  if (!c) return fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
  fr_chan_set(&c[j++], "time", "s", fr_get_time, 0, 0, FR_CHG_TIME);
  fr_chan_set(&c[j++], "x", "m", fr_get_x, 0, 0, FR_CHG_MOTION);
  fr_chan_set(&c[j++], "speed", "m/s", fr_get_speed, 0, 0, FR_CHG_MOTION);
  fr_chan_set(&c[j++], "drive_torque", "N m", fr_get_torque, 0, 0, FR_CHG_MOTION);
  for (size_t p = 0; p < np; p++, j += 3)
    fr_chan_acc(&c[j], fr_vehicle_point_name(v, p), (int)p, (int)p, FR_CHG_POINTS);
  for (int k = 0; k < FR_CORNER_COUNT; k++) {
    char pre[32];
    snprintf(pre, sizeof pre, "%s_knuckle", fr_corner_name(k));
    fr_chan_acc(&c[j], pre, (int)np + 2 * k, k, FR_CHG_KNUCKLES), j += 3;
    snprintf(pre, sizeof pre, "%s_wheel", fr_corner_name(k));
    fr_chan_acc(&c[j], pre, (int)np + 2 * k + 1, k, FR_CHG_WHEELS), j += 3;
    for (size_t q = 0; q < FR_CORNER_CHAN; q++, j++) {
      const frCornerChan *d = &fr_corner_chan[q];
      char name[80];
      snprintf(name, sizeof name, "%s_%s", fr_corner_name(k), d->suffix);
      fr_chan_set(&c[j], name, d->unit, d->get, k, d->k, d->group);
      c[j].element = k;
    }
    for (int q = 0; q < v->model->corner[k].tire.nslice && v->model->corner[k].tire.nslice > 1;
         q++, j++) { /* a tire of slices: each slice's load, right to left */
      char name[80];
      snprintf(name, sizeof name, "%s_slice%d_fz", fr_corner_name(k), q + 1);
      fr_chan_set(&c[j], name, "N", fr_get_slice_fz, k, q, FR_CHG_TIRES);
      c[j].element = k;
    }
  }
  if (fr_vehicle_flex_body(v)) /* the elastic part alone: acceleration, then displacement */
    for (size_t p = 0; p < np; p++) {
      static const char ax[3] = {'x', 'y', 'z'};
      char pre[64];
      snprintf(pre, sizeof pre, "%s_elastic", fr_vehicle_point_name(v, p));
      fr_chan_acc(&c[j], pre, (int)(np + 2 * FR_CORNER_COUNT + p), (int)p, FR_CHG_ELASTIC), j += 3;
      for (int k = 0; k < 3; k++) {
        char name[80];
        snprintf(name, sizeof name, "%s_elastic_d%c", fr_vehicle_point_name(v, p), ax[k]);
        fr_chan_set(&c[j], name, "m", fr_get_elastic_disp, (int)p, k, FR_CHG_ELASTIC);
        c[j].element = (int)p, c[j++].axis = k;
      }
    }
  *out = c;
  *n = j;
  return FR_OK;
}
