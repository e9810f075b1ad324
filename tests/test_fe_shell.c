/* Tests of flexbody/fe/fe_shell.c: the CQUAD4 / CTRIA3 element (rigid-body modes, symmetry,
 * mass, membrane and bending patch tests on a distorted mesh, no shear locking on a thin
 * strip) and plates and shells against published frequencies: Leissa's simply supported and
 * clamped square plates (convergence over three meshes), a thick plate against Mindlin's
 * closed form, NAFEMS FV12 and FV16, and the ring modes of a free cylinder. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fb_math.h"
#include "flexbody/fe.h"
#include "flexbody/modes.h"

#include "fe_internal.h"
#include "fe_test.h"
#include "shell_test.h"

#define PI 3.14159265358979323846

static fbShellSection steel(double k6rot) {
  fbShellSection s = {210e9,       0.3, 210e9 / 2.6, 210e9,  0.3, 210e9 / 2.6,
                      210e9 / 2.6, 1.0, 5.0 / 6,     7800.0, 0.5, k6rot};
  return s;
}

/* A distorted, slightly warped quad and a triangle, turned to a general orientation. */
static void element_grids(int nn, double x[4][3]) {
  static const double q[4][3] = {{0, 0, 0}, {1.1, -0.1, 0.01}, {1.3, 0.9, 0}, {-0.2, 1.0, 0.01}};
  static const double t[3][3] = {{0, 0, 0}, {1.0, 0.2, 0}, {0.3, 0.8, 0}};
  double c = cos(0.7), s = sin(0.7), c2 = cos(0.4), s2 = sin(0.4);
  for (int i = 0; i < nn; i++) {
    const double *p = nn == 4 ? q[i] : t[i];
    double y[3] = {c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]};
    x[i][0] = y[0] + 2.0;
    x[i][1] = c2 * y[1] - s2 * y[2] - 1.0;
    x[i][2] = s2 * y[1] + c2 * y[2] + 0.5;
  }
}

/* Element K: symmetric, K D = 0 for the six rigid motions, exactly six zero eigenvalues;
 * M symmetric with the total mass (rho t + nsm) A on each translation. */
static void check_element(int nn, int consistent) {
  double x[4][3], t[4] = {0.01, 0.012, 0.011, 0.009}, k[576], m[576];
  element_grids(nn, x);
  fbShellSection s = steel(100.0);
  fbError err;
  assert_int_equal(fb_fe_shell_matrices(&s, nn, (const double(*)[3])x, t, consistent, k, m, &err),
                   FB_OK);
  int nd = 6 * nn;
  double kmax = 0, mmax = 0;
  for (int i = 0; i < nd * nd; i++)
    kmax = fmax(kmax, fabs(k[i])), mmax = fmax(mmax, fabs(m[i]));
  for (int i = 0; i < nd; i++)
    for (int j = 0; j < nd; j++) {
      assert_true(fabs(k[i * nd + j] - k[j * nd + i]) <= 1e-12 * kmax);
      assert_true(fabs(m[i * nd + j] - m[j * nd + i]) <= 1e-14 * mmax);
    }
  for (int r = 0; r < 6; r++) { /* K times each rigid motion about the origin */
    double u[24], D[6];
    for (int i = 0; i < nd; i++) {
      fb_fe_rigid_row(x[i / 6], i % 6, D);
      u[i] = D[r];
    }
    for (int i = 0; i < nd; i++) {
      double f = 0;
      for (int j = 0; j < nd; j++)
        f += k[i * nd + j] * u[j];
      assert_true(fabs(f) <= 1e-9 * kmax * 3);
    }
  }
  double w[24], a[576];
  memcpy(a, k, sizeof a);
  assert_int_equal(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', nd, a, nd, w), 0);
  double wmax = w[nd - 1];
  for (int i = 0; i < 6; i++)
    assert_true(fabs(w[i]) < 1e-10 * wmax);
  print_message("%s: 7th eigenvalue / largest %.3g\n", nn == 4 ? "CQUAD4" : "CTRIA3", w[6] / wmax);
  assert_true(w[6] > 1e-9 * wmax); /* drilling 1e-4 G t: small, but no mechanism */
  double tc[4] = {0.01, 0.01, 0.01, 0.01};
  assert_int_equal(fb_fe_shell_matrices(&s, nn, (const double(*)[3])x, tc, consistent, k, m, &err),
                   FB_OK);
  double area = 0, mu = 0;
  for (int i = 1; i + 1 < nn; i++) { /* the projected area is the area to 1e-4 here */
    double e1[3], e2[3], c[3];
    fb_sub3(x[i], x[0], e1);
    fb_sub3(x[i + 1], x[0], e2);
    fb_cross3(e1, e2, c);
    area += 0.5 * fb_norm3(c);
  }
  for (int i = 0; i < nd; i += 6)
    for (int j = 0; j < nd; j += 6)
      mu += m[i * nd + j];
  double tm = tc[0];
  print_message("mass %.8g, (rho t_mean + nsm) A %.8g\n", mu, (s.rho * tm + s.nsm) * area);
  assert_true(fabs(mu / ((s.rho * tm + s.nsm) * area) - 1) <
              2e-4); /* flat projection of a 1 % warp */
}

static void test_element_rigid(void **state) {
  (void)state;
  check_element(4, 0);
  check_element(4, 1);
  check_element(3, 0);
  check_element(3, 1);
}

/* MacNeal-Harder's distorted five-quad patch (0.24 x 0.12), or each quad split into two
 * CTRIA3; no constraint. */
static fbFeModel *patch(int tri) {
  static const double xy[8][2] = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                                  {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
  static const int q[5][4] = {{1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8}, {5, 6, 7, 8}};
  stBuf d = {0};
  st_put(&d, "MAT1,1,2.1+11,,0.3,7800.\nPSHELL,1,1,0.001,1,,1\n");
  for (int i = 0; i < 8; i++)
    st_put(&d, "GRID,%d,,%.3f,%.3f,0.\n", i + 1, xy[i][0], xy[i][1]);
  for (int e = 0; e < 5; e++)
    if (tri)
      st_put(&d, "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", 2 * e + 1, q[e][0], q[e][1],
             q[e][2], 2 * e + 2, q[e][0], q[e][2], q[e][3]);
    else
      st_put(&d, "CQUAD4,%d,1,%d,%d,%d,%d\n", e + 1, q[e][0], q[e][1], q[e][2], q[e][3]);
  fbFeModel *fe = fe_test_build(d.s, NULL);
  free(d.s);
  assert_int_equal(fe->n, 48);
  return fe;
}

/* K u for a field u(x, y) (6 basic components per grid): the forces at the interior grids
 * vanish and the energy is the exact one, e0 (per area) times the patch area. */
static void patch_check(const fbFeModel *fe, void (*field)(const double *, double *), double e0) {
  double u[48], f[48], kmax = 0, umax = 0, e = 0;
  for (size_t i = 0; i < fe->n; i++) {
    double v[6];
    field(&fe->xyz[3 * fe->dof_grid[i]], v);
    u[i] = v[fe->dof_comp[i] - 1];
    umax = fmax(umax, fabs(u[i]));
  }
  for (size_t i = 0; i < fe->n; i++) {
    f[i] = 0;
    for (size_t j = 0; j < fe->n; j++) {
      f[i] += fe->K[i * fe->n + j] * u[j];
      kmax = fmax(kmax, fabs(fe->K[i * fe->n + j]));
    }
    e += 0.5 * u[i] * f[i];
  }
  for (size_t i = 0; i < fe->n; i++)
    if (fe->grid_id[fe->dof_grid[i]] > 4) assert_true(fabs(f[i]) < 1e-9 * kmax * umax);
  double exact = 0.5 * e0 * 0.24 * 0.12;
  print_message("patch energy %.10g, exact %.10g\n", e, exact);
  assert_true(fabs(e / exact - 1) < 1e-9);
}

/* Membrane: u = 1e-3 (x + 0.5 y), v = 1e-3 (0.3 x + 2 y), theta_z the in-plane rotation. */
static void membrane_field(const double *x, double *u) {
  memset(u, 0, 6 * sizeof *u);
  u[0] = 1e-3 * (x[0] + 0.5 * x[1]);
  u[1] = 1e-3 * (0.3 * x[0] + 2 * x[1]);
  u[5] = 0.5 * 1e-3 * (0.3 - 0.5);
}

/* Bending: w = (a x^2 + b y^2) / 2 + c x y, Kirchhoff rotations theta_x = w,y, theta_y = -w,x. */
static void bending_field(const double *x, double *u) {
  const double a = 0.1, b = -0.05, c = 0.03;
  memset(u, 0, 6 * sizeof *u);
  u[2] = 0.5 * (a * x[0] * x[0] + b * x[1] * x[1]) + c * x[0] * x[1];
  u[3] = b * x[1] + c * x[0];
  u[4] = -(a * x[0] + c * x[1]);
}

static void test_patch(void **state) {
  (void)state;
  const double E = 2.1e11, nu = 0.3, t = 0.001, G = E / 2.6, c = E / (1 - nu * nu);
  double ex = 1e-3, ey = 2e-3, gxy = 0.8e-3;
  double em = t * (c * (ex * ex + ey * ey + 2 * nu * ex * ey) + G * gxy * gxy);
  double kx = -0.1, ky = 0.05, kxy = -0.06, Ith = t * t * t / 12;
  double eb = Ith * (c * (kx * kx + ky * ky + 2 * nu * kx * ky) + G * kxy * kxy);
  for (int tri = 0; tri < 2; tri++) {
    fbFeModel *fe = patch(tri);
    patch_check(fe, membrane_field, em);
    patch_check(fe, bending_field, eb);
    fb_fe_free(fe);
  }
}

/* Tip deflection of a clamped strip under an end load (nu 0): shell against the beam. */
static double strip_tip(int tri, int nx, double t) {
  const double L = 1.0, b = 0.1, E = 2.1e11, F = 1.0;
  char *deck = st_plate(nx, 1, L, b, t, tri, ST_CANTILEVER, E, 0.0, 7800.0);
  fbFeModel *fe = fe_test_build(deck, NULL);
  free(deck);
  size_t n = fe->n;
  double *K = malloc(n * n * sizeof *K), *f = calloc(n, sizeof *f);
  assert_non_null(K);
  assert_non_null(f);
  memcpy(K, fe->K, n * n * sizeof *K);
  for (size_t i = 0; i < n; i++)
    if (fe->dof_comp[i] == 3 && fe->xyz[3 * fe->dof_grid[i]] > L - 1e-9) f[i] = 0.5 * F;
  assert_int_equal(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)n, 1, K, (lapack_int)n, f, 1),
                   0);
  double w = 0;
  for (size_t i = 0; i < n; i++)
    if (fe->dof_comp[i] == 3 && fe->xyz[3 * fe->dof_grid[i]] > L - 1e-9) w += 0.5 * f[i];
  double beam = F * L * L * L / (3 * E * b * t * t * t / 12);
  free(K);
  free(f);
  fb_fe_free(fe);
  return w / beam;
}

/* t/L = 1e-3 on 8 elements along the strip: within 2 % of Euler-Bernoulli (a locking element
 * gives a small fraction of it); t/L = 1e-2 likewise. */
static void test_no_shear_locking(void **state) {
  (void)state;
  for (int tri = 0; tri < 2; tri++)
    for (int k = 0; k < 2; k++) {
      double t = k ? 1e-2 : 1e-3, r = strip_tip(tri, 8, t);
      print_message("%s strip t/L %g, 8 x 1 mesh: tip deflection / beam theory %.5f\n",
                    tri ? "CTRIA3" : "CQUAD4", t, r);
      assert_true(fabs(r - 1) < 0.02);
    }
}

/* A clamped strip in its own plane, L 1 x depth 0.1 x t 0.01, nu 0, nx x 1 elements, an end
 * shear load along y: tip deflection over Timoshenko's (bending and 5/6 shear). */
static double membrane_tip(int tri, int nx) {
  const double L = 1.0, h = 0.1, t = 0.01, E = 2.1e11, F = 1.0;
  stBuf d = {0};
  st_put(&d, "MAT1,1,%.10g,,0.,7800.\nPSHELL,1,1,%.10g,1,,1\n", E, t);
  for (int j = 0; j <= 1; j++)
    for (int i = 0; i <= nx; i++)
      st_put(&d, "GRID,%d,,%.12g,%.12g,0.,,%s\n", 1 + i + (nx + 1) * j, L * i / nx, h * j,
             i ? "345" : "123456");
  for (int i = 0; i < nx; i++) {
    int g1 = 1 + i, g2 = g1 + 1, g3 = g2 + nx + 1, g4 = g1 + nx + 1;
    if (tri)
      st_put(&d, "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", 2 * i + 1, g1, g2, g3, 2 * i + 2,
             g1, g3, g4);
    else
      st_put(&d, "CQUAD4,%d,1,%d,%d,%d,%d\n", i + 1, g1, g2, g3, g4);
  }
  fbFeModel *fe = fe_test_build(d.s, NULL);
  free(d.s);
  size_t n = fe->n;
  double *K = malloc(n * n * sizeof *K), *f = calloc(n, sizeof *f);
  assert_non_null(K);
  assert_non_null(f);
  memcpy(K, fe->K, n * n * sizeof *K);
  for (size_t i = 0; i < n; i++)
    if (fe->dof_comp[i] == 2 && fe->xyz[3 * fe->dof_grid[i]] > L - 1e-9) f[i] = 0.5 * F;
  assert_int_equal(LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', (lapack_int)n, 1, K, (lapack_int)n, f, 1),
                   0);
  double v = 0;
  for (size_t i = 0; i < n; i++)
    if (fe->dof_comp[i] == 2 && fe->xyz[3 * fe->dof_grid[i]] > L - 1e-9) v += 0.5 * f[i];
  double Ib = t * h * h * h / 12,
         ref = F * L * L * L / (3 * E * Ib) + F * L / (5.0 / 6 * E / 2 * t * h);
  free(K);
  free(f);
  fb_fe_free(fe);
  return v / ref;
}

/* In-plane bending, one element through the depth: the quads' incompatible modes give the
 * beam within 3 % on 8 elements (a bilinear membrane gives a fraction); the constant-strain
 * triangles lock here, as CST does (reported, and asserted only to converge). */
static void test_membrane_bending(void **state) {
  (void)state;
  double q8 = membrane_tip(0, 8), q4 = membrane_tip(0, 4), t8 = membrane_tip(1, 8),
         t32 = membrane_tip(1, 32);
  print_message("in-plane bending, tip / Timoshenko: CQUAD4 4 x 1 %.4f, 8 x 1 %.4f; CTRIA3 8 x 1 "
                "%.4f, 32 x 1 %.4f\n",
                q4, q8, t8, t32);
  assert_true(fabs(q8 - 1) < 0.03 && fabs(q4 - 1) < 0.05);
  assert_true(t8 < t32 && t32 < 1.0);
}

/* The nf lowest frequencies of a plate mesh [Hz]. */
static void plate_freqs(int n, double a, double t, int tri, int bc, int consistent, size_t nf,
                        double shift, double *f) {
  char *deck = st_plate(n, n, a, a, t, tri, bc, 2.1e11, 0.3, 7800.0);
  fbFeOptions o = fb_fe_options_default();
  o.coupmass = consistent;
  fbFeModel *fe = fe_test_build(deck, &o);
  free(deck);
  st_freqs(fe, nf, shift, f);
  fb_fe_free(fe);
}

/* Leissa (NASA SP-160, 1969): square plate frequency parameters omega a^2 sqrt(rho t / D)
 * with nu 0.3: simply supported pi^2 (m^2 + n^2); clamped 35.985, 73.394 (twice), 108.22,
 * 131.58, 132.20 (Table 4.23, the converged values of the later superposition solutions). On
 * 4 x 4, 8 x 8 and 16 x 16 meshes the error of mode 1 and the mean error of modes 1-6
 * decrease; on the finest mesh the quads are within 1 % (mode 1) and 2 % (modes 2-6), the
 * triangles within 2.5 % and 6 %: MITC3 keeps some of the thin-plate constraint on coarse
 * meshes (Lee & Bathe 2004 note it; their MITC3+ adds a bubble), stiff on 4 x 4, then
 * converging. */
static void leissa(int bc, int tri) {
  const double a = 1.0, t = 0.01, E = 2.1e11, nu = 0.3, rho = 7800.0;
  const double D = E * t * t * t / (12 * (1 - nu * nu)), s = sqrt(D / (rho * t)) / (2 * PI * a * a);
  const double pi2 = PI * PI;
  const double ss[6] = {2 * pi2, 5 * pi2, 5 * pi2, 8 * pi2, 10 * pi2, 10 * pi2};
  const double cc[6] = {35.985, 73.394, 73.394, 108.22, 131.58, 132.20};
  const double *lam = bc == ST_SS ? ss : cc;
  double prev1 = 1e9, prevm = 1e9, e[6];
  for (int n = 4; n <= 16; n *= 2) {
    double f[6], mean = 0;
    plate_freqs(n, a, t, tri, bc, 0, 6, 0.0, f);
    print_message("%s %s %2d x %2d:", bc == ST_SS ? "SS" : "clamped", tri ? "CTRIA3" : "CQUAD4", n,
                  n);
    for (int k = 0; k < 6; k++) {
      e[k] = f[k] / (lam[k] * s) - 1;
      mean += fabs(e[k]) / 6;
      print_message(" %.4f (%+.2f%%)", f[k], 100 * e[k]);
    }
    print_message("\n");
    assert_true(fabs(e[0]) < prev1 && mean < prevm);
    prev1 = fabs(e[0]), prevm = mean;
  }
  assert_true(fabs(e[0]) < (tri ? 0.025 : 0.01));
  for (int k = 1; k < 6; k++)
    assert_true(fabs(e[k]) < (tri ? 0.06 : 0.02));
}

static void test_leissa_ss(void **state) {
  (void)state;
  leissa(ST_SS, 0);
  leissa(ST_SS, 1);
}

static void test_leissa_clamped(void **state) {
  (void)state;
  leissa(ST_CLAMPED, 0);
  leissa(ST_CLAMPED, 1);
}

/* Mindlin (1951) plate with hard simple supports, mode (m, n): with k^2 = (m^2 + n^2) pi^2
 * / a^2, S = (5/6) G t, I = t^3/12, the lowest root omega^2 of (S k^2 - rho t w)(D k^2 + S -
 * rho I w) - S^2 k^2 = 0 (rotary inertia included). */
static double mindlin_hz(int m, int n, double a, double t, double E, double nu, double rho) {
  double G = E / (2 * (1 + nu)), S = 5.0 / 6 * G * t, D = E * t * t * t / (12 * (1 - nu * nu));
  double k2 = (m * m + n * n) * PI * PI / (a * a), Ith = t * t * t / 12;
  double A = rho * t * rho * Ith, B = -(rho * t * (D * k2 + S) + S * k2 * rho * Ith);
  double C = S * k2 * (D * k2 + S) - S * S * k2;
  double w = (-B - sqrt(B * B - 4 * A * C)) / (2 * A);
  return sqrt(w) / (2 * PI);
}

/* A thick plate, t/a = 0.1, 16 x 16, consistent mass (rotary inertia as Mindlin's): modes
 * (1,1) within 1 % of Mindlin, (1,2) and (2,2) within 2 % (quads) and 4 % (triangles), the
 * consistent mass bounding them
 * from above; Mindlin lies 3-12 % under Kirchhoff there. */
static void test_thick_mindlin(void **state) {
  (void)state;
  const double a = 1.0, t = 0.1, E = 2.1e11, nu = 0.3, rho = 7800.0;
  const int mn[3][3] = {{1, 1, 0}, {1, 2, 1}, {2, 2, 3}};
  double D = E * t * t * t / (12 * (1 - nu * nu)), s = sqrt(D / (rho * t)) / (2 * PI * a * a);
  for (int tri = 0; tri < 2; tri++) {
    double f[4];
    plate_freqs(16, a, t, tri, ST_SS, 1, 4, 0.0, f);
    for (int k = 0; k < 3; k++) {
      double ref = mindlin_hz(mn[k][0], mn[k][1], a, t, E, nu, rho);
      double kir = (mn[k][0] * mn[k][0] + mn[k][1] * mn[k][1]) * PI * PI * s;
      double fe = f[mn[k][2]];
      print_message("thick %s (%d,%d): %.3f Hz, Mindlin %.3f (%+.2f%%), Kirchhoff %.3f\n",
                    tri ? "CTRIA3" : "CQUAD4", mn[k][0], mn[k][1], fe, ref, 100 * (fe / ref - 1),
                    kir);
      assert_true(fabs(fe / ref - 1) < (k == 0 ? 0.01 : tri ? 0.04 : 0.02));
      assert_true(ref < 0.975 * kir && fabs(fe - ref) < 0.5 * fabs(fe - kir));
    }
  }
}

/* MID3 blank (shear-rigid, NASTRAN's thin plate): the same thick plate (16 x 16 quads,
 * consistent mass) follows Kirchhoff with rotary inertia, omega^2 = D k^4 / (rho t + rho I
 * k^2), within 1 % for (1,1), where Mindlin is 2.6 % lower. */
static void test_shear_rigid(void **state) {
  (void)state;
  const double a = 1.0, t = 0.1, E = 2.1e11, nu = 0.3, rho = 7800.0;
  char *plate = st_plate(16, 16, a, a, t, 0, ST_SS, E, nu, rho);
  char *at = strstr(plate, ",1,,1\n");
  assert_non_null(at);
  memmove(at + 2, at + 5, strlen(at + 5) + 1); /* PSHELL,1,1,T,1 */
  fbFeOptions o = fb_fe_options_default();
  o.coupmass = 1;
  fbFeModel *fe = fe_test_build(plate, &o);
  free(plate);
  double f[1];
  st_freqs(fe, 1, 0.0, f);
  fb_fe_free(fe);
  double D = E * t * t * t / (12 * (1 - nu * nu)), k2 = 2 * PI * PI / (a * a);
  double ref = sqrt(D * k2 * k2 / (rho * t + rho * t * t * t / 12 * k2)) / (2 * PI);
  print_message("shear-rigid thick plate (1,1): %.3f Hz, Kirchhoff with rotary inertia %.3f "
                "(%+.2f%%), Mindlin %.3f\n",
                f[0], ref, 100 * (f[0] / ref - 1), mindlin_hz(1, 1, a, t, E, nu, rho));
  assert_true(fabs(f[0] / ref - 1) < 0.01);
}

/* NAFEMS FV12 (R0015, the values of the OptiStruct and CATIA verification manuals): the free
 * 10 m x 10 m x 0.05 m plate, E 200 GPa, nu 0.3, rho 8000, u v theta_z held at every grid
 * (three rigid modes); modes 4-9: 1.622, 2.360, 2.922, 4.233, 4.233, 7.416 Hz. FV16: the same
 * plate clamped along x = 0: 0.421, 1.029, 2.582, 3.306, 3.753, 6.555 Hz. 16 x 16 quads (and
 * FV16 in triangles too): within 2.5 %. The references are themselves approximate (Barton's
 * crossed-beam series): refined to 32 x 32 the quads go to 0.418 Hz for FV16 mode 1 (the
 * accurate Kirchhoff value 3.471 / (2 pi a^2) sqrt(D / rho t)) and to 4.175 Hz for the
 * FV12 pair (Leissa's 34.80: 4.190), 0.2-1.4 % under the published figures. */
static void nafems(int bc, int tri, const double *ref) {
  int rigid = bc == ST_FREE ? 3 : 0;
  double f[9];
  char *deck = st_plate(16, 16, 10.0, 10.0, 0.05, tri, bc, 200e9, 0.3, 8000.0);
  fbFeModel *fe = fe_test_build(deck, NULL);
  free(deck);
  st_freqs(fe, (size_t)(rigid + 6), bc == ST_FREE ? 1.0 : 0.0, f);
  fb_fe_free(fe);
  print_message("%s %s 16 x 16:", bc == ST_FREE ? "FV12" : "FV16", tri ? "CTRIA3" : "CQUAD4");
  for (int k = 0; k < rigid; k++)
    assert_true(f[k] < 1e-3);
  for (int k = 0; k < 6; k++) {
    double e = f[rigid + k] / ref[k] - 1;
    print_message(" %.4f (%+.2f%%)", f[rigid + k], 100 * e);
    assert_true(fabs(e) < 0.025);
  }
  print_message("\n");
}

static void test_nafems_fv12_fv16(void **state) {
  (void)state;
  const double fv12[6] = {1.622, 2.360, 2.922, 4.233, 4.233, 7.416};
  const double fv16[6] = {0.421, 1.029, 2.582, 3.306, 3.753, 6.555};
  nafems(ST_FREE, 0, fv12);
  nafems(ST_CANTILEVER, 0, fv16);
  nafems(ST_CANTILEVER, 1, fv16);
}

/* A free cylinder R 1 m, L 1 m, t 0.01 m, nu 0 (no coupling of the ring bending to the free
 * ends): its lowest elastic modes are the inextensional ring modes uniform along the axis,
 * omega^2 = E t^2 / (12 rho R^4) n^2 (n^2 - 1)^2 / (n^2 + 1) (Soedel, Vibrations of Shells
 * and Plates, the ring in plane strain), n = 2 twice, then n = 3 among the next four.
 * nt x 4 quads (or each split into two CTRIA3); six rigid modes. Errors of n = 2 and 3 in e. */
static void cylinder(int nt, int tri, double e[2]) {
  const double R = 1.0, L = 1.0, t = 0.01, E = 2.1e11, rho = 7800.0;
  const int nz = 4;
  stBuf d = {0};
  st_put(&d, "MAT1,1,%.10g,,0.,%.10g\nPSHELL,1,1,%.10g,1,,1\n", E, rho, t);
  for (int j = 0; j <= nz; j++)
    for (int i = 0; i < nt; i++)
      st_put(&d, "GRID,%d,,%.10f,%.10f,%.10f\n", 1 + i + nt * j, R * cos(2 * PI * i / nt),
             R * sin(2 * PI * i / nt), L * j / nz);
  for (int j = 0; j < nz; j++)
    for (int i = 0; i < nt; i++) {
      int g1 = 1 + i + nt * j, g2 = 1 + (i + 1) % nt + nt * j;
      if (tri)
        st_put(&d, "CTRIA3,%d,1,%d,%d,%d\nCTRIA3,%d,1,%d,%d,%d\n", 2 * g1, g1, g2, g2 + nt,
               2 * g1 + 1, g1, g2 + nt, g1 + nt);
      else
        st_put(&d, "CQUAD4,%d,1,%d,%d,%d,%d\n", g1, g1, g2, g2 + nt, g1 + nt);
    }
  fbFeModel *fe = fe_test_build(d.s, NULL);
  free(d.s);
  double f[12], fr[2];
  st_freqs(fe, 12, 100.0, f);
  fb_fe_free(fe);
  for (int k = 0; k < 6; k++)
    assert_true(f[k] < 1e-2);
  for (int n = 2; n <= 3; n++)
    fr[n - 2] = sqrt(E * t * t / (12 * rho * R * R * R * R) * n * n * (n * n - 1.0) *
                     (n * n - 1.0) / (n * n + 1.0)) /
                (2 * PI);
  assert_true(fabs(f[7] / f[6] - 1) < 1e-6); /* the n = 2 pair */
  e[0] = f[6] / fr[0] - 1;
  e[1] = 1e9;
  for (int k = 8; k < 12; k++)
    if (fabs(f[k] / fr[1] - 1) < fabs(e[1])) e[1] = f[k] / fr[1] - 1;
  print_message("cylinder %s %d x %d: n = 2 %.4f Hz (ring %.4f, %+.2f%%), n = 3 %.4f (%+.2f%%)\n",
                tri ? "CTRIA3" : "CQUAD4", nt, nz, f[6], fr[0], 100 * e[0], fr[1] * (1 + e[1]),
                100 * e[1]);
}

/* 16, 32 and 48 facets around: the errors fall (the facets' chord error); 48 quads within
 * 1 % (n = 2) and 1.5 % (n = 3), 48 triangles within 2 %. */
static void test_cylinder_ring(void **state) {
  (void)state;
  double prev[2] = {1e9, 1e9}, e[2];
  for (int nt = 16; nt <= 48; nt += 16) {
    cylinder(nt, 0, e);
    assert_true(fabs(e[0]) < prev[0] && fabs(e[1]) < prev[1]);
    prev[0] = fabs(e[0]), prev[1] = fabs(e[1]);
  }
  assert_true(prev[0] < 0.01 && prev[1] < 0.015);
  cylinder(48, 1, e);
  assert_true(fabs(e[0]) < 0.02 && fabs(e[1]) < 0.02);
}

/* $GROUP factors on shells: the section factor multiplies T (bending ~ T^3 with 12I/T^3 kept,
 * mass ~ T: frequencies ~ T; NSM per area kept), the E factor E and G (frequencies ~ sqrt);
 * the mass (rho T + NSM) A, and PARAM,COUPMASS the consistent mass (the same total). */
static void test_group_scaling(void **state) {
  (void)state;
  char *plate = st_plate(8, 8, 1.0, 1.0, 0.01, 0, ST_SS, 2.1e11, 0.3, 7800.0);
  stBuf d = {0};
  char *at = strstr(plate, ",1,,1\n");
  assert_non_null(at);
  st_put(&d, "$GROUP PANEL\n%.*s,1,,1,,2.5\n%s$END GROUP\n", (int)(at - plate), plate, at + 6);
  free(plate);
  const char *names[1] = {"PANEL"};
  double f0[2], f1[2], f2[2], f3[2];
  fbFeModel *fe = fe_test_build(d.s, NULL);
  assert_true(fabs(fe->mass.mass / (7800 * 0.01 + 2.5) - 1) < 1e-12);
  st_freqs(fe, 2, 0.0, f0);
  fb_fe_free(fe);
  fbFeOptions o = fb_fe_options_default();
  const double two = 2.0, four = 4.0;
  o.nsection = 1, o.section_group = names, o.section_t = &two;
  fe = fe_test_build(d.s, &o);
  assert_true(fabs(fe->mass.mass / (7800 * 0.02 + 2.5) - 1) < 1e-12);
  st_freqs(fe, 2, 0.0, f1);
  fb_fe_free(fe);
  o = fb_fe_options_default();
  o.nscale = 1, o.scale_group = names, o.scale_E = &four;
  fe = fe_test_build(d.s, &o);
  st_freqs(fe, 2, 0.0, f2);
  fb_fe_free(fe);
  o = fb_fe_options_default();
  o.coupmass = 1;
  fe = fe_test_build(d.s, &o);
  assert_true(fabs(fe->mass.mass / (7800 * 0.01 + 2.5) - 1) < 1e-12);
  st_freqs(fe, 2, 0.0, f3);
  fb_fe_free(fe);
  free(d.s);
  /* T doubled: f ~ sqrt(T^3 / (rho T + nsm)) (Mindlin shear adds a little at t/a 0.02) */
  double r = sqrt(8.0 * (7800 * 0.01 + 2.5) / (7800 * 0.02 + 2.5));
  print_message("section x2: f %.4f -> %.4f (x %.5f, Kirchhoff %.5f); E x4: x %.8f; "
                "consistent mass %.4f\n",
                f0[0], f1[0], f1[0] / f0[0], r, f2[0] / f0[0], f3[0]);
  assert_true(fabs(f1[0] / f0[0] / r - 1) < 2e-3);
  assert_true(fabs(f2[0] / f0[0] - 2) < 1e-9 && fabs(f2[1] / f0[1] - 2) < 1e-9);
  assert_true(f3[0] > f0[0] && f3[0] < 1.04 * f0[0]); /* the upper bound of the two */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_element_rigid),    cmocka_unit_test(test_patch),
      cmocka_unit_test(test_no_shear_locking), cmocka_unit_test(test_leissa_ss),
      cmocka_unit_test(test_leissa_clamped),   cmocka_unit_test(test_thick_mindlin),
      cmocka_unit_test(test_nafems_fv12_fv16), cmocka_unit_test(test_cylinder_ring),
      cmocka_unit_test(test_group_scaling),    cmocka_unit_test(test_membrane_bending),
      cmocka_unit_test(test_shear_rigid),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
