/* The 3-D beam element of CBAR/CBEAM: Euler-Bernoulli bending with optional Timoshenko shear
 * flexibility (phi = 12 E I / (K A G L^2)), axial and torsion; NASTRAN lumped mass (half the
 * line mass at each end; CBEAM also its torsional inertia) or consistent mass; orientation by
 * the v vector, principal axes for I12 != 0, rigid end offsets. */
#include <math.h>
#include <string.h>

#include "flexbody/fb_math.h"
#include "flexbody/fe.h"

/* Set a symmetric pair of entries of a 12x12 matrix. */
static void fb_sym(double *a, int i, int j, double v) {
  a[i * 12 + j] = v;
  a[j * 12 + i] = v;
}
#define FB_SYM(a, i, j, v) fb_sym((a), (i), (j), (v))
#define K_(i, j, v) FB_SYM(k, i, j, v)

/* Local stiffness, DOFs (u v w rx ry rz) at end A then B. */
static void fb_beam_k_local(const fbBeamSection *s, double L, double I1, double I2, double *k) {
  memset(k, 0, 144 * sizeof *k);
  double ea = s->E * s->A / L, gj = s->G * s->J / L;
  double p1 = s->K1 > 0 ? 12.0 * s->E * I1 / (s->K1 * s->A * s->G * L * L) : 0.0;
  double p2 = s->K2 > 0 ? 12.0 * s->E * I2 / (s->K2 * s->A * s->G * L * L) : 0.0;
  double c1 = s->E * I1 / ((1 + p1) * L * L * L), c2 = s->E * I2 / ((1 + p2) * L * L * L);
  K_(0, 0, ea), K_(6, 6, ea), K_(0, 6, -ea);
  K_(3, 3, gj), K_(9, 9, gj), K_(3, 9, -gj);
  /* plane 1: v (1, 7), rz (5, 11) */
  K_(1, 1, 12 * c1), K_(1, 5, 6 * L * c1), K_(1, 7, -12 * c1), K_(1, 11, 6 * L * c1);
  K_(5, 5, (4 + p1) * L * L * c1), K_(5, 7, -6 * L * c1), K_(5, 11, (2 - p1) * L * L * c1);
  K_(7, 7, 12 * c1), K_(7, 11, -6 * L * c1), K_(11, 11, (4 + p1) * L * L * c1);
  /* plane 2: w (2, 8), ry (4, 10) */
  K_(2, 2, 12 * c2), K_(2, 4, -6 * L * c2), K_(2, 8, -12 * c2), K_(2, 10, -6 * L * c2);
  K_(4, 4, (4 + p2) * L * L * c2), K_(4, 8, 6 * L * c2), K_(4, 10, (2 - p2) * L * L * c2);
  K_(8, 8, 12 * c2), K_(8, 10, 6 * L * c2), K_(10, 10, (4 + p2) * L * L * c2);
}

#undef K_

/* Local mass: lumped (NASTRAN default) or consistent (COUPMASS). */
static void fb_beam_m_local(const fbBeamSection *s, double L, int consistent, double *m) {
  memset(m, 0, 144 * sizeof *m);
  double ml = (s->rho * s->A + s->nsm) * L;            /* line mass */
  double jl = (s->rho * (s->I1 + s->I2) + s->nsi) * L; /* polar rotary inertia */
  if (!consistent) {
    for (int e = 0; e < 2; e++)
      for (int d = 0; d < 3; d++)
        m[(6 * e + d) * 13] = ml / 2;
    if (s->is_beam) m[3 * 13] = m[9 * 13] = jl / 2;
    return;
  }
  double a = ml / 420.0;
#define M_(i, j, v) FB_SYM(m, i, j, v)
  M_(0, 0, 2 * ml / 6), M_(6, 6, 2 * ml / 6), M_(0, 6, ml / 6);
  M_(3, 3, 2 * jl / 6), M_(9, 9, 2 * jl / 6), M_(3, 9, jl / 6);
  M_(1, 1, 156 * a), M_(1, 5, 22 * L * a), M_(1, 7, 54 * a), M_(1, 11, -13 * L * a);
  M_(5, 5, 4 * L * L * a), M_(5, 7, 13 * L * a), M_(5, 11, -3 * L * L * a);
  M_(7, 7, 156 * a), M_(7, 11, -22 * L * a), M_(11, 11, 4 * L * L * a);
  M_(2, 2, 156 * a), M_(2, 4, -22 * L * a), M_(2, 8, 54 * a), M_(2, 10, 13 * L * a);
  M_(4, 4, 4 * L * L * a), M_(4, 8, -13 * L * a), M_(4, 10, -3 * L * L * a);
  M_(8, 8, 156 * a), M_(8, 10, 22 * L * a), M_(10, 10, 4 * L * L * a);
#undef M_
}

/* out = B^T a B for 12x12 matrices. */
static void fb_congruence(const double *B, const double *a, double *out) {
  double t[144];
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      double s = 0;
      for (int k = 0; k < 12; k++)
        s += a[i * 12 + k] * B[k * 12 + j];
      t[i * 12 + j] = s;
    }
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      double s = 0;
      for (int k = 0; k < 12; k++)
        s += B[k * 12 + i] * t[k * 12 + j];
      out[i * 12 + j] = s;
    }
}

fbStatus fb_fe_beam_matrices(const fbBeamSection *s, const double xa[3], const double xb[3],
                             const double v[3], const double *wa, const double *wb, int consistent,
                             double *k, double *m, fbError *err) {
  static const double zero[3] = {0, 0, 0};
  if (!wa) wa = zero;
  if (!wb) wb = zero;
  double ex[3], ey[3], ez[3];
  for (int i = 0; i < 3; i++)
    ex[i] = xb[i] + wb[i] - xa[i] - wa[i];
  double L = fb_norm3(ex);
  if (!(L > 0)) return fb_error_set(err, FB_ERR_INPUT, "zero length");
  for (int i = 0; i < 3; i++)
    ex[i] /= L;
  fb_cross3(ex, v, ez);
  double nz = fb_norm3(ez);
  if (!(nz > 1e-9 * fb_norm3(v)) || !(fb_norm3(v) > 0))
    return fb_error_set(err, FB_ERR_INPUT, "orientation vector parallel to the axis");
  for (int i = 0; i < 3; i++)
    ez[i] /= nz;
  fb_cross3(ez, ex, ey);
  /* Principal axes: turn y, z about x by theta, tan(2 theta) = 2 I12 / (I1 - I2). */
  double I1 = s->I1, I2 = s->I2;
  if (s->I12 != 0.0) {
    double th = 0.5 * atan2(2 * s->I12, s->I1 - s->I2), c = cos(th), sn = sin(th);
    double avg = 0.5 * (s->I1 + s->I2), r = hypot(0.5 * (s->I1 - s->I2), s->I12);
    double y2[3], z2[3];
    for (int i = 0; i < 3; i++) {
      y2[i] = c * ey[i] + sn * ez[i];
      z2[i] = -sn * ey[i] + c * ez[i];
    }
    memcpy(ey, y2, sizeof ey);
    memcpy(ez, z2, sizeof ez);
    I1 = avg + r;
    I2 = avg - r;
    if (s->I1 < s->I2) I1 = avg - r, I2 = avg + r;
  }
  fbBeamSection sp = *s;
  sp.I1 = I1;
  sp.I2 = I2;
  /* B = rotation to local axes times the offset map (u_end = u_grid + theta x w). */
  double B[144] = {0};
  const double *R[3] = {ex, ey, ez};
  for (int e = 0; e < 2; e++) {
    const double *w = e ? wb : wa;
    double S[3][3] = {{0, -w[2], w[1]}, {w[2], 0, -w[0]}, {-w[1], w[0], 0}};
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        B[(6 * e + r) * 12 + 6 * e + c] = R[r][c];
        B[(6 * e + 3 + r) * 12 + 6 * e + 3 + c] = R[r][c];
        double off = 0; /* row r of R times (-S(w)) column c */
        for (int q = 0; q < 3; q++)
          off -= R[r][q] * S[q][c];
        B[(6 * e + r) * 12 + 6 * e + 3 + c] = off;
      }
  }
  double kl[144], ml[144];
  fb_beam_k_local(&sp, L, I1, I2, kl);
  fb_beam_m_local(&sp, L, consistent, ml);
  if (k) fb_congruence(B, kl, k);
  if (m) fb_congruence(B, ml, m);
  return FB_OK;
}
