/* The linear modes named by their dominant motion from kinetic energy shares: each body's
 * share of the mode's kinetic energy (its shape's pose rates through the body's mass
 * matrix), the chassis's split into fore-aft, lateral, vertical, roll, pitch and yaw; a mode
 * mostly in the chassis is bounce, pitch, roll ...; one mostly in the corners is a wheel's
 * hop (or fore-aft, lateral, steer, camber motion) or, where both wheels of an axle share it,
 * the axle's hop (in phase) or tramp (in opposition). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linear_internal.h"
/* last: complex.h's I would clash with ODE's dMass field */
#include <complex.h>
#undef I

static const char *const fr_chassis_motion[6] = {"fore-aft", "lateral", "bounce",
                                                 "roll",     "pitch",   "yaw"};
static const char *const fr_wheel_motion[6] = {"fore-aft", "lateral", "hop",
                                               "camber",   "wind-up", "steer"};

/* Pose rates x (nx complex) of mode j. */
static void fr_mode_pose(const frLinear *l, size_t j, double complex *x) {
  const double complex *phi = (const double complex *)(l->shape + 2 * l->n * j);
  for (size_t q = 0; q < l->nx; q++) {
    x[q] = 0.0;
    for (size_t k = 0; k < l->n; k++)
      x[q] += l->N[q * l->n + k] * phi[k];
  }
}

/* Kinetic energy of slot b's pose rates, and its six diagonal parts into e (may be NULL). */
static double fr_body_energy(const frLinear *l, size_t b, const double complex *x, double e[6]) {
  size_t o = 6 * b;
  double t = 0.0;
  for (int p = 0; p < 6; p++) {
    double complex row = 0.0;
    for (int q = 0; q < 6; q++)
      row += l->Mx[(o + p) * l->nx + o + q] * x[o + q];
    t += creal(conj(x[o + p]) * row);
    if (e) e[p] = l->Mx[(o + p) * l->nx + o + p] * creal(conj(x[o + p]) * x[o + p]);
  }
  return t;
}

static int fr_argmax6(const double e[6]) {
  int k = 0;
  for (int p = 1; p < 6; p++)
    if (e[p] > e[k]) k = p;
  return k;
}

/* The name of mode j from its shares (l->share[j], l->chassis[j]) and pose rates x. */
static void fr_mode_name(const frLinear *l, size_t j, const double complex *x, char *name,
                         size_t size) {
  double ch = 0.0, corner[FR_CORNER_COUNT] = {0}, best = -1.0;
  int kbest = 0;
  for (size_t b = 0; b < l->nb; b++) {
    int k = l->body[b];
    if (k == FR_BODY_CHASSIS) {
      ch = l->share[j][b];
      continue;
    }
    corner[(k - 1) / FR_ROLE_MAX] += l->share[j][b];
    if (l->share[j][b] > best) best = l->share[j][b], kbest = (int)b;
  }
  if (ch >= 0.5) {
    snprintf(name, size, "%s", fr_chassis_motion[fr_argmax6(l->chassis[j])]);
    return;
  }
  int c0 = 0;
  for (int i = 1; i < FR_CORNER_COUNT; i++)
    if (corner[i] > corner[c0]) c0 = i;
  int role = (l->body[kbest] - 1) % FR_ROLE_MAX;
  if (role != FR_ROLE_KNUCKLE) { /* a light link of the corner: the body's own motion */
    snprintf(name, size, "%s local", l->body_name[kbest]);
    return;
  }
  double e[6];
  (void)fr_body_energy(l, (size_t)kbest, x, e);
  int dir = fr_argmax6(e), mate = c0 ^ 1; /* the other wheel of the axle */
  double pair = corner[c0] + corner[mate];
  if (corner[mate] > 0.25 * pair) {
    int other = -1;
    for (size_t b = 0; b < l->nb; b++)
      if (l->body[b] == fr_body_index(mate, FR_ROLE_KNUCKLE)) other = (int)b;
    /* in phase: the two knuckles move the same way (y and the rotations mirrored) */
    int p = 6 * kbest + dir, q = 6 * other + dir;
    double sgn = (dir == 0 || dir == 2 || dir == 4) ? 1.0 : -1.0;
    double ph = other >= 0 ? sgn * creal(x[p] * conj(x[q])) : 1.0;
    const char *axle = c0 < 2 ? "front" : "rear";
    if (dir == 2)
      snprintf(name, size, "%s axle %s", axle, ph >= 0.0 ? "hop" : "tramp");
    else
      snprintf(name, size, "%s axle %s%s", axle, fr_wheel_motion[dir],
               ph >= 0.0 ? "" : " (opposed)");
    return;
  }
  snprintf(name, size, "%s wheel %s", fr_corner_name(c0), fr_wheel_motion[dir]);
}

void fr_linear_name_modes(frLinear *l) {
  double complex x[6 * FR_BODY_COUNT];
  for (size_t j = 0; j < l->nmode; j++) {
    fr_mode_pose(l, j, x);
    double t = 0.0, e[6];
    for (size_t b = 0; b < l->nb; b++)
      t += l->share[j][b] = fr_body_energy(l, b, x, NULL);
    memset(l->chassis[j], 0, sizeof l->chassis[j]);
    for (size_t b = 0; b < l->nb; b++) {
      l->share[j][b] = t > 0.0 ? l->share[j][b] / t : 0.0;
      if (l->body[b] != FR_BODY_CHASSIS) continue;
      double ct = fr_body_energy(l, b, x, e), es = 0.0;
      for (int p = 0; p < 6; p++)
        es += e[p];
      for (int p = 0; p < 6 && es > 0.0; p++) /* the diagonal parts, summing to the share */
        l->chassis[j][p] = l->share[j][b] * e[p] / es;
      (void)ct;
    }
    fr_mode_name(l, j, x, l->name[j], sizeof l->name[j]);
  }
}
