/* The strut templates' ops (corner_strut.h): their top mount key, default centres of mass,
 * geometry checks, bodies and ODE joints, static-solver joints and force elements. */
#include <math.h>
#include <string.h>

#include "corner_strut.h"

/* The strut's own compiled geometry (frCornerGeom.tpl): the slider between the knuckle and
 * the rod. Its ends are the unit's seats (r_seat: the top on the rod, the lower point on the
 * knuckle). */
typedef struct frStrutGeom {
  double slider_axis[3]; /* strut axis (lower to top), unit [-] */
  double slider_d0[3];   /* rod's centre of mass from the knuckle's [m] */
} frStrutGeom;
FR_CORNER_TPL_FITS(frStrutGeom, FR_CORNER_GEOM_TPL_SIZE);
static frStrutGeom *fr_strut_g(frCornerGeom *g) { return (frStrutGeom *)(void *)g->tpl; }
static const frStrutGeom *fr_strut_gc(const frCornerGeom *g) {
  return (const frStrutGeom *)(const void *)g->tpl;
}

frStatus fr_strut_read(frCfg root, frCornerModel *c, frError *err) {
  frCfg m;
  frStatus st = fr_cfg_map(root, "top_mount", FR_REQUIRED, &m, err);
  return st ? st : fr_bushing_read(m, &c->top_mount, err);
}

void fr_strut_derive(frCornerModel *c, const int given[4]) {
  double(*hp)[3] = c->hp;
  double L = fr_dist(hp[FR_HP_STRUT_TOP], hp[FR_HP_STRUT_LOWER]);
  for (int j = 0; j < 3; j++) {
    if (!given[0])
      c->lca.cg[j] = (hp[FR_HP_LCA_FRONT][j] + hp[FR_HP_LCA_REAR][j] + hp[FR_HP_LCA_BALL][j]) / 3;
    if (!given[1])
      c->knuckle.cg[j] =
          (2 * hp[FR_HP_WHEEL_CENTRE][j] + hp[FR_HP_LCA_BALL][j] + hp[FR_HP_STRUT_LOWER][j]) / 4;
    if (!given[2])
      c->body[FR_ROLE_ROD].cg[j] =
          hp[FR_HP_STRUT_TOP][j] + 0.1 / L * (hp[FR_HP_STRUT_LOWER][j] - hp[FR_HP_STRUT_TOP][j]);
    if (!given[3]) c->wheel.cg[j] = hp[FR_HP_WHEEL_CENTRE][j];
  }
  c->seat_ratio = 1.0;
}

frStatus fr_strut_check(frCfg hpm, const frCornerModel *c, const char *name,
                        const frCornerCheckIn *in, frError *err) {
  const frCornerOps *o = c->ops;
  const double(*hp)[3] = c->hp;
  double L = fr_dist(hp[FR_HP_STRUT_TOP], hp[FR_HP_STRUT_LOWER]);
  if (L < c->strut_min || L > c->strut_max)
    return fr_cfg_error(hpm, o->hp_names[FR_HP_STRUT_TOP], err,
                        "corner %s, joint strut: expected a strut length within [%g, %g] m, "
                        "found %g m",
                        name, c->strut_min, c->strut_max, L);
  if (hp[FR_HP_STRUT_TOP][2] <= hp[FR_HP_STRUT_LOWER][2])
    return fr_cfg_error(hpm, o->hp_names[FR_HP_STRUT_TOP], err,
                        "corner %s, joint top mount: expected above %s, found z = %g m", name,
                        o->hp_names[FR_HP_STRUT_LOWER], hp[FR_HP_STRUT_TOP][2]);
  return fr_corner_check_common(hpm, c, name, in, FR_HP_STRUT_TOP, err);
}

/* The strut: a slider between the knuckle (tube) and the rod along the design strut axis;
 * the top mount (an ideal spherical joint in a rigid-joint model); the seats. */
static void fr_strut_unit(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  frCornerGeom *g = &v->geo.c[i];
  dBodyID ch = v->body[FR_BODY_CHASSIS], kn = fr_corner_body(v, i, FR_ROLE_KNUCKLE);
  dBodyID rod = fr_corner_body(v, i, FR_ROLE_ROD);
  const double *pt = hp[FR_HP_STRUT_TOP], *pl = hp[FR_HP_STRUT_LOWER];
  dJointID sl = dJointCreateSlider(v->world, 0);
  dJointAttach(sl, kn, rod);
  dJointSetSliderAxis(sl, pt[0] - pl[0], pt[1] - pl[1], pt[2] - pl[2]);
  fr_build_keep(v, i, sl);
  double sa[3], nsa;
  fb_sub3(pt, pl, sa);
  nsa = fb_norm3(sa);
  const dReal *xk = dBodyGetPosition(kn), *xr = dBodyGetPosition(rod);
  frStrutGeom *sg = fr_strut_g(g);
  for (int k = 0; k < 3; k++)
    sg->slider_axis[k] = sa[k] / nsa, sg->slider_d0[k] = xr[k] - xk[k];
  if (v->model->rigid_joints) { /* the top mount as an ideal spherical joint */
    dJointID top = dJointCreateBall(v->world, 0);
    dJointAttach(top, rod, ch);
    dJointSetBallAnchor(top, pt[0], pt[1], pt[2]);
    fr_build_keep(v, i, top);
  }
}

/* The seats, the steer axis's top, the top mount's points and frame (z along the strut, x
 * towards the vehicle's front). */
static void fr_strut_geom(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  frCornerGeom *g = &v->geo.c[i];
  dBodyID ch = v->body[FR_BODY_CHASSIS], kn = fr_corner_body(v, i, FR_ROLE_KNUCKLE);
  dBodyID rod = fr_corner_body(v, i, FR_ROLE_ROD);
  const double *pt = hp[FR_HP_STRUT_TOP], *pl = hp[FR_HP_STRUT_LOWER];
  fr_body_local(rod, pt, g->r_seat[0]);
  fr_body_local(kn, pl, g->r_seat[1]);
  fr_body_local(ch, pt, g->r_mount);
  g->seat_body[0] = fr_body_index(i, FR_ROLE_ROD),
  g->seat_body[1] = fr_body_index(i, FR_ROLE_KNUCKLE);
  g->kp_body = fr_body_index(i, FR_ROLE_ROD);
  memcpy(g->r_kp, g->r_seat[0], sizeof g->r_kp);
  g->mount_on = 1;
  double Rz[3][3];
  fr_frame_rows(pt, pl, (const double[3]){1, 0, 0}, Rz);
  for (int k = 0; k < 3; k++) {
    g->R_mount[0][k] = Rz[1][k];
    g->R_mount[1][k] = Rz[2][k];
    g->R_mount[2][k] = Rz[0][k];
  }
}

void fr_strut_build(frVehicle *v, int i, const double hp[FR_HP_COUNT][3]) {
  const frCornerModel *c = &v->model->corner[i];
  (void)fr_build_body(v, i, FR_ROLE_LCA, &c->lca);
  (void)fr_build_knuckle(v, i);
  (void)fr_build_body(v, i, FR_ROLE_ROD, &c->body[FR_ROLE_ROD]);
  fr_build_lower_arm(v, i, hp);
  fr_strut_unit(v, i, hp);
  fr_build_link_wheel(v, i, hp);
  fr_strut_geom(v, i, hp);
}

void fr_strut_joints(frJointSet *s, const frVehicle *v, int i, int ideal) {
  const frCornerModel *cm = &v->model->corner[i];
  const frCornerGeom *g = &v->geo.c[i];
  int ch = FR_BODY_CHASSIS, lca = fr_body_index(i, FR_ROLE_LCA);
  int kn = fr_body_index(i, FR_ROLE_KNUCKLE), rod = fr_body_index(i, FR_ROLE_ROD);
  if (!cm->lca_bushed || ideal)
    fr_joint_revolute(s, i, "lower arm revolute", lca, g->r_hinge_lca, ch, g->r_hinge_chassis,
                      g->hinge_axis);
  fr_joint_point(s, i, "ball joint", kn, g->r_ball_knuckle, lca, g->r_ball_lca);
  const frStrutGeom *sg = fr_strut_gc(g);
  fr_joint_slider(s, i, "strut", kn, rod, sg->slider_axis, sg->slider_d0);
  fr_joint_dist(s, i, cm->link_name, kn, g->r_link_knuckle, ch, g->r_link_chassis, g->link_length,
                cm->steerable ? i / 2 : -1);
  if (ideal) fr_joint_point(s, i, "top mount", rod, g->r_seat[0], ch, g->r_mount);
}

void fr_strut_forces(frVehicle *v, int i) {
  frCornerData *d = &v->d.c[i];
  double fax, e[3];
  fr_seat_forces(v, i, &fax, e);
  fr_top_mount(v, i);
  fr_lca_bushings(v, i);
  d->out.strut_force = -fb_dot3(d->out.mount_force, e);
}

/* The rod along the strut (top mount axial, spring and damper; the chassis and the knuckle
 * are ten and several hundred times heavier), the rod and knuckle across it on the top mount
 * (the rod slides in the knuckle's tube); with rigid joints none (the top mount an ideal
 * joint). */
int fr_strut_step_elems(const frCornerModel *c, int rigid_joints, frStepElem *e) {
  const frBushingModel *tm = &c->top_mount;
  double m_rod = c->body[FR_ROLE_ROD].mass;
  if (rigid_joints) return 0;
  e[0] = (frStepElem){"strut rod on its top mount, spring and damper (along the strut)",
                      tm->k[2] + c->spring.rate, tm->c[2] + c->damper.slope_max, m_rod};
  e[1] = (frStepElem){"strut rod and knuckle on the top mount (across the strut)",
                      fmax(tm->k[0], tm->k[1]), fmax(tm->c[0], tm->c[1]), m_rod + c->knuckle.mass};
  return 2;
}
