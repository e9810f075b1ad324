/* The run's whole state as a flat array (flexride/run.h): its counters and phase, the settled
 * state, the monitors and the run-in's quiet test, the record so far, a flexible body's
 * participation sums, the warnings, then the vehicle's own state; one walk over the fields
 * counts, saves, checks and restores, so that a run restored continues bit for bit. */
#include <math.h>
#include <string.h>

#include "flexride/flex.h"
#include "sim_run_internal.h"

#define FR_RUN_STATE_MAGIC 20261225.0 /* the array's first value: a run state */
#define FR_RUN_STATE_HEAD 4           /* magic, size, columns, rows */

/* A walk: COUNT sizes the run's fields, SAVE writes them, CHECK reads the variable lengths
 * from the array and nothing else, LOAD writes the run. */
enum { FR_RS_COUNT, FR_RS_SAVE, FR_RS_CHECK, FR_RS_LOAD };
typedef struct frRunXfer {
  double *a;   /* the array (NULL when counting) */
  size_t n;    /* doubles so far */
  size_t size; /* the array's length (checking, loading) */
  int mode;
  int bad; /* checking: a length out of range or the array too short */
} frRunXfer;

static int fr_rs_room(frRunXfer *x, size_t n) {
  if (x->mode >= FR_RS_CHECK && x->n + n > x->size) x->bad = 1;
  return !x->bad;
}

/* bytes of field as whole doubles (the last one padded with zeros) */
static void fr_rs_bytes(frRunXfer *x, void *field, size_t bytes) {
  size_t n = (bytes + sizeof(double) - 1) / sizeof(double);
  if (!fr_rs_room(x, n)) return;
  if (x->mode == FR_RS_SAVE) {
    x->a[x->n + n - 1] = 0.0;
    memcpy(x->a + x->n, field, bytes);
  }
  if (x->mode == FR_RS_LOAD) memcpy(field, x->a + x->n, bytes);
  x->n += n;
}
#define FR_RS(x, f) fr_rs_bytes(x, &(f), sizeof(f))

/* An integer field as one double. */
static void fr_rs_int(frRunXfer *x, void *field, size_t bytes) {
  double d = 0.0;
  if (x->mode == FR_RS_SAVE)
    d = bytes == sizeof(int) ? (double)*(int *)field : (double)*(long *)field;
  FR_RS(x, d);
  if (x->mode != FR_RS_LOAD) return;
  if (bytes == sizeof(int))
    *(int *)field = (int)d;
  else
    *(long *)field = (long)d;
}
#define FR_RS_INT(x, f) fr_rs_int(x, &(f), sizeof(f))

/* A length: the run's when counting or saving, the array's (at most max) else. */
static size_t fr_rs_len(frRunXfer *x, size_t len, size_t max) {
  if (!fr_rs_room(x, 1)) return 0;
  if (x->mode == FR_RS_SAVE) x->a[x->n] = (double)len;
  double d = x->mode >= FR_RS_CHECK ? x->a[x->n] : (double)len;
  x->n++;
  if (x->mode < FR_RS_CHECK) return len;
  if (!(d >= 0.0 && d <= (double)max && d == floor(d))) x->bad = 1;
  return x->bad ? 0 : (size_t)d;
}

/* n doubles at p (p may be NULL when checking). */
static void fr_rs_doubles(frRunXfer *x, double *p, size_t n) {
  if (x->mode == FR_RS_CHECK) {
    if (fr_rs_room(x, n)) x->n += n;
    return;
  }
  if (n) fr_rs_bytes(x, p, n * sizeof *p);
}

static void fr_rs_static(frRunXfer *x, frRunStatic *s) {
  FR_RS_INT(x, s->dynamic);
  FR_RS(x, s->settle_time);
  FR_RS_INT(x, s->iterations);
  FR_RS(x, s->force_residual), FR_RS(x, s->moment_residual), FR_RS(x, s->weight);
  FR_RS(x, s->wheel_load_sum), FR_RS(x, s->wheel_load_sum_error);
  FR_RS(x, s->front_share), FR_RS(x, s->front_share_from_cg);
  FR_RS(x, s->wheel_load), FR_RS(x, s->body_point_height), FR_RS(x, s->body_above_wheel_centre);
  FR_RS(x, s->wheel_centre_height), FR_RS(x, s->strut_compression);
  FR_RS(x, s->mount_force), FR_RS(x, s->mount_torque);
}

static void fr_rs_monitors(frRunXfer *x, frMonitor *m, frQuiet *q) {
  FR_RS(x, m->v_target), FR_RS(x, m->band), FR_RS(x, m->band_fail), FR_RS(x, m->h);
  FR_RS(x, m->vc_prev);
  FR_RS_INT(x, m->primed);
  for (int e = 0; e < FR_MON_COUNT; e++)
    for (int i = 0; i < FR_CORNER_COUNT; i++) {
      frMonCount *c = &m->c[e][i];
      FR_RS_INT(x, c->n);
      FR_RS(x, c->t_first), FR_RS(x, c->t_last), FR_RS(x, c->worst);
    }
  FR_RS(x, q->h), FR_RS(x, q->t_from), FR_RS(x, q->vz), FR_RS(x, q->az), FR_RS(x, q->sum2);
  FR_RS_INT(x, q->n);
  FR_RS_INT(x, q->primed);
  FR_RS_INT(x, q->off_flat);
}

/* A flexible body's participation sums, and the samples a body stepping in eigen-blocks
   keeps for its next product (at most FR_RS_MODES_CHUNK). */
#define FR_RS_MODES_CHUNK 64
static void fr_rs_modes(frRunXfer *x, frModeStats *ms, const fbModalBody *b) {
  size_t nq = ms->nq, np = ms->np, n3 = 3 * np, ne = ms->ne;
  fr_rs_doubles(x, ms->num, np * nq);
  FR_RS(x, ms->den);
  fr_rs_doubles(x, ms->q_peak, nq);
  fr_rs_doubles(x, ms->qd_prev, nq);
  FR_RS(x, ms->t_prev);
  fr_rs_doubles(x, ms->a, nq);
  size_t nbuf = fr_rs_len(x, ms->nbuf, ms->blocks ? FR_RS_MODES_CHUNK : 0);
  if (x->mode == FR_RS_LOAD) ms->nbuf = nbuf;
  fr_rs_doubles(x, ms->zbuf, nbuf * ne);
  fr_rs_doubles(x, ms->tbuf, nbuf);
  if (!ms->blocks) return;
  /* the shares' sums in the stepping state and the last sample they were taken from; the
     rows pv are made again from the body where the saved run had made them */
  fr_rs_doubles(x, ms->msum, n3 * ne);
  fr_rs_doubles(x, ms->zprev, ne);
  fr_rs_doubles(x, ms->pprev, n3);
  FR_RS_INT(x, ms->zprev_ok);
  int pv_ok = ms->pv_ok;
  FR_RS_INT(x, pv_ok);
  if (x->mode == FR_RS_LOAD && pv_ok && !ms->pv_ok && b) {
    fb_modal_body_eigen_rows(b, ms->prow, n3, 1, ms->pv);
    ms->pv_ok = 1;
  }
}

/* A string into whole doubles: its length, then its bytes. */
static void fr_rs_string(frRunXfer *x, char *buf, size_t cap) {
  size_t len = fr_rs_len(x, x->mode < FR_RS_CHECK ? strlen(buf) : 0, cap - 1);
  size_t n = (len + sizeof(double) - 1) / sizeof(double);
  if (x->mode == FR_RS_CHECK) {
    if (fr_rs_room(x, n)) x->n += n;
    return;
  }
  fr_rs_bytes(x, buf, len);
  if (x->mode == FR_RS_LOAD) buf[len] = '\0';
}

#define FR_RS_WARN_MAX 4096 /* the longest warning a state holds [bytes] */
static void fr_rs_warnings(frRunXfer *x, json_t *w) {
  size_t n = fr_rs_len(x, json_array_size(w), 100000);
  if (x->mode == FR_RS_LOAD) json_array_clear(w);
  for (size_t i = 0; i < n && !x->bad; i++) {
    char s[FR_RS_WARN_MAX];
    if (x->mode < FR_RS_CHECK) snprintf(s, sizeof s, "%s", json_string_value(json_array_get(w, i)));
    fr_rs_string(x, s, sizeof s);
    if (x->mode == FR_RS_LOAD) json_array_append_new(w, json_string(s));
  }
}

/* The walk over the run's fields (the vehicle's state follows them). */
static void fr_rs_walk(frRun *r, frRunXfer *x) {
  FR_RS_INT(x, r->k);
  FR_RS_INT(x, r->phase);
  FR_RS_INT(x, r->reported);
  FR_RS_INT(x, r->has_static);
  int st = (int)r->st;
  FR_RS_INT(x, st);
  if (x->mode == FR_RS_LOAD) r->st = (frStatus)st, r->err.status = r->st;
  fr_rs_string(x, r->err.msg, sizeof r->err.msg);
  fr_rs_static(x, &r->stat);
  fr_rs_monitors(x, &r->mon, &r->quiet);
  frRecorder *rec = &r->rec;
  FR_RS(x, rec->t_prev);
  fr_rs_doubles(x, rec->v_prev, rec->nvel);
  fr_rs_doubles(x, rec->acc, rec->nvel);
  size_t nrow = fr_rs_len(x, rec->nrow, rec->cap);
  if (x->mode == FR_RS_LOAD) rec->nrow = nrow;
  fr_rs_doubles(x, rec->data, nrow * rec->ncol);
  fr_rs_modes(x, &r->modes, r->veh ? fr_vehicle_flex_body(r->veh) : NULL);
  fr_rs_warnings(x, r->warnings);
}

size_t fr_run_state_size(const frRun *r) {
  frRunXfer x = {NULL, FR_RUN_STATE_HEAD, 0, FR_RS_COUNT, 0};
  fr_rs_walk((frRun *)r, &x); /* read only when counting */
  return x.n + fr_vehicle_state_size(r->veh);
}

void fr_run_state_save(const frRun *r, double *state) {
  frRunXfer x = {state, FR_RUN_STATE_HEAD, 0, FR_RS_SAVE, 0};
  fr_rs_walk((frRun *)r, &x); /* read only when saving */
  state[0] = FR_RUN_STATE_MAGIC, state[1] = (double)(x.n + fr_vehicle_state_size(r->veh));
  state[2] = (double)r->rec.ncol, state[3] = (double)r->rec.nrow;
  fr_vehicle_state_save(r->veh, state + x.n);
}

/* The array's head and walk against this run: FR_OK and the vehicle's offset, or the
   refusal. */
static frStatus fr_rs_check(frRun *r, const double *state, size_t n, size_t *voff, frError *err) {
  size_t nv = fr_vehicle_state_size(r->veh);
  if (n < FR_RUN_STATE_HEAD + nv || state[0] != FR_RUN_STATE_MAGIC || state[1] != (double)n)
    return fr_error_set(err, FR_ERR_INPUT,
                        "run state: expected an array from fr_run_state_save of %zu doubles, "
                        "found one that is not",
                        n);
  double k = state[FR_RUN_STATE_HEAD], phase = state[FR_RUN_STATE_HEAD + 1];
  if (!(k >= (double)-r->n_in && k <= (double)r->n_run && phase >= FR_RUN_BUILT &&
        phase <= FR_RUN_DONE))
    return fr_error_set(err, FR_ERR_INPUT,
                        "run state: expected a step in %ld .. %ld and a phase 0 .. 3, found %g "
                        "and %g",
                        -r->n_in, r->n_run, k, phase);
  if (state[2] != (double)r->rec.ncol)
    return fr_error_set(err, FR_ERR_INPUT,
                        "run state: expected the %zu channels of this case, found %g", r->rec.ncol,
                        state[2]);
  frRunXfer x = {(double *)state, FR_RUN_STATE_HEAD, n - nv, FR_RS_CHECK, 0};
  fr_rs_walk(r, &x);
  if (x.bad || x.n != n - nv)
    return fr_error_set(err, FR_ERR_INPUT,
                        "run state: expected a state of this case's run, found lengths that do "
                        "not fit (%zu doubles)",
                        n);
  *voff = x.n;
  return FR_OK;
}

frStatus fr_run_state_restore(frRun *r, const double *state, size_t n, frError *err) {
  if (r->stream)
    return fr_error_set(err, FR_ERR_USAGE,
                        "run state: a run that streams channels.csv is not restored (the file "
                        "has its rows)");
  size_t voff = 0;
  frStatus st = fr_rs_check(r, state, n, &voff, err);
  if (st == FR_OK) st = fr_vehicle_state_restore(r->veh, state + voff, err);
  if (st != FR_OK) return st; /* the run left as it was */
  frRunXfer x = {(double *)state, FR_RUN_STATE_HEAD, voff, FR_RS_LOAD, 0};
  fr_rs_walk(r, &x);
  frVehicleData *d = &r->veh->d;
  fr_vehicle_set_control(r->veh, d->drive.on ? fr_driver_control : NULL, NULL);
  /* the timers restart where the run stands (a restored run's timings are not kept) */
  d->timing = r->tm != NULL && r->phase == FR_RUN_DRIVING && r->k >= 0 && r->k < r->n_run;
  d->clock_chained = 0;
  r->t_run_in0 = r->t_record0 = fr_clock_seconds();
  return FR_OK;
}
