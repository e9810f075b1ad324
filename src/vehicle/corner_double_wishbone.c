/* Corner template "double_wishbone": lower and upper A-arms, each on a revolute to the body
 * about its two pivots (the lower one on two bushings where the file has lca_bushings), ball
 * joints from both to the upright (knuckle), a tie rod from the steering rack (or, with
 * steered: false, a toe link from the body) at fixed distance to the upright, and a coil-over
 * (spring, damper, bump and rebound stops on its length) from the body to the lower arm (or,
 * with coilover_on: knuckle, to the upright);
 * wheel on a revolute to the upright. Hard points as Adams/Car names them. */
#include <math.h>
#include <string.h>

#include "vehicle_internal.h"

/* The template's own hard points and body. */
enum { FR_HP_UCA_FRONT = FR_HP_TPL0, FR_HP_UCA_REAR, FR_HP_UCA_OUTER, FR_HP_DW_END };
_Static_assert((int)FR_HP_DW_END <= (int)FR_HP_COUNT, "the upper arm's hard points fit the slots");
#define FR_ROLE_UCA FR_ROLE_TPL0

/* Its own fields of the model (frCornerModel.tpl) and of the compiled geometry
 * (frCornerGeom.tpl): the upper arm's revolute about its pivots (chassis, arm frame; axis)
 * and its ball joint (arm, knuckle frame). */
typedef struct frDwModel {
  double uca_radius; /* bodies.uca.radius (0: not given) [m] */
  int seat_role;     /* body role of damper_lower (coilover_on): FR_ROLE_LCA or FR_ROLE_KNUCKLE */
} frDwModel;
typedef struct frDwGeom {
  double r_uhinge_chassis[3], r_uhinge_uca[3], uhinge_axis[3]; /* [m, m, -] */
  double r_uball_uca[3], r_uball_knuckle[3];                   /* [m] */
} frDwGeom;
FR_CORNER_TPL_FITS(frDwModel, FR_CORNER_MODEL_TPL_SIZE);
FR_CORNER_TPL_FITS(frDwGeom, FR_CORNER_GEOM_TPL_SIZE);
static frDwModel *fr_dw_m(frCornerModel *c) { return (frDwModel *)(void *)c->tpl; }
static const frDwModel *fr_dw_mc(const frCornerModel *c) {
  return (const frDwModel *)(const void *)c->tpl;
}
static frDwGeom *fr_dw_g(frCornerGeom *g) { return (frDwGeom *)(void *)g->tpl; }
static const frDwGeom *fr_dw_gc(const frCornerGeom *g) {
  return (const frDwGeom *)(const void *)g->tpl;
}

/* The optional keys: steered (default true: the tie rod's inner end on the rack), coilover_on
 * (lca, the default, or knuckle: the body of damper_lower) and the upper arm's radius
 * bodies.uca.radius (checked against the hard points). */
static frStatus fr_dw_read(frCfg root, frCornerModel *c, frError *err) {
  int steered = 1, on = 0;
  static const char *const ons[] = {"lca", "knuckle", NULL};
  frStatus st = fr_cfg_bool(root, "steered", FR_OPTIONAL, &steered, err);
  if (st || (st = fr_cfg_choice(root, "coilover_on", FR_OPTIONAL, ons, &on, err))) return st;
  frDwModel *dm = fr_dw_m(c);
  dm->seat_role = on ? FR_ROLE_KNUCKLE : FR_ROLE_LCA;
  c->steerable = steered;
  c->link_name = steered ? "tie rod" : "toe link";
  frCfg b, u;
  if ((st = fr_cfg_map(root, "bodies", FR_REQUIRED, &b, err)) ||
      (st = fr_cfg_map(b, "uca", FR_REQUIRED, &u, err)))
    return st;
  return fr_cfg_real(u, "radius", FR_OPTIONAL, FR_BOUND_NONNEG, &dm->uca_radius, err);
}

/* Distance of p from the line through a and b, and the unit tangent of p's motion about it. */
static double fr_dw_radius(const double a[3], const double b[3], const double p[3], double t[3]) {
  double ax[3], w[3], n = fr_dist(a, b);
  for (int k = 0; k < 3; k++)
    ax[k] = (a[k] - b[k]) / n, w[k] = p[k] - b[k];
  double al = fb_dot3(ax, w);
  for (int k = 0; k < 3; k++)
    w[k] -= al * ax[k];
  double r = fb_norm3(w);
  fb_cross3(ax, w, t);
  double nt = fb_norm3(t);
  for (int k = 0; k < 3; k++)
    t[k] = nt > 0.0 ? t[k] / nt : 0.0;
  return r;
}

static void fr_dw_derive(frCornerModel *c, const int given[4]) {
  double(*hp)[3] = c->hp;
  for (int j = 0; j < 3; j++) {
    if (!given[0])
      c->lca.cg[j] = (hp[FR_HP_LCA_FRONT][j] + hp[FR_HP_LCA_REAR][j] + hp[FR_HP_LCA_BALL][j]) / 3;
    if (!given[1])
      c->knuckle.cg[j] =
          (2 * hp[FR_HP_WHEEL_CENTRE][j] + hp[FR_HP_LCA_BALL][j] + hp[FR_HP_UCA_OUTER][j]) / 4;
    if (!given[2])
      c->body[FR_ROLE_UCA].cg[j] =
          (hp[FR_HP_UCA_FRONT][j] + hp[FR_HP_UCA_REAR][j] + hp[FR_HP_UCA_OUTER][j]) / 3;
    if (!given[3]) c->wheel.cg[j] = hp[FR_HP_WHEEL_CENTRE][j];
  }
  /* the unit's travel per wheel travel: on the arm, the damper's lower end and the ball joint
     turning about the lower arm's axis, the ball's motion taken as the wheel's vertical one;
     on the upright, the lower end moving with the wheel */
  double td[3], tb[3], u[3];
  double rd = fr_dw_radius(hp[FR_HP_LCA_FRONT], hp[FR_HP_LCA_REAR], hp[FR_HP_STRUT_LOWER], td);
  double rb = fr_dw_radius(hp[FR_HP_LCA_FRONT], hp[FR_HP_LCA_REAR], hp[FR_HP_LCA_BALL], tb);
  double L = fr_dist(hp[FR_HP_STRUT_TOP], hp[FR_HP_STRUT_LOWER]);
  for (int k = 0; k < 3; k++)
    u[k] = (hp[FR_HP_STRUT_TOP][k] - hp[FR_HP_STRUT_LOWER][k]) / L;
  double r = fabs(u[2]);
  if (fr_dw_mc(c)->seat_role == FR_ROLE_LCA)
    r = rb > 0.0 && fabs(tb[2]) > 0.0 ? rd * fabs(fb_dot3(u, td)) / (rb * fabs(tb[2])) : 1.0;
  c->seat_ratio = r > 0.05 && r < 2.0 ? r : 1.0;
}

/* An arm's pivots distinct and its ball joint off their axis (on radius where given). */
static frStatus fr_dw_arm(frCfg hpm, const frCornerModel *c, const char *name, int front, int rear,
                          int ball, const char *arm, double radius, frError *err) {
  const frCornerOps *o = c->ops;
  double n = fr_dist(c->hp[front], c->hp[rear]), t[3];
  if (n < 1e-3)
    return fr_cfg_error(hpm, o->hp_names[rear], err,
                        "corner %s, joint %s pivots: expected two distinct pivots, found %g m "
                        "apart",
                        name, arm, n);
  double r = fr_dw_radius(c->hp[front], c->hp[rear], c->hp[ball], t);
  if (r < 0.05)
    return fr_cfg_error(hpm, o->hp_names[ball], err,
                        "corner %s, joint %s ball joint: expected at least 0.05 m off the %s "
                        "axis, found %g m",
                        name, arm, arm, r);
  if (radius > 0.0 && fabs(r - radius) > 1e-3)
    return fr_cfg_error(hpm, o->hp_names[ball], err,
                        "corner %s, joint %s ball joint: the %s cannot close: expected the ball "
                        "joint on its radius %g m from the pivot axis, found %g m",
                        name, arm, arm, radius, r);
  return FR_OK;
}

static frStatus fr_dw_check(frCfg hpm, const frCornerModel *c, const char *name,
                            const frCornerCheckIn *in, frError *err) {
  const frCornerOps *o = c->ops;
  const double(*hp)[3] = c->hp;
  double L = fr_dist(hp[FR_HP_STRUT_TOP], hp[FR_HP_STRUT_LOWER]), t[3];
  if (L < c->strut_min || L > c->strut_max)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_STRUT_TOP], err,
                        "corner %s, joint coil-over: expected a length within [%g, %g] m, "
                        "found %g m",
                        name, c->strut_min, c->strut_max, L);
  if (hp[FR_HP_STRUT_TOP][2] <= hp[FR_HP_STRUT_LOWER][2])
    return fr_cfg_error(hpm, o->hp_names[FR_HP_STRUT_TOP], err,
                        "corner %s, joint coil-over: expected above %s, found z = %g m", name,
                        o->hp_names[FR_HP_STRUT_LOWER], hp[FR_HP_STRUT_TOP][2]);
  frStatus st = fr_dw_arm(hpm, c, name, FR_HP_UCA_FRONT, FR_HP_UCA_REAR, FR_HP_UCA_OUTER,
                          "upper arm", fr_dw_mc(c)->uca_radius, err);
  if (st) return st;
  if (hp[FR_HP_UCA_OUTER][2] < hp[FR_HP_LCA_BALL][2] + 0.05)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_UCA_OUTER], err,
                        "corner %s, joint upper ball joint: expected at least 0.05 m above %s "
                        "(z = %g m), found z = %g m",
                        name, o->hp_names[FR_HP_LCA_BALL], hp[FR_HP_LCA_BALL][2],
                        hp[FR_HP_UCA_OUTER][2]);
  if (fr_dw_mc(c)->seat_role == FR_ROLE_LCA &&
      fr_dw_radius(hp[FR_HP_LCA_FRONT], hp[FR_HP_LCA_REAR], hp[FR_HP_STRUT_LOWER], t) < 0.02)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_STRUT_LOWER], err,
                        "corner %s, joint coil-over: expected its lower end at least 0.02 m off "
                        "the lower arm axis (on the arm), found on it",
                        name);
  return fr_corner_check_common(hpm, c, name, in, FR_HP_UCA_OUTER, err);
}

static void fr_dw_build(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  const frCornerModel *c = &v->model->corner[i];
  frCornerGeom *g = &v->geo.c[i];
  frDwGeom *dg = fr_dw_g(g);
  int seat_role = fr_dw_mc(c)->seat_role;
  dBodyID ch = v->body[FR_BODY_CHASSIS];
  dBodyID lca = fr_build_body(v, i, FR_ROLE_LCA, &c->lca), kn = fr_build_knuckle(v, i);
  dBodyID uca = fr_build_body(v, i, FR_ROLE_UCA, &c->body[FR_ROLE_UCA]);
  fr_build_lower_arm(v, i, hp);
  fr_build_revolute(v, i, uca, hp[FR_HP_UCA_FRONT], hp[FR_HP_UCA_REAR], 1, dg->r_uhinge_chassis,
                    dg->r_uhinge_uca, dg->uhinge_axis);
  const double *pu = hp[FR_HP_UCA_OUTER];
  dJointID ball = dJointCreateBall(v->world, 0);
  dJointAttach(ball, uca, kn);
  dJointSetBallAnchor(ball, pu[0], pu[1], pu[2]);
  fr_build_keep(v, i, ball);
  fr_body_local(uca, pu, dg->r_uball_uca);
  fr_body_local(kn, pu, dg->r_uball_knuckle);
  fr_build_link_wheel(v, i, hp);
  /* the coil-over from the body (damper_upper) to the lower arm or the upright (damper_lower) */
  const double *pt = hp[FR_HP_STRUT_TOP], *pl = hp[FR_HP_STRUT_LOWER];
  g->seat_body[0] = FR_BODY_CHASSIS, g->seat_body[1] = fr_body_index(i, seat_role);
  fr_body_local(ch, pt, g->r_seat[0]);
  fr_body_local(seat_role == FR_ROLE_LCA ? lca : kn, pl, g->r_seat[1]);
  memcpy(g->r_mount, g->r_seat[0], sizeof g->r_mount);
  g->kp_body = fr_body_index(i, FR_ROLE_KNUCKLE);
  memcpy(g->r_kp, dg->r_uball_knuckle, sizeof g->r_kp);
  g->mount_on = 0;
  double Rz[3][3];
  fr_frame_rows(pt, pl, (const double[3]){1, 0, 0}, Rz);
  for (int k = 0; k < 3; k++)
    g->R_mount[0][k] = Rz[1][k], g->R_mount[1][k] = Rz[2][k], g->R_mount[2][k] = Rz[0][k];
}

static void fr_dw_joints(frJointSet *s, const frVehicle *v, int i, int ideal) {
  const frCornerModel *cm = &v->model->corner[i];
  const frCornerGeom *g = &v->geo.c[i];
  const frDwGeom *dg = fr_dw_gc(g);
  int ch = FR_BODY_CHASSIS, lca = fr_body_index(i, FR_ROLE_LCA);
  int kn = fr_body_index(i, FR_ROLE_KNUCKLE), uca = fr_body_index(i, FR_ROLE_UCA);
  if (!cm->lca_bushed || ideal)
    fr_joint_revolute(s, i, "lower arm revolute", lca, g->r_hinge_lca, ch, g->r_hinge_chassis,
                      g->hinge_axis);
  fr_joint_point(s, i, "lower ball joint", kn, g->r_ball_knuckle, lca, g->r_ball_lca);
  fr_joint_revolute(s, i, "upper arm revolute", uca, dg->r_uhinge_uca, ch, dg->r_uhinge_chassis,
                    dg->uhinge_axis);
  fr_joint_point(s, i, "upper ball joint", kn, dg->r_uball_knuckle, uca, dg->r_uball_uca);
  fr_joint_dist(s, i, cm->link_name, kn, g->r_link_knuckle, ch, g->r_link_chassis, g->link_length,
                cm->steerable ? i / 2 : -1);
}

/* The coil-over's load on the body stands for the top mount's in the outputs (mount force,
 * strut force: compression +). */
static void fr_dw_forces(frVehicle *v, int i) {
  frCornerData *d = &v->d.c[i];
  double fax, e[3], pt[3];
  fr_seat_forces(v, i, &fax, e);
  fr_seat_point(v, i, 0, pt, NULL);
  for (int k = 0; k < 3; k++) {
    d->w_mount.f[k] = fax * e[k], d->w_mount.t[k] = 0.0, d->w_mount.p[k] = pt[k];
    d->out.mount_force[k] = d->w_mount.f[k], d->out.mount_torque[k] = 0.0;
  }
  fr_lca_bushings(v, i);
  d->out.strut_force = -fb_dot3(d->out.mount_force, e);
}

/* The coil-over between the body and the lower arm or the upright: its spring and damper
 * on the wheel, the upright and wheel moving with it (rates at the wheel: the unit's times
 * its travel per wheel travel squared). The arms' own shares of the moving mass are left out
 * (a lower bound on it, so the step's bound errs safe). No top mount. */
static int fr_dw_step_elems(const frCornerModel *c, int rigid_joints, frStepElem *e) {
  (void)rigid_joints;
  double r2 = c->seat_ratio * c->seat_ratio;
  e[0] =
      (frStepElem){"coil-over spring and damper, on the wheel and upright (rates at the wheel)",
                   r2 * c->spring.rate, r2 * c->damper.slope_max, c->knuckle.mass + c->wheel.mass};
  return 1;
}

const frCornerOps fr_corner_double_wishbone_ops = {
    .name = "double_wishbone",
    .hp_names = {[FR_HP_WHEEL_CENTRE] = "wheel_centre",
                 [FR_HP_LCA_FRONT] = "lca_front",
                 [FR_HP_LCA_REAR] = "lca_rear",
                 [FR_HP_LCA_BALL] = "lca_outer",
                 [FR_HP_STRUT_TOP] = "damper_upper",
                 [FR_HP_STRUT_LOWER] = "damper_lower",
                 [FR_HP_LINK_INNER] = "tierod_inner",
                 [FR_HP_LINK_OUTER] = "tierod_outer",
                 [FR_HP_ARB_LINK] = "arb_link",
                 [FR_HP_UCA_FRONT] = "uca_front",
                 [FR_HP_UCA_REAR] = "uca_rear",
                 [FR_HP_UCA_OUTER] = "uca_outer"},
    .link_name = "tie rod",
    .unit_key = "coilover",
    .steerable = 1,
    .nrole = 3,
    .role_names = {"lower arm", "knuckle", "upper arm"},
    .body_keys = {"lca", "knuckle", "uca"},
    .read = fr_dw_read,
    .derive = fr_dw_derive,
    .check = fr_dw_check,
    .build = fr_dw_build,
    .joints = fr_dw_joints,
    .forces = fr_dw_forces,
    .step_elems = fr_dw_step_elems,
    .top_mount = 0,
};
