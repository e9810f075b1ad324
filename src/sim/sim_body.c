/* The case's flexible body: for a scenario with body.type flexible, the modal model of the
 * vehicle's body model (a modal file, or the deck's free-free modes solved here with residual
 * modes at the four mounts), cut to the nodes the vehicle couples or measures at
 * (fr_vehicle_model_body_nodes: mounts, points, attachments), and the modal body's options;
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

/* The variant's groups are the deck's, and its section factors give walls that fit. */
/* Above this many DOFs the body's modes and residual modes come from the sparse solver: the
 * dense path's n^3 factorisations (112 s and 3.1 GB for the 9654-DOF shell deck) cost more
 * than its sparse twin (20 s) there; below, the dense path stays as it was. */
#define FR_BODY_SPARSE_DOF 4000

static frStatus fr_body_groups(const frScnBody *sb, const fbBdfDeck *d, const char *model,
                               frError *err) {
  for (int kind = 0; kind < 2; kind++) {
    const frScnScale *sc = kind ? sb->scale_section : sb->scale_E;
    size_t n = kind ? sb->nscale_section : sb->nscale_E;
    const char *key = kind ? "body.scale_section" : "body.scale_E";
    for (size_t i = 0; i < n; i++) {
      long gi = fb_bdf_group_index(d, sc[i].group);
      if (gi < 0) {
        char names[512] = "";
        for (size_t g = 0, len = 0; g < d->ngroup && len < sizeof names; g++)
          len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", g ? ", " : "",
                                  d->groups[g].name);
        return fr_error_set(err, FR_ERR_INPUT,
                            "%s: %s.%s: expected an element group of the body model %s "
                            "($GROUP: %s), found '%s'",
                            sc[i].at, key, sc[i].group, model, d->ngroup ? names : "none",
                            sc[i].group);
      }
      for (size_t e = 0; kind && e < d->nbeam; e++) {
        const fbBdfBeam *b = &d->beams[e];
        const fbBdfBeamProp *p = d->props;
        while (b->group == gi && p->id != b->pid)
          p++;
        fbBeamSection bs;
        fbError fe_err;
        if (b->group == gi && fb_fe_section_scaled(p, sc[i].factor, &bs, &fe_err) != FB_OK)
          return fr_error_set(err, FR_ERR_INPUT,
                              "%s: %s.%s: expected a factor that keeps the walls of the "
                              "group's sections inside them, found %g (%s)",
                              sc[i].at, key, sc[i].group, sc[i].factor, fe_err.msg);
      }
    }
  }
  return FR_OK;
}

/* The nodes that take loads: the four mounts, then the body.attachments. */
static size_t fr_body_loaded_nodes(const frBodyRef *b, int nodes[FR_FLEX_SLOTS]) {
  size_t n = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    nodes[n++] = b->mount[i];
  for (size_t a = 0; a < b->nattach; a++)
    nodes[n++] = b->attach[a].node;
  return n;
}

/* The deck's modes: nmodes free-free normal modes (every grid), residual modes at the
 * mounts and attachments (x, y, z loads) if asked. */
static frStatus fr_body_modes(const frScenario *s, const frBodyRef *b, const fbBdfDeck *deck,
                              const fbFeOptions *fo, const fbModesOptions *mo, fbModal **out,
                              frError *err) {
  fbError fe_err;
  fb_error_clear(&fe_err);
  fbFeModel *fe = NULL;
  fbFeOptions fs = *fo; /* the dense K and M made below, only for the dense solver */
  fs.dense = 0;
  if (fb_fe_build(deck, &fs, &fe, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  fr_log(FR_LOG_DEBUG, "body %s: FE model built, %zu DOFs", b->model, fe->n);
  frStatus st = FR_OK;
  /* at most one mode per DOF with mass (M_ii > 0), six of them the rigid-body modes */
  size_t nmass = 0;
  for (size_t i = 0; i < fe->n; i++)
    nmass += fb_fe_diag(fe, i, 1) > 0;
  if (s->body.modes + 6 > (long)nmass)
    st = fr_error_set(err, FR_ERR_INPUT,
                      "%s: body.modes: expected at most %zu modes (the body model %s has %zu "
                      "DOFs with mass of its %zu DOFs, six of them rigid-body modes), found %ld",
                      s->body.at_modes, nmass > 6 ? nmass - 6 : 0, b->model, nmass, fe->n,
                      s->body.modes);
  fbModesOptions ms = *mo; /* a large deck: the sparse solver, the residual modes with it */
  if (ms.solver == FB_SOLVER_AUTO)
    ms.solver = fe->n > FR_BODY_SPARSE_DOF ? FB_SOLVER_SPARSE : FB_SOLVER_DENSE;
  if (st == FR_OK && ms.solver == FB_SOLVER_DENSE && fb_fe_dense(fe, &fe_err) != FB_OK)
    st = fr_error_from_fb(err, &fe_err);
  /* the residual modes at the mounts and attachments (x, y, z loads) if asked */
  int nodes[FR_FLEX_SLOTS], solved = 0;
  fbFrfPoint pts[3 * FR_FLEX_SLOTS];
  size_t nnode = fr_body_loaded_nodes(b, nodes);
  size_t npt = fb_frf_points_xyz(nodes, nnode, pts);
  size_t nblock = s->body.residual ? (size_t)s->body.residual_blocks : 0;
  if (st == FR_OK &&
      fb_modes_solve_residual(fe, &ms, pts, npt, nblock, out, &solved, &fe_err) != FB_OK) {
    st = fr_error_from_fb(err, &fe_err);
    if (st == FR_ERR_INPUT && !solved) { /* the solver counts the six rigid-body modes */
      char why[sizeof err->msg];
      snprintf(why, sizeof why, "%s", err->msg);
      st = fr_error_set(err, FR_ERR_INPUT,
                        "%s: body.modes: %ld elastic modes: %s (its counts include the six "
                        "rigid-body modes)",
                        s->body.at_modes, s->body.modes, why);
    }
  }
  /* the descriptions from the shapes at every grid, mass-weighted, kept through the cut */
  if (st == FR_OK && fb_modal_describe_keep_fe(*out, fe, &fe_err) != FB_OK)
    st = fr_error_from_fb(err, &fe_err);
  fb_fe_free(fe);
  return st;
}

/* The body's modes from its deck: from the cache when it holds the checksum of the deck and
 * its variant (scaled groups) with every option of the solve (the FE model then not built),
 * else solved and stored there. */
static frStatus fr_body_solve(frScenario *s, const frBodyRef *b, const int *ids, size_t nid,
                              fbModal **out, frError *err) {
  frScnBody *sb = &s->body;
  fbError fe_err;
  fb_error_clear(&fe_err);
  fbBdfDeck *deck = NULL;
  if (fb_bdf_load(b->model, &deck, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  const char *gE[FR_SCN_BODY_SCALES], *gt[FR_SCN_BODY_SCALES];
  double fE[FR_SCN_BODY_SCALES], ft[FR_SCN_BODY_SCALES];
  for (size_t i = 0; i < sb->nscale_E; i++)
    gE[i] = sb->scale_E[i].group, fE[i] = sb->scale_E[i].factor;
  for (size_t i = 0; i < sb->nscale_section; i++)
    gt[i] = sb->scale_section[i].group, ft[i] = sb->scale_section[i].factor;
  fbFeOptions fo = fb_fe_options_default();
  fo.spc_set = 0, fo.ignore_ps = 1;
  fo.nscale = sb->nscale_E, fo.scale_group = gE, fo.scale_E = fE;
  fo.nsection = sb->nscale_section, fo.section_group = gt, fo.section_t = ft;
  fbModesOptions mo = fb_modes_options_default();
  mo.nmodes = (size_t)sb->modes, mo.free_free = 1;
  frStatus st = fr_body_groups(sb, deck, b->model, err);
  if (st == FR_OK) {
    int nodes[FR_FLEX_SLOTS];
    size_t nn = fr_body_loaded_nodes(b, nodes);
    sb->variant = fr_body_variant_checksum(sb, deck->checksum, &fo, &mo, FR_BODY_SPARSE_DOF, nodes,
                                           (int)nn, (int)sb->residual_blocks, ids, nid);
    const frHostOps *h = &s->host; /* the host's cache, if any */
    *out = h->modes_load ? h->modes_load(sb->variant, deck->checksum, mo.nmodes, sb->residual, ids,
                                         nid, h->user)
                         : NULL;
    sb->from_cache = *out != NULL;
  }
  if (st == FR_OK && !*out) st = fr_body_modes(s, b, deck, &fo, &mo, out, err);
  if (st == FR_OK && !sb->from_cache) { /* the modes at the nodes only */
    fbModal *cut = NULL;
    if (fb_modal_subset(*out, ids, nid, &cut, &fe_err) != FB_OK)
      st = fr_error_from_fb(err, &fe_err);
    if (st == FR_OK && s->host.modes_store) s->host.modes_store(sb->variant, cut, s->host.user);
    fb_modal_free(*out);
    *out = cut;
  }
  fb_bdf_free(deck);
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

/* A body variant needs the deck: a modal file's modes cannot be scaled. */
static frStatus fr_body_variant_file(const frScenario *s, const char *file, frError *err) {
  const frScnBody *sb = &s->body;
  if (!file || sb->nscale_E + sb->nscale_section == 0) return FR_OK;
  const frScnScale *sc = sb->nscale_E ? sb->scale_E : sb->scale_section;
  return fr_error_set(err, FR_ERR_INPUT,
                      "%s: %s: expected the body model as a deck (body.model a .bdf, without "
                      "body.modal) to scale its groups, found the modal file %s",
                      sc->at, sb->nscale_E ? "body.scale_E" : "body.scale_section", file);
}

/* A flexible case's body source: the vehicle must have a body section; *file gets its modal
 * file, or NULL for a deck (the modes solved). */
static frStatus fr_body_source(const frCase *c, const char **file, frError *err) {
  const frScenario *s = &c->s;
  const frBodyRef *b = &c->model->body;
  if (!b->on)
    return fr_error_set(err, FR_ERR_INPUT,
                        "%s: body.type: expected rigid: the vehicle %s has no body section "
                        "(body.model, body.mounts, body.points) to make flexible",
                        s->body.at_type, c->model->path);
  *file = b->model_fbm ? b->model : b->modal[0] ? b->modal : NULL;
  return fr_body_variant_file(s, *file, err);
}

frStatus fr_case_body_check(frCase *c, frError *err) {
  frScenario *s = &c->s;
  const frBodyRef *b = &c->model->body;
  const char *file = NULL;
  if (!s->body.flexible) return FR_OK;
  frStatus st = fr_body_source(c, &file, err);
  if (st != FR_OK || file || s->body.nscale_E + s->body.nscale_section == 0) return st;
  fbError fe_err;
  fb_error_clear(&fe_err);
  fbBdfDeck *deck = NULL;
  if (fb_bdf_load(b->model, &deck, &fe_err) != FB_OK) return fr_error_from_fb(err, &fe_err);
  st = fr_body_groups(&s->body, deck, b->model, err);
  fb_bdf_free(deck);
  return st;
}

frStatus fr_case_body(frCase *c, frError *err) {
  frScenario *s = &c->s;
  const frBodyRef *b = &c->model->body;
  if (!s->body.flexible) return FR_OK;
  const char *file = NULL;
  frStatus st = fr_body_source(c, &file, err);
  if (st != FR_OK) return st;
  /* shapes at the nodes the vehicle couples or measures at only */
  int ids[FR_BODY_NODE_MAX];
  size_t n = fr_vehicle_model_body_nodes(c->model, ids);
  fbModal *m = NULL;
  st = file ? fr_body_file(s, file, &m, err) : fr_body_solve(s, b, ids, n, &m, err);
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
