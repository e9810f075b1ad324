/* Static equilibrium of a built vehicle: Newton on the force residual and the joints. The
 * unknowns are the free bodies' poses (centre of mass and a rotation increment, world) and
 * one multiplier per joint row; the force residual is the stage list's force buffer (cleared,
 * suspension; road contact and tires with a road) with gravity and the spec's loads, plus the
 * joints' reactions J^T lambda. The joints are those the build gives ODE, from the same
 * compiled geometry (frCornerGeom), as each corner's template gives them (its joints op, from
 * the primitives here: point, dot, slide, distance, revolute), and the held wheel-centre
 * heights. The stiffness is a central difference of the residual over each pose
 * coordinate (the joints' own Jacobian is exact, so their geometric stiffness is in it); the
 * system is solved by dense LU with a backtracking line search. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "flexbody/fb_base.h"
#include "vehicle_internal.h"

#define FR_FLEX_STATIC_UPDATES 40 /* a flexible body's static deflection: updates at most */
#define FR_STATIC_JSCALE 1e6      /* joint rows and multipliers in the Newton matrix [N/m] */

enum { FR_CON_POINT, FR_CON_DOT, FR_CON_SLIDE, FR_CON_DIST, FR_CON_HEIGHT, FR_CON_XFIX };

/* One joint constraint between bodies a and b (b < 0: the world). */
typedef struct frCon {
  int type;
  int a, b;
  double ra[3], rb[3]; /* points (from the centre of mass) or vectors, in a's and b's frames */
  double c;            /* distance, height or dot value */
  int corner;          /* for messages */
  const char *joint;
  int rack; /* POINT/DIST: axle whose rack moves rb along the chassis y, or -1 */
  int hold; /* HEIGHT: the corner whose hold_z is c */
  int row;  /* first row */
} frCon;

#define FR_CON_MAX 64

struct frStatic {
  frVehicle *v;
  int nb;                  /* free bodies */
  int body[FR_BODY_COUNT]; /* their indices */
  int slot[FR_BODY_COUNT]; /* body -> free slot, or -1 */
  int ncon, m, n;          /* constraints, rows, unknowns (6 nb + m) */
  frCon con[FR_CON_MAX];
  double *lam;                     /* multipliers [m] */
  double *A, *r, *r1, *r2, *J, *y; /* Newton matrix, residuals, Jacobian, step */
  double *A0;                      /* the Newton matrix before its factoring */
  int *piv;
  int factored;                                         /* 1: A holds the factors at the solution */
  double pos[FR_BODY_COUNT][3], quat[FR_BODY_COUNT][4]; /* solved poses */
  double mass[FR_BODY_COUNT];                           /* the bodies' (taken at make) [kg] */
};

size_t fr_static_dof(const frStatic *s) { return 6 * (size_t)s->nb; }
size_t fr_static_mult_count(const frStatic *s) { return (size_t)s->m; }
void fr_static_mult_get(const frStatic *s, double *lam) {
  memcpy(lam, s->lam, (size_t)s->m * sizeof *lam);
}
void fr_static_mult_set(frStatic *s, const double *lam) {
  memcpy(s->lam, lam, (size_t)s->m * sizeof *lam);
  s->factored = 0;
}

/* ---- poses ---- */
/* The solver hands ODE only finite poses with a quaternion it can normalise (the steps and
 * tangents are checked before they move a body; this is the last guard: a pose ODE would
 * assert on leaves the body where it is, and the residual there says the solve failed). */
static void fr_pose_set(frVehicle *v, int k, const double p[3], const double q[4]) {
  double qq = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!(qq > 1e-12 && qq < 1e12) || !isfinite(p[0] + p[1] + p[2])) return;
  fr_body_place(v, k, p, q);
}

/* The pose of body k moved by dx (centre of mass) and the rotation vector dt (world). */
static void fr_pose_move(frVehicle *v, int k, const double p0[3], const double q0[4],
                         const double dx[3], const double dt[3]) {
  double p[3] = {p0[0] + dx[0], p0[1] + dx[1], p0[2] + dx[2]}, q[4];
  double a = fb_norm3(dt), c = cos(0.5 * a), sn = a > 0.0 ? sin(0.5 * a) / a : 0.5;
  double e[4] = {c, sn * dt[0], sn * dt[1], sn * dt[2]}; /* e * q0 */
  q[0] = e[0] * q0[0] - e[1] * q0[1] - e[2] * q0[2] - e[3] * q0[3];
  q[1] = e[0] * q0[1] + e[1] * q0[0] + e[2] * q0[3] - e[3] * q0[2];
  q[2] = e[0] * q0[2] - e[1] * q0[3] + e[2] * q0[0] + e[3] * q0[1];
  q[3] = e[0] * q0[3] + e[1] * q0[2] - e[2] * q0[1] + e[3] * q0[0];
  fr_pose_set(v, k, p, q);
}

static void fr_static_take(frStatic *s) {
  for (int j = 0; j < s->nb; j++) {
    int k = s->body[j];
    memcpy(s->pos[k], s->v->ode[k].pos, sizeof s->pos[k]);
    memcpy(s->quat[k], s->v->ode[k].quat, sizeof s->quat[k]);
  }
}

static void fr_static_put(frStatic *s) {
  for (int j = 0; j < s->nb; j++) {
    int k = s->body[j];
    fr_pose_set(s->v, k, s->pos[k], s->quat[k]);
  }
}

void fr_static_point_rate(const frStatic *s, const double *dx, int k, const double r[3],
                          double rate[3]) {
  memset(rate, 0, 3 * sizeof *rate);
  if (k < 0 || s->slot[k] < 0) return;
  const double *d = dx + 6 * s->slot[k];
  double q[3], w[3];
  fr_ode_rot(s->v->ode[k].rot, r, q);
  fb_cross3(d + 3, q, w);
  for (int j = 0; j < 3; j++)
    rate[j] = d[j] + w[j];
}

void fr_static_move(frStatic *s, const double *dx, double eps) {
  for (int j = 0; j < s->nb; j++) {
    int k = s->body[j];
    if (!dx) {
      fr_pose_set(s->v, k, s->pos[k], s->quat[k]);
      continue;
    }
    double d[6];
    for (int q = 0; q < 6; q++)
      d[q] = eps * dx[6 * j + q];
    fr_pose_move(s->v, k, s->pos[k], s->quat[k], d, d + 3);
  }
  fr_vehicle_mirror(s->v);
}

/* ---- constraints ---- */
static frCon *fr_con_add(frStatic *s, int type, int a, int b, int corner, const char *joint) {
  frCon *c = &s->con[s->ncon++];
  memset(c, 0, sizeof *c);
  c->type = type, c->a = a, c->b = b, c->corner = corner, c->joint = joint;
  c->rack = -1, c->hold = -1;
  c->row = s->m;
  s->m += type == FR_CON_POINT ? 3 : 1;
  return c;
}

static void fr_perp(const double a[3], double n1[3], double n2[3]) {
  double t[3] = {0, 0, 0};
  t[fabs(a[0]) < 0.6 ? 0 : (fabs(a[1]) < 0.6 ? 1 : 2)] = 1.0;
  fb_cross3(a, t, n1);
  double n = fb_norm3(n1);
  for (int k = 0; k < 3; k++)
    n1[k] /= n;
  fb_cross3(a, n1, n2);
}

/* The rows a template's joints op adds (vehicle_internal.h), onto the solver s where one of
 * a joint's bodies is free. */
struct frJointSet {
  frStatic *s;
  unsigned free_mask;
};

static int fr_js_free(const frJointSet *js, int a, int b) {
  return (a >= 0 && ((js->free_mask >> a) & 1u)) || (b >= 0 && ((js->free_mask >> b) & 1u));
}

static frCon *fr_js_add(frJointSet *js, int type, int i, const char *joint, int a,
                        const double ra[3], int b, const double rb[3]) {
  if (!fr_js_free(js, a, b) || js->s->ncon >= FR_CON_MAX) return NULL;
  frCon *c = fr_con_add(js->s, type, a, b, i, joint);
  memcpy(c->ra, ra, sizeof c->ra);
  if (rb) memcpy(c->rb, rb, sizeof c->rb);
  return c;
}

void fr_joint_point(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                    const double rb[3]) {
  (void)fr_js_add(s, FR_CON_POINT, i, joint, a, ra, b, rb);
}

void fr_joint_dot(frJointSet *s, int i, const char *joint, int a, const double ua[3], int b,
                  const double ub[3], double cv) {
  frCon *c = fr_js_add(s, FR_CON_DOT, i, joint, a, ua, b, ub);
  if (c) c->c = cv;
}

void fr_joint_slide(frJointSet *s, int i, const char *joint, int a, const double ua[3], int b,
                    const double d0[3]) {
  (void)fr_js_add(s, FR_CON_SLIDE, i, joint, a, ua, b, d0);
}

void fr_joint_dist(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                   const double rb[3], double cv, int rack) {
  frCon *c = fr_js_add(s, FR_CON_DIST, i, joint, a, ra, b, rb);
  if (c) c->c = cv, c->rack = rack;
}

void fr_joint_revolute(frJointSet *s, int i, const char *joint, int a, const double ra[3], int b,
                       const double rb[3], const double axis[3]) {
  if (!fr_js_free(s, a, b)) return;
  fr_joint_point(s, i, joint, a, ra, b, rb);
  double n1[3], n2[3];
  fr_perp(axis, n1, n2);
  fr_joint_dot(s, i, joint, a, n1, b, axis, 0.0);
  fr_joint_dot(s, i, joint, a, n2, b, axis, 0.0);
}

void fr_joint_slider(frJointSet *s, int i, const char *joint, int a, int b, const double axis[3],
                     const double d0[3]) {
  static const double e[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int q = 0; q < 3; q++) /* no relative rotation */
    fr_joint_dot(s, i, joint, a, e[q], b, e[(q + 1) % 3], 0.0);
  double n[2][3];
  fr_perp(axis, n[0], n[1]);
  for (int q = 0; q < 2; q++) /* b on the axis */
    fr_joint_slide(s, i, joint, a, n[q], b, d0);
}

/* The joints of corner i where one of their bodies is free (its template's, ideal: the ideal
 * joints in place of the bushings too, the rigid-joint model's), and the wheel-centre hold. */
static void fr_static_corner(frStatic *s, const frStaticSpec *sp, int i, int ideal) {
  const frVehicle *v = s->v;
  const frCornerGeom *g = &v->geo.c[i];
  int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
  frJointSet js = {s, sp->free_mask};
  v->model->corner[i].ops->joints(&js, v, i, ideal || v->model->rigid_joints);
  if (sp->hold[i] && ((sp->free_mask >> kn) & 1u)) {
    frCon *c = fr_con_add(s, FR_CON_HEIGHT, kn, -1, i, "wheel-centre hold");
    memcpy(c->ra, g->r_wc_knuckle, sizeof c->ra);
    c->hold = i;
  }
}

/* The chassis's centre of mass held in x (a whole vehicle at rest). */
static void fr_static_xfix(frStatic *s, const frStaticSpec *sp) {
  if (sp->fix_x && ((sp->free_mask >> FR_BODY_CHASSIS) & 1u))
    (void)fr_con_add(s, FR_CON_XFIX, FR_BODY_CHASSIS, -1, 0, "chassis x hold");
}

/* World point (or vector with vec) r of body k: q = R r, p = x + q. */
static void fr_con_point(const frVehicle *v, int k, const double r[3], int vec, double q[3],
                         double p[3]) {
  if (k < 0) {
    memcpy(q, r, 3 * sizeof *q), memcpy(p, r, 3 * sizeof *p);
    return;
  }
  fr_ode_rot(v->ode[k].rot, r, q);
  for (int j = 0; j < 3; j++)
    p[j] = (vec ? 0.0 : v->ode[k].pos[j]) + q[j];
}

/* Jacobian row entries of body k: the translation part t and rotation part w (world). */
static void fr_jrow(frStatic *s, double *Jrow, int k, const double t[3], const double w[3],
                    double sign) {
  if (k < 0 || s->slot[k] < 0) return;
  double *o = Jrow + 6 * s->slot[k];
  for (int j = 0; j < 3; j++)
    o[j] += sign * t[j], o[3 + j] += sign * w[j];
}

/* Residuals g (rows of constraint c) and, with J, their Jacobian rows (6 nb wide, zeroed). */
static void fr_con_eval(frStatic *s, const frStaticSpec *sp, const frCon *c, double *g, double *J) {
  const frVehicle *v = s->v;
  int nx = 6 * s->nb;
  double qa[3], pa[3], qb[3], pb[3], rb[3];
  memcpy(rb, c->rb, sizeof rb);
  if (c->rack >= 0) rb[1] += sp->rack[c->rack];
  switch (c->type) {
  case FR_CON_POINT:
    fr_con_point(v, c->a, c->ra, 0, qa, pa);
    fr_con_point(v, c->b, rb, 0, qb, pb);
    for (int i = 0; i < 3; i++) {
      g[i] = pa[i] - pb[i];
      if (!J) continue;
      double e[3] = {0, 0, 0}, wa[3], wb[3];
      e[i] = 1.0;
      fb_cross3(qa, e, wa);
      fb_cross3(qb, e, wb);
      fr_jrow(s, J + (size_t)i * nx, c->a, e, wa, 1.0);
      fr_jrow(s, J + (size_t)i * nx, c->b, e, wb, -1.0);
    }
    break;
  case FR_CON_DOT: {
    fr_con_point(v, c->a, c->ra, 1, qa, pa);
    fr_con_point(v, c->b, rb, 1, qb, pb);
    g[0] = fb_dot3(qa, qb) - c->c;
    if (J) {
      double w[3], z[3] = {0, 0, 0};
      fb_cross3(qa, qb, w);
      fr_jrow(s, J, c->a, z, w, 1.0);
      fr_jrow(s, J, c->b, z, w, -1.0);
    }
    break;
  }
  case FR_CON_SLIDE: {
    double n[3], d0[3], xab[3], w[3];
    fr_con_point(v, c->a, c->ra, 1, n, pa);
    fr_con_point(v, c->a, rb, 1, d0, pa);
    fb_sub3(v->ode[c->b].pos, v->ode[c->a].pos, xab);
    g[0] = fb_dot3(n, xab) - fb_dot3(n, d0);
    if (J) {
      double z[3] = {0, 0, 0};
      fb_cross3(n, xab, w);
      fr_jrow(s, J, c->b, n, z, 1.0);
      double mn[3] = {-n[0], -n[1], -n[2]}; /* a: -n, and n x (x_b - x_a) in rotation */
      fr_jrow(s, J, c->a, mn, w, 1.0);
    }
    break;
  }
  case FR_CON_DIST: {
    double d[3], u[3], wa[3], wb[3];
    fr_con_point(v, c->a, c->ra, 0, qa, pa);
    fr_con_point(v, c->b, rb, 0, qb, pb);
    fb_sub3(pa, pb, d);
    double L = fb_norm3(d);
    g[0] = L - c->c;
    if (J) {
      for (int j = 0; j < 3; j++)
        u[j] = d[j] / L;
      fb_cross3(qa, u, wa);
      fb_cross3(qb, u, wb);
      fr_jrow(s, J, c->a, u, wa, 1.0);
      fr_jrow(s, J, c->b, u, wb, -1.0);
    }
    break;
  }
  case FR_CON_XFIX: {
    g[0] = v->ode[c->a].pos[0] - sp->x_fixed;
    if (J) {
      double e[3] = {1, 0, 0}, z[3] = {0, 0, 0};
      fr_jrow(s, J, c->a, e, z, 1.0);
    }
    break;
  }
  default: { /* FR_CON_HEIGHT */
    fr_con_point(v, c->a, c->ra, 0, qa, pa);
    g[0] = pa[2] - sp->hold_z[c->hold];
    if (J) {
      double e[3] = {0, 0, 1}, w[3];
      fb_cross3(qa, e, w);
      fr_jrow(s, J, c->a, e, w, 1.0);
    }
    break;
  }
  }
}

void fr_static_link_forces(const frStatic *s, const frStaticSpec *sp,
                           double f[FR_CORNER_COUNT][3]) {
  memset(f, 0, FR_CORNER_COUNT * sizeof *f);
  for (int c = 0; c < s->ncon; c++) {
    const frCon *k = &s->con[c];
    if (k->type != FR_CON_DIST || k->b != FR_BODY_CHASSIS) continue;
    double qa[3], pa[3], qb[3], pb[3], rb[3], d[3];
    memcpy(rb, k->rb, sizeof rb);
    if (k->rack >= 0) rb[1] += sp->rack[k->rack];
    fr_con_point(s->v, k->a, k->ra, 0, qa, pa);
    fr_con_point(s->v, k->b, rb, 0, qb, pb);
    fb_sub3(pa, pb, d);
    double L = fb_norm3(d), lam = s->lam[k->row];
    for (int j = 0; j < 3; j++) /* the reaction J^T lam on the chassis: -u lam */
      f[k->corner][j] = -d[j] / L * lam;
  }
}

/* ---- the residual ---- */
/* The head of every force evaluation at a pose the solver set: the bodies' mirror from ODE,
 * the force buffer cleared (the stage list's own stages, run by its runner). */
#define FR_STATIC_HEAD (FR_STAGE_BIT(FR_STAGE_KINEMATICS) | FR_STAGE_BIT(FR_STAGE_CLEAR))
/* The tires' relaxation states at rest (frStaticSpec): no longitudinal deflection, the
 * lateral one u_y = -(P - P0) . lat of the contact's material point (the knuckle point that
 * was there at the start; u' = -V_s at rest), lat the spin axis in the road plane. */
static void fr_static_tires(frVehicle *v, const frStaticSpec *sp) {
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(v->model, i)) continue;
    double p[3], s[3], d[3], lat[3], slope = v->d.c[i].out.road_slope;
    double nn = sqrt(1.0 + slope * slope), n[3] = {-slope / nn, 0.0, 1.0 / nn};
    fr_vehicle_point(v, fr_body_index(i, FR_ROLE_KNUCKLE), sp->tire_r[i], p, NULL);
    fr_wheel_axis_left(v, i, s);
    double sn = fb_dot3(s, n);
    for (int k = 0; k < 3; k++)
      lat[k] = s[k] - sn * n[k];
    double ln = fb_norm3(lat);
    fb_sub3(p, sp->tire_p0[i], d);
    v->d.c[i].tire.ux = 0.0;
    v->d.c[i].tire.uy = -fb_dot3(d, lat) / ln;
    v->d.c[i].spin_rate = 0.0;
  }
}

/* r[n]: force residual of the free bodies (6 each: force, moment about the centre of mass)
 * with the reactions J^T lam, then the joint residuals; J (m x 6 nb) filled. */
static frStatus fr_static_residual(frStatic *s, const frStaticSpec *sp, const double *lam,
                                   double *r, double *J, frError *err) {
  frVehicle *v = s->v;
  int nx = 6 * s->nb;
  frStepArgs a = {sp->road, 0.0, 0.0}; /* h = 0: the forces at the pose itself */
  unsigned road = sp->road ? FR_STAGE_BIT(FR_STAGE_CONTACT) : 0u;
  frStatus st = fr_stages_mask(v, FR_STATIC_HEAD | road, &a, err);
  if (st == FR_OK && sp->road) fr_static_tires(v, sp);
  road = sp->road ? FR_STAGE_BIT(FR_STAGE_TIRE) : 0u;
  if (st == FR_OK) st = fr_stages_mask(v, road | FR_STAGE_BIT(FR_STAGE_SUSPENSION), &a, err);
  if (st != FR_OK) return st;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    if (!fr_corner_on(v->model, i)) continue;
    int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
    const double *fc = sp->f_contact[i], *fw = sp->f_centre[i];
    if (fc[0] != 0.0 || fc[1] != 0.0 || fc[2] != 0.0) {
      double p[3];
      fr_wheel_contact_point(v, i, sp->r_contact[i], p);
      fr_force_at(v, kn, fc, p);
    }
    if (fw[0] != 0.0 || fw[1] != 0.0 || fw[2] != 0.0) {
      double p[3];
      fr_wheel_centre(v, i, p, NULL);
      fr_force_at(v, kn, fw, p);
    }
    if (sp->m_z[i] != 0.0) fr_torque_add(v, kn, (const double[3]){0, 0, sp->m_z[i]});
  }
  const double *grav = v->d.gravity; /* mirrored by the head of the stages */
  for (int j = 0; j < s->nb; j++) {
    int k = s->body[j];
    for (int q = 0; q < 3; q++) {
      r[6 * j + q] = v->d.force[k].f[q] + s->mass[k] * grav[q];
      r[6 * j + 3 + q] = v->d.force[k].t[q];
    }
  }
  memset(J, 0, (size_t)s->m * nx * sizeof *J);
  for (int c = 0; c < s->ncon; c++)
    fr_con_eval(s, sp, &s->con[c], r + nx + s->con[c].row, J + (size_t)s->con[c].row * nx);
  for (int i = 0; i < s->m; i++)
    for (int q = 0; q < nx; q++)
      r[q] += J[(size_t)i * nx + q] * lam[i];
  return FR_OK;
}

/* The body of pose unknown q, or the joint of multiplier q (0-based), for messages. */
static void fr_static_unknown_name(const frStatic *s, int q, char *name, size_t size) {
  int nx = 6 * s->nb;
  if (q < nx) {
    fr_body_name_of(s->v->model, s->body[q / 6], name, size);
    return;
  }
  const frCon *c = &s->con[0];
  for (int j = 0; j < s->ncon; j++)
    if (s->con[j].row <= q - nx) c = &s->con[j];
  snprintf(name, size, "corner %s, joint %s", fr_corner_name(c->corner), c->joint);
}

/* The Newton matrix at the solved poses: d r / d pose by central differences (steps of 1e-4 m
 * and rad: smaller ones let rounding part a mirrored pair's tangents by 1e-8, 1e-4 keeps them
 * within 5e-10 and the compliances within 5e-5 of differences of the solutions), the reactions'
 * columns J^T, the joints' rows J; factored. */
static frStatus fr_static_matrix(frStatic *s, const frStaticSpec *sp, frError *err) {
  int nx = 6 * s->nb, n = s->n;
  frStatus st = FR_OK;
  const double h = 1e-4;
  for (int col = 0; col < nx && st == FR_OK; col++) {
    double d[6] = {0, 0, 0, 0, 0, 0};
    int j = col / 6, k = s->body[j];
    for (int sg = 0; sg < 2 && st == FR_OK; sg++) {
      d[col % 6] = sg ? -h : h;
      fr_pose_move(s->v, k, s->pos[k], s->quat[k], d, d + 3);
      st = fr_static_residual(s, sp, s->lam, sg ? s->r2 : s->r1, s->J, err);
      fr_pose_set(s->v, k, s->pos[k], s->quat[k]);
    }
    for (int row = 0; row < nx; row++)
      s->A[(size_t)row * n + col] = (s->r1[row] - s->r2[row]) / (2.0 * h);
  }
  if (st == FR_OK) st = fr_static_residual(s, sp, s->lam, s->r, s->J, err);
  if (st != FR_OK) return st;
  for (int i = 0; i < s->m; i++)
    for (int q = 0; q < nx; q++) {
      double Jiq = FR_STATIC_JSCALE * s->J[(size_t)i * nx + q];
      s->A[(size_t)q * n + nx + i] = Jiq;
      s->A[(size_t)(nx + i) * n + q] = Jiq;
    }
  for (int i = 0; i < s->m; i++)
    for (int q = 0; q < s->m; q++)
      s->A[(size_t)(nx + i) * n + nx + q] = 0.0;
  memcpy(s->A0, s->A, (size_t)n * n * sizeof *s->A);
  int z = fb_lu_factor((size_t)n, s->A, s->piv);
  if (z == 0) {
    s->factored = 1;
    return FR_OK;
  }
  char what[96];
  fr_static_unknown_name(s, z - 1, what, sizeof what);
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "static equilibrium: singular at %s (a free motion or redundant joint)",
                      what);
}

/* Solve A y = b (b in y) with the factors of the matrix, whose joint rows and multiplier
 * columns carry FR_STATIC_JSCALE (an equilibrated matrix: N/m against m/m entries), and one
 * step of iterative refinement against its copy A0. */
static void fr_static_lin(frStatic *s, double *y) {
  int nx = 6 * s->nb, n = s->n;
  for (int q = nx; q < n; q++)
    y[q] *= FR_STATIC_JSCALE;
  memcpy(s->r1, y, (size_t)n * sizeof *y);
  fb_lu_solve((size_t)n, s->A, s->piv, y);
  for (int q = 0; q < n; q++) {
    double e = s->r1[q];
    for (int c = 0; c < n; c++)
      e -= s->A0[(size_t)q * n + c] * y[c];
    s->r2[q] = e;
  }
  fb_lu_solve((size_t)n, s->A, s->piv, s->r2);
  for (int q = 0; q < n; q++)
    y[q] += s->r2[q];
  for (int q = nx; q < n; q++)
    y[q] *= FR_STATIC_JSCALE;
}

/* A solve's vector y (pose rates, then multipliers) finite, else FR_ERR_NUMERIC naming the
 * first body or joint where it is not (a linkage at or near a lock). */
static frStatus fr_static_finite(const frStatic *s, const double *y, const char *what,
                                 frError *err) {
  for (int q = 0; q < s->n; q++) {
    if (isfinite(y[q])) continue;
    char name[96];
    fr_static_unknown_name(s, q, name, sizeof name);
    return fr_error_set(err, FR_ERR_NUMERIC,
                        "static equilibrium: the %s is not finite at %s (a singular linkage)", what,
                        name);
  }
  return FR_OK;
}

/* Scaled size of a residual: force [N], moment [N m], joints [um, urad]. */
static double fr_merit(const frStatic *s, const double *r) {
  double e = 0.0;
  int nx = 6 * s->nb;
  for (int q = 0; q < nx; q++)
    e += r[q] * r[q];
  for (int i = 0; i < s->m; i++)
    e += 1e12 * r[nx + i] * r[nx + i];
  return e;
}

static void fr_static_norms(const frStatic *s, const double *r, frStaticInfo *info) {
  int nx = 6 * s->nb;
  info->f_res = info->m_res = info->g_res = 0.0;
  for (int q = 0; q < nx; q++) {
    double *t = q % 6 < 3 ? &info->f_res : &info->m_res;
    *t = fmax(*t, fabs(r[q]));
    if (!isfinite(r[q])) *t = INFINITY;
  }
  for (int i = 0; i < s->m; i++) {
    info->g_res = fmax(info->g_res, fabs(r[nx + i]));
    if (!isfinite(r[nx + i])) info->g_res = INFINITY;
  }
}

static int fr_static_converged(const frStaticInfo *in) {
  return in->f_res <= FR_STATIC_FTOL && in->m_res <= FR_STATIC_MTOL && in->g_res <= FR_STATIC_GTOL;
}

/* The joint with the largest residual, for a failure's message. */
static const frCon *fr_static_worst(const frStatic *s, const double *r) {
  const frCon *w = NULL;
  double e = -1.0;
  for (int c = 0; c < s->ncon; c++) {
    const frCon *k = &s->con[c];
    int rows = k->type == FR_CON_POINT ? 3 : 1;
    for (int i = 0; i < rows; i++) {
      double x = fabs(r[6 * s->nb + k->row + i]);
      if (!isfinite(x)) x = INFINITY;
      if (x > e) e = x, w = k;
    }
  }
  return w;
}

static void fr_static_holds(const frStatic *s, frStaticInfo *info) {
  memset(info->hold_force, 0, sizeof info->hold_force);
  for (int c = 0; c < s->ncon; c++)
    if (s->con[c].type == FR_CON_HEIGHT) info->hold_force[s->con[c].hold] = s->lam[s->con[c].row];
}

frStatus fr_static_solve(frStatic *s, const frStaticSpec *sp, frStaticInfo *info, frError *err) {
  frStaticInfo in = {0};
  int nx = 6 * s->nb, n = s->n;
  fr_static_take(s);
  s->factored = 0;
  frStatus st = fr_static_residual(s, sp, s->lam, s->r, s->J, err);
  double e = fr_merit(s, s->r);
  fr_static_norms(s, s->r, &in);
  int it = 0;
  for (; st == FR_OK && !fr_static_converged(&in) && it < 50; it++) {
    if ((st = fr_static_matrix(s, sp, err))) break;
    for (int q = 0; q < n; q++)
      s->y[q] = -s->r[q];
    fr_static_lin(s, s->y);
    s->factored = 0;
    if ((st = fr_static_finite(s, s->y, "Newton step", err))) break;
    /* backtracking on the scaled residual */
    double step = 1.0, e1 = e;
    for (int ls = 0; ls < 30; ls++, step *= 0.5) {
      for (int j = 0; j < s->nb; j++) {
        double d[6];
        for (int q = 0; q < 6; q++)
          d[q] = step * s->y[6 * j + q];
        fr_pose_move(s->v, s->body[j], s->pos[s->body[j]], s->quat[s->body[j]], d, d + 3);
      }
      for (int i = 0; i < s->m; i++)
        s->r2[nx + i] = s->lam[i] + step * s->y[nx + i]; /* trial multipliers */
      if ((st = fr_static_residual(s, sp, s->r2 + nx, s->r1, s->J, err))) break;
      e1 = fr_merit(s, s->r1);
      if (e1 < e || ls == 29) break;
    }
    if (st != FR_OK) break;
    fr_static_take(s);
    memcpy(s->lam, s->r2 + nx, (size_t)s->m * sizeof *s->lam);
    memcpy(s->r, s->r1, (size_t)n * sizeof *s->r);
    e = e1;
    fr_static_norms(s, s->r, &in);
    if (!isfinite(e)) break;
  }
  fr_static_put(s);
  fr_vehicle_mirror(s->v);
  in.iterations = it;
  fr_static_holds(s, &in);
  if (info) *info = in;
  if (st != FR_OK) return st;
  if (fr_static_converged(&in)) return FR_OK;
  const frCon *w = fr_static_worst(s, s->r);
  if (w && in.g_res > FR_STATIC_GTOL)
    return fr_error_set(err, FR_ERR_NUMERIC,
                        "static equilibrium not found in %d iterations: corner %s, joint %s "
                        "does not close (residual %.3g)",
                        it, fr_corner_name(w->corner), w->joint, in.g_res);
  return fr_error_set(err, FR_ERR_NUMERIC,
                      "static equilibrium not found in %d iterations: force residual %.3g N, "
                      "moment residual %.3g N m",
                      it, in.f_res, in.m_res);
}

frStatus fr_static_tangent(frStatic *s, const frStaticSpec *sp, const frStaticSpec *rate,
                           double *dx, double dhold[FR_CORNER_COUNT], frError *err) {
  int nx = 6 * s->nb, n = s->n;
  frStatus st = s->factored ? FR_OK : fr_static_matrix(s, sp, err);
  if (st != FR_OK) return st;
  /* d r / d p by a central difference of the residual over the spec's values: the
     residual is linear in the held heights and the loads (a unit step is exact to rounding),
     not in the rack travel */
  const double h = rate->rack[0] != 0.0 || rate->rack[1] != 0.0 ? 1e-6 : 1.0;
  frStaticSpec a = *sp, b = *sp;
  for (int i = 0; i < FR_CORNER_COUNT; i++) {
    a.hold_z[i] += h * rate->hold_z[i], b.hold_z[i] -= h * rate->hold_z[i];
    a.m_z[i] += h * rate->m_z[i], b.m_z[i] -= h * rate->m_z[i];
    for (int q = 0; q < 3; q++) {
      a.f_contact[i][q] += h * rate->f_contact[i][q],
          b.f_contact[i][q] -= h * rate->f_contact[i][q];
      a.f_centre[i][q] += h * rate->f_centre[i][q], b.f_centre[i][q] -= h * rate->f_centre[i][q];
    }
  }
  for (int x = 0; x < 2; x++)
    a.rack[x] += h * rate->rack[x], b.rack[x] -= h * rate->rack[x];
  if ((st = fr_static_residual(s, &a, s->lam, s->r1, s->J, err)) ||
      (st = fr_static_residual(s, &b, s->lam, s->r2, s->J, err)))
    return st;
  for (int q = 0; q < n; q++)
    s->y[q] = -(s->r1[q] - s->r2[q]) / (2.0 * h);
  fr_static_lin(s, s->y);
  if ((st = fr_static_finite(s, s->y, "tangent", err))) return st;
  memcpy(dx, s->y, (size_t)nx * sizeof *dx);
  if (dhold) {
    memset(dhold, 0, FR_CORNER_COUNT * sizeof *dhold);
    for (int c = 0; c < s->ncon; c++)
      if (s->con[c].type == FR_CON_HEIGHT) dhold[s->con[c].hold] = s->y[nx + s->con[c].row];
  }
  return fr_static_residual(s, sp, s->lam, s->r, s->J, err);
}

int fr_static_linkage(const frStatic *s, const frStaticSpec *sp, int i,
                      double J[FR_LINKAGE_ROWS][FR_LINKAGE_COLS],
                      const char *joint[FR_LINKAGE_ROWS]) {
  frStatic *t = malloc(sizeof *t);
  double *Jw = malloc(FR_LINKAGE_ROWS * 6 * (size_t)s->nb * sizeof *Jw), g[3];
  int m = 0, nx = 6 * s->nb;
  if (t && Jw) {
    *t = *s; /* the same bodies, the corner's ideal joints alone */
    t->ncon = 0, t->m = 0;
    fr_static_corner(t, sp, i, 1);
    m = t->m <= FR_LINKAGE_ROWS ? t->m : 0;
    memset(Jw, 0, (size_t)m * nx * sizeof *Jw);
    for (int c = 0; c < t->ncon && m; c++) {
      const frCon *k = &t->con[c];
      fr_con_eval(t, sp, k, g, Jw + (size_t)k->row * nx);
      for (int r = 0; r < (k->type == FR_CON_POINT ? 3 : 1); r++)
        joint[k->row + r] = k->joint;
    }
    for (int r = 0; r < m; r++)
      for (int role = 0; role < FR_ROLE_MAX; role++) {
        int slot = s->slot[fr_body_index(i, role)];
        for (int q = 0; q < 6; q++)
          J[r][6 * role + q] = slot < 0 ? 0.0 : Jw[(size_t)r * nx + 6 * slot + q];
      }
  }
  free(t), free(Jw);
  return m;
}

frStatus fr_static_make(frVehicle *v, const frStaticSpec *spec, frStatic **out, frError *err) {
  *out = NULL;
  frStatic *s = calloc(1, sizeof *s);
  if (!s) return fr_error_set(err, FR_ERR_NOMEM, "static equilibrium: out of memory");
  s->v = v;
  for (int k = 0; k < FR_BODY_COUNT; k++) {
    s->slot[k] = -1;
    if (((spec->free_mask >> k) & 1u) && v->body[k]) s->slot[k] = s->nb, s->body[s->nb++] = k;
    if (v->body[k]) s->mass[k] = v->ode[k].mass; /* the build's (ODE's mass of the body) */
  }
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_corner_on(v->model, i)) fr_static_corner(s, spec, i, 0);
  fr_static_xfix(s, spec);
  s->n = 6 * s->nb + s->m;
  size_t n = (size_t)s->n, m = (size_t)s->m;
  s->lam = calloc(m + 1, sizeof *s->lam);
  s->A = malloc(n * n * sizeof *s->A), s->A0 = malloc(n * n * sizeof *s->A0);
  s->r = malloc(n * sizeof *s->r), s->r1 = malloc(n * sizeof *s->r1);
  s->r2 = malloc(n * sizeof *s->r2), s->y = malloc(n * sizeof *s->y);
  s->J = malloc((m + 1) * 6 * (size_t)(s->nb + 1) * sizeof *s->J);
  s->piv = malloc(n * sizeof *s->piv);
  if (!s->lam || !s->A || !s->A0 || !s->r || !s->r1 || !s->r2 || !s->y || !s->J || !s->piv) {
    fr_static_free(s);
    return fr_error_set(err, FR_ERR_NOMEM, "static equilibrium: out of memory");
  }
  *out = s;
  return FR_OK;
}

void fr_static_free(frStatic *s) {
  if (!s) return;
  free(s->lam), free(s->A), free(s->A0), free(s->r), free(s->r1), free(s->r2), free(s->y),
      free(s->J);
  free(s->piv);
  free(s);
}

/* A flexible body's one-way loads (tie rods, toe links, anti-roll bars) at the equilibrium
 * just solved: the links' forces from their multipliers, the bars' from the poses. */
static void fr_settle_flex_loads(const frStatic *s, const frStaticSpec *sp, frVehicle *v) {
  if (!v->flex.nload) return;
  double lf[FR_CORNER_COUNT][3];
  fr_static_link_forces(s, sp, lf);
  fr_vehicle_arb_forces(v); /* the bars' forces (into a force buffer cleared before use) */
  fr_flex_static_loads(v, (const double(*)[3])lf);
}

frStatus fr_vehicle_settle_static(frVehicle *v, const frRoad *road, frStaticInfo *info,
                                  frError *err) {
  frStaticSpec sp;
  memset(&sp, 0, sizeof sp);
  for (int k = 0; k < FR_BODY_COUNT; k++)
    if (v->body[k]) sp.free_mask |= 1u << k;
  sp.road = road;
  sp.fix_x = 1, sp.x_fixed = v->d.body[FR_BODY_CHASSIS].pos[0];
  frStepArgs a = {road, 0.0, 0.0};
  frStatus st = fr_stages_mask(
      v, FR_STAGE_BIT(FR_STAGE_KINEMATICS) | FR_STAGE_BIT(FR_STAGE_CONTACT), &a, err);
  for (int i = 0; i < FR_CORNER_COUNT && st == FR_OK; i++) {
    if (!fr_corner_on(v->model, i)) continue;
    int kn = fr_body_index(i, FR_ROLE_KNUCKLE);
    double wc[3], d[3];
    fr_wheel_centre(v, i, wc, NULL);
    memcpy(sp.tire_p0[i], wc, sizeof wc); /* the road below the wheel centre */
    sp.tire_p0[i][2] = v->d.c[i].out.road_height;
    fb_sub3(sp.tire_p0[i], v->d.body[kn].pos, d);
    fr_ode_rot_t(v->d.rot[kn], d, sp.tire_r[i]);
    v->d.c[i].tire.ux = v->d.c[i].tire.uy = 0.0;
  }
  frStatic *s = NULL;
  frStaticInfo in;
  if (st == FR_OK) st = fr_static_make(v, &sp, &s, err);
  /* a flexible body: its static deflection under the mount loads, and the equilibrium again
     with it, until the deflection stays (the body is far stiffer than the suspension; with
     stiff pivot bushings on body nodes each update still shrinks the change only to about
     0.4 of the last, so the sedan with its pivots coupled takes some 20 of them) */
  for (int it = 0; st == FR_OK; it++) {
    st = fr_static_solve(s, &sp, &in, err);
    double change = 0.0;
    if (st == FR_OK) fr_settle_flex_loads(s, &sp, v);
    if (st == FR_OK) st = fr_flex_static_update(v, &change, err);
    if (st != FR_OK || change <= 1e-12) break;
    if (it == FR_FLEX_STATIC_UPDATES) {
      st = fr_error_set(
          err, FR_ERR_NUMERIC,
          "static equilibrium: the flexible body's static deflection still changes by %.3g m after "
          "%d updates",
          change, it);
      break;
    }
  }
  fr_static_free(s);
  if (info) *info = in;
  if (st != FR_OK) {
    char msg[sizeof err->msg];
    snprintf(msg, sizeof msg, "settling at rest: %.900s", err->msg);
    memcpy(err->msg, msg, sizeof msg);
    return st;
  }
  /* the corner results at the equilibrium (the tires' states as they are at rest) */
  unsigned mask = FR_STATIC_HEAD | FR_STAGE_BIT(FR_STAGE_CONTACT) | FR_STAGE_BIT(FR_STAGE_TIRE) |
                  FR_STAGE_BIT(FR_STAGE_SUSPENSION);
  if ((st = fr_stages_mask(v, mask, &a, err))) return st;
  fr_vehicle_commit_road(v); /* the road under the settled wheels, for the driver */
  return FR_OK;
}

/* ---- the linear model's access (src/linear) ---- */
int fr_static_body(const frStatic *s, int slot) { return s->body[slot]; }

int fr_static_xfix_row(const frStatic *s) {
  for (int c = 0; c < s->ncon; c++)
    if (s->con[c].type == FR_CON_XFIX) return s->con[c].row;
  return -1;
}

frStatus fr_static_eval(frStatic *s, const frStaticSpec *sp, const double *dx, double eps,
                        const double *vel, double *r, double *J, frError *err) {
  if (dx) fr_static_move(s, dx, eps);
  for (int j = 0; vel && j < s->nb; j++)
    fr_body_vel_set(s->v, s->body[j], &vel[6 * j], &vel[6 * j + 3]);
  frStatus st = fr_static_residual(s, sp, s->lam, r, s->J, err);
  if (st == FR_OK && J) memcpy(J, s->J, (size_t)s->m * 6 * (size_t)s->nb * sizeof *J);
  fr_static_move(s, NULL, 0.0); /* the solved poses, at rest */
  return st;
}
