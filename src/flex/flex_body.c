/* A flexible body on a host's ODE body (flexride/flex.h): the host body carries the rigid
 * motion, flexbody's fbModalBody the elastic modal coordinates; bushings to other bodies (or
 * the world) couple them. Each attachment's other end is described to the modal body as it
 * expects: its displacement and velocity relative to the undeformed node carried by the host's
 * rigid motion, in the body frame (translation, then small rotation). The host's bodies are
 * read, and the world stepped, through the host side (flex_kinematics.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "flex_internal.h"
#include "flexbody/fb_math.h"
#include "flexride/flex.h"

typedef struct frFlexEnd {
  dBodyID other;           /* or NULL: the world */
  double local[3];         /* the end point in the other body's frame (or the world) [m] */
  double Q0[3][3];         /* the other end's orientation in the body frame at make [-] */
  double K[6][6], C[6][6]; /* body frame */
} frFlexEnd;

struct frFlexBody {
  dBodyID body;
  fbModalBody *mb;
  size_t natt, npoint;
  double (*r0)[3]; /* undeformed nodes from the centre of mass, body frame (natt + npoint) */
  frFlexEnd *end;  /* natt */
  double *r, *v;   /* other ends at the step start (natt x 6) */
  double *r1, *v1; /* and at its end */
  double *disp, *vel, *acc; /* elastic motion of every point (npoint_all x 6) */
};

/* The other end's orientation in the body frame: R_b^T R_o (the world: R_b^T). */
static void fr_end_orient(const frFlexBody *f, const frFlexEnd *e, double Q[3][3]) {
  const dReal *Rb = fr_flex_host(f->body).R;
  static const dReal I[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  const dReal *Ro = e->other ? fr_flex_host(e->other).R : I;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      Q[i][j] = Rb[i] * Ro[j] + Rb[4 + i] * Ro[4 + j] + Rb[8 + i] * Ro[8 + j];
}

/* World position and velocity of the other end of attachment a. */
static void fr_end_point(const frFlexEnd *e, double p[3], double v[3]) {
  if (!e->other) {
    memcpy(p, e->local, sizeof e->local);
    v[0] = v[1] = v[2] = 0.0;
    return;
  }
  fr_flex_host_point(e->other, e->local, p, v);
}

/* The other ends now: r, v (6 per attachment, body frame, relative to the rigid node), read
 * from the host's ODE bodies into fr_rel_motion (the vehicle's flexible chassis's adapter). */
static void fr_flex_ends(const frFlexBody *f, double *r, double *v) {
  frFlexHost hb = fr_flex_host(f->body);
  const dReal *pb = hb.p, *Rb = hb.R, *vb = hb.v, *wb = hb.w;
  for (size_t a = 0; a < f->natt; a++) {
    const frFlexEnd *e = &f->end[a];
    double pe[3], ve[3], rr[3], vr[3], pn[3], vn[3];
    fr_end_point(e, pe, ve);
    fr_ode_rot(Rb, f->r0[a], rr);
    fb_cross3(wb, rr, vr);
    for (int k = 0; k < 3; k++)
      pn[k] = pb[k] + rr[k], vn[k] = vb[k] + vr[k]; /* the undeformed node */
    frFlexHost ho = e->other ? fr_flex_host(e->other) : (frFlexHost){NULL, NULL, NULL, NULL};
    const dReal *Ro = ho.R, *wo = ho.w;
    fr_rel_motion(Rb, wb, pn, vn, Ro, wo, pe, ve, (const double(*)[3])e->Q0, r + 6 * a, v + 6 * a);
  }
}

static frStatus fr_flex_fb(frError *err, const fbError *fe) { return fr_error_from_fb(err, fe); }

static frStatus fr_flex_alloc(frFlexBody *f, size_t natt, size_t npoint, frError *err) {
  size_t nall = natt + npoint;
  f->natt = natt, f->npoint = npoint;
  f->r0 = calloc(nall ? nall : 1, sizeof *f->r0);
  f->end = calloc(natt ? natt : 1, sizeof *f->end);
  f->r = calloc(6 * (natt ? natt : 1), sizeof(double));
  f->v = calloc(6 * (natt ? natt : 1), sizeof(double));
  f->r1 = calloc(6 * (natt ? natt : 1), sizeof(double));
  f->v1 = calloc(6 * (natt ? natt : 1), sizeof(double));
  f->disp = calloc(6 * (nall ? nall : 1), sizeof(double));
  f->vel = calloc(6 * (nall ? nall : 1), sizeof(double));
  f->acc = calloc(6 * (nall ? nall : 1), sizeof(double));
  if (!f->r0 || !f->end || !f->r || !f->v || !f->r1 || !f->v1 || !f->disp || !f->vel || !f->acc)
    return fr_error_set(err, FR_ERR_NOMEM, "flexible body: out of memory");
  return FR_OK;
}

/* The undeformed node id in the body frame, from the centre of mass. */
static frStatus fr_flex_node(const fbModal *m, int id, double r0[3], frError *err) {
  long i = fb_modal_node_index(m, id);
  if (i < 0)
    return fr_error_set(err, FR_ERR_INPUT,
                        "flexible body: node %d has no shapes in the modal model", id);
  for (int k = 0; k < 3; k++)
    r0[k] = m->xyz[3 * (size_t)i + (size_t)k] - m->mass.cg[k];
  return FR_OK;
}

/* Attachment a's other end placed where the node is now, and its bushing in the body frame. */
static void fr_flex_end_make(frFlexBody *f, const frFlexAttach *at, size_t a, fbModalAttach *ma) {
  frFlexEnd *e = &f->end[a];
  frFlexHost hb = fr_flex_host(f->body);
  const dReal *pb = hb.p, *Rb = hb.R;
  double rr[3], pw[3];
  fr_ode_rot(Rb, f->r0[a], rr);
  for (int k = 0; k < 3; k++)
    pw[k] = pb[k] + rr[k];
  e->other = at->other;
  if (e->other) {
    fr_flex_host_local(e->other, pw, e->local);
  } else {
    memcpy(e->local, pw, sizeof pw);
  }
  fr_end_orient(f, e, e->Q0);
  double R[3][3];
  int zero = 1;
  for (int i = 0; i < 9; i++)
    zero &= at->R[i / 3][i % 3] == 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      R[i][j] = zero ? (i == j) : at->R[i][j];
  ma->node = at->node;
  fb_modal_attach_axes(ma, (const double(*)[3])R, at->k, at->c);
  memcpy(e->K, ma->K, sizeof e->K);
  memcpy(e->C, ma->C, sizeof e->C);
}

frStatus fr_flex_make(dBodyID body, const fbModal *m, const fbModalBodyOptions *opt,
                      const frFlexAttach *att, size_t natt, const int *point_ids, size_t npoint,
                      frFlexBody **out, frError *err) {
  *out = NULL;
  frFlexBody *f = calloc(1, sizeof *f);
  if (!f) return fr_error_set(err, FR_ERR_NOMEM, "flexible body: out of memory");
  f->body = body;
  fbModalAttach *ma = calloc(natt ? natt : 1, sizeof *ma);
  frStatus st = ma ? fr_flex_alloc(f, natt, npoint, err)
                   : fr_error_set(err, FR_ERR_NOMEM, "flexible body: out of memory");
  for (size_t a = 0; a < natt && st == FR_OK; a++)
    st = fr_flex_node(m, att[a].node, f->r0[a], err);
  for (size_t p = 0; p < npoint && st == FR_OK; p++)
    st = fr_flex_node(m, point_ids[p], f->r0[natt + p], err);
  for (size_t a = 0; a < natt && st == FR_OK; a++)
    fr_flex_end_make(f, &att[a], a, &ma[a]);
  if (st == FR_OK) {
    fbModalBodyOptions o = *opt;
    o.attach = ma, o.nattach = natt, o.output_ids = point_ids, o.noutput = npoint, o.rigid = 0;
    fbError fe;
    fb_error_clear(&fe);
    if (fb_modal_body_make(m, &o, &f->mb, &fe) != FB_OK) st = fr_flex_fb(err, &fe);
  }
  if (st == FR_OK) {
    fr_flex_ends(f, f->r, f->v);
    fbError fe;
    fb_error_clear(&fe);
    if (fb_modal_body_set(f->mb, 0.0, NULL, NULL, f->r, f->v, NULL, &fe) != FB_OK)
      st = fr_flex_fb(err, &fe);
  }
  free(ma);
  if (st != FR_OK) {
    fr_flex_free(f);
    return st;
  }
  *out = f;
  return FR_OK;
}

void fr_flex_free(frFlexBody *f) {
  if (!f) return;
  fb_modal_body_free(f->mb);
  free(f->r0), free(f->end), free(f->r), free(f->v), free(f->r1), free(f->v1);
  free(f->disp), free(f->vel), free(f->acc);
  free(f);
}

/* Wrench of attachment a on the body, body frame, from the other end (r, v) and the elastic
 * motion of its node. */
static void fr_flex_wrench(const frFlexBody *f, size_t a, const double *r, const double *v,
                           double w[6]) {
  const frFlexEnd *e = &f->end[a];
  const double *u = f->disp + 6 * a, *du = f->vel + 6 * a;
  for (int i = 0; i < 6; i++) {
    double s = 0.0;
    for (int j = 0; j < 6; j++)
      s += e->K[i][j] * (r[6 * a + j] - u[j]) + e->C[i][j] * (v[6 * a + j] - du[j]);
    w[i] = s;
  }
}

frStatus fr_flex_forces(frFlexBody *f, frError *err) {
  (void)err;
  fr_flex_ends(f, f->r, f->v);
  fb_modal_body_motion(f->mb, f->disp, f->vel, f->acc);
  frFlexHost hb = fr_flex_host(f->body);
  const dReal *pb = hb.p, *Rb = hb.R;
  for (size_t a = 0; a < f->natt; a++) {
    double w[6], F[3], M[3], x[3], xw[3];
    fr_flex_wrench(f, a, f->r, f->v, w);
    fr_ode_rot(Rb, w, F);
    fr_ode_rot(Rb, w + 3, M);
    for (int k = 0; k < 3; k++)
      x[k] = f->r0[a][k] + f->disp[6 * a + k];
    fr_ode_rot(Rb, x, xw);
    for (int k = 0; k < 3; k++)
      xw[k] += pb[k];
    fr_ode_add_load(f->body, F, xw, M);
    if (f->end[a].other) {
      const double Fo[3] = {-F[0], -F[1], -F[2]}, Mo[3] = {-M[0], -M[1], -M[2]};
      fr_ode_add_load(f->end[a].other, Fo, xw, Mo);
    }
  }
  return FR_OK;
}

frStatus fr_flex_advance(frFlexBody *f, double t, double h, frError *err) {
  fr_flex_ends(f, f->r1, f->v1);
  fbModalBodyInput in = {f->r, f->v, f->r1, f->v1, NULL, NULL};
  fbError fe;
  fb_error_clear(&fe);
  if (fb_modal_body_step(f->mb, t, h, &in, &fe) != FB_OK) {
    frStatus st = fr_flex_fb(err, &fe);
    if (fe.status == FB_ERR_NUMERIC) err->status = st = FR_ERR_DIVERGED;
    return st;
  }
  fb_modal_body_motion(f->mb, f->disp, f->vel, f->acc);
  return FR_OK;
}

/* The step as a stage list on the vehicle's runner: the loads onto the bodies, the world
 * step (its failure an error), the modal advance. */
enum { FR_FLEX_STAGE_FORCES, FR_FLEX_STAGE_WORLD, FR_FLEX_STAGE_ADVANCE, FR_FLEX_STAGE_COUNT };
typedef struct frFlexStep {
  frFlexBody *f;
  dWorldID world;
} frFlexStep;

static frStatus fr_flex_stage(void *obj, int s, const frStepArgs *a, frError *err) {
  frFlexStep *x = obj;
  if (s == FR_FLEX_STAGE_FORCES) return fr_flex_forces(x->f, err);
  if (s == FR_FLEX_STAGE_ADVANCE) return fr_flex_advance(x->f, a->t, a->h, err);
  return fr_flex_world_step(x->world, a->t, a->h, err);
}
static int fr_flex_stage_timer(int s) {
  return s == FR_FLEX_STAGE_ADVANCE ? FR_TIMER_BODY : FR_TIMER_ODE;
}
static const frStageList fr_flex_stages = {FR_FLEX_STAGE_COUNT, fr_flex_stage, fr_flex_stage_timer};

frStatus fr_flex_step(frFlexBody *f, dWorldID world, double t, double h, frError *err) {
  frFlexStep x = {f, world};
  frStepArgs a = {NULL, t, h};
  return fr_stage_list_run(&fr_flex_stages, &x, (1u << FR_FLEX_STAGE_COUNT) - 1u, &a, NULL, err);
}

frStatus fr_flex_static(frFlexBody *f, frError *err) {
  fr_flex_ends(f, f->r, f->v);
  fbError fe;
  fb_error_clear(&fe);
  if (fb_modal_body_static(f->mb, f->r, NULL, &fe) != FB_OK) return fr_flex_fb(err, &fe);
  fb_modal_body_motion(f->mb, f->disp, f->vel, f->acc);
  return FR_OK;
}

frStatus fr_flex_point(const frFlexBody *f, size_t i, double pos[3], double vel[3], double u[3],
                       double du[3], double ddu[3]) {
  if (i >= f->npoint)
    return fr_error_set(NULL, FR_ERR_USAGE, "flexible body: no output point %zu", i);
  size_t j = f->natt + i;
  const double *d = f->disp + 6 * j, *dv = f->vel + 6 * j, *da = f->acc + 6 * j;
  frFlexHost hb = fr_flex_host(f->body);
  const dReal *pb = hb.p, *Rb = hb.R, *vb = hb.v, *wb = hb.w;
  double x[3], xw[3], dvw[3], wbw[3] = {wb[0], wb[1], wb[2]}, wx[3];
  for (int k = 0; k < 3; k++)
    x[k] = f->r0[j][k] + d[k];
  fr_ode_rot(Rb, x, xw);
  fr_ode_rot(Rb, dv, dvw);
  fb_cross3(wbw, xw, wx);
  for (int k = 0; k < 3; k++) {
    if (pos) pos[k] = pb[k] + xw[k];
    if (vel) vel[k] = vb[k] + wx[k] + dvw[k];
    if (u) u[k] = d[k];
    if (du) du[k] = dv[k];
    if (ddu) ddu[k] = da[k];
  }
  return FR_OK;
}

frStatus fr_flex_attach_wrench(const frFlexBody *f, size_t a, double force[3], double moment[3]) {
  if (a >= f->natt) return fr_error_set(NULL, FR_ERR_USAGE, "flexible body: no attachment %zu", a);
  double w[6];
  fr_flex_wrench(f, a, f->r1, f->v1, w);
  const dReal *Rb = fr_flex_host(f->body).R;
  fr_ode_rot(Rb, w, force);
  fr_ode_rot(Rb, w + 3, moment);
  return FR_OK;
}

const fbModalBody *fr_flex_modal(const frFlexBody *f) { return f->mb; }
