/* The CQUAD4 / CTRIA3 shell element: a flat Reissner-Mindlin facet with 6 DOFs per grid.
 * Bending with MITC4 (Bathe & Dvorkin 1985) on quads and MITC3+ (Lee, Lee & Bathe 2014: a
 * cubic bubble on the rotations, condensed out) on triangles: covariant transverse shear
 * strains tied inside the element, so thin shells do not lock and thick ones keep their
 * Mindlin shear. Membrane bilinear with Wilson-Taylor
 * incompatible modes (QM6) or constant strain (CST); drilling DOF by NASTRAN's K6ROT penalty. A
 * warped quad is built on its mean plane and tied rigidly to the grids (the offsets along the
 * normal), so rigid motions stay exact. */
#include <math.h>
#include <string.h>

#include "fe_internal.h"
#include "flexbody/fb_math.h"

/* Transverse shear stiffness of a shear-rigid section (MID3 blank) over G2 t: the shear
 * deflection is 1e-3 of the Mindlin one, the Kirchhoff plate of NASTRAN's thin option. */
#define FB_SHELL_RIGID_SHEAR 1e3

/* One element's local geometry: frame, projected corners, warp heights. */
typedef struct fbShellGeo {
  int nn, nd;
  int ne;          /* integration columns: nd, and the triangle's two bubble rotations */
  double R[3][3];  /* rows: local x, y, z (normal) in basic */
  double xl[4][2]; /* corners on the mean plane, local x y [m] */
  double h[4];     /* height of each grid above the mean plane [m] */
  double warp;     /* warping coefficient: |h| over the mean diagonal [-] */
} fbShellGeo;

/* Shape functions and their natural derivatives: quad (-1..1)^2 bilinear, triangle linear. */
static void fb_shell_shape(int nn, double r, double s, double *N, double dN[2][4]) {
  if (nn == 3) {
    N[0] = 1 - r - s, N[1] = r, N[2] = s;
    dN[0][0] = -1, dN[0][1] = 1, dN[0][2] = 0;
    dN[1][0] = -1, dN[1][1] = 0, dN[1][2] = 1;
    return;
  }
  static const double rn[4] = {-1, 1, 1, -1}, sn[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; i++) {
    N[i] = 0.25 * (1 + rn[i] * r) * (1 + sn[i] * s);
    dN[0][i] = 0.25 * rn[i] * (1 + sn[i] * s);
    dN[1][i] = 0.25 * sn[i] * (1 + rn[i] * r);
  }
}

/* J = [x,r y,r; x,s y,s] at (r, s); returns det J. */
static double fb_shell_jac(const fbShellGeo *g, const double dN[2][4], double J[2][2]) {
  memset(J, 0, 4 * sizeof J[0][0]);
  for (int i = 0; i < g->nn; i++)
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2; b++)
        J[a][b] += dN[a][i] * g->xl[i][b];
  return J[0][0] * J[1][1] - J[0][1] * J[1][0];
}

double fb_fe_shell_warp(int nn, const double x[][3]) {
  if (nn != 4) return 0.0;
  double d1[3], d2[3], n[3], c[3];
  fb_sub3(x[2], x[0], d1);
  fb_sub3(x[3], x[1], d2);
  fb_cross3(d1, d2, n);
  double nn2 = fb_norm3(n), dm = 0.5 * (fb_norm3(d1) + fb_norm3(d2));
  if (!(nn2 > 0) || !(dm > 0)) return 0.0;
  for (int k = 0; k < 3; k++)
    c[k] = 0.25 * (x[0][k] + x[1][k] + x[2][k] + x[3][k]);
  double r[3];
  fb_sub3(x[0], c, r);
  return fabs(fb_dot3(r, n)) / nn2 / dm;
}

/* The local frame (normal from the diagonals' cross product, or the triangle's), the corners
 * projected on the mean plane, the warp; coincident or collinear grids are an error. */
static fbStatus fb_shell_frame(int nn, const double x[][3], fbShellGeo *g, fbError *err) {
  double c[3] = {0, 0, 0}, n[3], ex[3], a[3], b[3], size = 0;
  g->nn = nn, g->nd = 6 * nn, g->ne = 6 * nn + (nn == 3 ? 2 : 0);
  for (int i = 0; i < nn; i++)
    for (int k = 0; k < 3; k++)
      c[k] += x[i][k] / nn;
  for (int i = 0; i < nn; i++) {
    fb_sub3(x[(i + 1) % nn], x[i], a);
    size = fmax(size, fb_norm3(a));
  }
  for (int i = 0; i < nn; i++)
    for (int j = i + 1; j < nn; j++) {
      fb_sub3(x[j], x[i], a);
      if (!(fb_norm3(a) > 1e-10 * size))
        return fb_error_set(err, FB_ERR_INPUT, "grids G%d and G%d coincide", i + 1, j + 1);
    }
  fb_sub3(x[nn == 4 ? 2 : 1], x[0], a);
  fb_sub3(x[nn == 4 ? 3 : 2], x[nn == 4 ? 1 : 0], b);
  fb_cross3(a, b, n);
  double nl = fb_norm3(n);
  if (!(nl > 1e-12 * fb_norm3(a) * fb_norm3(b)))
    return fb_error_set(err, FB_ERR_INPUT, "collinear grids (zero area)");
  for (int k = 0; k < 3; k++)
    n[k] /= nl, ex[k] = nn == 4 ? x[1][k] + x[2][k] - x[0][k] - x[3][k] : x[1][k] - x[0][k];
  double en = fb_dot3(ex, n);
  for (int k = 0; k < 3; k++)
    ex[k] -= en * n[k];
  double el = fb_norm3(ex);
  for (int k = 0; k < 3; k++)
    g->R[0][k] = ex[k] / el, g->R[2][k] = n[k];
  fb_cross3(g->R[2], g->R[0], g->R[1]);
  for (int i = 0; i < nn; i++) {
    fb_sub3(x[i], c, a);
    g->xl[i][0] = fb_dot3(a, g->R[0]);
    g->xl[i][1] = fb_dot3(a, g->R[1]);
    g->h[i] = fb_dot3(a, g->R[2]);
  }
  g->warp = fb_fe_shell_warp(nn, x);
  return FB_OK;
}

/* Interior angles below 180 deg on the mean plane (grids in order around the element). */
static fbStatus fb_shell_angles(const fbShellGeo *g, fbError *err) {
  for (int i = 0; i < g->nn; i++) {
    const double *p = g->xl[i], *q = g->xl[(i + 1) % g->nn], *o = g->xl[(i + g->nn - 1) % g->nn];
    double a[2] = {q[0] - p[0], q[1] - p[1]}, b[2] = {o[0] - p[0], o[1] - p[1]};
    double cr = a[0] * b[1] - a[1] * b[0], dt = a[0] * b[0] + a[1] * b[1];
    double ang = atan2(cr, dt) / FB_DEG;
    if (ang <= 0) ang += 360.0;
    if (!(ang < 180.0 - 1e-6) || !(ang > 1e-6))
      return fb_error_set(err, FB_ERR_INPUT,
                          "interior angle at G%d is %.4g deg (expected between 0 and 180: grids "
                          "in order around a convex element)",
                          i + 1, ang);
  }
  return FB_OK;
}

/* Covariant transverse shear row gamma_r (dir 0) or gamma_s (1) at (r, s): w,r + x,r beta_x +
 * y,r beta_y, beta_x = theta_y, beta_y = -theta_x (local DOFs u v w tx ty tz per grid). */
static void fb_shell_cov(const fbShellGeo *g, double r, double s, int dir, double *row) {
  double N[4], dN[2][4], J[2][2];
  fb_shell_shape(g->nn, r, s, N, dN);
  fb_shell_jac(g, (const double(*)[4])dN, J);
  memset(row, 0, (size_t)g->ne * sizeof *row);
  for (int i = 0; i < g->nn; i++) {
    row[6 * i + 2] = dN[dir][i];
    row[6 * i + 4] = N[i] * J[dir][0];
    row[6 * i + 3] = -N[i] * J[dir][1];
  }
  if (g->nn == 3) { /* the cubic bubble of the rotations, DOFs theta_x 18, theta_y 19 */
    double f4 = 27 * r * s * (1 - r - s);
    row[19] = f4 * J[dir][0];
    row[18] = -f4 * J[dir][1];
  }
}

/* Assumed covariant shear at (r, s). MITC4: gamma_r tied at (0, -+1), gamma_s at (-+1, 0).
 * MITC3+ (Lee, Lee & Bathe 2014): e_rt = 2/3 (e_rt^B - e_st^B / 2) + 1/3 (e_rt^C + e_st^C)
 * + c (3 s - 1) / 3, e_st = 2/3 (e_st^A - e_rt^A / 2) + 1/3 (e_rt^C + e_st^C) + c (1 - 3 r)
 * / 3, c = e_rt^F - e_rt^D - e_st^F + e_st^E, tied at A (1/6, 2/3), B (2/3, 1/6), C (1/6,
 * 1/6) and D, E, F within d = 1e-4 of the centroid. */
static void fb_shell_mitc(const fbShellGeo *g, double r, double s, double cov[2][24]) {
  int ne = g->ne;
  double a[24], b[24];
  if (g->nn == 4) {
    fb_shell_cov(g, 0, -1, 0, a);
    fb_shell_cov(g, 0, 1, 0, b);
    for (int j = 0; j < ne; j++)
      cov[0][j] = 0.5 * (1 - s) * a[j] + 0.5 * (1 + s) * b[j];
    fb_shell_cov(g, -1, 0, 1, a);
    fb_shell_cov(g, 1, 0, 1, b);
    for (int j = 0; j < ne; j++)
      cov[1][j] = 0.5 * (1 - r) * a[j] + 0.5 * (1 + r) * b[j];
    return;
  }
  const double d = 1e-4, t3 = 1.0 / 3;
  const double pt[6][2] = {{1.0 / 6, 2.0 / 3},   {2.0 / 3, 1.0 / 6},   {1.0 / 6, 1.0 / 6},
                           {t3 + d, t3 - 2 * d}, {t3 - 2 * d, t3 + d}, {t3 + d, t3 + d}};
  double e[6][2][24]; /* A..F, rt and st */
  for (int k = 0; k < 6; k++)
    for (int dir = 0; dir < 2; dir++)
      fb_shell_cov(g, pt[k][0], pt[k][1], dir, e[k][dir]);
  for (int j = 0; j < ne; j++) {
    double c = e[5][0][j] - e[3][0][j] - e[5][1][j] + e[4][1][j];
    double m = (e[2][0][j] + e[2][1][j]) / 3;
    cov[0][j] = 2.0 / 3 * (e[1][0][j] - 0.5 * e[1][1][j]) + m + c * (3 * s - 1) / 3;
    cov[1][j] = 2.0 / 3 * (e[0][1][j] - 0.5 * e[0][0][j]) + m + c * (1 - 3 * r) / 3;
  }
}

/* Section stiffnesses at thickness t: membrane, bending, shear, drilling. */
typedef struct fbShellD {
  double m[3][3], b[3][3], s, drill;
} fbShellD;

static void fb_shell_plane(double E, double nu, double G, double f, double D[3][3]) {
  double c = f * E / (1 - nu * nu);
  memset(D, 0, 9 * sizeof D[0][0]);
  D[0][0] = D[1][1] = c;
  D[0][1] = D[1][0] = c * nu;
  D[2][2] = f * G;
}

static void fb_shell_d(const fbShellSection *s, double t, fbShellD *D) {
  fb_shell_plane(s->E1, s->nu1, s->G1, t, D->m);
  fb_shell_plane(s->E2, s->nu2, s->G2, s->bend_ratio * t * t * t / 12.0, D->b);
  double G3 = s->G3 > 0 ? s->G3 : FB_SHELL_RIGID_SHEAR * s->G2;
  D->s = s->E2 > 0 ? s->ts_ratio * t * G3 : 0.0;
  /* MSC QRG PARAM,K6ROT: 1e-6 K6ROT G over the volume, on (theta_z - in-plane rotation)^2 */
  D->drill = 1e-6 * s->k6rot * (s->E1 > 0 ? s->G1 : s->G2) * t;
}

/* K += w B^T D B for a block of nr strain rows. */
static void fb_shell_btdb(int nd, int nr, const double *B, const double *D, double w, double *K) {
  double DB[3][24];
  for (int p = 0; p < nr; p++)
    for (int j = 0; j < nd; j++) {
      double v = 0;
      for (int q = 0; q < nr; q++)
        v += D[p * nr + q] * B[q * 24 + j];
      DB[p][j] = v * w;
    }
  for (int i = 0; i < nd; i++)
    for (int p = 0; p < nr; p++) {
      double bi = B[p * 24 + i];
      if (bi == 0.0) continue;
      for (int j = 0; j < nd; j++)
        K[i * nd + j] += bi * DB[p][j];
    }
}

/* Gauss rules: 2x2 on the quad, the 3-point (mid-interior) rule on the triangle. */
static int fb_shell_gauss(int nn, double (*rs)[3]) {
  const double g = 1.0 / sqrt(3.0);
  if (nn == 4) {
    static const double sg[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int q = 0; q < 4; q++)
      rs[q][0] = sg[q][0] * g, rs[q][1] = sg[q][1] * g, rs[q][2] = 1.0;
    return 4;
  }
  static const double tg[3][2] = {{1.0 / 6, 1.0 / 6}, {2.0 / 3, 1.0 / 6}, {1.0 / 6, 2.0 / 3}};
  for (int q = 0; q < 3; q++)
    rs[q][0] = tg[q][0], rs[q][1] = tg[q][1], rs[q][2] = 1.0 / 6;
  return 3;
}

/* One Gauss point's strain rows (local flat DOFs): membrane Bm, bending Bb, Cartesian shear
 * Bs (from the assumed covariant strains), drilling bd; N and det J for the mass. */
typedef struct fbShellB {
  double m[3][24], b[3][24], s[2][24], d[24], N[4], detJ;
} fbShellB;

static fbStatus fb_shell_b(const fbShellGeo *g, double r, double s, fbShellB *B, fbError *err) {
  double dN[2][4], J[2][2];
  fb_shell_shape(g->nn, r, s, B->N, dN);
  double det = fb_shell_jac(g, (const double(*)[4])dN, J);
  double area = fabs(g->xl[0][0] * g->xl[1][1] - g->xl[1][0] * g->xl[0][1]) + 1e-300;
  if (!(det > 1e-12 * area))
    return fb_error_set(err, FB_ERR_INPUT,
                        "Jacobian %.4g at a Gauss point is not positive (a degenerate element)",
                        det);
  B->detJ = det;
  double Ji[2][2] = {{J[1][1] / det, -J[0][1] / det}, {-J[1][0] / det, J[0][0] / det}};
  memset(B->m, 0, sizeof B->m + sizeof B->b + sizeof B->s + sizeof B->d);
  double cov[2][24];
  fb_shell_mitc(g, r, s, cov);
  for (int i = 0; i < g->nn; i++) {
    double nx = Ji[0][0] * dN[0][i] + Ji[0][1] * dN[1][i];
    double ny = Ji[1][0] * dN[0][i] + Ji[1][1] * dN[1][i];
    int u = 6 * i, v = u + 1, tx = u + 3, ty = u + 4, tz = u + 5;
    B->m[0][u] = nx, B->m[1][v] = ny, B->m[2][u] = ny, B->m[2][v] = nx;
    B->b[0][ty] = nx, B->b[1][tx] = -ny, B->b[2][ty] = ny, B->b[2][tx] = -nx;
    B->d[tz] = B->N[i], B->d[v] = -0.5 * nx, B->d[u] = 0.5 * ny;
  }
  if (g->nn == 3) { /* bubble rotations: bending from f4 = 27 r s (1 - r - s) */
    double fr = 27 * s * (1 - 2 * r - s), fs = 27 * r * (1 - r - 2 * s);
    double fx = Ji[0][0] * fr + Ji[0][1] * fs, fy = Ji[1][0] * fr + Ji[1][1] * fs;
    B->b[0][19] = fx, B->b[1][18] = -fy, B->b[2][19] = fy, B->b[2][18] = -fx;
  }
  for (int j = 0; j < g->ne; j++)
    for (int a = 0; a < 2; a++)
      B->s[a][j] = Ji[a][0] * cov[0][j] + Ji[a][1] * cov[1][j];
  return FB_OK;
}

/* Incompatible membrane modes of the quad (Wilson; Taylor, Beresford & Wilson 1976): u, v +=
 * a1 (1 - r^2) + a2 (1 - s^2), their derivatives taken with the centre Jacobian J0 and scaled
 * by det J0 / det J so that constant strain stays exact (the patch test); one Gauss point's
 * share of Kii (4 x 4) and Kci (nd x 4). Without them the bilinear membrane locks in
 * in-plane bending. */
static void fb_shell_inc(const fbShellGeo *g, double r, double s, const fbShellB *B,
                         double Dm[3][3], double w, double Kii[4][4], double Kci[24][4]) {
  double N[4], dN[2][4], J0[2][2];
  fb_shell_shape(4, 0, 0, N, dN);
  double d0 = fb_shell_jac(g, (const double(*)[4])dN, J0), f = d0 / B->detJ;
  const double dp[2][2] = {{-2 * r, 0}, {0, -2 * s}};
  double px[2], py[2];
  for (int k = 0; k < 2; k++) {
    px[k] = f * (J0[1][1] * dp[k][0] - J0[0][1] * dp[k][1]) / d0;
    py[k] = f * (-J0[1][0] * dp[k][0] + J0[0][0] * dp[k][1]) / d0;
  }
  const double Bi[3][4] = {
      {px[0], px[1], 0, 0}, {0, 0, py[0], py[1]}, {py[0], py[1], px[0], px[1]}};
  double DB[3][4];
  for (int p = 0; p < 3; p++)
    for (int j = 0; j < 4; j++)
      DB[p][j] = w * (Dm[p][0] * Bi[0][j] + Dm[p][1] * Bi[1][j] + Dm[p][2] * Bi[2][j]);
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++)
      for (int p = 0; p < 3; p++)
        Kii[i][j] += Bi[p][i] * DB[p][j];
  for (int i = 0; i < g->nd; i++)
    for (int j = 0; j < 4; j++)
      for (int p = 0; p < 3; p++)
        Kci[i][j] += B->m[p][i] * DB[p][j];
}

/* K -= Kci Kii^-1 Kci^T (Kii symmetric positive definite: Gauss elimination in place). */
static void fb_shell_condense(int nd, double Kii[4][4], double Kci[24][4], double *K) {
  double X[4][24];
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < nd; j++)
      X[i][j] = Kci[j][i];
  for (int k = 0; k < 4; k++)
    for (int i = k + 1; i < 4; i++) {
      double l = Kii[i][k] / Kii[k][k];
      for (int j = k; j < 4; j++)
        Kii[i][j] -= l * Kii[k][j];
      for (int j = 0; j < nd; j++)
        X[i][j] -= l * X[k][j];
    }
  for (int k = 3; k >= 0; k--)
    for (int j = 0; j < nd; j++) {
      for (int i = k + 1; i < 4; i++)
        X[k][j] -= Kii[k][i] * X[i][j];
      X[k][j] /= Kii[k][k];
    }
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++)
      for (int k = 0; k < 4; k++)
        K[i * nd + j] -= Kci[i][k] * X[k][j];
}

/* The triangle's bubble rotations (columns nd, nd + 1 of Ke, stride nd + 2) condensed out:
 * K = Kcc - Kcb Kbb^-1 Kbc; without bending (has_b 0) they carry nothing. */
static void fb_shell_bubble(int nd, int has_b, const double *Ke, double *K) {
  int ne = nd + 2;
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++)
      K[i * nd + j] = Ke[i * ne + j];
  if (!has_b) return;
  double a = Ke[nd * ne + nd], b = Ke[nd * ne + nd + 1], c = Ke[(nd + 1) * ne + nd + 1];
  double det = a * c - b * b, inv[2][2] = {{c / det, -b / det}, {-b / det, a / det}};
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      double v = 0;
      for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++)
          v += Ke[i * ne + nd + p] * inv[p][q] * Ke[(nd + q) * ne + j];
      K[i * nd + j] -= v;
    }
}

/* Flat-element stiffness and mass in the local DOFs (u v w tx ty tz per grid). Lumped mass:
 * each grid's share of the mass per area, int (rho t + nsm) N_i dA, on its translations (no
 * rotary inertia, as NASTRAN lumps shells); consistent: int mu N_i N_j dA on the translations
 * and rho t^3/12 on the bending rotations. */
static fbStatus fb_shell_local(const fbShellSection *sec, const fbShellGeo *g, const double *t,
                               int consistent, double *K, double *M, fbError *err) {
  double gp[4][3];
  int ng = fb_shell_gauss(g->nn, gp), nd = g->nd, ne = g->ne;
  double Ke[24 * 24];
  memset(Ke, 0, (size_t)(ne * ne) * sizeof *Ke);
  memset(M, 0, (size_t)(nd * nd) * sizeof *M);
  double Kii[4][4] = {{0}}, Kci[24][4] = {{0}};
  for (int q = 0; q < ng; q++) {
    fbShellB B;
    if (fb_shell_b(g, gp[q][0], gp[q][1], &B, err) != FB_OK) return err->status;
    double tq = 0;
    for (int i = 0; i < g->nn; i++)
      tq += B.N[i] * t[i];
    fbShellD D;
    fb_shell_d(sec, tq, &D);
    double w = gp[q][2] * B.detJ, Ds[4] = {D.s, 0, 0, D.s};
    fb_shell_btdb(ne, 3, &B.m[0][0], &D.m[0][0], w, Ke);
    if (g->nn == 4 && sec->E1 > 0) fb_shell_inc(g, gp[q][0], gp[q][1], &B, D.m, w, Kii, Kci);
    fb_shell_btdb(ne, 3, &B.b[0][0], &D.b[0][0], w, Ke);
    fb_shell_btdb(ne, 2, &B.s[0][0], Ds, w, Ke);
    fb_shell_btdb(ne, 1, B.d, &D.drill, w, Ke);
    double mu = (sec->rho * tq + sec->nsm) * w, ir = sec->rho * tq * tq * tq / 12.0 * w;
    for (int i = 0; i < g->nn; i++)
      for (int j = 0; j < g->nn; j++) {
        double nij = consistent ? B.N[i] * B.N[j] : (i == j ? B.N[i] : 0.0);
        for (int c = 0; c < 3; c++)
          M[(6 * i + c) * nd + 6 * j + c] += mu * nij;
        for (int c = 3; consistent && c < 5; c++)
          M[(6 * i + c) * nd + 6 * j + c] += ir * nij;
      }
  }
  if (g->nn == 4) {
    memcpy(K, Ke, (size_t)(nd * nd) * sizeof *K);
    if (sec->E1 > 0) fb_shell_condense(nd, Kii, Kci, K);
  } else {
    fb_shell_bubble(nd, sec->E2 > 0, Ke, K);
  }
  return FB_OK;
}

/* A = T^T A T, T = W R: R the basic-to-local rotation per grid, W the rigid tie from each grid
 * to its projection on the mean plane (u -= h theta_y, v += h theta_x in local; warp_tie 0
 * for the mass, which stays at the grids). */
static void fb_shell_to_basic(const fbShellGeo *g, int warp_tie, double *A) {
  int nd = g->nd;
  double T[4][6][6]; /* one block per grid: T is block diagonal */
  memset(T, 0, sizeof T);
  for (int i = 0; i < g->nn; i++) {
    for (int b = 0; b < 6; b += 3)
      for (int p = 0; p < 3; p++)
        for (int k = 0; k < 3; k++)
          T[i][b + p][b + k] = g->R[p][k];
    double h = warp_tie ? g->h[i] : 0.0;
    for (int k = 0; k < 3; k++) {
      T[i][0][3 + k] -= h * g->R[1][k];
      T[i][1][3 + k] += h * g->R[0][k];
    }
  }
  for (int bi = 0; bi < g->nn; bi++)
    for (int bj = 0; bj < g->nn; bj++) {
      double tmp[6][6], out[6][6];
      for (int p = 0; p < 6; p++) /* tmp = A_ij T_j */
        for (int q = 0; q < 6; q++) {
          double v = 0;
          for (int k = 0; k < 6; k++)
            v += A[(6 * bi + p) * nd + 6 * bj + k] * T[bj][k][q];
          tmp[p][q] = v;
        }
      for (int p = 0; p < 6; p++) /* out = T_i^T tmp */
        for (int q = 0; q < 6; q++) {
          double v = 0;
          for (int k = 0; k < 6; k++)
            v += T[bi][k][p] * tmp[k][q];
          out[p][q] = v;
        }
      for (int p = 0; p < 6; p++)
        memcpy(&A[(6 * bi + p) * nd + 6 * bj], out[p], sizeof out[p]);
    }
}

fbStatus fb_fe_shell_matrices(const fbShellSection *s, int nn, const double x[][3], const double *t,
                              int consistent, double *k, double *m, fbError *err) {
  FB_ASSERT(s && (nn == 3 || nn == 4) && x && t && k && m);
  for (int i = 0; i < nn; i++)
    if (!(t[i] > 0) || t[i] > 1e300)
      return fb_error_set(err, FB_ERR_INPUT, "thickness %g at G%d (expected > 0)", t[i], i + 1);
  fbShellGeo g;
  memset(&g, 0, sizeof g);
  if (fb_shell_frame(nn, x, &g, err) != FB_OK) return err->status;
  if (g.warp > FB_SHELL_WARP_MAX)
    return fb_error_set(err, FB_ERR_INPUT,
                        "warping coefficient %.4g (corner height over the mean diagonal) above "
                        "the limit %g",
                        g.warp, FB_SHELL_WARP_MAX);
  if (fb_shell_angles(&g, err) != FB_OK) return err->status;
  if (fb_shell_local(s, &g, t, consistent, k, m, err) != FB_OK) return err->status;
  fb_shell_to_basic(&g, 1, k);
  fb_shell_to_basic(&g, 0, m);
  return FB_OK;
}

static const fbBdfMat *fb_shell_mat(const fbBdfDeck *d, int id) {
  for (size_t i = 0; id && i < d->nmat; i++)
    if (d->mats[i].id == id) return &d->mats[i];
  return NULL;
}

/* The section of a PSHELL: MAT1 moduli times fE; 12I/T^3 and TS/T stay NASTRAN's ratios to
 * the (scaled) T, so the bending stiffness goes with T^3 and the shear with T. */
static void fb_shell_section(const fbBdfDeck *d, const fbBdfPshell *p, double fE,
                             fbShellSection *s) {
  const fbBdfMat *m1 = fb_shell_mat(d, p->mid1), *m2 = fb_shell_mat(d, p->mid2);
  const fbBdfMat *m3 = p->mid2 ? fb_shell_mat(d, p->mid3) : NULL;
  memset(s, 0, sizeof *s);
  if (m1) s->E1 = m1->E * fE, s->nu1 = m1->nu, s->G1 = m1->G * fE;
  if (m2) s->E2 = m2->E * fE, s->nu2 = m2->nu, s->G2 = m2->G * fE;
  if (m3) s->G3 = m3->G * fE;
  s->bend_ratio = p->bend_ratio;
  s->ts_ratio = p->ts_ratio;
  s->rho = (m1 ? m1->rho : m2->rho) * d->wtmass;
  s->nsm = p->nsm * d->wtmass;
  s->k6rot = d->k6rot;
}

fbStatus fb_fe_shell_element(const fbBdfDeck *d, size_t i, double fE, double ft, int consistent,
                             double *ke, double *me, size_t *fd, int *nd, fbError *err) {
  const fbBdfShell *e = &d->shells[i];
  const fbBdfPshell *p = d->pshells;
  while (p->id != e->pid)
    p++;
  fbShellSection s;
  fb_shell_section(d, p, fE, &s);
  double x[4][3], t[4];
  for (int k = 0; k < e->nn; k++) {
    size_t g = (size_t)fb_bdf_grid_index(d, e->g[k]);
    memcpy(x[k], d->grids[g].x, sizeof x[k]);
    t[k] = e->t[k] * ft;
    for (int c = 0; c < 6; c++)
      fd[6 * k + c] = 6 * g + (size_t)c;
  }
  *nd = 6 * e->nn;
  if (!ke) return FB_OK;
  fbError sub;
  if (fb_fe_shell_matrices(&s, e->nn, (const double(*)[3])x, t, consistent, ke, me, &sub) != FB_OK)
    return fb_error_set(err, FB_ERR_INPUT, "%s:%d: %s %d: %s", e->loc.file, e->loc.line,
                        e->nn == 4 ? "CQUAD4" : "CTRIA3", e->id, sub.msg);
  return FB_OK;
}
