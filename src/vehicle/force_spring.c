/* Coil spring, linear rate ("linear", the default): F = preload + k (free_length - L); the
 * preload and free length are the spring's common part (force_element.c). Also the
 * piecewise-linear curve helpers the curve spring and the damper share. */
#include "vehicle_internal.h"

/* Piecewise-linear interpolation of rows [x, y] (x ascending), linear beyond the ends. */
double fr_curve_eval(const double *curve, size_t n, double x) {
  if (n == 1) return curve[1];
  size_t i = 0;
  while (i + 2 < n && x > curve[2 * (i + 1)])
    i++;
  double x0 = curve[2 * i], y0 = curve[2 * i + 1], x1 = curve[2 * i + 2], y1 = curve[2 * i + 3];
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

/* Check that the first column of a curve increases strictly. */
frStatus fr_curve_check(frCfg m, const char *key, const double *curve, size_t n, frError *err) {
  for (size_t i = 1; i < n; i++)
    if (!(curve[2 * i] > curve[2 * i - 2]))
      return fr_cfg_error(m, key, err, "expected the first column ascending, found %g after %g",
                          curve[2 * i], curve[2 * i - 2]);
  return FR_OK;
}

typedef struct frSpringLinear {
  double rate; /* [N/m] */
} frSpringLinear;

static frStatus fr_spring_linear_read(frCfg m, void *elem, void *p, frError *err) {
  frSpringLinear *s = p;
  frStatus st = fr_cfg_real(m, "rate", FR_REQUIRED, FR_BOUND_POS, &s->rate, err);
  ((frSpringModel *)elem)->rate = s->rate;
  return st;
}

static void fr_spring_linear_force(const void *p, const double *x, const double *v, double *f) {
  (void)v;
  *f = ((const frSpringLinear *)p)->rate * *x;
}

static void fr_spring_linear_deriv(const void *p, const double *x, const double *v, double *dfdx,
                                   double *dfdv) {
  (void)x, (void)v;
  *dfdx = ((const frSpringLinear *)p)->rate, *dfdv = 0.0;
}

const frForceOps fr_spring_linear_ops = {.name = "linear",
                                         .kind = FR_FORCE_SPRING,
                                         .dim = 1,
                                         .size = sizeof(frSpringLinear),
                                         .read = fr_spring_linear_read,
                                         .force = fr_spring_linear_force,
                                         .deriv = fr_spring_linear_deriv};
