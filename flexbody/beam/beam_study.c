/* The stiffened-region study of the 1-D model: a region of given length and increments
 * moved along the beam (centre at fractions of L), and the front and rear regions of the
 * model scaled against each other; each case runs the forced response and reports RMSI
 * peak and mean at every output point. */
#include <math.h>
#include <string.h>

#include "beam_internal.h"

/* Forced response of one variant and its RMSI figures. */
static fbStatus fb_study_case(const fbBeamModel *m, const fbBeamStudy *s, const fbBeamRoad *road,
                              const fbBeamRun *run, fbBeamStudyCase *c, fbError *err) {
  fbBeamBasis b;
  fbBeamResponse r;
  fbStatus st = fb_beam_basis_exact(m, s->nmode, &b, err);
  if (!st) st = fb_beam_forced(m, &b, road, run, &r, err);
  if (st) return st;
  for (size_t p = 0; p < m->npoint; p++)
    fb_beam_rmsi(r.acc + p, r.n, m->npoint, r.fs, s->window_s, NULL, &c->rmsi_peak[p],
                 &c->rmsi_mean[p]);
  fb_beam_response_free(&r);
  return FB_OK;
}

/* The model with one region of the study's length centred at pos * L (clipped to [0, L]). */
static void fb_study_moved(const fbBeamModel *m, const fbBeamStudy *s, double pos, fbBeamModel *v) {
  *v = *m;
  double c = pos * m->L;
  v->nregion = 1;
  v->region[0].x_a = fmax(0.0, c - 0.5 * s->length);
  v->region[0].x_b = fmin(m->L, c + 0.5 * s->length);
  v->region[0].d_EI = s->d_EI;
  v->region[0].d_m = s->d_m;
}

/* The model with the increments of its front (rear = 0) or rear (rear = 1) regions scaled. */
static void fb_study_scaled(const fbBeamModel *m, int rear, double f, fbBeamModel *v) {
  *v = *m;
  for (size_t i = 0; i < v->nregion; i++) {
    int is_rear = 0.5 * (v->region[i].x_a + v->region[i].x_b) > 0.5 * m->L;
    if (is_rear == rear) {
      v->region[i].d_EI *= f;
      v->region[i].d_m *= f;
    }
  }
}

/* Prefix the error message with the case that failed. */
static fbStatus fb_study_fail(fbError *err, fbStatus st, const char *what, double value) {
  if (!err) return st;
  char msg[sizeof err->msg];
  memcpy(msg, err->msg, sizeof msg);
  return fb_error_set(err, st, "study %s %g: %s", what, value, msg);
}

fbStatus fb_beam_study(const fbBeamModel *m, const fbBeamStudy *s, const fbBeamRoad *road,
                       const fbBeamRun *run, fbBeamStudyCase *cases, fbError *err) {
  fbStatus st = fb_beam_validate(m, err);
  if (st) return st;
  if (s->npos > 32 || s->nscale > 16 || !(s->length > 0.0) || !(s->window_s > 0.0))
    return fb_error_set(err, FB_ERR_INPUT,
                        "study: expected <= 32 positions, <= 16 scales, "
                        "length > 0 and window > 0");
  size_t k = 0;
  for (size_t i = 0; i < s->npos; i++, k++) {
    fbBeamModel v;
    fb_study_moved(m, s, s->pos[i], &v);
    memset(&cases[k], 0, sizeof cases[k]);
    cases[k].kind = 0;
    cases[k].value = s->pos[i];
    if ((st = fb_beam_validate(&v, err)) || (st = fb_study_case(&v, s, road, run, &cases[k], err)))
      return fb_study_fail(err, st, "position", s->pos[i]);
  }
  for (int rear = 0; rear <= 1; rear++)
    for (size_t i = 0; i < s->nscale; i++, k++) {
      fbBeamModel v;
      fb_study_scaled(m, rear, s->scale[i], &v);
      memset(&cases[k], 0, sizeof cases[k]);
      cases[k].kind = 1 + rear;
      cases[k].value = s->scale[i];
      if ((st = fb_beam_validate(&v, err)) ||
          (st = fb_study_case(&v, s, road, run, &cases[k], err)))
        return fb_study_fail(err, st, rear ? "rear scale" : "front scale", s->scale[i]);
    }
  return FB_OK;
}
