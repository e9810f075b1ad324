/* Step stage "outputs": one row of named channels per output sample: accelerations (chassis
 * frame, mean over the sample interval from the velocity change) at the measurement points,
 * knuckles and wheel centres; strut, spring, damper, stop and tire forces; strut and wheel
 * travel; effective road. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_internal.h"
#include "vehicle_internal.h"

static const char *const fr_corner_ch[] = {
    "strut_force[N]", "spring_force[N]", "damper_force[N]", "stop_force[N]", "tire_fz[N]",
    "tire_fx[N]",     "tire_fy[N]",      "travel[m]",       "wheel_travel[m]", "road_height[m]"};
#define FR_CORNER_CH 10

static frStatus fr_add_name(frRecorder *r, const char *fmt, const char *a, const char *b) {
  char buf[128];
  snprintf(buf, sizeof buf, fmt, a, b);
  r->names[r->ncol] = malloc(strlen(buf) + 1);
  if (!r->names[r->ncol]) return FR_ERR_NOMEM;
  strcpy(r->names[r->ncol++], buf);
  return FR_OK;
}

frStatus fr_recorder_init(frRecorder *r, const frVehicle *v, size_t rows, frError *err) {
  memset(r, 0, sizeof *r);
  size_t np = fr_vehicle_point_count(v), cap_cols = 4 + 3 * np + FR_CORNER_COUNT * (6 + FR_CORNER_CH);
  r->names = calloc(cap_cols, sizeof *r->names);
  r->nvel = 3 * (np + 2 * FR_CORNER_COUNT);
  r->v_prev = calloc(r->nvel, sizeof *r->v_prev);
  r->cap = rows;
  r->data = malloc(rows * cap_cols * sizeof *r->data);
  if (!r->names || !r->v_prev || !r->data) return fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
  static const char ax[3] = {'x', 'y', 'z'};
  static const char *const head[4] = {"time[s]", "x[m]", "speed[m/s]", "drive_torque[N m]"};
  int bad = 0;
  for (int k = 0; k < 4; k++) bad |= fr_add_name(r, "%s%s", head[k], "");
  for (size_t p = 0; p < np; p++)
    for (int k = 0; k < 3; k++) {
      char s[2] = {ax[k], 0};
      bad |= fr_add_name(r, "%s_a%s[m/s^2]", fr_vehicle_point_name(v, p), s);
    }
  for (int c = 0; c < FR_CORNER_COUNT; c++) {
    for (int k = 0; k < 3; k++) {
      char s[2] = {ax[k], 0};
      bad |= fr_add_name(r, "%s_knuckle_a%s[m/s^2]", fr_corner_name(c), s);
    }
    for (int k = 0; k < 3; k++) {
      char s[2] = {ax[k], 0};
      bad |= fr_add_name(r, "%s_wheel_a%s[m/s^2]", fr_corner_name(c), s);
    }
    for (int k = 0; k < FR_CORNER_CH; k++) bad |= fr_add_name(r, "%s_%s", fr_corner_name(c), fr_corner_ch[k]);
  }
  if (bad) return fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
  r->t_prev = NAN;
  return FR_OK;
}

/* World velocities of every accelerometer: points, knuckles (strut lower point), wheels. */
static void fr_velocities(const frVehicle *v, double *vel) {
  size_t np = fr_vehicle_point_count(v), j = 0;
  for (size_t p = 0; p < np; p++, j += 3) {
    double pos[3];
    fr_vehicle_body_point(v, FR_MOUNT_COUNT + (int)p, pos, vel + j);
  }
  for (int c = 0; c < FR_CORNER_COUNT; c++, j += 6) {
    double pos[3];
    fr_strut_lower_point(v, c, pos, vel + j);
    fr_wheel_centre(v, c, pos, vel + j + 3);
  }
}

void fr_recorder_sample(frRecorder *r, const frVehicle *v, double t, double x, double speed,
                        double torque) {
  double vel[3 * (FR_POINT_MAX + 2 * FR_CORNER_COUNT)], acc[3 * (FR_POINT_MAX + 2 * FR_CORNER_COUNT)];
  fr_velocities(v, vel);
  int prime = isnan(r->t_prev);
  for (size_t k = 0; k < r->nvel; k += 3) {
    double a[3];
    for (int j = 0; j < 3; j++) a[j] = prime ? 0.0 : (vel[k + j] - r->v_prev[k + j]) / (t - r->t_prev);
    dVector3 ac;
    dBodyVectorFromWorld(fr_vehicle_chassis(v), a[0], a[1], a[2], ac);
    acc[k] = ac[0], acc[k + 1] = ac[1], acc[k + 2] = ac[2];
  }
  memcpy(r->v_prev, vel, r->nvel * sizeof *vel);
  r->t_prev = t;
  if (prime || r->nrow >= r->cap) return;
  double *row = r->data + r->nrow * r->ncol;
  size_t j = 0, np = fr_vehicle_point_count(v);
  row[j++] = t, row[j++] = x, row[j++] = speed, row[j++] = torque;
  for (size_t k = 0; k < 3 * np; k++) row[j++] = acc[k];
  for (int c = 0; c < FR_CORNER_COUNT; c++) {
    const frCornerOut *o = fr_vehicle_corner_out(v, c);
    for (int k = 0; k < 6; k++) row[j++] = acc[3 * np + 6 * (size_t)c + (size_t)k];
    row[j++] = o->strut_force, row[j++] = o->spring_force, row[j++] = o->damper_force;
    row[j++] = o->stop_force, row[j++] = o->tire_fz, row[j++] = o->tire_force[0];
    row[j++] = o->tire_force[1];
    /* wheel travel: wheel centre above its design position, in the chassis frame (bump +) */
    double wc[3];
    dVector3 q;
    fr_wheel_centre(v, c, wc, NULL);
    dBodyGetPosRelPoint(fr_vehicle_chassis(v), wc[0], wc[1], wc[2], q);
    row[j++] = o->travel, row[j++] = q[2] - v->geo.c[c].r_wc_chassis[2], row[j++] = o->road_height;
  }
  r->nrow++;
}

void fr_recorder_free(frRecorder *r) {
  if (r->names)
    for (size_t i = 0; i < r->ncol; i++) free(r->names[i]);
  free(r->names);
  free(r->data);
  free(r->v_prev);
  memset(r, 0, sizeof *r);
}
