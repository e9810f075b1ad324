/* Independent kinematic reference of a strut corner (MacPherson front, strut rear): a Newton
 * solve of the loop-closure equations in four unknowns (the lower arm's angle about its pivot
 * axis and the knuckle's rotation; the knuckle's translation follows from the ball joint),
 * with an analytic Jacobian. Written for the tests: libm and fb_math.h only, no ODE, no
 * flexride source. Definitions and signs: kc_reference.h. */
#include "kc_reference.h"

#include <math.h>
#include <string.h>

#include "flexbody/fb_math.h"

#define KCREF_TOL 1e-13       /* residual inf-norm of a converged solve [m] */
#define KCREF_MAX_ITER 40     /* Newton iterations per continuation step */
#define KCREF_STEP 0.01       /* largest continuation step in travel [m] */
#define KCREF_RACK_STEP 0.005 /* largest continuation step in rack shift [m] */
#define KCREF_MIN_STEP 1e-4   /* smallest continuation step before a failure is reported [m] */
#define KCREF_PIVOT_MIN 1e-9  /* smallest pivot of the 4x4 Jacobian (row-scaled) */

/* The corner in the frame of the wheel that is solved: hard points with y mirrored for the
 * right wheel, the static spin axis, the strut direction and two unit normals to it. */
typedef struct {
  double a0[3], axis[3]; /* arm pivot axis: through lca_front, unit towards lca_rear */
  double ball[3], top[3], lower[3], inner[3], outer[3], wc[3];
  double spin[3];      /* static unit spin axis (outboard) */
  double contact0[3];  /* design contact point (lowest point of the wheel circle) */
  double n1[3], n2[3]; /* unit normals to the design strut axis, in the knuckle */
  double link_length;  /* design inner-outer distance [m] */
  double radius;       /* wheel radius [m] */
  double rack;         /* current shift of the inner link point along vehicle y [m] */
  double sgn;          /* +1 left, -1 right: y of the left-wheel formulas = sgn * y */
  double strut_min, strut_max;
} kcrefGeom;

/* The unknowns: arm angle from design [rad] and the knuckle's rotation from design. */
typedef struct {
  double m[3][3];
} kcrefMat3;

typedef struct {
  double theta;
  kcrefMat3 rot;
} kcrefState;

static void v_set(double out[3], double x, double y, double z) {
  out[0] = x, out[1] = y, out[2] = z;
}

static void v_copy(double out[3], const double a[3]) { memcpy(out, a, 3 * sizeof(double)); }

static void v_axpy(double out[3], const double a[3], double s, const double b[3]) {
  for (int i = 0; i < 3; i++)
    out[i] = a[i] + s * b[i];
}

static void v_unit(double a[3]) {
  double n = fb_norm3(a);
  for (int i = 0; i < 3; i++)
    a[i] /= n;
}

static void v_mirror(double out[3], const double a[3], double sgn) {
  v_set(out, a[0], sgn * a[1], a[2]);
}

/* out = m a */
static void m_apply(const kcrefMat3 *m, const double a[3], double out[3]) {
  for (int i = 0; i < 3; i++)
    out[i] = fb_dot3(m->m[i], a);
}

/* Rodrigues: the rotation by angle |w| about w/|w|. */
static void m_rotvec(const double w[3], kcrefMat3 *out) {
  double(*m)[3] = out->m;
  double th = fb_norm3(w);
  double k[3] = {0, 0, 0};
  if (th > 0) v_set(k, w[0] / th, w[1] / th, w[2] / th);
  double c = cos(th), s = sin(th), v = 1.0 - c;
  m[0][0] = c + k[0] * k[0] * v, m[0][1] = k[0] * k[1] * v - k[2] * s;
  m[0][2] = k[0] * k[2] * v + k[1] * s;
  m[1][0] = k[1] * k[0] * v + k[2] * s, m[1][1] = c + k[1] * k[1] * v;
  m[1][2] = k[1] * k[2] * v - k[0] * s;
  m[2][0] = k[2] * k[0] * v - k[1] * s, m[2][1] = k[2] * k[1] * v + k[0] * s;
  m[2][2] = c + k[2] * k[2] * v;
}

/* out = a b */
static void m_mul(const kcrefMat3 *a, const kcrefMat3 *b, kcrefMat3 *out) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      out->m[i][j] = a->m[i][0] * b->m[0][j] + a->m[i][1] * b->m[1][j] + a->m[i][2] * b->m[2][j];
}

/* The lowest point of the wheel circle (centre w, unit spin axis s, radius r):
 * c = w + r unit(s s_z - e_z). */
static void contact_point(const double w[3], const double s[3], double r, double c[3]) {
  double dn[3] = {s[0] * s[2], s[1] * s[2], s[2] * s[2] - 1.0};
  v_unit(dn);
  v_axpy(c, w, r, dn);
}

static void geom_init(const kcrefCorner *c, kcrefSide side, kcrefGeom *g) {
  double s = side == KCREF_RIGHT ? -1.0 : 1.0;
  g->sgn = s;
  v_mirror(g->a0, c->lca_front, s);
  double rear[3];
  v_mirror(rear, c->lca_rear, s);
  fb_sub3(rear, g->a0, g->axis);
  v_unit(g->axis);
  v_mirror(g->ball, c->lca_ball, s);
  v_mirror(g->top, c->strut_top, s);
  v_mirror(g->lower, c->strut_lower, s);
  v_mirror(g->outer, c->link_outer, s);
  v_mirror(g->wc, c->wheel_centre, s);
  v_mirror(g->inner, c->link_inner, s);
  g->link_length = sqrt(pow(g->outer[0] - g->inner[0], 2) + pow(g->outer[1] - g->inner[1], 2) +
                        pow(g->outer[2] - g->inner[2], 2));
  g->rack = 0.0; /* moved to c->rack_shift by the continuation */
  double spin[3] = {tan(c->toe_deg * FB_DEG), 1.0, -tan(c->camber_deg * FB_DEG)};
  v_unit(spin);
  v_mirror(g->spin, spin, s);
  double d[3], ex[3] = {1, 0, 0};
  fb_sub3(g->top, g->lower, d);
  v_unit(d);
  fb_cross3(d, ex, g->n1);
  v_unit(g->n1);
  fb_cross3(d, g->n1, g->n2);
  g->radius = c->wheel_radius;
  contact_point(g->wc, g->spin, g->radius, g->contact0);
  g->strut_min = c->strut_min;
  g->strut_max = c->strut_max;
}

/* The arm's ball point at angle theta and its derivative d/dtheta. */
static void arm_ball(const kcrefGeom *g, double theta, double b[3], double db[3]) {
  double r0[3], w[3], r[3];
  kcrefMat3 rot;
  fb_sub3(g->ball, g->a0, r0);
  v_set(w, theta * g->axis[0], theta * g->axis[1], theta * g->axis[2]);
  m_rotvec(w, &rot);
  m_apply(&rot, r0, r);
  v_axpy(b, g->a0, 1.0, r);
  fb_cross3(g->axis, r, db);
}

/* A knuckle point p (design position) in the current pose: x = b + R (p - ball0); u = R (p -
 * ball0) is its lever from the ball joint. */
static void knuckle_point(const kcrefGeom *g, const kcrefState *q, const double b[3],
                          const double p[3], double x[3], double u[3]) {
  double d[3];
  fb_sub3(p, g->ball, d);
  m_apply(&q->rot, d, u);
  v_axpy(x, b, 1.0, u);
}

/* Residual r[4] and Jacobian jac[4][4] (columns: dtheta, then the knuckle's rotation
 * increment dw, x = exp([dw]) R applied on the left, in the solved frame):
 *   r0 = wheel centre z - (design z + travel)
 *   r1 = |outer - inner| - design length
 *   r2, r3 = (R n1) . (top - lower), (R n2) . (top - lower)   (strut axis through the top) */
static void residual(const kcrefGeom *g, const kcrefState *q, double travel, double r[4],
                     double jac[4][4]) {
  double b[3], db[3], x[3], u[3], n[3], tmp[3];
  arm_ball(g, q->theta, b, db);
  knuckle_point(g, q, b, g->wc, x, u);
  r[0] = x[2] - g->wc[2] - travel;
  jac[0][0] = db[2];
  jac[0][1] = u[1], jac[0][2] = -u[0], jac[0][3] = 0.0; /* u x e_z */
  knuckle_point(g, q, b, g->outer, x, u);
  double inner[3] = {g->inner[0], g->inner[1] + g->rack, g->inner[2]};
  fb_sub3(x, inner, n);
  double len = fb_norm3(n);
  r[1] = len - g->link_length;
  for (int i = 0; i < 3; i++)
    n[i] /= len;
  jac[1][0] = fb_dot3(n, db);
  fb_cross3(u, n, tmp);
  for (int j = 0; j < 3; j++)
    jac[1][1 + j] = tmp[j];
  double v[3], rn[3], t1[3], t2[3];
  knuckle_point(g, q, b, g->lower, x, u);
  fb_sub3(g->top, x, v);
  const double *nrm[2] = {g->n1, g->n2};
  for (int k = 0; k < 2; k++) {
    m_apply(&q->rot, nrm[k], rn);
    r[2 + k] = fb_dot3(rn, v);
    jac[2 + k][0] = -fb_dot3(rn, db);
    fb_cross3(rn, v, t1);
    fb_cross3(u, rn, t2);
    for (int j = 0; j < 3; j++)
      jac[2 + k][1 + j] = t1[j] - t2[j];
  }
}

static double inf_norm4(const double r[4]) {
  double m = 0.0;
  for (int i = 0; i < 4; i++)
    m = fmax(m, fabs(r[i]));
  return m;
}

/* Solves a x = rhs (4x4, partial pivoting on row-scaled pivots); 0 if singular. */
static int solve4(double a_in[4][4], const double rhs[4], double x[4]) {
  double a[4][5];
  for (int i = 0; i < 4; i++) {
    double s = 0.0;
    for (int j = 0; j < 4; j++)
      s = fmax(s, fabs(a_in[i][j]));
    if (s == 0.0) return 0;
    for (int j = 0; j < 4; j++)
      a[i][j] = a_in[i][j] / s;
    a[i][4] = rhs[i] / s;
  }
  for (int c = 0; c < 4; c++) {
    int p = c;
    for (int i = c + 1; i < 4; i++)
      if (fabs(a[i][c]) > fabs(a[p][c])) p = i;
    if (fabs(a[p][c]) < KCREF_PIVOT_MIN) return 0;
    if (p != c)
      for (int j = 0; j < 5; j++) {
        double t = a[c][j];
        a[c][j] = a[p][j], a[p][j] = t;
      }
    for (int i = c + 1; i < 4; i++) {
      double f = a[i][c] / a[c][c];
      for (int j = c; j < 5; j++)
        a[i][j] -= f * a[c][j];
    }
  }
  for (int i = 3; i >= 0; i--) {
    double s = a[i][4];
    for (int j = i + 1; j < 4; j++)
      s -= a[i][j] * x[j];
    x[i] = s / a[i][i];
  }
  return 1;
}

static void state_update(kcrefState *q, const double dq[4]) {
  kcrefMat3 rot, out;
  q->theta += dq[0];
  m_rotvec(dq + 1, &rot);
  m_mul(&rot, &q->rot, &out);
  q->rot = out;
}

/* Newton from q at one travel; returns the iterations (>0) or -1 on failure (q unchanged). */
static int newton(const kcrefGeom *g, kcrefState *q, double travel, double *res_out) {
  kcrefState w = *q;
  double r[4], jac[4][4], dq[4], mr[4];
  double best = INFINITY;
  int stall = 0;
  for (int it = 1; it <= KCREF_MAX_ITER; it++) {
    residual(g, &w, travel, r, jac);
    double res = inf_norm4(r);
    if (!isfinite(res)) return -1;
    if (res <= KCREF_TOL) {
      *q = w;
      *res_out = res;
      return it;
    }
    /* rounding floor: stop once the residual no longer falls, accept if near the tolerance */
    if (res >= best) stall++;
    best = fmin(best, res);
    if (stall >= 3) {
      if (best > 10.0 * KCREF_TOL) return -1;
      *q = w;
      *res_out = res;
      return it;
    }
    for (int i = 0; i < 4; i++)
      mr[i] = -r[i];
    if (!solve4(jac, mr, dq)) return -1;
    if (inf_norm4(dq) > 0.5) return -1; /* a step of half a radian: no nearby closure */
    state_update(&w, dq);
  }
  return -1;
}

/* d(state)/d(travel) at a solution: J dq = -dr/dtravel = e0. */
static int tangent(const kcrefGeom *g, const kcrefState *q, double travel, double dq[4]) {
  double r[4], jac[4][4], rhs[4] = {1, 0, 0, 0};
  residual(g, q, travel, r, jac);
  return solve4(jac, rhs, dq);
}

/* The strut length |top - lower| at a state. */
static double strut_length(const kcrefGeom *g, const kcrefState *q) {
  double b[3], db[3], x[3], u[3], v[3];
  arm_ball(g, q->theta, b, db);
  knuckle_point(g, q, b, g->lower, x, u);
  fb_sub3(g->top, x, v);
  return fb_norm3(v);
}

/* Continuation in the rack shift at zero travel (Newton from the previous step). */
static kcrefStatus continue_rack(kcrefGeom *g, double rack, kcrefState *q, int *total) {
  double h = KCREF_RACK_STEP, r = 0.0;
  while (g->rack != rack) {
    double from = g->rack, d = rack - from;
    if (fabs(d) > h) d = d > 0 ? h : -h;
    kcrefState trial = *q;
    g->rack = fabs(rack - (from + d)) < 1e-15 ? rack : from + d;
    int n = newton(g, &trial, 0.0, &r);
    if (n < 0) {
      g->rack = from;
      h *= 0.5;
      if (h < KCREF_MIN_STEP) return KCREF_NO_CLOSURE;
      continue;
    }
    *total += n;
    *q = trial;
  }
  return KCREF_OK;
}

/* Continuation from design (travel 0, rack 0): first the rack shift at zero travel, then the
 * travel, with a tangent predictor and step halving. */
static kcrefStatus solve_state(kcrefGeom *g, double rack, double travel, kcrefState *q, double *res,
                               int *iters) {
  kcrefState cur = {0.0, {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}};
  double z = 0.0, h = KCREF_STEP, r = 0.0;
  int total = 0;
  int n = newton(g, &cur, 0.0, &r);
  if (n < 0) return KCREF_NO_CLOSURE;
  total += n;
  if (continue_rack(g, rack, &cur, &total) != KCREF_OK) return KCREF_NO_CLOSURE;
  double len = strut_length(g, &cur);
  if ((g->strut_min > 0 && len < g->strut_min) || (g->strut_max > 0 && len > g->strut_max))
    return KCREF_STRUT_RANGE;
  while (z != travel) {
    double dz = travel - z;
    if (fabs(dz) > h) dz = dz > 0 ? h : -h;
    double dq[4];
    kcrefState trial = cur;
    if (tangent(g, &cur, z, dq)) {
      for (int i = 0; i < 4; i++)
        dq[i] *= dz;
      state_update(&trial, dq);
    }
    n = newton(g, &trial, z + dz, &r);
    if (n < 0) {
      h *= 0.5;
      if (h < KCREF_MIN_STEP) return KCREF_NO_CLOSURE;
      continue;
    }
    total += n;
    len = strut_length(g, &trial);
    if ((g->strut_min > 0 && len < g->strut_min) || (g->strut_max > 0 && len > g->strut_max))
      return KCREF_STRUT_RANGE;
    cur = trial;
    z = fabs(travel - (z + dz)) < 1e-15 ? travel : z + dz;
  }
  double rr[4], jac[4][4];
  residual(g, &cur, travel, rr, jac);
  *q = cur;
  *res = inf_norm4(rr);
  *iters = total;
  return KCREF_OK;
}

/* Velocity per unit travel of the knuckle point now at x. */
static void point_rate(const kcrefGeom *g, const kcrefState *q, const double dq[4],
                       const double x[3], double v[3]) {
  double b[3], db[3], rel[3], wx[3];
  arm_ball(g, q->theta, b, db);
  fb_sub3(x, b, rel);
  fb_cross3(dq + 1, rel, wx);
  for (int i = 0; i < 3; i++)
    v[i] = db[i] * dq[0] + wx[i];
}

static int check_corner(const kcrefCorner *c) {
  const double *pts[8] = {c->lca_front,   c->lca_rear,   c->lca_ball,   c->strut_top,
                          c->strut_lower, c->link_inner, c->link_outer, c->wheel_centre};
  for (int i = 0; i < 8; i++)
    for (int j = 0; j < 3; j++)
      if (!isfinite(pts[i][j])) return 0;
  if (!(c->wheel_radius > 0) || !isfinite(c->camber_deg) || !isfinite(c->toe_deg) ||
      !isfinite(c->rack_shift) || fabs(c->camber_deg) >= 45 || fabs(c->toe_deg) >= 45)
    return 0;
  double d[3];
  fb_sub3(c->lca_rear, c->lca_front, d);
  if (fb_norm3(d) < 1e-6) return 0;
  fb_sub3(c->strut_top, c->strut_lower, d);
  return fb_norm3(d) >= 1e-6;
}

/* Fills the reported quantities from a solved state (left-wheel formulas on the vectors of
 * the solved frame, which is the left wheel's frame mirrored for the right wheel: every y
 * of the formulas below is sgn * y of the vehicle frame). */
static void report(const kcrefGeom *g, const kcrefState *q, double travel, kcrefResult *o) {
  double b[3], db[3], w[3], u[3], s[3], k[3], dq[4] = {0, 0, 0, 0};
  arm_ball(g, q->theta, b, db);
  knuckle_point(g, q, b, g->wc, w, u);
  m_apply(&q->rot, g->spin, s);
  fb_sub3(g->top, b, k);
  double sy = g->sgn * s[1], ky = g->sgn * k[1];
  o->travel = travel;
  o->camber_deg = atan2(-s[2], sy) / FB_DEG;
  o->toe_deg = atan2(s[0], sy) / FB_DEG;
  o->caster_deg = atan2(-k[0], k[2]) / FB_DEG;
  o->kpi_deg = atan2(-ky, k[2]) / FB_DEG;
  double c[3];
  contact_point(w, s, g->radius, c);
  /* steer axis meets the ground plane z = C_z at G = ball + t k */
  double t = (c[2] - b[2]) / k[2], gp[3];
  v_axpy(gp, b, t, k);
  /* wheel heading h = unit(s_y, -s_x) and lateral l = (s_x, s_y) / |.| in the ground plane
   * (left-wheel components) */
  double hn = hypot(s[0], sy);
  double hx = sy / hn, hy = -s[0] / hn; /* forward along the wheel's ground line */
  double gcx = gp[0] - c[0], gcy = g->sgn * (gp[1] - c[1]);
  o->trail_mm = 1000.0 * (gcx * hx + gcy * hy);
  o->scrub_mm = -1000.0 * (gcx * (-hy) + gcy * hx);
  o->wc_dx_mm = 1000.0 * (w[0] - g->wc[0]);
  o->wc_dy_mm = 1000.0 * g->sgn * (w[1] - g->wc[1]);
  o->wc_dz_mm = 1000.0 * (w[2] - g->wc[2]);
  double xl[3], ul[3], vl[3];
  knuckle_point(g, q, b, g->lower, xl, ul);
  fb_sub3(g->top, xl, vl);
  double len = fb_norm3(vl);
  o->strut_length_mm = 1000.0 * len;
  tangent(g, q, travel, dq);
  double rate_l[3], rate_c[3];
  point_rate(g, q, dq, xl, rate_l);
  o->motion_ratio = fb_dot3(vl, rate_l) / len; /* -dL/dz, dL = -(v/|v|) . dx_lower */
  /* roll centre: the knuckle point at the design contact, carried to this pose */
  double pc[3], upc[3];
  knuckle_point(g, q, b, g->contact0, pc, upc);
  point_rate(g, q, dq, pc, rate_c);
  o->rch_mm = 1000.0 * (g->sgn * pc[1]) * (g->sgn * rate_c[1]) / rate_c[2];
  for (int i = 0; i < 4; i++)
    o->dstate_dtravel[i] = dq[i];
  o->arm_angle = q->theta;
  v_copy(o->contact, c);
  v_copy(o->wheel_centre, w);
  v_copy(o->spin_axis, s);
  v_copy(o->steer_axis, k);
  v_copy(o->steer_ground, gp);
  v_copy(o->arm_ball, b);
  v_copy(o->contact_carried, pc);
  v_copy(o->carried_rate, rate_c);
  memcpy(o->rot, q->rot.m, sizeof o->rot);
  double rb[3];
  m_apply(&q->rot, g->ball, rb);
  fb_sub3(b, rb, o->trans);
}

kcrefStatus kcref_solve(const kcrefCorner *c, kcrefSide side, double travel, kcrefResult *out) {
  memset(out, 0, sizeof *out);
  if (!c || !check_corner(c) || !isfinite(travel) || (side != KCREF_LEFT && side != KCREF_RIGHT))
    return KCREF_BAD_INPUT;
  kcrefGeom g;
  geom_init(c, side, &g);
  kcrefState q;
  double res = 0.0;
  int iters = 0;
  kcrefStatus st = solve_state(&g, c->rack_shift, travel, &q, &res, &iters);
  if (st != KCREF_OK) return st;
  report(&g, &q, travel, out);
  out->residual = res;
  out->iterations = iters;
  return KCREF_OK;
}

int kcref_sweep(const kcrefCorner *c, kcrefSide side, double from, double step, int n,
                kcrefResult *out, kcrefStatus *status) {
  *status = KCREF_OK;
  for (int i = 0; i < n; i++) {
    kcrefStatus st = kcref_solve(c, side, from + i * step, &out[i]);
    if (st != KCREF_OK) {
      *status = st;
      return i;
    }
  }
  return n;
}

const char *kcref_status_text(kcrefStatus st) {
  switch (st) {
  case KCREF_OK:
    return "ok";
  case KCREF_BAD_INPUT:
    return "bad input (non-finite value, zero-length axis, radius <= 0 or |angle| >= 45 deg)";
  case KCREF_NO_CLOSURE:
    return "the loop cannot close (Newton found no solution on the path from design)";
  case KCREF_STRUT_RANGE:
    return "the strut length leaves its range";
  }
  return "unknown status";
}

void kcref_e90_front(kcrefCorner *c) {
  memset(c, 0, sizeof *c);
  v_set(c->wheel_centre, 0.0, 0.750062, 0.0);
  v_set(c->lca_front, 0.27051, 0.34544, -0.05969);
  v_set(c->lca_rear, -0.04318, 0.37338, -0.12573);
  v_set(c->lca_ball, 0.02794, 0.66294, -0.10414);
  v_set(c->strut_top, -0.08382, 0.54102, 0.46863);
  v_set(c->strut_lower, -0.00508, 0.61976, -0.00127);
  v_set(c->link_inner, -0.2, 0.2, -0.05);
  v_set(c->link_outer, -0.2, 0.574803759, -0.00127);
  c->camber_deg = -2.0;
  c->toe_deg = 0.0;
  c->wheel_radius = 0.3186;
}

void kcref_strut_rear(kcrefCorner *c) {
  memset(c, 0, sizeof *c);
  v_set(c->wheel_centre, 0.0, 0.7495, 0.0);
  v_set(c->lca_front, 0.20, 0.33, -0.08);
  v_set(c->lca_rear, -0.20, 0.33, -0.08);
  v_set(c->lca_ball, 0.0, 0.68, -0.11);
  v_set(c->strut_top, 0.02, 0.56, 0.50);
  v_set(c->strut_lower, 0.0, 0.63, 0.02);
  v_set(c->link_inner, -0.22, 0.33, -0.04);
  v_set(c->link_outer, -0.20, 0.66, -0.04);
  c->camber_deg = -1.5;
  c->toe_deg = 0.1;
  c->wheel_radius = 0.3186;
}
