/* The flexible chassis: the ODE chassis carries the body model's mass, centre of mass and
 * inertia (the rigid motion, mean axes); flexbody's modal body adds the elastic modal
 * coordinates q, u = Phi q in the chassis frame. Each top mount bushing joins the strut rod
 * to the deformed mount node (body.mount_rotation coupled: translation and rotation of the
 * node's shapes; rigid, the default: its translations, the bushing's rotational rows acting
 * between the rod and the rigid chassis alone, their rates two orders below the translational
 * ones): its load acts on the rod and, reversed, on the chassis in ODE (sim_suspension.c), and
 * through Phi_m^T on the modal equations, where it depends on q inside the update over the
 * step (the rod's motion linear over it). Each body.attachments node (a lower-arm pivot) is coupled
 * the same way: the pivot bushing joins the arm to the deformed node, its load acts on the arm and,
 * reversed, on the chassis in ODE and on the modal equations through Phi_a^T. The tie rods',
 * toe links' and anti-roll bars' body.attachments are one-way: their load on the chassis
 * (the link's ODE joint reaction, the bar's drop-link force) acts on the rigid chassis in ODE
 * as before and, as a point load at the node (first-order hold over the step), on the
 * elastic modes; the joint's chassis anchor does not follow the deformation. A coil-over's
 * chassis end (a corner without a top mount: its mount node at damper_upper) carries no
 * bushing: the end follows the deformed node (fr_seat_point: its elastic motion after the
 * last update) and the unit's force (spring, damper and stops along it) acts on the rigid
 * chassis in ODE and as a point load at the node on the modes, as a one-way load does: a
 * two-way coupling, staggered by the step. Stage "body"
 * advances q after the world step; the measurement points report rigid + elastic motion. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "flexride/flex.h"
#include "vehicle_internal.h"

/* Elastic motion of point j (mount or measurement point) in the world: R u, and the rate
 * w x (R u) + R du; a measurement point's u (and a coil-over mount's) from the body when
 * asked (the step updates the held attachments' alone). */
static void fr_flex_point_world(const frVehicle *v, size_t j, const double r0[3], double pos[3],
                                double vel[3]) {
  const double *u = v->flex.disp + 6 * j, *du = v->flex.vel + 6 * j;
  double up[6]; /* a coil-over's mount slot holds no DOF: its node's motion asked for too */
  if (j >= FR_CORNER_COUNT + v->flex.nattach ||
      (j < FR_CORNER_COUNT && !v->model->corner[j].ops->top_mount)) {
    fb_modal_body_point_motion(v->flex.mb, j, up, up + 3, NULL);
    u = up, du = up + 3;
  }
  double r[3] = {r0[0] + u[0], r0[1] + u[1], r0[2] + u[2]}, q[3], dq[3];
  const double *x = v->d.body[FR_BODY_CHASSIS].pos, *R = v->d.rot[FR_BODY_CHASSIS];
  const double *lv = v->d.body[FR_BODY_CHASSIS].lvel, *w = v->d.body[FR_BODY_CHASSIS].avel;
  fr_ode_rot(R, r, q);
  fr_ode_rot(R, du, dq);
  for (int k = 0; k < 3; k++)
    pos[k] = x[k] + q[k];
  vel[0] = lv[0] + w[1] * q[2] - w[2] * q[1] + dq[0];
  vel[1] = lv[1] + w[2] * q[0] - w[0] * q[2] + dq[1];
  vel[2] = lv[2] + w[0] * q[1] - w[1] * q[0] + dq[2];
}

/* The body point function of a flexible chassis: the mounts (ids 0..3) and the measurement
 * points at pose o (r0 + Phi q); the points come after the attachments' slots. */
static void fr_flex_point_fn(const frVehicle *v, int id, const double r0[3], double pos[3],
                             double vel[3], void *user) {
  (void)user;
  size_t j = (size_t)id < FR_CORNER_COUNT ? (size_t)id : (size_t)id + v->flex.nattach;
  fr_flex_point_world(v, j, r0, pos, vel);
}

const double *fr_flex_mount_motion(frVehicle *v, int i, double u[12]) {
  if (!v->flex.mb) return NULL;
  memcpy(u, v->flex.disp + 6 * i, 6 * sizeof *u);
  memcpy(u + 6, v->flex.vel + 6 * i, 6 * sizeof *u);
  return u;
}

/* The attachments' elastic displacement and rate after an update (the measurement points'
 * are computed when asked for: fr_flex_point_world, fr_vehicle_flex_point). */
static void fr_flex_motion(frVehicle *v) {
  fb_modal_body_attach_motion(v->flex.mb, v->flex.disp, v->flex.vel);
}

/* The strut rods' ends relative to the undeformed mounts now (after the world step), and
 * the arm pivots' relative to their undeformed attachment nodes. */
static void fr_flex_ends(const frVehicle *v, double *r, double *w) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    double pb[3], vb[3], pr[3];
    if (!v->model->corner[i].ops->top_mount) { /* a coil-over's end: a one-way load there */
      memset(r + 6 * i, 0, 6 * sizeof *r), memset(w + 6 * i, 0, 6 * sizeof *w);
      continue;
    }
    fr_vehicle_point(v, FR_BODY_CHASSIS, v->geo.c[i].r_mount, pb, vb);
    fr_bushing_rel(v, pb, vb, v->geo.c[i].seat_body[0], v->geo.c[i].r_seat[0], r + 6 * i, w + 6 * i,
                   pr);
  }
  for (size_t a = 0; a < v->flex.nattach; a++) {
    const frBodyAttach *at = &v->model->body.attach[v->flex.slot_attach[a]];
    const frCornerGeom *g = &v->geo.c[at->corner];
    int k = at->hp == FR_HP_LCA_REAR;
    size_t j = FR_CORNER_COUNT + a;
    double pb[3], vb[3], pr[3];
    fr_vehicle_point(v, FR_BODY_CHASSIS, g->r_piv_chassis[k], pb, vb);
    fr_bushing_rel(v, pb, vb, fr_body_index(at->corner, FR_ROLE_LCA), g->r_piv_lca[k], r + 6 * j,
                   w + 6 * j, pr);
  }
}

static frStatus fr_flex_fail(const fbError *fe, frError *err) {
  frStatus st = fr_error_from_fb(err, fe);
  if (fe->status == FB_ERR_NUMERIC)
    st = fr_error_set(err, FR_ERR_DIVERGED, "flexible body: %.900s", fe->msg);
  return st;
}

/* The body.attachments entry of point j, a bushing slot or an appended load point. */
static size_t fr_flex_point_attach(const frVehicleFlex *f, size_t j) {
  if (j < FR_CORNER_COUNT + f->nattach) return f->slot_attach[j - FR_CORNER_COUNT];
  for (size_t l = 0; l < f->nload; l++)
    if (f->load_point[l] == j && f->load_attach[l] != FR_FLEX_LOAD_COILOVER)
      return f->load_attach[l];
  return 0; /* not reached: every point past the measurement points is a load's */
}

/* The one-way loads into load (chassis frame, 6 per point): each coil-over's force on the
 * chassis at its mount node (a corner without a top mount: v->d.c[i].w_mount, the force stage's),
 * each link's force on the chassis at its inner joint (world, per corner: link_w) and each
 * anti-roll bar's drop-link force on the chassis (v->d.arb_force). */
static void fr_flex_loads(frVehicle *v, const double link_w[FR_CORNER_COUNT][3], double *load) {
  frVehicleFlex *f = &v->flex;
  const double *R = v->d.rot[FR_BODY_CHASSIS];
  for (size_t l = 0; l < f->nload; l++)
    memset(load + 6 * f->load_point[l], 0, 6 * sizeof *load);
  for (size_t l = 0; l < f->nload; l++) {
    double F[3] = {0.0, 0.0, 0.0}, *dst = load + 6 * f->load_point[l];
    if (f->load_attach[l] == FR_FLEX_LOAD_COILOVER) { /* point i: corner i's mount node */
      fr_ode_rot_t(R, v->d.c[f->load_point[l]].w_mount.f, F);
      for (int k = 0; k < 3; k++)
        dst[k] += F[k];
      continue;
    }
    const frBodyAttach *at = &v->model->body.attach[f->load_attach[l]];
    if (at->hp == FR_HP_LINK_INNER) {
      fr_ode_rot_t(R, link_w[at->corner], F);
    } else { /* the bar: -f along the chassis z at the left link, +f at the right */
      double fa = v->d.arb_force[at->corner / 2];
      F[2] = at->corner % 2 ? fa : -fa;
    }
    for (int k = 0; k < 3; k++)
      dst[k] += F[k];
  }
}

/* The links' reactions on the chassis after the world step: their ODE joints' feedback (the
 * chassis is body 1 of each; the force acts at its anchor, the inner joint). */
static void fr_flex_link_feedback(const frVehicle *v, double link_w[FR_CORNER_COUNT][3]) {
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    for (int k = 0; k < 3; k++)
      link_w[i][k] = v->flex.link_fb[i].f1[k];
}

void fr_flex_static_loads(frVehicle *v, const double link_w[FR_CORNER_COUNT][3]) {
  if (v->flex.mb && v->flex.nload) fr_flex_loads(v, link_w, v->flex.load0);
}

/* The elastic deflection beyond which a body has diverged (a car body's is below 1 mm). */
#define FR_FLEX_MAX_DEFLECTION 0.05 /* [m] */

/* After the update: every attachment's elastic deflection finite and below the bound, else
 * the one furthest beyond it is named, with the coordinate of the largest |q| (a diverging
 * body diverges at its attachments). */
static frStatus fr_flex_check(const frVehicle *v, double t, frError *err) {
  const frVehicleFlex *f = &v->flex;
  size_t worst = 0;
  double e = 0.0;
  for (size_t j = 0; j < FR_CORNER_COUNT + f->nattach; j++) {
    const double *u = f->disp + 6 * j;
    double d = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (!isfinite(d)) d = INFINITY;
    if (d > e) e = d, worst = j;
  }
  if (e <= FR_FLEX_MAX_DEFLECTION) return FR_OK;
  const double *q = fb_modal_body_q(f->mb);
  size_t kq = 0, nq = fb_modal_body_nq(f->mb);
  for (size_t k = 1; k < nq; k++)
    if (!(fabs(q[k]) <= fabs(q[kq]))) kq = k;
  char what[96];
  const frBodyRef *br = &v->model->body;
  size_t na = FR_CORNER_COUNT + f->nattach;
  if (worst < FR_CORNER_COUNT)
    snprintf(what, sizeof what, "the %s mount (node %d)", fr_corner_name((int)worst),
             br->mount[worst]);
  else if (worst < na || worst >= na + v->model->npoint) {
    const frBodyAttach *at = &br->attach[fr_flex_point_attach(f, worst)];
    snprintf(what, sizeof what, "the %s %s attachment (node %d)", fr_corner_name(at->corner),
             v->model->corner[at->corner].ops->hp_names[at->hp], at->node);
  } else
    snprintf(what, sizeof what, "%s (node %d)", v->model->point[worst - na].name,
             br->point[worst - na]);
  return fr_error_set(err, FR_ERR_DIVERGED,
                      "flexible body diverged at t = %.6f s: %s deflects %.3g m (bound %g m); "
                      "the largest modal coordinate is mode %zu at %.4g Hz",
                      t, what, e, FR_FLEX_MAX_DEFLECTION, fb_modal_body_mode(f->mb, kq) + 1,
                      fb_modal_body_freq_hz(f->mb, kq));
}

frStatus fr_stage_body(frVehicle *v, const frStepArgs *a, frError *err) {
  frVehicleFlex *f = &v->flex;
  if (!f->mb || a->h <= 0.0) return FR_OK;
  fr_flex_ends(v, f->r1, f->v1);
  if (f->nload) {
    double link_w[FR_CORNER_COUNT][3];
    fr_flex_link_feedback(v, link_w);
    fr_flex_loads(v, (const double(*)[3])link_w, f->load1);
  }
  const double *l0 = f->nload ? f->load0 : NULL, *l1 = f->nload ? f->load1 : NULL;
  fbError fe;
  fb_error_clear(&fe);
  fbStatus s;
  if (f->settle) {
    s = fb_modal_body_static(f->mb, f->r1, l1, &fe);
  } else {
    fbModalBodyInput in = {f->r0, f->v0, f->r1, f->v1, l0, l1};
    s = fb_modal_body_step(f->mb, a->t, a->h, &in, &fe);
  }
  if (s != FB_OK) return fr_flex_fail(&fe, err);
  if (f->nload) memcpy(f->load0, f->load1, sizeof f->load0); /* the next step's start */
  fr_flex_motion(v);
  return fr_flex_check(v, a->t + a->h, err);
}

/* The lower-arm pivot bushings' slots (4 ..) into att, and their attachments' order. */
static size_t fr_flex_slots(frVehicle *v, fbModalAttach *att) {
  const frVehicleModel *vm = v->model;
  size_t nb = 0;
  memset(v->flex.lca_slot, 0, sizeof v->flex.lca_slot);
  for (size_t a = 0; a < vm->body.nattach && !vm->rigid_joints; a++) {
    const frBodyAttach *at = &vm->body.attach[a]; /* ideal joints: no pivot bushings */
    if (at->hp != FR_HP_LCA_FRONT && at->hp != FR_HP_LCA_REAR) continue;
    const frBushingModel *b = &vm->corner[at->corner].lca_bushing;
    size_t j = FR_CORNER_COUNT + nb;
    att[j].node = at->node;
    fb_modal_attach_axes(&att[j], (const double(*)[3])v->geo.c[at->corner].R_lca, b->k, b->c);
    v->flex.lca_slot[at->corner][at->hp == FR_HP_LCA_REAR] = (int)j + 1;
    v->flex.slot_attach[nb++] = a;
  }
  return nb;
}

/* The one-way loads' points: a point of the same node (a mount, a bushing slot, a measurement
 * point or an earlier load's), else one appended to the outputs ids (nout of them so far);
 * each link's ODE joint reports its reaction. Returns the outputs. */
static size_t fr_flex_load_points(frVehicle *v, size_t nb, int *ids, size_t nout) {
  const frVehicleModel *vm = v->model;
  frVehicleFlex *f = &v->flex;
  f->nload = 0;
  for (int i = 0; i < FR_CORNER_COUNT; i++) /* a coil-over's chassis end: its mount node */
    if (!vm->corner[i].ops->top_mount)
      f->load_attach[f->nload] = FR_FLEX_LOAD_COILOVER, f->load_point[f->nload++] = (size_t)i;
  for (size_t a = 0; a < vm->body.nattach; a++) {
    const frBodyAttach *at = &vm->body.attach[a];
    if (at->hp != FR_HP_LINK_INNER && at->hp != FR_HP_ARB_LINK) continue;
    size_t p = SIZE_MAX, na = FR_CORNER_COUNT + nb;
    for (size_t j = 0; j < na + nout && p == SIZE_MAX; j++) {
      int node = j < FR_CORNER_COUNT ? vm->body.mount[j]
                 : j < na            ? vm->body.attach[f->slot_attach[j - FR_CORNER_COUNT]].node
                                     : ids[j - na];
      if (node == at->node) p = j;
    }
    if (p == SIZE_MAX) ids[nout] = at->node, p = na + nout++;
    if (at->hp == FR_HP_LINK_INNER)
      fr_vehicle_link_feedback(v, at->corner, &f->link_fb[at->corner]);
    f->load_attach[f->nload] = a, f->load_point[f->nload++] = p;
  }
  return nout;
}

frStatus fr_vehicle_flex_attach(frVehicle *v, const fbModal *m, const fbModalBodyOptions *opt,
                                frError *err) {
  const frVehicleModel *vm = v->model;
  if (!vm->body.on)
    return fr_error_set(err, FR_ERR_USAGE,
                        "flexible body: the vehicle %s has no body section (body.model, "
                        "body.mounts, body.points)",
                        vm->path);
  if (v->flex.mb) return fr_error_set(err, FR_ERR_USAGE, "flexible body: already attached");
  fbModalAttach att[FR_FLEX_SLOTS];
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    const frBushingModel *b = &vm->corner[i].top_mount;
    double k[6], c[6]; /* body.mount_rotation rigid: the rotational rows off the modes */
    int nk = vm->body.mount_rotation == FR_MOUNT_ROT_RIGID ? 3 : 6;
    if (!vm->corner[i].ops->top_mount) nk = 0; /* a coil-over: no bushing, a one-way load */
    for (int d = 0; d < 6; d++)
      k[d] = d < nk ? b->k[d] : 0.0, c[d] = d < nk ? b->c[d] : 0.0;
    att[i].node = vm->body.mount[i]; /* the bushing frame's rows in the chassis frame */
    fb_modal_attach_axes(&att[i], (const double(*)[3])v->geo.c[i].R_mount, k, c);
  }
  size_t na = fr_flex_slots(v, att);
  int ids[FR_POINT_MAX + FR_ATTACH_MAX];
  memcpy(ids, vm->body.point, vm->npoint * sizeof *ids);
  size_t nout = fr_flex_load_points(v, na, ids, vm->npoint);
  v->flex.nattach = na;
  memset(v->flex.load0, 0, sizeof v->flex.load0);
  memset(v->flex.load1, 0, sizeof v->flex.load1);
  fbModalBodyOptions o = *opt;
  o.attach = att, o.nattach = FR_CORNER_COUNT + na, o.rigid = 0;
  o.on_demand = 1; /* each step needs q and q' alone */
  o.step_cutoff_hz = vm->body.dynamic_cutoff_hz;
  o.single_step = vm->body.step_precision == FR_STEP_PREC_SINGLE;
  o.held_dofs_only = vm->body.mount_rotation == FR_MOUNT_ROT_RIGID; /* its rows off the step */
  o.output_ids = ids, o.noutput = nout;
  o.load_points = v->flex.load_point, o.nload_points = v->flex.nload;
  fbError fe;
  fb_error_clear(&fe);
  if (fb_modal_body_make(m, &o, &v->flex.mb, &fe) != FB_OK) return fr_error_from_fb(err, &fe);
  v->flex.npoint = FR_CORNER_COUNT + na + nout;
  fr_vehicle_set_body_point_fn(v, fr_flex_point_fn, NULL);
  fr_flex_ends(v, v->flex.r0, v->flex.v0);
  if (fb_modal_body_set(v->flex.mb, 0.0, NULL, NULL, v->flex.r0, v->flex.v0, NULL, &fe) != FB_OK) {
    frStatus st = fr_error_from_fb(err, &fe);
    fb_modal_body_free(v->flex.mb);
    v->flex.mb = NULL;
    fr_vehicle_set_body_point_fn(v, NULL, NULL);
    return st;
  }
  fr_flex_motion(v);
  return FR_OK;
}

const fbModalBody *fr_vehicle_flex_body(const frVehicle *v) { return v->flex.mb; }

frStatus fr_vehicle_flex_point(const frVehicle *v, size_t p, double u[3], double du[3],
                               double ddu[3]) {
  if (!v->flex.mb || p >= v->model->npoint) return FR_ERR_USAGE;
  size_t j = FR_CORNER_COUNT + v->flex.nattach + p;
  double m[9];
  fb_modal_body_point_motion(v->flex.mb, j, m, m + 3, ddu ? m + 6 : NULL);
  for (int k = 0; k < 3; k++) {
    if (u) u[k] = m[k];
    if (du) du[k] = m[3 + k];
    if (ddu) ddu[k] = m[6 + k];
  }
  return FR_OK;
}

void fr_vehicle_flex_settle(frVehicle *v, int on) { v->flex.settle = on; }

frStatus fr_vehicle_flex_static(frVehicle *v, frError *err) {
  if (!v->flex.mb) return FR_OK;
  fr_flex_ends(v, v->flex.r1, v->flex.v1);
  fbError fe;
  fb_error_clear(&fe);
  /* the one-way loads as the last step left them (none before a step) */
  if (fb_modal_body_static(v->flex.mb, v->flex.r1, v->flex.nload ? v->flex.load0 : NULL, &fe) !=
      FB_OK)
    return fr_flex_fail(&fe, err);
  fr_flex_motion(v);
  return FR_OK;
}

frStatus fr_flex_static_update(frVehicle *v, double *change, frError *err) {
  *change = 0.0;
  if (!v->flex.mb) return FR_OK;
  double before[FR_FLEX_SLOTS * 6];
  size_t n = (FR_MOUNT_COUNT + v->flex.nattach) * 6;
  memcpy(before, v->flex.disp, n * sizeof *before);
  frStatus st = fr_vehicle_flex_static(v, err);
  for (size_t k = 0; k < n; k++)
    *change = fmax(*change, fabs(v->flex.disp[k] - before[k]));
  return st == FR_OK ? fr_flex_check(v, 0.0, err) : st; /* a body too soft: its bound */
}

/* The one-way loads' share of the state: the last step's loads (6 per point), where any. */
static size_t fr_flex_load_size(const frVehicle *v) {
  return v->flex.nload ? 6 * fb_modal_body_npoint(v->flex.mb) : 0;
}

size_t fr_flex_state_size(const frVehicle *v) {
  return v->flex.mb ? fb_modal_body_state_size(v->flex.mb) + fr_flex_load_size(v) : 0;
}

void fr_flex_state_save(const frVehicle *v, double *x) {
  if (!v->flex.mb) return;
  fb_modal_body_state_get(v->flex.mb, x);
  memcpy(x + fb_modal_body_state_size(v->flex.mb), v->flex.load0, fr_flex_load_size(v) * sizeof *x);
}

void fr_flex_state_restore(frVehicle *v, const double *x) {
  if (!v->flex.mb) return;
  fbError fe;
  memcpy(v->flex.load0, x + fb_modal_body_state_size(v->flex.mb), fr_flex_load_size(v) * sizeof *x);
  /* a saved state is finite: the run's divergence checks stop before one is not */
  if (fb_modal_body_state_set(v->flex.mb, x, &fe) == FB_OK) fr_flex_motion(v);
}
