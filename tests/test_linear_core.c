/* Tests of the frequency-domain core (src/linear/linear_core.c) against closed forms: a single
 * degree of freedom (eigenvalue -zeta wn +- i wn sqrt(1 - zeta^2)); the quarter car (the
 * undamped frequencies from the biquadratic, the damped eigenvalues as roots of
 * det(lambda^2 M + lambda C + K), the road-to-body and road-to-wheel FRFs in closed form); the
 * half car in the pitch plane (bounce and pitch from the biquadratic, uncoupled where
 * kf a = kr b, the FRFs of the front and rear road inputs by Cramer's rule). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "flexride/linear.h"
/* last: complex.h's I */
#include <complex.h>
#undef I
#define J_ _Complex_I

static double relerr(double a, double b) { return fabs(a - b) / fabs(b); }
static double crelerr(double complex a, double complex b) { return cabs(a - b) / cabs(b); }

static void test_single_dof(void **state) {
  (void)state;
  const double m = 2.0, k = 800.0, c = 8.0, wn = sqrt(k / m), zeta = c / (2 * sqrt(k * m));
  frLinMode md[1];
  size_t nm = 0, nr = 0;
  frError err;
  assert_int_equal(fr_lin_modes(1, &m, &c, &k, md, NULL, &nm, &nr, &err), FR_OK);
  assert_int_equal(nm, 1);
  assert_int_equal(nr, 0);
  printf("  1 dof: %.12g Hz (closed form %.12g), zeta %.12g (%.12g)\n", md[0].freq_hz,
         wn / (2 * M_PI), md[0].zeta, zeta);
  assert_true(relerr(md[0].freq_hz, wn / (2 * M_PI)) < 1e-12);
  assert_true(relerr(md[0].zeta, zeta) < 1e-12);
  assert_true(relerr(md[0].damped_hz, wn * sqrt(1 - zeta * zeta) / (2 * M_PI)) < 1e-12);
}

/* The quarter car: body ms on spring ks and damper cs over the wheel mu on the tire kt. */
static const double QS = 400.0, QU = 40.0, QK = 20000.0, QT = 200000.0, QC = 1500.0;

static void quarter(double c, double M[4], double C[4], double K[4]) {
  const double m[4] = {QS, 0, 0, QU}, cc[4] = {c, -c, -c, c}, k[4] = {QK, -QK, -QK, QK + QT};
  memcpy(M, m, sizeof m), memcpy(C, cc, sizeof cc), memcpy(K, k, sizeof k);
}

static void test_quarter_car_modes(void **state) {
  (void)state;
  double M[4], C[4], K[4];
  frLinMode md[2];
  size_t nm = 0;
  frError err;
  /* undamped: ms mu w^4 - (ms (ks + kt) + mu ks) w^2 + ks kt = 0 */
  quarter(0.0, M, C, K);
  assert_int_equal(fr_lin_modes(2, M, C, K, md, NULL, &nm, NULL, &err), FR_OK);
  assert_int_equal(nm, 2);
  double a = QS * QU, b = -(QS * (QK + QT) + QU * QK), cq = QK * QT, d = sqrt(b * b - 4 * a * cq);
  double f[2] = {sqrt((-b - d) / (2 * a)) / (2 * M_PI), sqrt((-b + d) / (2 * a)) / (2 * M_PI)};
  printf("  quarter car undamped: %.10f %.10f Hz (closed form %.10f %.10f)\n", md[0].freq_hz,
         md[1].freq_hz, f[0], f[1]);
  for (int j = 0; j < 2; j++) {
    assert_true(relerr(md[j].freq_hz, f[j]) < 1e-12);
    assert_true(fabs(md[j].zeta) < 1e-12);
  }
  /* damped: each eigenvalue a root of ms mu l^4 + (ms + mu) cs l^3 + (ms (ks + kt) + mu ks)
     l^2 + cs kt l + ks kt */
  quarter(QC, M, C, K);
  double shapes[8];
  assert_int_equal(fr_lin_modes(2, M, C, K, md, shapes, &nm, NULL, &err), FR_OK);
  assert_int_equal(nm, 2);
  for (int j = 0; j < 2; j++) {
    double complex l = md[j].re + J_ * md[j].im;
    double complex p = (((a * l + (QS + QU) * QC) * l - b) * l + QC * QT) * l + cq;
    double scale = cq + fabs(b) * cabs(l * l) + a * pow(cabs(l), 4);
    printf("  quarter car damped mode %d: %.6f Hz, zeta %.6f, |p(lambda)| / scale %.2e\n", j + 1,
           md[j].freq_hz, md[j].zeta, cabs(p) / scale);
    assert_true(cabs(p) / scale < 1e-13);
    /* the shape is a null vector of lambda^2 M + lambda C + K */
    const double complex *x = (const double complex *)(shapes + 4 * j);
    double complex r0 = (l * l * QS + l * QC + QK) * x[0] - (l * QC + QK) * x[1];
    assert_true(cabs(r0) / (QK * cabs(x[0]) + QK * cabs(x[1])) < 1e-10);
  }
}

static void test_quarter_car_frf(void **state) {
  (void)state;
  double M[4], C[4], K[4], Bk[2] = {0.0, QT}, X[4];
  quarter(QC, M, C, K);
  frError err;
  double worst = 0.0;
  const double fhz[5] = {0.5, 1.1, 3.0, 10.0, 80.0};
  for (int k = 0; k < 5; k++) {
    double w = 2 * M_PI * fhz[k];
    assert_int_equal(fr_lin_frf(2, M, C, K, 1, Bk, NULL, w, X, &err), FR_OK);
    double complex ksc = QK + J_ * w * QC;
    double complex D = (ksc - QS * w * w) * (ksc + QT - QU * w * w) - ksc * ksc;
    double complex zs = QT * ksc / D, zu = QT * (ksc - QS * w * w) / D;
    double complex xs = X[0] + J_ * X[1], xu = X[2] + J_ * X[3];
    worst = fmax(worst, fmax(crelerr(xs, zs), crelerr(xu, zu)));
  }
  printf("  quarter car FRF (road to body, road to wheel) at 5 frequencies: largest error %.2e\n",
         worst);
  assert_true(worst < 1e-12);
}

/* The half car in the pitch plane: z (up) and pitch th at the centre of mass, the front axle a
 * ahead (its point moves z - a th), the rear b behind (z + b th). */
static void half(double kf, double kr, double cf, double cr, double a, double b, double M[4],
                 double C[4], double K[4], double Bk[4], double Bc[4]) {
  const double m = 1200.0, Iy = 1800.0;
  double mm[4] = {m, 0, 0, Iy};
  double kk[4] = {kf + kr, -kf * a + kr * b, -kf * a + kr * b, kf * a * a + kr * b * b};
  double c[4] = {cf + cr, -cf * a + cr * b, -cf * a + cr * b, cf * a * a + cr * b * b};
  double bk[4] = {kf, kr, -kf * a, kr * b}, bc[4] = {cf, cr, -cf * a, cr * b};
  memcpy(M, mm, sizeof mm), memcpy(K, kk, sizeof kk), memcpy(C, c, sizeof c);
  memcpy(Bk, bk, sizeof bk), memcpy(Bc, bc, sizeof bc);
}

static void test_half_car_modes(void **state) {
  (void)state;
  double M[4], C[4], K[4], Bk[4], Bc[4];
  frLinMode md[2];
  size_t nm;
  frError err;
  /* coupled: m Iy w^4 - (m K22 + Iy K11) w^2 + det K = 0 */
  half(40000, 36000, 0, 0, 1.2, 1.5, M, C, K, Bk, Bc);
  assert_int_equal(fr_lin_modes(2, M, C, K, md, NULL, &nm, NULL, &err), FR_OK);
  assert_int_equal(nm, 2);
  double qa = M[0] * M[3], qb = -(M[0] * K[3] + M[3] * K[0]), qc = K[0] * K[3] - K[1] * K[2];
  double qd = sqrt(qb * qb - 4 * qa * qc);
  double f[2] = {sqrt((-qb - qd) / (2 * qa)) / (2 * M_PI),
                 sqrt((-qb + qd) / (2 * qa)) / (2 * M_PI)};
  printf("  half car coupled: %.10f %.10f Hz (closed form %.10f %.10f)\n", md[0].freq_hz,
         md[1].freq_hz, f[0], f[1]);
  assert_true(relerr(md[0].freq_hz, f[0]) < 1e-12 && relerr(md[1].freq_hz, f[1]) < 1e-12);
  /* uncoupled (kf a = kr b): bounce sqrt((kf + kr) / m), pitch sqrt((kf a^2 + kr b^2) / Iy) */
  half(40000, 32000, 0, 0, 1.2, 1.5, M, C, K, Bk, Bc);
  assert_int_equal(fr_lin_modes(2, M, C, K, md, NULL, &nm, NULL, &err), FR_OK);
  double fb = sqrt(K[0] / M[0]) / (2 * M_PI), fp = sqrt(K[3] / M[3]) / (2 * M_PI);
  double lo = fmin(fb, fp), hi = fmax(fb, fp);
  printf("  half car uncoupled: %.10f %.10f Hz (bounce %.10f, pitch %.10f)\n", md[0].freq_hz,
         md[1].freq_hz, fb, fp);
  assert_true(relerr(md[0].freq_hz, lo) < 1e-12 && relerr(md[1].freq_hz, hi) < 1e-12);
}

static void test_half_car_frf(void **state) {
  (void)state;
  double M[4], C[4], K[4], Bk[4], Bc[4], X[8];
  half(40000, 36000, 2500, 2200, 1.2, 1.5, M, C, K, Bk, Bc);
  frError err;
  double worst = 0.0;
  const double fhz[5] = {0.5, 1.2, 1.6, 8.0, 80.0};
  for (int k = 0; k < 5; k++) {
    double w = 2 * M_PI * fhz[k];
    assert_int_equal(fr_lin_frf(2, M, C, K, 2, Bk, Bc, w, X, &err), FR_OK);
    double complex Z[4], B[4];
    for (int i = 0; i < 4; i++)
      Z[i] = K[i] - w * w * M[i] + J_ * w * C[i], B[i] = Bk[i] + J_ * w * Bc[i];
    double complex det = Z[0] * Z[3] - Z[1] * Z[2];
    for (int c = 0; c < 2; c++) { /* Cramer: the columns of Z^-1 B */
      double complex z = (Z[3] * B[c] - Z[1] * B[2 + c]) / det;
      double complex th = (Z[0] * B[2 + c] - Z[2] * B[c]) / det;
      double complex xz = X[2 * c] + J_ * X[2 * c + 1], xt = X[4 + 2 * c] + J_ * X[4 + 2 * c + 1];
      worst = fmax(worst, fmax(crelerr(xz, z), crelerr(xt, th)));
    }
  }
  printf("  half car FRF (front and rear road to bounce and pitch) at 5 frequencies: largest "
         "error %.2e\n",
         worst);
  assert_true(worst < 1e-12);
}

static void test_singular_mass(void **state) {
  (void)state;
  double M[4] = {1, 0, 0, 0}, K[4] = {1, 0, 0, 1};
  frLinMode md[2];
  size_t nm;
  frError err;
  assert_int_equal(fr_lin_modes(2, M, NULL, K, md, NULL, &nm, NULL, &err), FR_ERR_NUMERIC);
  assert_non_null(strstr(err.msg, "mass matrix is singular"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_single_dof),      cmocka_unit_test(test_quarter_car_modes),
      cmocka_unit_test(test_quarter_car_frf), cmocka_unit_test(test_half_car_modes),
      cmocka_unit_test(test_half_car_frf),    cmocka_unit_test(test_singular_mass),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
