/* The geometry of a wheel on the rig (kc-definitions of the reference; left-wheel formulas,
 * the right wheel's vectors mirrored y -> -y first): camber and toe from the spin axis, caster
 * and kingpin inclination from the steer axis (lower ball joint to its upper point: the
 * strut's top on the rod, the upper ball joint), trail and scrub where the steer axis meets the
 * ground plane through the contact point (along the wheel's heading and across it), wheel-centre
 * displacement, strut seat distance, the design contact point carried by the knuckle; their rates
 * along an equilibrium tangent by a central difference of the poses. */
#include <math.h>
#include <string.h>

#include "kc_internal.h"

static void fr_mirror(int s, double v[3]) {
  if (s) v[1] = -v[1];
}

double fr_kc_strut_length(const frKcRig *k, int i) {
  double pt[3], pl[3], d[3];
  fr_seat_point(k->v, i, 0, pt, NULL);
  fr_seat_point(k->v, i, 1, pl, NULL);
  fb_sub3(pt, pl, d);
  return fb_norm3(d);
}

void fr_kc_geom(const frKcRig *k, int s, double q[FR_KQ_COUNT]) {
  const frVehicle *v = k->v;
  int i = 2 * k->axle + s;
  double sp[3], top[3], ball[3], kv[3], wc[3], c[3];
  fr_wheel_axis_left(v, i, sp);
  if (s)
    for (int j = 0; j < 3; j++)
      sp[j] = -sp[j]; /* outboard */
  fr_mirror(s, sp);
  q[FR_KQ_CAMBER] = atan2(-sp[2], sp[1]) / FB_DEG;
  q[FR_KQ_TOE] = atan2(sp[0], sp[1]) / FB_DEG;
  fr_vehicle_point(v, v->geo.c[i].kp_body, v->geo.c[i].r_kp, top, NULL);
  fr_vehicle_point(v, fr_body_index(i, FR_ROLE_KNUCKLE), v->geo.c[i].r_ball_knuckle, ball, NULL);
  fr_mirror(s, top), fr_mirror(s, ball);
  fb_sub3(top, ball, kv);
  q[FR_KQ_CASTER] = atan2(-kv[0], kv[2]) / FB_DEG;
  q[FR_KQ_KPI] = atan2(-kv[1], kv[2]) / FB_DEG;
  fr_wheel_contact_point(v, i, k->m->corner[i].tire.r0, c);
  fr_mirror(s, c);
  double t = (c[2] - ball[2]) / kv[2], g[3];
  for (int j = 0; j < 3; j++)
    g[j] = ball[j] + t * kv[j];
  /* along the wheel's heading on the ground h, and across it outboard l */
  double hn = hypot(sp[1], sp[0]), h[3] = {sp[1] / hn, -sp[0] / hn, 0.0}, l[3] = {-h[1], h[0], 0};
  double gc[3];
  fb_sub3(g, c, gc);
  q[FR_KQ_TRAIL] = 1e3 * fb_dot3(gc, h);
  q[FR_KQ_SCRUB] = -1e3 * fb_dot3(gc, l);
  fr_wheel_centre(v, i, wc, NULL);
  double d0[3];
  memcpy(d0, k->wc0[s], sizeof d0);
  fr_mirror(s, wc), fr_mirror(s, d0);
  for (int j = 0; j < 3; j++)
    q[FR_KQ_WCX + j] = 1e3 * (wc[j] - d0[j]);
  q[FR_KQ_L] = fr_kc_strut_length(k, i);
  double pc[3]; /* the design contact point carried by the knuckle */
  fr_vehicle_point(v, fr_body_index(i, FR_ROLE_KNUCKLE), k->r_c0[s], pc, NULL);
  fr_mirror(s, pc);
  for (int j = 0; j < 3; j++)
    q[FR_KQ_CX + j] = pc[j];
}

void fr_kc_geom_rates(frKcRig *k, const double *dx, double q[2][FR_KQ_COUNT],
                      double dq[2][FR_KQ_COUNT]) {
  size_t n = fr_static_dof(k->st);
  double big = 0.0;
  for (size_t j = 0; j < n; j++)
    big = fmax(big, fabs(dx[j]));
  double eps = big > 0.0 ? 1e-6 / big : 1.0, qm[FR_KQ_COUNT];
  for (int s = 0; s < 2; s++)
    fr_kc_geom(k, s, q[s]);
  double qp2[2][FR_KQ_COUNT];
  fr_static_move(k->st, dx, eps);
  for (int s = 0; s < 2; s++)
    fr_kc_geom(k, s, qp2[s]);
  fr_static_move(k->st, dx, -eps);
  for (int s = 0; s < 2; s++) {
    fr_kc_geom(k, s, qm);
    for (int j = 0; j < FR_KQ_COUNT; j++)
      dq[s][j] = (qp2[s][j] - qm[j]) / (2.0 * eps);
  }
  fr_static_move(k->st, NULL, 0.0);
  /* the points' rates exactly: the wheel centre, the carried contact point, the strut */
  for (int s = 0; s < 2; s++) {
    int i = 2 * k->axle + s, kn = fr_body_index(i, FR_ROLE_KNUCKLE);
    const frCornerGeom *g = &k->v->geo.c[i];
    double vw[3], vc[3], vt[3], vl[3], pt[3], pl[3], e[3];
    fr_static_point_rate(k->st, dx, kn, g->r_wc_knuckle, vw);
    fr_static_point_rate(k->st, dx, kn, k->r_c0[s], vc);
    fr_static_point_rate(k->st, dx, g->seat_body[0], g->r_seat[0], vt);
    fr_static_point_rate(k->st, dx, g->seat_body[1], g->r_seat[1], vl);
    fr_seat_point(k->v, i, 0, pt, NULL);
    fr_seat_point(k->v, i, 1, pl, NULL);
    fb_sub3(pt, pl, e);
    double L = fb_norm3(e), dv[3];
    fb_sub3(vt, vl, dv);
    fr_mirror(s, vw), fr_mirror(s, vc);
    for (int j = 0; j < 3; j++)
      dq[s][FR_KQ_WCX + j] = 1e3 * vw[j], dq[s][FR_KQ_CX + j] = vc[j];
    dq[s][FR_KQ_L] = fb_dot3(e, dv) / L;
  }
}

double fr_kc_rch(const double *q, const double *dq) {
  return 1e3 * q[FR_KQ_CY] * dq[FR_KQ_CY] / dq[FR_KQ_CZ];
}

void fr_kc_row_fill(const frKcRig *k, int s, const double *q, const double *dq, double dzdt,
                    frKcRow *r) {
  (void)k;
  memset(r, 0, sizeof *r);
  r->travel_mm = q[FR_KQ_WCZ];
  r->camber_deg = q[FR_KQ_CAMBER], r->toe_deg = q[FR_KQ_TOE];
  r->caster_deg = q[FR_KQ_CASTER], r->kpi_deg = q[FR_KQ_KPI];
  r->trail_mm = q[FR_KQ_TRAIL], r->scrub_mm = q[FR_KQ_SCRUB];
  for (int j = 0; j < 3; j++)
    r->wc_d_mm[j] = q[FR_KQ_WCX + j];
  r->strut_length_mm = 1e3 * q[FR_KQ_L];
  r->motion_ratio = -dq[FR_KQ_L] / dzdt;
  r->rch_mm = fr_kc_rch(q, dq);
  (void)s;
}
