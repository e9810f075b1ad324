/* Step stage "outputs": one row of every registered channel per output sample (see
 * sim_channels.c): accelerations (chassis frame, mean over the sample interval from the
 * velocity change) at the measurement points, knuckles and wheel centres; strut, spring,
 * damper, stop and tire forces; strut and wheel travel; effective road. output.channels
 * chooses the columns of channels.csv. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexride/flex.h"
#include "sim_internal.h"
#include "vehicle_internal.h"

frStatus fr_recorder_find(const frRecorder *r, const char *name, size_t *h, frError *err) {
  for (size_t c = 0; c < r->ncol; c++)
    if (!strcmp(r->chan[c].name, name)) {
      *h = c;
      return FR_OK;
    }
  return fr_error_set(err, FR_ERR_INPUT, "outputs: no channel '%s'", name);
}

/* The groups' names as a list for messages. */
static void fr_group_list(char *buf, size_t size) {
  size_t k = 0;
  buf[0] = '\0';
  for (int g = 0; g < FR_CHG_COUNT && k < size; g++)
    k += (size_t)snprintf(buf + k, size - k, "%s, ", fr_chan_group_name((frChanGroup)g));
  if (k < size) snprintf(buf + k, size - k, "seats, all");
}

/* Mark the columns of channels.csv: time always, then each output.channels entry (a group,
 * "all", or a channel name). */
static frStatus fr_recorder_select(frRecorder *r, const frScenario *s, frError *err) {
  for (size_t c = 0; c < r->ncol; c++)
    r->write[c] = s->nchan == 0 || r->chan[c].group == FR_CHG_TIME;
  for (size_t i = 0; i < s->nchan; i++) {
    const char *w = s->channels[i];
    int g = fr_chan_group_find(w);
    size_t h;
    if (!strcmp(w, "all")) {
      memset(r->write, 1, r->ncol);
    } else if (g >= 0) {
      for (size_t c = 0; c < r->ncol; c++)
        if (r->chan[c].group == (frChanGroup)g) r->write[c] = 1;
    } else if (fr_recorder_find(r, w, &h, NULL) == FR_OK) {
      r->write[h] = 1;
    } else {
      char groups[256];
      fr_group_list(groups, sizeof groups);
      return fr_error_set(err, FR_ERR_INPUT,
                          "%s.%zu: expected a channel of the vehicle (as named in the "
                          "channels.csv header, e.g. %s) or a group (%s), found '%s'",
                          s->channels_at, i, r->chan[r->ncol - 1].name, groups, w);
    }
  }
  return FR_OK;
}

frStatus fr_recorder_init(frRecorder *r, const frVehicle *v, const frScenario *s, size_t rows,
                          frError *err) {
  memset(r, 0, sizeof *r);
  r->t_prev = NAN;
  frStatus st = fr_channels_list(v, &r->chan, &r->ncol, err);
  if (st != FR_OK) return st;
  r->names = calloc(r->ncol, sizeof *r->names);
  r->write = calloc(r->ncol, 1);
  r->call = malloc(r->ncol * sizeof *r->call);
  r->nvel = 3 * fr_chan_sensor_count(v);
  r->v_prev = calloc(r->nvel, sizeof *r->v_prev);
  r->acc = calloc(r->nvel, sizeof *r->acc);
  r->cap = rows;
  r->data = malloc(rows * r->ncol * sizeof *r->data);
  if (!r->names || !r->write || !r->call || !r->v_prev || !r->acc || !r->data)
    return fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
  for (size_t c = 0; c < r->ncol; c++) {
    r->call[c] = (frChanCall){r->chan[c].get, r->chan[c].index, r->chan[c].k};
    size_t l = strlen(r->chan[c].name) + strlen(r->chan[c].unit) + 3;
    if (!(r->names[c] = malloc(l)))
      return fr_error_set(err, FR_ERR_NOMEM, "outputs: out of memory");
    snprintf(r->names[c], l, "%s[%s]", r->chan[c].name, r->chan[c].unit);
  }
  st = fr_recorder_select(r, s, err);
  if (st == FR_OK) st = fr_summary_channels(r, v, err);
  return st;
}

/* World velocities of every accelerometer: points, knuckles (strut lower point), wheels (the
 * wheel centres as the step's mirror has them). */
static void fr_velocities(const frVehicle *v, double *vel) {
  size_t np = fr_vehicle_point_count(v), j = 0;
  for (size_t p = 0; p < np; p++, j += 3) {
    double pos[3];
    (void)fr_vehicle_body_point(v, FR_MOUNT_COUNT + (int)p, pos, vel + j); /* p < np */
  }
  for (int c = 0; c < FR_CORNER_COUNT; c++, j += 6) {
    double pos[3];
    fr_chan_knuckle_point(v, c, pos, vel + j);
    memcpy(vel + j + 3, v->d.wheel[c].vwc, 3 * sizeof *vel); /* the mirror's wheel centre */
  }
  if (!fr_vehicle_flex_body(v)) return;
  /* the elastic rates, into the world as the recorder expects (it turns every sensor's
     acceleration into the chassis frame) */
  for (size_t p = 0; p < np; p++, j += 3) {
    double du[3], w[3];
    (void)fr_vehicle_flex_point(v, p, NULL, du, NULL);
    fr_ode_rot(v->d.rot[FR_BODY_CHASSIS], du, w);
    vel[j] = w[0], vel[j + 1] = w[1], vel[j + 2] = w[2];
  }
}

void fr_recorder_sample(frRecorder *r, const frVehicle *v, double t, double x, double speed,
                        double torque) {
  double vel[3 * (2 * FR_POINT_MAX + 2 * FR_CORNER_COUNT)];
  fr_velocities(v, vel);
  int prime = isnan(r->t_prev);
  const double *Rc = v->d.rot[FR_BODY_CHASSIS]; /* into the chassis frame */
  for (size_t k = 0; k < r->nvel; k += 3) {
    double a[3];
    for (int j = 0; j < 3; j++)
      a[j] = prime ? 0.0 : (vel[k + j] - r->v_prev[k + j]) / (t - r->t_prev);
    fr_ode_rot_t(Rc, a, r->acc + k);
  }
  memcpy(r->v_prev, vel, r->nvel * sizeof *vel);
  r->t_prev = t;
  if (prime || r->nrow >= r->cap) return;
  const frSample s = {v, t, x, speed, torque, r->acc};
  double *row = r->data + r->nrow * r->ncol;
  const frChanCall *call = r->call;
  for (size_t c = 0; c < r->ncol; c++)
    row[c] = call[c].get(&s, call[c].index, call[c].k);
  r->nrow++;
}

void fr_recorder_free(frRecorder *r) {
  if (r->names)
    for (size_t i = 0; i < r->ncol; i++)
      free(r->names[i]);
  free(r->names);
  free(r->chan);
  free(r->write);
  free(r->call);
  free(r->data);
  free(r->v_prev);
  free(r->acc);
  memset(r, 0, sizeof *r);
}
