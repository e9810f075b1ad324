/* Assembly of the vehicle on ODE from its model: the chassis and, per corner, the bodies and
 * joints its template's build op makes (corner_*.c) from the helpers here (lower arm on a
 * revolute or bushings with its ball joint, an arm revolute, tie rod or toe link as a fixed
 * distance, wheel). The wheel's mass and transverse inertia ride on the
 * knuckle; its spin about the bearing is a state of its own (sim_tire.c), which keeps the
 * wheel revolutes out of ODE's constraint solve. Also the body points of the chassis (top
 * mounts, measurement points), and the rigid body-point function. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vehicle_internal.h"

static dBodyID fr_make_body(dWorldID w, const frBodyModel *b, const double off[3]) {
  dBodyID id = dBodyCreate(w);
  dMass m;
  dMassSetZero(&m);
  dMassSetParameters(&m, b->mass, 0, 0, 0, b->inertia[0], b->inertia[1], b->inertia[2],
                     b->products[0], b->products[1], b->products[2]);
  dBodySetMass(id, &m);
  dBodySetPosition(id, b->cg[0] + off[0], b->cg[1] + off[1], b->cg[2] + off[2]);
  return id;
}

dBodyID fr_build_body(frVehicle *v, int i, int role, const frBodyModel *b) {
  dBodyID id = fr_make_body(v->world, b, v->geo.offset);
  v->body[fr_body_index(i, role)] = id;
  return id;
}

/* Knuckle carrying the wheel: masses added, the wheel's transverse inertia (vehicle x and z)
 * moved to the common centre of mass; its spin inertia stays with the spin state. */
dBodyID fr_build_knuckle(frVehicle *v, int i) {
  const frCornerModel *c = &v->model->corner[i];
  const frBodyModel *k = &c->knuckle, *wh = &c->wheel;
  const double *off = v->geo.offset;
  dMass a, b;
  dMassSetZero(&a);
  dMassSetZero(&b);
  dMassSetParameters(&a, k->mass, 0, 0, 0, k->inertia[0], k->inertia[1], k->inertia[2], 0, 0, 0);
  dMassSetParameters(&b, wh->mass, 0, 0, 0, wh->inertia[0], 1e-6 * wh->inertia[1], wh->inertia[2],
                     0, 0, 0);
  double cg[3];
  for (int j = 0; j < 3; j++)
    cg[j] = (k->mass * k->cg[j] + wh->mass * wh->cg[j]) / (k->mass + wh->mass);
  dMassTranslate(&a, k->cg[0] - cg[0], k->cg[1] - cg[1], k->cg[2] - cg[2]);
  dMassTranslate(&b, wh->cg[0] - cg[0], wh->cg[1] - cg[1], wh->cg[2] - cg[2]);
  dMassAdd(&a, &b);
  dMassTranslate(&a, -a.c[0], -a.c[1], -a.c[2]);
  dBodyID id = dBodyCreate(v->world);
  dBodySetMass(id, &a);
  dBodySetPosition(id, cg[0] + off[0], cg[1] + off[1], cg[2] + off[2]);
  v->body[fr_body_index(i, FR_ROLE_KNUCKLE)] = id;
  v->geo.c[i].spin_inertia = c->wheel.inertia[1];
  return id;
}

static void fr_world_pt(const double p[3], const double off[3], double out[3]) {
  for (int k = 0; k < 3; k++)
    out[k] = p[k] + off[k];
}

void fr_body_local(dBodyID b, const double p[3], double r[3]) {
  dVector3 v;
  dBodyGetPosRelPoint(b, p[0], p[1], p[2], v);
  for (int k = 0; k < 3; k++)
    r[k] = v[k];
}

void fr_frame_rows(const double a[3], const double b[3], const double hint[3], double R[3][3]) {
  double e[3], r1[3];
  fb_sub3(a, b, e);
  double L = fb_norm3(e);
  for (int k = 0; k < 3; k++)
    e[k] /= L;
  double d = fb_dot3(hint, e);
  for (int k = 0; k < 3; k++)
    r1[k] = hint[k] - d * e[k];
  double n = fb_norm3(r1);
  for (int k = 0; k < 3; k++)
    R[0][k] = e[k], R[1][k] = r1[k] / n;
  fb_cross3(R[0], R[1], R[2]);
}

void fr_build_keep(frVehicle *v, int i, dJointID j) {
  if (v->j[i].npart < FR_CORNER_JOINT_MAX) v->j[i].part[v->j[i].npart++] = j;
}

/* The lower arm's rocking about its ball joint pb at design (the bushings' implicit share,
 * sim_suspension.c): every body is built with the vehicle frame's axes, the chassis frame. */
static void fr_arm_rocking_geom(const frCornerModel *c, frCornerGeom *g, dBodyID lca,
                                const double pb[3], const double *pf, const double *pr) {
  dMass ml;
  dBodyGetMass(lca, &ml);
  const dReal *x = dBodyGetPosition(lca);
  double s[3] = {x[0] - pb[0], x[1] - pb[1], x[2] - pb[2]}, ss = fb_dot3(s, s);
  g->lca_mass = ml.mass;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      g->lca_Ib[a][b] = ml.I[4 * a + b] + ml.mass * ((a == b ? ss : 0.0) - s[a] * s[b]);
  for (int k = 0; k < 3; k++)
    g->lca_r[0][k] = pf[k] - pb[k], g->lca_r[1][k] = pr[k] - pb[k];
  const frBushingModel *bm = &c->lca_bushing;
  memset(g->lca_K, 0, sizeof g->lca_K), memset(g->lca_C, 0, sizeof g->lca_C);
  memset(g->lca_Kr, 0, sizeof g->lca_Kr), memset(g->lca_Cr, 0, sizeof g->lca_Cr);
  for (int a = 0; a < 3; a++) /* the bushing axes (rows of R_lca) */
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++) {
        double e = g->R_lca[a][r] * g->R_lca[a][q];
        g->lca_K[r][q] += bm->k[a] * e, g->lca_C[r][q] += bm->c[a] * e;
        g->lca_Kr[r][q] += 2.0 * bm->k[3 + a] * e, g->lca_Cr[r][q] += 2.0 * bm->c[3 + a] * e;
      }
}

void fr_build_revolute(frVehicle *v, int i, dBodyID arm, const double pf[3], const double pr[3],
                       int joint, double r_chassis[3], double r_arm[3], double axis[3]) {
  dBodyID ch = v->body[FR_BODY_CHASSIS];
  double mid[3], ax[3];
  for (int k = 0; k < 3; k++)
    mid[k] = 0.5 * (pf[k] + pr[k]), ax[k] = pf[k] - pr[k];
  double na = fb_norm3(ax);
  for (int k = 0; k < 3; k++)
    axis[k] = ax[k] / na;
  fr_body_local(ch, mid, r_chassis);
  fr_body_local(arm, mid, r_arm);
  if (!joint) return;
  dJointID j = dJointCreateHinge(v->world, 0);
  dJointAttach(j, ch, arm);
  dJointSetHingeAnchor(j, mid[0], mid[1], mid[2]);
  dJointSetHingeAxis(j, ax[0], ax[1], ax[2]);
  fr_build_keep(v, i, j);
}

void fr_build_lower_arm(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  const frCornerModel *c = &v->model->corner[i];
  frCornerGeom *g = &v->geo.c[i];
  dBodyID ch = v->body[FR_BODY_CHASSIS], lca = fr_corner_body(v, i, FR_ROLE_LCA);
  dBodyID kn = fr_corner_body(v, i, FR_ROLE_KNUCKLE);
  /* lower arm revolute about the two pivots, or two bushings there */
  const double *pf = hp[FR_HP_LCA_FRONT], *pr = hp[FR_HP_LCA_REAR];
  fr_build_revolute(v, i, lca, pf, pr, !c->lca_bushed || v->model->rigid_joints, g->r_hinge_chassis,
                    g->r_hinge_lca, g->hinge_axis);
  fr_body_local(lca, pf, g->r_piv_lca[0]);
  fr_body_local(lca, pr, g->r_piv_lca[1]);
  fr_body_local(ch, pf, g->r_piv_chassis[0]);
  fr_body_local(ch, pr, g->r_piv_chassis[1]);
  /* lower-arm bushing frame: x along the pivot axis, z up, y = z x x */
  double Rl[3][3];
  fr_frame_rows(pf, pr, (const double[3]){0, 0, 1}, Rl);
  for (int k = 0; k < 3; k++) {
    g->R_lca[0][k] = Rl[0][k];
    g->R_lca[1][k] = -Rl[2][k];
    g->R_lca[2][k] = Rl[1][k];
  }
  fr_arm_rocking_geom(c, g, lca, hp[FR_HP_LCA_BALL], pf, pr);
  dJointID ball = dJointCreateBall(v->world, 0);
  dJointAttach(ball, lca, kn);
  const double *pb = hp[FR_HP_LCA_BALL];
  dJointSetBallAnchor(ball, pb[0], pb[1], pb[2]);
  fr_build_keep(v, i, ball);
  fr_body_local(lca, pb, g->r_ball_lca);
  fr_body_local(kn, pb, g->r_ball_knuckle);
}

void fr_build_link_wheel(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  const frCornerModel *c = &v->model->corner[i];
  frCornerGeom *g = &v->geo.c[i];
  dBodyID ch = v->body[FR_BODY_CHASSIS], lca = fr_corner_body(v, i, FR_ROLE_LCA);
  dBodyID kn = fr_corner_body(v, i, FR_ROLE_KNUCKLE);
  /* tie rod or toe link: fixed distance between the body and the knuckle */
  const double *pi = hp[FR_HP_LINK_INNER], *po = hp[FR_HP_LINK_OUTER];
  v->j[i].link = dJointCreateDBall(v->world, 0);
  dJointAttach(v->j[i].link, ch, kn);
  dJointSetDBallAnchor1(v->j[i].link, pi[0], pi[1], pi[2]);
  dJointSetDBallAnchor2(v->j[i].link, po[0], po[1], po[2]);
  fr_body_local(ch, pi, g->r_link_chassis);
  fr_body_local(kn, po, g->r_link_knuckle);
  g->link_length = dJointGetDBallDistance(v->j[i].link);
  const double *pw = hp[FR_HP_WHEEL_CENTRE];
  dVector3 sk;
  dBodyVectorFromWorld(kn, c->spin[0], c->spin[1], c->spin[2], sk);
  for (int k = 0; k < 3; k++)
    g->r_spin_knuckle[k] = sk[k];
  fr_body_local(lca, hp[FR_HP_ARB_LINK], g->r_arb_lca);
  fr_body_local(kn, pw, g->r_wc_knuckle);
  fr_body_local(ch, hp[FR_HP_ARB_LINK], g->r_arb_chassis);
  fr_body_local(ch, pw, g->r_wc_chassis);
}

static void fr_corner_build(frVehicle *v, int i, const double off[3]) {
  const frCornerModel *c = &v->model->corner[i];
  double hp[FR_HP_COUNT][3];
  for (int k = 0; k < FR_HP_COUNT; k++)
    fr_world_pt(c->hp[k], off, hp[k]);
  c->ops->build(v, i, (const double(*)[3])hp);
}

void fr_body_name_of(const frVehicleModel *m, int k, char *buf, size_t size) {
  if (k == FR_BODY_CHASSIS) {
    snprintf(buf, size, "chassis");
    return;
  }
  int i = (k - 1) / FR_ROLE_MAX, r = (k - 1) % FR_ROLE_MAX;
  const frCornerOps *o = m && i < FR_CORNER_COUNT ? m->corner[i].ops : fr_corner_types[0];
  if (!o || r >= o->nrole || !o->role_names[r]) o = fr_corner_types[0];
  const char *name = r < o->nrole && o->role_names[r] ? o->role_names[r] : "body";
  snprintf(buf, size, "%s %s", fr_corner_name(i), name);
}

void fr_body_name(int k, char *buf, size_t size) { fr_body_name_of(NULL, k, buf, size); }

void fr_body_point_world(dBodyID b, const double r[3], double p[3], double vel[3]) {
  const dReal *R = dBodyGetRotation(b), *x = dBodyGetPosition(b); /* R: 3x4 row-major */
  double q[3]; /* R r, then x + R r and v + w x (R r) */
  fr_ode_rot(R, r, q);
  for (int k = 0; k < 3; k++)
    p[k] = x[k] + q[k];
  if (vel) {
    const dReal *v = dBodyGetLinearVel(b), *w = dBodyGetAngularVel(b);
    vel[0] = v[0] + w[1] * q[2] - w[2] * q[1];
    vel[1] = v[1] + w[2] * q[0] - w[0] * q[2];
    vel[2] = v[2] + w[0] * q[1] - w[1] * q[0];
  }
}

void fr_wheel_centre(const frVehicle *v, int i, double p[3], double vel[3]) {
  fr_vehicle_point(v, fr_body_index(i, FR_ROLE_KNUCKLE), v->geo.c[i].r_wc_knuckle, p, vel);
}

void fr_strut_lower_point(const frVehicle *v, int i, double p[3], double vel[3]) {
  fr_vehicle_point(v, v->geo.c[i].seat_body[1], v->geo.c[i].r_seat[1], p, vel);
}

/* A unit without a top mount (a coil-over) ends on the chassis at its mount (r_mount, body
 * point i): on a flexible body that end follows the deformed mount node. */
void fr_seat_point(const frVehicle *v, int i, int end, double p[3], double vel[3]) {
  if (end == 0 && !v->model->corner[i].ops->top_mount) {
    (void)fr_vehicle_body_point(v, i, p, vel); /* i: a mount, a valid id */
    return;
  }
  fr_vehicle_point(v, v->geo.c[i].seat_body[end], v->geo.c[i].r_seat[end], p, vel);
}

void fr_wheel_axis_left(const frVehicle *v, int i, double s[3]) {
  const double *r = v->geo.c[i].r_spin_knuckle;
  double q[3];
  fr_ode_rot(v->d.rot[fr_body_index(i, FR_ROLE_KNUCKLE)], r, q);
  double sg = v->model->corner[i].side > 0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; k++)
    s[k] = sg * q[k];
}

void fr_wheel_contact_point(const frVehicle *v, int i, double r, double p[3]) {
  double wc[3], s[3], d[3];
  fr_wheel_centre(v, i, wc, NULL);
  fr_wheel_axis_left(v, i, s);
  /* down in the wheel plane: -z less its part along the spin axis */
  double sz = s[2];
  for (int k = 0; k < 3; k++)
    d[k] = (k == 2 ? -1.0 : 0.0) + sz * s[k];
  double n = fb_norm3(d);
  for (int k = 0; k < 3; k++)
    p[k] = wc[k] + r * d[k] / n;
}

void fr_vehicle_rigid_point(const frVehicle *v, int id, const double r0[3], double pos[3],
                            double vel[3], void *user) {
  (void)id, (void)user;
  fr_vehicle_point(v, FR_BODY_CHASSIS, r0, pos, vel);
}

void fr_vehicle_bind_body(frVehicle *v, int k) {
  dBodyID b = v->body[k];
  v->ode[k].pos = dBodyGetPosition(b), v->ode[k].quat = dBodyGetQuaternion(b);
  v->ode[k].lvel = dBodyGetLinearVel(b), v->ode[k].avel = dBodyGetAngularVel(b);
  v->ode[k].rot = dBodyGetRotation(b);
  dMass dm;
  dBodyGetMass(b, &dm);
  v->ode[k].mass = dm.mass;
}

frStatus fr_vehicle_build(const frVehicleModel *m, dWorldID world, const double offset[3],
                          frVehicle **out, frError *err) {
  *out = NULL;
  if (fr_check_ode(err) != FR_OK) return err->status;
  frVehicle *v = calloc(1, sizeof *v);
  if (!v) return fr_error_set(err, FR_ERR_NOMEM, "vehicle: out of memory");
  v->model = m;
  v->world = world;
  if (offset) memcpy(v->geo.offset, offset, sizeof v->geo.offset);
  v->point_fn = fr_vehicle_rigid_point;
  v->d.damper_scale = 1.0;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (!(v->d.c[i].contact = fr_tire_work_new(&m->corner[i].tire))) {
      fr_vehicle_destroy(v);
      return fr_error_set(err, FR_ERR_NOMEM, "vehicle: out of memory");
    }
  v->body[FR_BODY_CHASSIS] = fr_make_body(world, &m->chassis, v->geo.offset);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_corner_on(m, i)) fr_corner_build(v, i, v->geo.offset);
  for (size_t p = 0; p < m->npoint; p++) {
    double q[3];
    fr_world_pt(m->point[p].r, v->geo.offset, q);
    fr_body_local(v->body[FR_BODY_CHASSIS], q, v->geo.r_point[p]);
  }
  for (int k = 0; k < FR_BODY_COUNT; k++)
    if (v->body[k]) fr_vehicle_bind_body(v, k);
  fr_vehicle_mirror(v);
  *out = v;
  return FR_OK;
}

void fr_vehicle_destroy(frVehicle *v) {
  if (!v) return;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    for (int k = 0; k < v->j[i].npart; k++)
      dJointDestroy(v->j[i].part[k]);
    if (v->j[i].link) dJointDestroy(v->j[i].link);
    if (v->j[i].hold) dJointDestroy(v->j[i].hold);
  }
  if (v->j_fix) dJointDestroy(v->j_fix);
  for (int k = FR_BODY_COUNT - 1; k >= 0; k--)
    if (v->body[k]) dBodyDestroy(v->body[k]);
  fb_modal_body_free(v->flex.mb);
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    fr_tire_work_free(v->d.c[i].contact);
  free(v);
}

dBodyID fr_vehicle_chassis(const frVehicle *v) { return v->body[FR_BODY_CHASSIS]; }
void fr_vehicle_set_body_point_fn(frVehicle *v, frBodyPointFn fn, void *user) {
  v->point_fn = fn ? fn : fr_vehicle_rigid_point;
  v->point_user = fn ? user : NULL;
}
size_t fr_vehicle_point_count(const frVehicle *v) { return v->model->npoint; }
const char *fr_vehicle_point_name(const frVehicle *v, size_t i) {
  return i < v->model->npoint ? v->model->point[i].name : NULL;
}

frStatus fr_vehicle_body_point(const frVehicle *v, int id, double pos[3], double vel[3]) {
  if (id < 0 || id >= FR_MOUNT_COUNT + (int)v->model->npoint) return FR_ERR_USAGE;
  const double *r0 =
      id < FR_MOUNT_COUNT ? v->geo.c[id].r_mount : v->geo.r_point[id - FR_MOUNT_COUNT];
  double tmp[3];
  v->point_fn(v, id, r0, pos, vel ? vel : tmp, v->point_user);
  return FR_OK;
}
