/* The checks of a solved increment that say whether its row can be trusted: the linkage away
 * from a lock (the ideal-joint Jacobian of each corner well conditioned), every bushing
 * within the range of deflection a rubber bushing has, and the wheel load near design where
 * the test holds the wheel at design height. Past a lock the static solve still finds an
 * equilibrium with bushings, the bushings carrying what the linkage cannot: those rows stop
 * the test (FR_ERR_NUMERIC naming the corner and the element). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kc_internal.h"

/* Singular values s[m] of the m x n matrix A (m <= n, rows scaled as they come) by one-sided
 * Jacobi on its rows (Hestenes), and in u[m] the weights of the rows in the combination of
 * the smallest (the rows that lose their independence). Returns the index of the smallest. */
static int fr_kc_svd_rows(int m, int n, double A[FR_LINKAGE_ROWS][FR_LINKAGE_COLS], double *s,
                          double *u) {
  double W[FR_LINKAGE_ROWS][FR_LINKAGE_ROWS];
  for (int a = 0; a < m; a++)
    for (int b = 0; b < m; b++)
      W[a][b] = a == b;
  for (int sweep = 0; sweep < 60; sweep++) {
    double off = 0.0;
    for (int a = 0; a < m; a++)
      for (int b = a + 1; b < m; b++) {
        double al = 0.0, be = 0.0, ga = 0.0;
        for (int q = 0; q < n; q++)
          al += A[a][q] * A[a][q], be += A[b][q] * A[b][q], ga += A[a][q] * A[b][q];
        if (ga == 0.0 || fabs(ga) <= 1e-15 * sqrt(al * be)) continue;
        off = fmax(off, fabs(ga) / sqrt(al * be));
        double z = (be - al) / (2.0 * ga), t = (z >= 0 ? 1.0 : -1.0) / (fabs(z) + hypot(1.0, z));
        double c = 1.0 / hypot(1.0, t), sn = c * t;
        for (int q = 0; q < n; q++) {
          double x = A[a][q], y = A[b][q];
          A[a][q] = c * x - sn * y, A[b][q] = sn * x + c * y;
        }
        for (int q = 0; q < m; q++) {
          double x = W[a][q], y = W[b][q];
          W[a][q] = c * x - sn * y, W[b][q] = sn * x + c * y;
        }
      }
    if (off <= 1e-15) break;
  }
  int lo = 0;
  for (int a = 0; a < m; a++) {
    double e = 0.0;
    for (int q = 0; q < n; q++)
      e += A[a][q] * A[a][q];
    s[a] = sqrt(e);
    if (s[a] < s[lo]) lo = a;
  }
  for (int q = 0; q < m; q++)
    u[q] = W[lo][q];
  return lo;
}

/* The inverse condition number of corner i's ideal-joint Jacobian (rotations as the
 * displacement they give FR_KC_LINK_L away, angle rows likewise), and the joint that weighs
 * most in its smallest singular value's row combination. */
#define FR_KC_LINK_L 0.1 /* [m] */
static double fr_kc_link_rcond(const frKcRig *k, const frStaticSpec *sp, int i,
                               const char **joint) {
  double J[FR_LINKAGE_ROWS][FR_LINKAGE_COLS], s[FR_LINKAGE_ROWS], u[FR_LINKAGE_ROWS];
  const char *names[FR_LINKAGE_ROWS];
  int m = fr_static_linkage(k->st, sp, i, J, names);
  *joint = "linkage";
  if (m == 0) return 1.0;
  for (int r = 0; r < m; r++) {
    int angle = 1; /* a row of angles has no translation entries */
    for (int c = 0; c < FR_LINKAGE_COLS; c++)
      if (c % 6 < 3 && J[r][c] != 0.0) angle = 0;
    for (int c = 0; c < FR_LINKAGE_COLS; c++) {
      if (c % 6 >= 3) J[r][c] /= FR_KC_LINK_L;
      if (angle) J[r][c] *= FR_KC_LINK_L;
    }
  }
  int lo = fr_kc_svd_rows(m, FR_LINKAGE_COLS, J, s, u);
  double smax = 0.0;
  int w = 0;
  for (int r = 0; r < m; r++) {
    smax = fmax(smax, s[r]);
    if (fabs(u[r]) > fabs(u[w])) w = r;
  }
  *joint = names[w];
  return smax > 0.0 ? s[lo] / smax : 0.0;
}

/* The deflections of corner i's bushings in their frames: the top mount where the corner has
 * one, lower-arm front and rear pivots where it has them (d[b][0..2] translation [m],
 * d[b][3..5] small rotation [rad]); the count (0 with rigid joints). */
static int fr_kc_bushings(const frKcRig *k, int i, double d[3][6]) {
  const frVehicle *v = k->v;
  if (v->model->rigid_joints) return 0;
  const frCornerGeom *g = &v->geo.c[i];
  double pb[3], vb[3], dl[6], wl[6], p[3];
  const double(*R)[3] = (const double(*)[3])g->R_mount;
  int nb = 0;
  if (g->mount_on) {
    fr_vehicle_point(v, FR_BODY_CHASSIS, g->r_mount, pb, vb);
    fr_bushing_rel(v, pb, vb, g->seat_body[0], g->r_seat[0], dl, wl, p);
    for (int a = 0; a < 3; a++) {
      d[nb][a] = fb_dot3(R[a], dl);
      d[nb][3 + a] = fb_dot3(R[a], dl + 3);
    }
    nb++;
  }
  if (!v->model->corner[i].lca_bushed) return nb;
  R = (const double(*)[3])g->R_lca;
  for (int b = 0; b < 2; b++, nb++) {
    fr_vehicle_point(v, FR_BODY_CHASSIS, g->r_piv_chassis[b], pb, vb);
    fr_bushing_rel(v, pb, vb, fr_body_index(i, FR_ROLE_LCA), g->r_piv_lca[b], dl, wl, p);
    for (int a = 0; a < 3; a++) {
      d[nb][a] = fb_dot3(R[a], dl);
      d[nb][3 + a] = fb_dot3(R[a], dl + 3);
    }
  }
  return nb;
}

/* The limits. A lock: the inverse condition number of the ideal-joint Jacobian is 0.048 to
 * 0.065 for both bundled corners over every default test and falls as the square root of
 * the distance to a lock (0.017 at 1 mm of rack before the sedan's steering lock at 115 mm);
 * below 0.01 the linkage is within a few mm of it, or past it with bushings (0.003 at 10 mm
 * past). Bushings: no rubber bushing of a suspension deflects 25 mm (arm bushings' rubber
 * walls are 5 to 15 mm, top mounts' 10 to 20 mm) or turns 15 deg conically; torsion about the
 * axis the ideal joint leaves free (the arm's pivot axis, the strut axis) is its working
 * motion and not limited. The bundled corners reach 19.5 mm (top mount, axially, under the
 * bump stop at 130 mm of bump), 2.4 mm elsewhere, and 2 deg conically over the default
 * tests. Loads: where the wheel is held at design height (steer, force tests) its load moves
 * by the steering's jacking and the forces' (at most 34 % at the sedan's steering lock); half
 * its design load more or less is a linkage the rig forces past where it can go. */
#define FR_KC_RCOND_MIN 0.01
#define FR_KC_BUSH_MAX_M 0.025
#define FR_KC_BUSH_MAX_RAD (15.0 * FB_DEG)
#define FR_KC_LOAD_DEV 0.5

/* A bushing's deflection beyond its limits: its axis and size into what, or 0. */
static int fr_kc_bushing_over(const double d[6], int torsion, char *what, size_t size) {
  for (int a = 0; a < 6; a++) {
    double lim = a < 3 ? FR_KC_BUSH_MAX_M : FR_KC_BUSH_MAX_RAD;
    if (a == torsion || fabs(d[a]) <= lim) continue;
    if (a < 3)
      snprintf(what, size, "deflection %.1f mm along its %c axis beyond %g mm", 1e3 * d[a],
               "xyz"[a], 1e3 * lim);
    else
      snprintf(what, size, "rotation %.1f deg about its %c axis beyond %g deg", d[a] / FB_DEG,
               "xyz"[a - 3], lim / FB_DEG);
    return 1;
  }
  return 0;
}

frStatus fr_kc_check_linkage(const frKcRig *k, const frStaticSpec *sp, int i, frStatus status,
                             frError *err) {
  const char *joint;
  double rc = fr_kc_link_rcond(k, sp, i, &joint);
  if (rc >= FR_KC_RCOND_MIN) return FR_OK;
  return fr_error_set(err, status,
                      "corner %s: the linkage is at or past a lock: its ideal joints' Jacobian "
                      "has an inverse condition number %.2g, below %g (the %s weighs most in "
                      "its singular direction)",
                      fr_corner_name(i), rc, FR_KC_RCOND_MIN, joint);
}

frStatus fr_kc_check_row(const frKcRig *k, int test, double p, const frStaticSpec *sp,
                         const frStaticInfo *info, frError *err) {
  (void)p;
  static const char *const bn[3] = {"top mount", "lower-arm front bushing",
                                    "lower-arm rear bushing"};
  for (int s = 0; s < 2; s++) {
    int i = 2 * k->axle + s;
    frStatus st = fr_kc_check_linkage(k, sp, i, FR_ERR_NUMERIC, err);
    if (st != FR_OK) return st;
    double d[3][6];
    char what[160];
    int nb = fr_kc_bushings(k, i, d), o = k->v->geo.c[i].mount_on ? 0 : 1; /* bn's first */
    for (int b = 0; b < nb; b++)
      if (fr_kc_bushing_over(d[b], b + o == 0 ? 5 : 3, what, sizeof what))
        return fr_error_set(err, FR_ERR_NUMERIC,
                            "corner %s, %s: %s (the bushings carry what the linkage cannot)",
                            fr_corner_name(i), bn[b + o], what);
    double fz = info->hold_force[i], f0 = k->fz0[s];
    int held = test != FR_KC_PARALLEL && test != FR_KC_OPPOSITE;
    if (held && f0 > 0.0 && !(fabs(fz - f0) <= FR_KC_LOAD_DEV * f0))
      return fr_error_set(err, FR_ERR_NUMERIC,
                          "corner %s: wheel load %.0f N, %.2f x its design load %.0f N with "
                          "the wheel held at design height (beyond %g x off design: the "
                          "linkage forced past where it can go)",
                          fr_corner_name(i), fz, fz / f0, f0, FR_KC_LOAD_DEV);
  }
  return FR_OK;
}
