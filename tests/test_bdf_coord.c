/* Tests of flexbody/bdf/bdf_coord.c and the CD frames of the assembly: a space frame and a ring
 * written in the basic frame and again in CORD2R, chained CORD2R, CORD1R and CORD2C systems (GRID
 * CP and CD, CBAR vectors, CONM2 CID) give the same K and M after the transformation T^T K T
 * and the same frequencies; an SPC in a CD frame is the constraint of the rotated direction;
 * bad systems are refused at their file:line:col. The transformations are computed here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "flexbody/bdf.h"
#include "flexbody/fe.h"
#include "flexbody/modal.h"
#include "flexbody/modes.h"

#include "fe_test.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct frame {
  double o[3], A[3][3]; /* origin, rows: unit axes in basic */
} frame;

static void cross(const double *a, const double *b, double *c) {
  c[0] = a[1] * b[2] - a[2] * b[1], c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static void unit(double *a) {
  double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  for (int k = 0; k < 3; k++)
    a[k] /= l;
}
/* The frame of points A, B, C (QRG: origin, on z, in xz) given in basic. */
static frame from_points(double P[3][3]) {
  frame f;
  double ac[3];
  for (int k = 0; k < 3; k++)
    f.o[k] = P[0][k], f.A[2][k] = P[1][k] - P[0][k], ac[k] = P[2][k] - P[0][k];
  unit(f.A[2]);
  cross(f.A[2], ac, f.A[1]);
  unit(f.A[1]);
  cross(f.A[1], f.A[2], f.A[0]);
  return f;
}
static void to_local(const frame *f, const double *xb, double *xl) {
  for (int i = 0; i < 3; i++)
    xl[i] = f->A[i][0] * (xb[0] - f->o[0]) + f->A[i][1] * (xb[1] - f->o[1]) +
            f->A[i][2] * (xb[2] - f->o[2]);
}
static void to_basic(const frame *f, const double *xl, double *xb) {
  for (int k = 0; k < 3; k++)
    xb[k] = f->o[k] + xl[0] * f->A[0][k] + xl[1] * f->A[1][k] + xl[2] * f->A[2][k];
}
static void vec_local(const frame *f, const double *vb, double *vl) {
  for (int i = 0; i < 3; i++)
    vl[i] = f->A[i][0] * vb[0] + f->A[i][1] * vb[1] + f->A[i][2] * vb[2];
}

/* x in at most 16 characters (a free field), as precise as they allow. */
static const char *F(double x) {
  static char buf[32][24];
  static int k;
  char *b = buf[k++ % 32];
  for (int p = 15; p > 0; p--) {
    snprintf(b, 24, "%.*g", p, x);
    if (strlen(b) <= 16) break;
  }
  return b;
}

static fbFeModel *build(const char *text) { return fe_test_build(text, NULL); }

/* K_r == T^T K_b T and M likewise, T from the CD axes of r's DOFs (the same grids and DOFs). */
static void same_after_transform(const fbFeModel *b, const fbFeModel *r) {
  size_t n = b->n;
  assert_int_equal(r->n, n);
  double kmax = 0, mmax = 0, dk = 0, dm = 0;
  for (size_t i = 0; i < n * n; i++)
    kmax = fmax(kmax, fabs(b->K[i])), mmax = fmax(mmax, fabs(b->M[i]));
  for (size_t i = 0; i < n; i++) {
    assert_int_equal(b->dof_grid[i], r->dof_grid[i]);
    assert_int_equal(b->dof_comp[i], r->dof_comp[i]);
  }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double k = 0, m = 0;
      /* T[p][i] = axis of r's DOF i along b's (basic) DOF p of the same grid and block */
      for (size_t p = 0; p < n; p++) {
        if (b->dof_grid[p] != r->dof_grid[i] ||
            (b->dof_comp[p] - 1) / 3 != (r->dof_comp[i] - 1) / 3)
          continue;
        double tp = r->dof_axis[3 * i + (size_t)(b->dof_comp[p] - 1) % 3];
        for (size_t q = 0; q < n; q++) {
          if (b->dof_grid[q] != r->dof_grid[j] ||
              (b->dof_comp[q] - 1) / 3 != (r->dof_comp[j] - 1) / 3)
            continue;
          double tq = r->dof_axis[3 * j + (size_t)(b->dof_comp[q] - 1) % 3];
          k += tp * b->K[p * n + q] * tq, m += tp * b->M[p * n + q] * tq;
        }
      }
      dk = fmax(dk, fabs(k - r->K[i * n + j])), dm = fmax(dm, fabs(m - r->M[i * n + j]));
    }
  if (dk > 1e-12 * kmax || dm > 1e-12 * mmax)
    print_message("K off by %.3g of %.3g, M off by %.3g of %.3g\n", dk, kmax, dm, mmax);
  assert_true(dk <= 1e-12 * kmax);
  assert_true(dm <= 1e-12 * mmax);
}

static void same_frequencies(const fbFeModel *b, const fbFeModel *r, int free_free, size_t nm) {
  fbModesOptions o = fb_modes_options_default();
  o.free_free = free_free;
  o.nmodes = nm;
  fbModal *mb, *mr;
  fbError err;
  fbStatus st = fb_modes_solve(b, &o, &mb, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  st = fb_modes_solve(r, &o, &mr, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  assert_int_equal(mb->nmode, mr->nmode);
  for (size_t j = mb->nrigid; j < mb->nrigid + mb->nmode; j++) {
    double a = mb->freq_hz[j], c = mr->freq_hz[j];
    if (fabs(a - c) > 1e-10 * a) print_message("mode %zu: %.15g vs %.15g Hz\n", j + 1, a, c);
    assert_true(fabs(a - c) <= 1e-10 * a);
    assert_true(a > 1.0);
  }
  fb_modal_free(mb);
  fb_modal_free(mr);
}

/* ---- a space frame, six grids, eight bars, a CONM2 with offset and inertia ---- */

static const double P6[6][3] = {{0, 0, 0},   {1, 0, 0},       {1, 1, 0},
                                {0, 1, 0.5}, {0.5, 0.5, 1.0}, {0, 0, 1}};
static const int BARS[8][2] = {{1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 6}, {6, 1}, {1, 3}, {2, 5}};
static const double V[3] = {0.2, 0.5, 0.9};
static const double OFF[3] = {0.05, -0.02, 0.1};
static const double IN[6] = {0.3, 0.01, 0.25, 0.02, -0.015, 0.2}; /* I11 I21 I22 I31 I32 I33 */

/* The frame deck. f NULL: basic. Otherwise cp, cd: the grids' systems, whose basic frame is f;
 * head: the system cards. CBAR vectors and CONM2 data are written in the CD frame. */
static void frame_deck(char *buf, size_t size, const frame *f, int cp, int cd, const char *head) {
  size_t n = (size_t)snprintf(buf, size,
                              "%sMAT1,1,2.1e11,,0.3,7850.\n"
                              "PBAR,1,1,1.e-3,1.e-6,2.e-6,1.5e-6,5.\n",
                              head ? head : "");
  for (int g = 0; g < 6; g++) {
    double x[3];
    if (cp)
      to_local(f, P6[g], x);
    else
      memcpy(x, P6[g], sizeof x);
    n += (size_t)snprintf(buf + n, size - n, "GRID,%d,%d,%s,%s,%s,%d\n", g + 1, cp, F(x[0]),
                          F(x[1]), F(x[2]), cd);
  }
  double v[3], off[3];
  const frame *fd = cd ? f : NULL;
  if (fd)
    vec_local(fd, V, v), vec_local(fd, OFF, off);
  else
    memcpy(v, V, sizeof v), memcpy(off, OFF, sizeof off);
  for (int e = 0; e < 8; e++)
    n += (size_t)snprintf(buf + n, size - n, "CBAR,%d,1,%d,%d,%s,%s,%s\n", e + 1, BARS[e][0],
                          BARS[e][1], F(v[0]), F(v[1]), F(v[2]));
  /* inertia in the CD frame: A I A^T */
  double I[3][3] = {{IN[0], -IN[1], -IN[3]}, {-IN[1], IN[2], -IN[4]}, {-IN[3], -IN[4], IN[5]}};
  double J[3][3];
  for (int p = 0; p < 3; p++)
    for (int q = 0; q < 3; q++) {
      J[p][q] = 0;
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
          J[p][q] += (fd ? fd->A[p][a] : (p == a)) * I[a][b] * (fd ? fd->A[q][b] : (q == b));
    }
  snprintf(buf + n, size - n,
           "CONM2,1,5,%d,2.5,%s,%s,%s,,+\n+,%s,%s,%s,%s,%s,"
           "%s\n",
           cd, F(off[0]), F(off[1]), F(off[2]), F(J[0][0]), F(-J[1][0]), F(J[1][1]), F(-J[2][0]),
           F(-J[2][1]), F(J[2][2]));
}

static frame frame5(void) {
  double P[3][3] = {{0.3, -0.2, 0.7}, {0.3 + 0.2, -0.2 + 0.6, 0.7 + 0.5}, {2.0, 0.1, -0.4}};
  return from_points(P);
}
static const char *CORD5 = "CORD2R,5,,0.3,-0.2,0.7,0.5,0.4,1.2,+\n+,2.0,0.1,-0.4\n";

static void test_cord2r_frame(void **state) {
  (void)state;
  static char b[8192], r[8192], q[8192];
  frame f = frame5();
  frame_deck(b, sizeof b, NULL, 0, 0, NULL);
  frame_deck(r, sizeof r, &f, 5, 0, CORD5); /* geometry in CORD2R only */
  frame_deck(q, sizeof q, &f, 5, 5, CORD5); /* and the displacement frame */
  fbFeModel *mb = build(b), *mr = build(r), *mq = build(q);
  same_after_transform(mb, mr);
  same_after_transform(mb, mq);
  /* the CD frame: DOF 1 of grid 1 along the system's x axis in basic */
  for (int k = 0; k < 3; k++)
    assert_true(fabs(mq->dof_axis[k] - f.A[0][k]) < 1e-15);
  assert_true(fabs(mq->mass.mass - mb->mass.mass) < 1e-12 * mb->mass.mass);
  for (int k = 0; k < 3; k++) {
    assert_true(fabs(mq->mass.cg[k] - mb->mass.cg[k]) < 1e-12);
    for (int l = 0; l < 3; l++)
      assert_true(fabs(mq->mass.I_cg[k][l] - mb->mass.I_cg[k][l]) < 1e-12);
  }
  same_frequencies(mb, mq, 1, 8);
  fb_fe_free(mb), fb_fe_free(mr), fb_fe_free(mq);
}

/* CORD2R 6 given in CORD2R 5 (cards in the reverse order), grids in 6. */
static void test_cord2r_chain(void **state) {
  (void)state;
  static char b[8192], r[8192];
  frame f5 = frame5();
  double P5[3][3] = {{0.1, 0.2, -0.3}, {0.1, 1.2, -0.3}, {1.1, 0.2, 0.5}}, P[3][3];
  for (int j = 0; j < 3; j++)
    to_basic(&f5, P5[j], P[j]);
  frame f6 = from_points(P);
  char head[256];
  snprintf(head, sizeof head, "CORD2R,6,5,0.1,0.2,-0.3,0.1,1.2,-0.3,+\n+,1.1,0.2,0.5\n%s", CORD5);
  frame_deck(b, sizeof b, NULL, 0, 0, NULL);
  frame_deck(r, sizeof r, &f6, 6, 6, head);
  fbFeModel *mb = build(b), *mr = build(r);
  same_after_transform(mb, mr);
  same_frequencies(mb, mr, 1, 8);
  fb_fe_free(mb), fb_fe_free(mr);
}

/* CORD1R 7 on grids 101-103, themselves given in CORD2R 5; the frame's grids in 7. */
static void test_cord1r(void **state) {
  (void)state;
  static char b[8192], r[8192];
  frame f5 = frame5();
  double G5[3][3] = {{0.2, 0.1, 0.0}, {0.2, -0.4, 1.1}, {1.3, 0.6, 0.2}}, P[3][3];
  for (int j = 0; j < 3; j++)
    to_basic(&f5, G5[j], P[j]);
  frame f7 = from_points(P);
  char head[512];
  snprintf(head, sizeof head,
           "CORD1R,7,101,102,103\nGRID,101,5,0.2,0.1,0.0\nGRID,102,5,0.2,-0.4,1.1\n"
           "GRID,103,5,1.3,0.6,0.2\n%s",
           CORD5);
  frame_deck(b, sizeof b, NULL, 0, 0, NULL);
  frame_deck(r, sizeof r, &f7, 7, 7, head);
  fbFeModel *mb = build(b), *mr = build(r); /* 101-103 unconnected: AUTOSPC */
  same_after_transform(mb, mr);
  same_frequencies(mb, mr, 1, 8);
  fb_fe_free(mb), fb_fe_free(mr);
}

/* A ring of 12 grids in CORD2C 8 (R, theta, Z) with CD 8 (radial, tangential, axial), spokes
 * to a hub grid in basic. */
static void ring_deck(char *buf, size_t size, const frame *f, int cyl) {
  size_t n = (size_t)snprintf(buf, size,
                              "MAT1,1,7.e10,,0.33,2700.\nPBAR,1,1,4.e-4,2.e-8,3.e-8,"
                              "2.5e-8\nCORD2C,8,,0.1,0.2,0.3,0.1,0.8,1.1,+\n+,1.,0.,0.\n"
                              "GRID,100,,0.1,0.2,0.3\nCONM2,1,100,,3.\n");
  for (int g = 0; g < 12; g++) {
    double th = 30.0 * g + 5.0, xl[3] = {0.8 * cos(th * DEG), 0.8 * sin(th * DEG), 0.25}, xb[3];
    to_basic(f, xl, xb);
    if (cyl)
      n += (size_t)snprintf(buf + n, size - n, "GRID,%d,8,0.8,%s,0.25,8\n", g + 1, F(th));
    else
      n += (size_t)snprintf(buf + n, size - n, "GRID,%d,,%s,%s,%s\n", g + 1, F(xb[0]), F(xb[1]),
                            F(xb[2]));
  }
  for (int e = 0; e < 12; e++) {
    n += (size_t)snprintf(buf + n, size - n, "CBAR,%d,1,%d,%d,100\n", e + 1, e + 1,
                          (e + 1) % 12 + 1);
    n += (size_t)snprintf(buf + n, size - n, "CBAR,%d,1,100,%d,%d\n", e + 21, e + 1,
                          (e + 1) % 12 + 1);
  }
}

static void test_cord2c_ring(void **state) {
  (void)state;
  static char b[8192], r[8192];
  double P[3][3] = {{0.1, 0.2, 0.3}, {0.1, 0.8, 1.1}, {1., 0., 0.}};
  frame f = from_points(P);
  ring_deck(b, sizeof b, &f, 0);
  ring_deck(r, sizeof r, &f, 1);
  fbFeModel *mb = build(b), *mr = build(r);
  same_after_transform(mb, mr);
  /* grid 1's DOF 1 is radial: along the basic direction from the axis to the grid */
  double xl[3], e[3];
  long g1 = fb_fe_grid_index(mr, 1);
  to_local(&f, &mr->xyz[3 * g1], xl);
  double rad[3] = {xl[0], xl[1], 0};
  unit(rad);
  for (int k = 0; k < 3; k++)
    e[k] = rad[0] * f.A[0][k] + rad[1] * f.A[1][k];
  size_t i = 0;
  while (mr->dof_grid[i] != g1)
    i++;
  for (int k = 0; k < 3; k++)
    assert_true(fabs(mr->dof_axis[3 * i + (size_t)k] - e[k]) < 1e-14);
  same_frequencies(mb, mr, 1, 10);
  fb_fe_free(mb), fb_fe_free(mr);
}

/* Spherical (R, theta, phi) and cylindrical positions, by hand. */
static void test_curvilinear_points(void **state) {
  (void)state;
  const char *deck = "CORD2S,3,,1.,2.,3.,1.,2.,4.,+\n+,2.,2.,3.\nCORD2C,4,3,0.,0.,0.,1.,0.,0.,+\n"
                     "+,1.,90.,0.\nGRID,1,3,2.,90.,90.\nGRID,2,4,2.,30.,1.5\nGRID,3,3,1.,60.,0.\n";
  fbBdfDeck *d = NULL;
  fbError err;
  fbStatus st = fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err);
  if (st != FB_OK) print_message("%s\n", err.msg);
  assert_int_equal(st, FB_OK);
  /* system 3: origin (1,2,3), basic axes; (R 2, theta 90, phi 90): +2 y */
  const double want[3][3] = {{1, 4, 3},
                             {1 + 2 * cos(30 * DEG), 2 + 2 * sin(30 * DEG), 4.5},
                             {1 + sin(60 * DEG), 2, 3 + 0.5}};
  for (int g = 0; g < 3; g++)
    for (int k = 0; k < 3; k++)
      if (fabs(d->grids[g].x[k] - want[g][k]) > 1e-14)
        print_message("grid %d x%d: %.15g, want %.15g\n", g + 1, k + 1, d->grids[g].x[k],
                      want[g][k]);
  for (int g = 0; g < 3; g++)
    for (int k = 0; k < 3; k++)
      assert_true(fabs(d->grids[g].x[k] - want[g][k]) < 1e-14);
  fb_bdf_free(d);
}

/* A roller on an incline: grid 1 of a frame tilted by 30 deg about y, constrained normal to
 * the incline in its CD frame (SPC and PS), equals the upright frame held in basic z. */
static void test_cd_spc_incline(void **state) {
  (void)state;
  static char b[8192], r[8192];
  double c = cos(30 * DEG), s = sin(30 * DEG);
  frame tilt = {{0, 0, 0}, {{c, 0, -s}, {0, 1, 0}, {s, 0, c}}}; /* basic = A^T local */
  const char *tilt_card = "CORD2R,9,,0.,0.,0.,0.5,0.,0.86602540378444,+\n+,0.86602540378444,"
                          "0.,-0.5\n";
  for (int variant = 0; variant < 2; variant++) {
    size_t nb = 0, nr = 0;
    const char *hold = variant ? "" : "SPC1,1,3,1\nSPC,1,2,123,,6,2\n";
    /* the case control selects the SPC set where there is one (PS needs none) */
    const char *head = variant ? "CEND\nBEGIN BULK\n%s%s" : "CEND\nSPC = 1\nBEGIN BULK\n%s%s";
    nb += (size_t)snprintf(b + nb, sizeof b - nb, head, hold, tilt_card);
    nr += (size_t)snprintf(r + nr, sizeof r - nr, head, hold, tilt_card);
    for (int g = 0; g < 6; g++) {
      double xr[3];
      to_basic(&tilt, P6[g], xr); /* the tilted frame, in basic */
      const char *ps = !variant ? "" : g == 0 ? "3" : g == 1 ? "123" : g == 5 ? "2" : "";
      nb += (size_t)snprintf(b + nb, sizeof b - nb, "GRID,%d,,%s,%s,%s,,%s\n", g + 1, F(P6[g][0]),
                             F(P6[g][1]), F(P6[g][2]), ps);
      nr += (size_t)snprintf(r + nr, sizeof r - nr, "GRID,%d,,%s,%s,%s,%d,%s\n", g + 1, F(xr[0]),
                             F(xr[1]), F(xr[2]), g < 2 || g == 5 ? 9 : 0, ps);
    }
    double vr[3];
    to_basic(&(frame){{0, 0, 0}, {{c, 0, -s}, {0, 1, 0}, {s, 0, c}}}, V, vr);
    nb += (size_t)snprintf(b + nb, sizeof b - nb,
                           "MAT1,1,2.1e11,,0.3,7850.\n"
                           "PBAR,1,1,1.e-3,1.e-6,2.e-6,1.5e-6,5.\n"
                           "CELAS2,50,1.e5,1,1\nCELAS2,51,2.e5,1,2\nCONM2,1,5,,2.5\n");
    nr += (size_t)snprintf(r + nr, sizeof r - nr,
                           "MAT1,1,2.1e11,,0.3,7850.\n"
                           "PBAR,1,1,1.e-3,1.e-6,2.e-6,1.5e-6,5.\n"
                           "CELAS2,50,1.e5,1,1\nCELAS2,51,2.e5,1,2\nCONM2,1,5,,2.5\n");
    for (int e = 0; e < 8; e++) {
      nb += (size_t)snprintf(b + nb, sizeof b - nb, "CBAR,%d,1,%d,%d,%s,%s,%s\n", e + 1, BARS[e][0],
                             BARS[e][1], F(V[0]), F(V[1]), F(V[2]));
      /* in the CD frame of GA: grids 1, 2, 6 in system 9 (= V), the others in basic (= vr) */
      const double *v = BARS[e][0] <= 2 || BARS[e][0] == 6 ? V : vr;
      nr += (size_t)snprintf(r + nr, sizeof r - nr, "CBAR,%d,1,%d,%d,%s,%s,%s\n", e + 1, BARS[e][0],
                             BARS[e][1], F(v[0]), F(v[1]), F(v[2]));
    }
    snprintf(b + nb, sizeof b - nb, "ENDDATA\n");
    snprintf(r + nr, sizeof r - nr, "ENDDATA\n");
    fbFeModel *mb = build(b), *mr = build(r);
    assert_int_equal(mb->n, 36 - 5);
    same_frequencies(mb, mr, 0, 6);
    /* the roller's basic displacement of any vector: no motion along the incline normal */
    size_t n = mr->n;
    double x[64], u[36];
    for (size_t i = 0; i < n; i++)
      x[i] = sin(1.0 + (double)i);
    fb_fe_expand(mr, x, u);
    double nrm = s * u[0] + c * u[2];
    assert_true(fabs(nrm) < 1e-13);
    assert_true(fabs(u[0]) > 1e-3); /* it slides along the incline */
    fb_fe_free(mb), fb_fe_free(mr);
  }
}

/* Bad systems: refused at file:line:col, naming the card and the CID. */
static void read_fails(const char *text, const char *needle) {
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(text, "t.bdf", NULL, &d, &err), FB_ERR_INPUT);
  if (!strstr(err.msg, needle)) print_message("'%s' lacks '%s'\n", err.msg, needle);
  assert_non_null(strstr(err.msg, needle));
  assert_null(d);
}

static void test_bad_systems(void **state) {
  (void)state;
  read_fails("CORD2R,5,5,0.,0.,0.,0.,0.,1.,+\n+,1.\n",
             "t.bdf:1:10: CORD2R field 3 (RID): expected a system other than the card's own CID, "
             "found '5'");
  read_fails("GRID,1\nCORD2R,5,6,0.,0.,0.,0.,0.,1.,+\n+,1.\nCORD2C,6,5,0.,0.,0.,0.,0.,1.,+\n+,1.\n",
             "t.bdf:2:10: CORD2R 5 RID: expected references that end in the basic system, found a "
             "cycle 5 -> 6 -> 5");
  read_fails("CORD1R,7,1,2,3\nGRID,1,7\nGRID,2\nGRID,3,,1.\n",
             "t.bdf:1:10: CORD1R 7 G1: expected references that end in the basic system, found a "
             "cycle 7 -> GRID 1 -> 7");
  read_fails("GRID,1,,0.,0.,0.,9\n",
             "t.bdf:1:18: GRID 1 field 7 (CD): expected a defined coordinate system, found 9");
  read_fails("GRID,1,4,0.,0.,0.\n",
             "t.bdf:1:8: GRID 1 field 3 (CP): expected a defined coordinate system, found 4");
  read_fails("CORD2R,5,3,0.,0.,0.,0.,0.,1.,+\n+,1.\n",
             "t.bdf:1:10: CORD2R 5 field 3 (RID): expected a defined coordinate system, found 3");
  read_fails("CORD2R,5,,0.,0.,0.,0.,0.,1.,+\n+,0.,0.,2.\n",
             "t.bdf:1:1: CORD2R 5: expected A, B, C not on one line (origin, z axis, xz plane), "
             "found collinear points");
  read_fails("CORD2S,5,,1.,1.,1.,1.,1.,1.,+\n+,0.,0.,2.\n",
             "t.bdf:1:1: CORD2S 5: expected A, B, C not on one line (origin, z axis, xz plane), "
             "found coincident points");
  read_fails("CORD1C,7,1,2,3\nGRID,1\nGRID,2,,1.\nGRID,3,,1.\n",
             "t.bdf:1:1: CORD1C 7: expected G1, G2, G3 not on one line (distinct grids), found "
             "coincident points");
  read_fails("CORD1R,7,1,2,1\n", "t.bdf:1:14: CORD1R field 5 (G3): expected a grid other than "
                                 "G1 and G2, found '1'");
  read_fails("CORD1R,7,1,2,5\nGRID,1\nGRID,2,,1.\n",
             "t.bdf:1:14: CORD1R 7 field G3: expected a defined grid, found 5");
  read_fails("CORD2R,0,,0.,0.,0.,0.,0.,1.,+\n+,1.\n",
             "t.bdf:1:8: CORD2R field 2 (CID): expected a system id > 0, found '0'");
  read_fails("CORD2R,5,,0.,0.,0.,0.,0.,1.,+\n+,1.\nCORD2C,5,,0.,0.,0.,0.,0.,1.,+\n+,1.\n",
             "t.bdf:3:1: CORD2C 5: expected a new CID, found one defined before (t.bdf:1)");
  read_fails("GRID,1\nCONM2,1,1,4,1.\n",
             "t.bdf:2: CONM2 1 field 4 (CID): expected a defined coordinate system, found 4");
}

/* An RBE2 dependent grid in a rotated CD frame must follow with all six DOFs. */
static void test_rbe2_cd(void **state) {
  (void)state;
  const char *deck = "CORD2R,5,,0.,0.,0.,0.,1.,1.,+\n+,1.\nGRID,1\nGRID,2,,1.,,,5\nGRID,3,,2.\n"
                     "CBAR,1,1,1,3,0.,0.,1.\nPBAR,1,1,1.e-3,1.e-6,2.e-6,1.e-6\n"
                     "MAT1,1,2.1e11,,0.3,7850.\nRBE2,9,1,123,2\n";
  fbBdfDeck *d = NULL;
  fbError err;
  assert_int_equal(fb_bdf_read_string(deck, "t.bdf", NULL, &d, &err), FB_OK);
  fbFeModel *fe = NULL;
  assert_int_equal(fb_fe_build(d, NULL, &fe, &err), FB_ERR_INPUT);
  assert_non_null(strstr(err.msg, "t.bdf:9:14: RBE2 9: dependent grid 2 has CD 5: expected CM "
                                  "123456"));
  fb_bdf_free(d);
  /* all six: grid 2 moves rigidly with grid 1 whatever its CD frame */
  char d2[1024];
  snprintf(d2, sizeof d2, "%s", deck);
  strcpy(strstr(d2, "RBE2,9,1,123,2"), "RBE2,9,1,123456,2\nCONM2,2,2,,1.\n");
  fbFeModel *m = build(d2);
  assert_true(fabs(m->mass.mass - (1.0 + 7850 * 2e-3)) < 1e-9);
  fb_fe_free(m);
}

/* Springs on CD-frame components act on those components exactly: the grids' other DOFs stay
 * empty and AUTOSPC removes them (through basic, round-off left them with K ~ 1e-28 k and a
 * singular K + s M). */
static void test_celas_cd(void **state) {
  (void)state;
  char deck[1024];
  snprintf(deck, sizeof deck,
           "%sGRID,1,,0.,0.,0.,5\nGRID,2,5,1.,0.,0.,5\n"
           "CELAS2,1,1.e4,1,2,2,2\nCELAS2,2,3.e4,2,2\n",
           CORD5);
  fbFeModel *fe = build(deck);
  assert_int_equal(fe->n, 2);
  assert_int_equal(fe->nautospc, 10);
  assert_int_equal(fe->dof_comp[0], 2);
  assert_int_equal(fe->dof_comp[1], 2);
  assert_true(fe->K[0] == 1.e4 && fe->K[1] == -1.e4 && fe->K[3] == 4.e4);
  /* DOF 2 of grid 1 is the system's y axis in basic */
  frame f = frame5();
  for (int k = 0; k < 3; k++)
    assert_true(fabs(fe->dof_axis[k] - f.A[1][k]) < 1e-15);
  fb_fe_free(fe);
}

/* CBAR OFFT BGG: the orientation vector in basic, the offsets in the CD frames (GGG: both in
 * the CD frames). */
static void test_offt_bgg(void **state) {
  (void)state;
  frame f = frame5();
  double vl[3], wl[3];
  const double w[3] = {0.01, -0.02, 0.03};
  vec_local(&f, V, vl);
  vec_local(&f, w, wl);
  char g[4096], b[4096];
  const char *rest = "GRID,1,,0.,0.,0.,5\nGRID,2,,1.,0.2,0.1,5\nPBAR,1,1,1.e-3,1.e-6,2.e-6,1.e-6\n"
                     "MAT1,1,2.1e11,,0.3,7850.\n";
  snprintf(g, sizeof g, "%s%sCBAR,1,1,1,2,%s,%s,%s,GGG,+\n+,,,%s,%s,%s\n", CORD5, rest, F(vl[0]),
           F(vl[1]), F(vl[2]), F(wl[0]), F(wl[1]), F(wl[2]));
  snprintf(b, sizeof b, "%s%sCBAR,1,1,1,2,%s,%s,%s,BGG,+\n+,,,%s,%s,%s\n", CORD5, rest, F(V[0]),
           F(V[1]), F(V[2]), F(wl[0]), F(wl[1]), F(wl[2]));
  fbFeModel *mg = build(g), *mb = build(b);
  assert_int_equal(mg->n, 12);
  double kmax = 0, dk = 0;
  for (size_t i = 0; i < 144; i++)
    kmax = fmax(kmax, fabs(mg->K[i])), dk = fmax(dk, fabs(mg->K[i] - mb->K[i]));
  assert_true(dk <= 1e-12 * kmax);
  fb_fe_free(mg), fb_fe_free(mb);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_cord2r_frame),
      cmocka_unit_test(test_cord2r_chain),
      cmocka_unit_test(test_cord1r),
      cmocka_unit_test(test_cord2c_ring),
      cmocka_unit_test(test_curvilinear_points),
      cmocka_unit_test(test_cd_spc_incline),
      cmocka_unit_test(test_bad_systems),
      cmocka_unit_test(test_rbe2_cd),
      cmocka_unit_test(test_celas_cd),
      cmocka_unit_test(test_offt_bgg),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
