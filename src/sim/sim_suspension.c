/* Step stage "suspension forces": per corner its template's force op (corner_*.c) from the
 * elements here: spring, damper, bump and rebound stops between the seats of its
 * spring-damper unit (a strut's rod and knuckle, a coil-over's chassis and arm), the top
 * mount bushing between the unit's upper end and the chassis body point, the lower-arm bushings
 * where a corner has them; the anti-roll bars and the constant chassis load; all into the
 * force buffer, each bushing's body-side wrench kept per attachment. */
#include <math.h>
#include <string.h>

#include "vehicle_internal.h"

/* A bushing between the chassis point (pb, vb, world) and point r of body k: relative
 * displacement and small rotation (the skew part of Rc^T Rb) in the bushing frame R (rows,
 * chassis frame), load added to both bodies; w gets the load on the chassis at pb (world). */
/* y = A x and y = A^T x for a 3x3 row matrix (sums in index order). */
static inline void fr_rows3(const double A[3][3], const double x[3], double y[3]) {
  for (int q = 0; q < 3; q++)
    y[q] = A[q][0] * x[0] + A[q][1] * x[1] + A[q][2] * x[2];
}
static inline void fr_cols3(const double A[3][3], const double x[3], double y[3]) {
  for (int a = 0; a < 3; a++)
    y[a] = A[0][a] * x[0] + A[1][a] * x[1] + A[2][a] * x[2];
}

void fr_bushing_rel(const frVehicle *v, const double pb[3], const double vb[3], int k_body,
                    const double r[3], double dl[6], double wl[6], double pr[3]) {
  double vr[3];
  fr_vehicle_point(v, k_body, r, pr, vr); /* the point on b: x + R r, velocity v + w x (R r) */
  fr_rel_motion(v->d.rot[FR_BODY_CHASSIS], v->d.body[FR_BODY_CHASSIS].avel, pb, vb,
                v->d.rot[k_body], v->d.body[k_body].avel, pr, vr, NULL, dl, wl);
}

/* fr_bushing_apply on the relative motion rel (d, w: 6 each, as fr_bushing_rel gives them)
 * and pr, the bushing's point on body k_body, world. */
static void fr_bushing_apply_rel(frVehicle *v, const double pb[3], int k_body, const double R[3][3],
                                 const frBushingModel *bm, const double *u, const double d[6],
                                 const double w6[6], const double pr[3], frAttachWrench *w) {
  const double *Rc = v->d.rot[FR_BODY_CHASSIS];
  double dl[6], wl[6], db[6], wb[6], f[6], fc[6], pa[3];
  memcpy(dl, d, sizeof dl);
  memcpy(wl, w6, sizeof wl);
  memcpy(pa, pb, sizeof pa);
  if (u) { /* the chassis end moved by the body's elastic deformation (chassis frame) */
    double uw[3];
    for (int k = 0; k < 6; k++)
      dl[k] -= u[k], wl[k] -= u[6 + k];
    fr_ode_rot(Rc, u, uw);
    for (int k = 0; k < 3; k++)
      pa[k] += uw[k];
  }
  /* into the bushing frame, the load there, and back to the chassis frame */
  fr_rows3(R, dl, db);
  fr_rows3(R, dl + 3, db + 3);
  fr_rows3(R, wl, wb);
  fr_rows3(R, wl + 3, wb + 3);
  if (bm->e.ops == &fr_bushing_linear_ops) /* its law in line: f = -(K d + C w), the same */
    for (int k = 0; k < 6; k++)            /*   operations on the same k and c */
      f[k] = -(bm->k[k] * db[k] + bm->c[k] * wb[k]);
  else
    fr_bushing_load(bm, db, wb, f);
  fr_cols3(R, f, fc);
  fr_cols3(R, f + 3, fc + 3);
  double F[3], T[3];
  fr_ode_rot(Rc, fc, F);
  fr_ode_rot(Rc, fc + 3, T);
  fr_force_at(v, k_body, F, pr);
  fr_torque_add(v, k_body, T);
  for (int k = 0; k < 3; k++)
    w->f[k] = -F[k], w->t[k] = -T[k], w->p[k] = pa[k];
  fr_force_at(v, FR_BODY_CHASSIS, w->f, pa);
  fr_torque_add(v, FR_BODY_CHASSIS, w->t);
}

void fr_bushing_apply(frVehicle *v, const double pb[3], const double vb[3], int k_body,
                      const double r[3], const double R[3][3], const frBushingModel *bm,
                      const double *u, frAttachWrench *w) {
  double pr[3], dl[6], wl[6];
  fr_bushing_rel(v, pb, vb, k_body, r, dl, wl, pr);
  fr_bushing_apply_rel(v, pb, k_body, R, bm, u, dl, wl, pr, w);
}

void fr_top_mount(frVehicle *v, int i) {
  frCornerData *d = &v->d.c[i];
  if (v->model->rigid_joints) { /* an ideal joint: its load is ODE's (not in the buffer) */
    memset(&d->w_mount, 0, sizeof d->w_mount);
    memset(d->out.mount_force, 0, sizeof d->out.mount_force);
    memset(d->out.mount_torque, 0, sizeof d->out.mount_torque);
    return;
  }
  double pb[3], vb[3], u[12];
  const double *el = fr_flex_mount_motion(v, i, u);
  const frCornerGeom *g = &v->geo.c[i];
  if (el) { /* the undeformed mount, the elastic motion given to the bushing; the unit's
               upper end relative to it noted for the modal update over the step, and the
               bushing's load on that motion */
    double pr[3], *r0 = v->flex.r0 + 6 * i, *v0 = v->flex.v0 + 6 * i;
    fr_vehicle_point(v, FR_BODY_CHASSIS, g->r_mount, pb, vb);
    fr_bushing_rel(v, pb, vb, g->seat_body[0], g->r_seat[0], r0, v0, pr);
    fr_bushing_apply_rel(v, pb, g->seat_body[0], (const double(*)[3])g->R_mount,
                         &v->model->corner[i].top_mount, el, r0, v0, pr, &d->w_mount);
  } else {
    (void)fr_vehicle_body_point(v, i, pb, vb); /* a mount: a valid id */
    fr_bushing_apply(v, pb, vb, g->seat_body[0], g->r_seat[0], (const double(*)[3])g->R_mount,
                     &v->model->corner[i].top_mount, NULL, &d->w_mount);
  }
  for (int k = 0; k < 3; k++)
    d->out.mount_force[k] = d->w_mount.f[k], d->out.mount_torque[k] = d->w_mount.t[k];
}

/* Lower-arm bushings at both pivots, where the corner has them instead of a revolute; a pivot
 * with a body.attachments node on a flexible chassis takes that node's elastic motion. */
void fr_lca_bushings(frVehicle *v, int i) {
  if (!v->model->corner[i].lca_bushed || v->model->rigid_joints) return;
  const frCornerGeom *g = &v->geo.c[i];
  for (int k = 0; k < 2; k++) {
    double pb[3], vb[3], u[12];
    fr_vehicle_point(v, FR_BODY_CHASSIS, g->r_piv_chassis[k], pb, vb);
    int slot = fr_flex_lca_slot(v, i, k);
    const double *el = slot >= 0 ? fr_flex_mount_motion(v, slot, u) : NULL;
    if (el) { /* a body.attachments node: coupled as the top mount is */
      double pr[3], *r0 = v->flex.r0 + 6 * slot, *v0 = v->flex.v0 + 6 * slot;
      fr_bushing_rel(v, pb, vb, fr_body_index(i, FR_ROLE_LCA), g->r_piv_lca[k], r0, v0, pr);
      fr_bushing_apply_rel(v, pb, fr_body_index(i, FR_ROLE_LCA), (const double(*)[3])g->R_lca,
                           &v->model->corner[i].lca_bushing, el, r0, v0, pr, &v->d.c[i].w_lca[k]);
    } else
      fr_bushing_apply(v, pb, vb, fr_body_index(i, FR_ROLE_LCA), g->r_piv_lca[k],
                       (const double(*)[3])g->R_lca, &v->model->corner[i].lca_bushing, NULL,
                       &v->d.c[i].w_lca[k]);
  }
}

void fr_seat_forces(frVehicle *v, int i, double *fax_out, double e[3]) {
  const frCornerModel *c = &v->model->corner[i];
  const frCornerGeom *g = &v->geo.c[i];
  frCornerData *d = &v->d.c[i];
  double pt[3], vt[3], pl[3], vl[3], dp[3], dv[3];
  fr_seat_point(v, i, 0, pt, vt);
  fr_seat_point(v, i, 1, pl, vl);
  fb_sub3(pt, pl, dp);
  fb_sub3(vt, vl, dv);
  double L = fb_norm3(dp);
  for (int k = 0; k < 3; k++)
    e[k] = dp[k] / L;
  double Ld = fb_dot3(e, dv);
  double fs = fr_spring_force(&c->spring, L);
  double fd = v->d.damper_scale * fr_damper_force(&c->damper, Ld);
  double comp = c->strut_design - L;
  double fb = fr_stop_force(&c->bump, comp, -Ld), fr = fr_stop_force(&c->rebound, -comp, Ld);
  double fax = fs - fd + fb - fr; /* pushes the seats apart */
  double f_up[3] = {fax * e[0], fax * e[1], fax * e[2]},
         f_lo[3] = {-fax * e[0], -fax * e[1], -fax * e[2]};
  fr_force_at(v, g->seat_body[0], f_up, pt);
  fr_force_at(v, g->seat_body[1], f_lo, pl);
  d->out.spring_force = fs;
  d->out.damper_force = fd;
  d->out.stop_force = fb - fr;
  d->out.strut_length = L;
  d->out.travel = comp;
  *fax_out = fax;
}

void fr_vehicle_corner_forces(frVehicle *v, int i) { v->model->corner[i].ops->forces(v, i); }

void fr_vehicle_arb_forces(frVehicle *v) {
  for (int a = 0; a < 2; a++) {
    if (!v->model->arb_on[a] || !v->model->axle_on[a]) continue;
    double dz[2], vz[2], p[2][3], up[3];
    for (int s = 0; s < 2; s++) {
      int i = 2 * a + s;
      double pv[3], pc[3], vc[3], rel[3], rl[3], cl[3];
      fr_vehicle_point(v, fr_body_index(i, FR_ROLE_LCA), v->geo.c[i].r_arb_lca, p[s], pv);
      fr_vehicle_point(v, FR_BODY_CHASSIS, v->geo.c[i].r_arb_chassis, pc, vc);
      fb_sub3(p[s], pc, rel);
      fb_sub3(pv, vc, rl);
      fr_ode_rot_t(v->d.rot[FR_BODY_CHASSIS], rel, cl);
      dz[s] = cl[2];
      fr_ode_rot_t(v->d.rot[FR_BODY_CHASSIS], rl, cl);
      vz[s] = cl[2];
    }
    double f = fr_arb_force(&v->model->arb[a], dz[0], dz[1], vz[0], vz[1]);
    v->d.arb_force[a] = f; /* its chassis side: -f up at the left link, +f at the right */
    const double *R = v->d.rot[FR_BODY_CHASSIS];
    up[0] = R[2], up[1] = R[6], up[2] = R[10];
    for (int s = 0; s < 2; s++) {
      double fs = s == 0 ? f : -f;
      double fl[3] = {fs * up[0], fs * up[1], fs * up[2]},
             fc[3] = {-fs * up[0], -fs * up[1], -fs * up[2]};
      fr_force_at(v, fr_body_index(2 * a + s, FR_ROLE_LCA), fl, p[s]);
      fr_force_at(v, FR_BODY_CHASSIS, fc, p[s]);
    }
  }
}

frStatus fr_stage_suspension(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)a, (void)err;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_corner_on(v->model, i)) fr_vehicle_corner_forces(v, i);
  fr_vehicle_arb_forces(v);
  const double *f = v->d.load_force, *t = v->d.load_torque;
  if (f[0] != 0.0 || f[1] != 0.0 || f[2] != 0.0) fr_force_add(v, FR_BODY_CHASSIS, f);
  if (t[0] != 0.0 || t[1] != 0.0 || t[2] != 0.0) fr_torque_add(v, FR_BODY_CHASSIS, t);
  return FR_OK;
}

/* ---- stage "arm bushings, implicit": the lower-arm bushings' change over the step ----
 * The light arm on its stiff bushings rocks about the ball joint at several hundred hertz
 * (the sedan's front arm near 600 Hz); with the bushings' loads of the step's start alone
 * that mode bounds the step to about 0.3 ms. This stage adds to those loads the change the
 * step's own velocity change makes: -(h K + C) dv at each pivot, dv = dw x r the arm's
 * rotation about the ball joint over the step, dw from
 *   (I_b + h D + h sum_j [r_j]x^T (h K + C) [r_j]x) dw = h tau,
 * I_b the arm's inertia about the ball, tau the torque about the ball of every load on it
 * (gravity included), K and C a pivot's translational stiffness and damping, D = h K_r + C_r
 * the rotational rows of both, r_j the pivots from the ball. The prediction takes the knuckle
 * and the chassis as held over the step (their masses are ten and several hundred times the
 * arm's) and the arm at its design attitude to the chassis (the matrix is then constant for
 * a step h, factored once). The motion the arm already has stays explicit, so the slower
 * modes through the bushings (the wheel's fore-aft mode near 22 Hz) keep their damping; the
 * arm's rocking is stable at any step, and at rest in equilibrium (tau = 0) nothing is added,
 * so the static solutions are the same. The outputs keep the loads of the present state. */

/* C = A B, and C = A^T B, for 3x3 matrices (sums in index order). */
static void fr_mat3_mul(const double A[3][3], const double B[3][3], double C[3][3]) {
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      C[a][b] = A[a][0] * B[0][b] + A[a][1] * B[1][b] + A[a][2] * B[2][b];
}
static void fr_mat3_tmul(const double A[3][3], const double B[3][3], double C[3][3]) {
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      C[a][b] = A[0][a] * B[0][b] + A[1][a] * B[1][b] + A[2][a] * B[2][b];
}

/* The implicit share of corner i at step h from the design geometry (chassis frame), as
 * matrices of the torque tau about the ball: dw = h A^-1 tau with
 * A = I_b + h D + h sum_j [r_j]x^T B [r_j]x, B = h K + C, D = h K_r + C_r; a pivot's load
 * change -B (dw x r_j) = M_j tau, the rotational rows' -D dw = N tau. */
static void fr_arm_matrices(const frCornerGeom *g, double h, double M[2][3][3], double N[3][3]) {
  double A[3][3], B[3][3], D[3][3], S[2][3][3];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      B[a][b] = h * g->lca_K[a][b] + g->lca_C[a][b];
      D[a][b] = h * g->lca_Kr[a][b] + g->lca_Cr[a][b];
      A[a][b] = g->lca_Ib[a][b] + h * D[a][b];
    }
  for (int j = 0; j < 2; j++) {
    const double *r = g->lca_r[j]; /* S = [r]x: S w = r x w */
    const double Sj[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
    memcpy(S[j], Sj, sizeof Sj);
    double BS[3][3], SBS[3][3];
    fr_mat3_mul((const double(*)[3])B, Sj, BS);
    fr_mat3_tmul(Sj, (const double(*)[3])BS, SBS);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++)
        A[a][b] += h * SBS[a][b];
  }
  /* h A^-1, column by column through A's Cholesky factor (A: an inertia plus positive
     semidefinite terms) */
  double L[3][3] = {{0}}, Ai[3][3];
  for (int c = 0; c < 3; c++) {
    double d = A[c][c];
    for (int k = 0; k < c; k++)
      d -= L[c][k] * L[c][k];
    L[c][c] = sqrt(d);
    for (int r = c + 1; r < 3; r++) {
      double e = A[r][c];
      for (int k = 0; k < c; k++)
        e -= L[r][k] * L[c][k];
      L[r][c] = e / L[c][c];
    }
  }
  for (int c = 0; c < 3; c++) {
    double y[3], x[3];
    for (int a = 0; a < 3; a++) {
      double e = (a == c) ? h : 0.0;
      for (int b = 0; b < a; b++)
        e -= L[a][b] * y[b];
      y[a] = e / L[a][a];
    }
    for (int a = 2; a >= 0; a--) {
      double e = y[a];
      for (int b = a + 1; b < 3; b++)
        e -= L[b][a] * x[b];
      x[a] = e / L[a][a];
    }
    for (int a = 0; a < 3; a++)
      Ai[a][c] = x[a];
  }
  /* dw x r_j = -[r_j]x dw: M_j = B [r_j]x hA^-1; N = -D hA^-1 */
  for (int j = 0; j < 2; j++) {
    double SA[3][3];
    fr_mat3_mul((const double(*)[3])S[j], (const double(*)[3])Ai, SA);
    fr_mat3_mul((const double(*)[3])B, (const double(*)[3])SA, M[j]);
  }
  fr_mat3_mul((const double(*)[3])D, (const double(*)[3])Ai, N);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      N[a][b] = -N[a][b];
}

static void fr_lca_implicit(frVehicle *v, int i, double h, const double grav[3]) {
  const frCornerGeom *g = &v->geo.c[i];
  frCornerData *d = &v->d.c[i];
  if (d->arm.h != h) {
    fr_arm_matrices(g, h, d->arm.M, d->arm.N);
    d->arm.h = h;
  }
  int k = fr_body_index(i, FR_ROLE_LCA);
  const double *Rc = v->d.rot[FR_BODY_CHASSIS];
  /* the torque about the ball of every load on the arm so far and of gravity, chassis frame
     (s: the centre of mass from the ball) */
  double s[3], fg[3], tw[3], tc[3];
  fr_ode_rot(v->d.rot[k], g->r_ball_lca, s);
  const frWrench *wb = &v->d.force[k];
  for (int a = 0; a < 3; a++)
    s[a] = -s[a], fg[a] = wb->f[a] + g->lca_mass * grav[a];
  fb_cross3(s, fg, tw);
  for (int a = 0; a < 3; a++)
    tw[a] += wb->t[a];
  fr_ode_rot_t(Rc, tw, tc);
  /* the loads' change onto the arm and the opposite onto the chassis, both at the chassis
     pivot point (from the suspension stage); the rotational rows' torque */
  for (int j = 0; j < 2; j++) {
    double fc[3], F[3], Fc[3];
    fr_rows3((const double(*)[3])d->arm.M[j], tc, fc);
    fr_ode_rot(Rc, fc, F);
    for (int a = 0; a < 3; a++)
      Fc[a] = -F[a];
    fr_force_at(v, k, F, d->w_lca[j].p);
    fr_force_at(v, FR_BODY_CHASSIS, Fc, d->w_lca[j].p);
  }
  double tcr[3], T[3], Tc[3];
  fr_rows3((const double(*)[3])d->arm.N, tc, tcr);
  fr_ode_rot(Rc, tcr, T);
  for (int a = 0; a < 3; a++)
    Tc[a] = -T[a];
  fr_torque_add(v, k, T);
  fr_torque_add(v, FR_BODY_CHASSIS, Tc);
}

frStatus fr_stage_implicit(frVehicle *v, const frStepArgs *a, frError *err) {
  (void)err;
  if (!(a->h > 0.0) || v->model->rigid_joints) return FR_OK;
  for (int i = 0; i < FR_CORNER_COUNT; i++)
    if (fr_corner_on(v->model, i) && v->model->corner[i].lca_bushed)
      fr_lca_implicit(v, i, a->h, v->d.gravity);
  return FR_OK;
}
