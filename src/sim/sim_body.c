/* The case's flexible body: for a scenario with body.type flexible, the modal model of the
 * vehicle's body model (a modal file, or the deck's free-free modes solved here with residual
 * modes at the four mounts), cut to the mount and point nodes, and the modal body's options;
 * checked against the scenario's body section. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/frf.h"
#include "flexbody/modes.h"
#include "sim_internal.h"

#define FR_RESIDUAL_BLOCKS 2 /* Krylov blocks of residual vectors per mount load */

/* The deck's modes: nmodes free-free normal modes (every grid), residual modes at the
 * mounts (x, y, z loads) if asked. */
static frStatus fr_body_solve(const frScenario *s, const frBodyRef *b, fbModal **out,
                              frError *err) {
  fbError fe_err;
  fb_error_clear(&fe_err);
  fbBdfDeck *deck = NULL;
  fbFeModel *fe = NULL;
  if (fb_bdf_load(b->model, &deck, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  fbFeOptions fo = fb_fe_options_default();
  fo.spc_set = 0, fo.ignore_ps = 1;
  fbStatus fs = fb_fe_build(deck, &fo, &fe, &fe_err);
  fb_bdf_free(deck);
  if (fs != FB_OK) return fr_error_from_fb(err, &fe_err);
  frStatus st = FR_OK;
  if (s->body.modes + 6 > (long)fe->n)
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: body.modes: expected at most %zu modes (the body model %s has %zu "
                      "DOFs, six of them rigid-body modes), found %ld",
                      s->body.at_modes, fe->n > 6 ? fe->n - 6 : 0, b->model, fe->n, s->body.modes);
  fbModesOptions mo = fb_modes_options_default();
  mo.nmodes = (size_t)s->body.modes, mo.free_free = 1;
  if (st == FR_OK && fb_modes_solve(fe, &mo, out, &fe_err) != FB_OK)
    st = fr_error_from_fb(err, &fe_err);
  if (st == FR_OK && s->body.residual) {
    fbFrfPoint pts[3 * FR_CORNER_COUNT];
    for (int i = 0; i < FR_CORNER_COUNT; i++)
      for (int d = 0; d < 3; d++)
        pts[3 * i + d] = (fbFrfPoint){b->mount[i], d};
    fbModal *a = NULL;
    if (fb_modal_residual_modes(fe, *out, pts, 3 * FR_CORNER_COUNT, FR_RESIDUAL_BLOCKS, &a, NULL,
                                &fe_err) != FB_OK)
      st = fr_error_from_fb(err, &fe_err);
    fb_modal_free(*out);
    *out = a;
  }
  fb_fe_free(fe);
  return st;
}

/* A modal file's modes against the scenario's body section. */
static frStatus fr_body_file(const frScenario *s, const char *path, fbModal **out, frError *err) {
  fbError fe_err;
  fb_error_clear(&fe_err);
  if (fb_modal_file_load(path, out, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  const fbModal *m = *out;
  size_t normal = m->nmode - m->nresidual;
  if ((size_t)s->body.modes > normal)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: body.modes: expected at most %zu modes (the normal modes of %s), "
                        "found %ld",
                        s->body.at_modes, normal, path, s->body.modes);
  if (s->body.residual && m->nresidual == 0)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: body.residual: expected false: %s has no residual modes (name the "
                        "deck as body.model, without body.modal, to compute them)",
                        s->body.at_residual, path);
  if (m->nrigid != 6)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: expected the free-free modes of the body (six rigid-body modes), "
                        "found %zu rigid-body modes",
                        path, m->nrigid);
  return FR_OK;
}

frStatus fr_case_body(frCase *c, frError *err) {
  const frScenario *s = &c->s;
  const frBodyRef *b = &c->model->body;
  if (!s->body.flexible) return FR_OK;
  if (!b->on)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: body.type: expected rigid: the vehicle %s has no body section "
                        "(body.model, body.mounts, body.points) to make flexible",
                        s->body.at_type, c->model->path);
  fbModal *m = NULL;
  const char *file = b->model_fbm ? b->model : b->modal[0] ? b->modal : NULL;
  frStatus st = file ? fr_body_file(s, file, &m, err) : fr_body_solve(s, b, &m, err);
  /* shapes at the mounts and points only */
  int ids[FR_CORNER_COUNT + FR_POINT_MAX];
  size_t n = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    ids[n++] = b->mount[i];
  for (size_t p = 0; p < c->model->npoint; p++)
    ids[n++] = b->point[p];
  fbError fe_err;
  fb_error_clear(&fe_err);
  if (st == FR_OK && fb_modal_subset(m, ids, n, &c->modal, &fe_err) != FB_OK)
    st = fr_error_from_fb(err, &fe_err);
  fb_modal_free(m);
  if (st != FR_OK) return st;
  fbModalBodyOptions *o = &c->body_opt;
  *o = fb_modal_body_options_default();
  o->nmodes = (size_t)s->body.modes, o->residual = s->body.residual;
  o->damping = s->body.damping ? FB_MODAL_BODY_ZETA_FILE : FB_MODAL_BODY_ZETA_DEFAULT;
  o->stiffness_scale = s->body.stiffness_scale;
  o->method = s->body.method ? FB_MODAL_BODY_CVODE : FB_MODAL_BODY_EXACT;
  return FR_OK;
}
