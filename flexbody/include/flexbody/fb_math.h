/* Constants and 3-vector helpers shared by flexbody, flexride and the command line: one
 * definition of pi and of the products that the force elements, the tire and the FE code
 * write. Header only, static inline, plain arrays of three doubles. */
#ifndef FLEXBODY_FB_MATH_H
#define FLEXBODY_FB_MATH_H

#include <math.h>

#define FB_PI 3.14159265358979323846
#define FB_TWO_PI 6.28318530717958647692
#define FB_DEG (FB_PI / 180.0) /* one degree [rad] */

/* a . b */
static inline double fb_dot3(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a x b (out may not alias a or b) */
static inline void fb_cross3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

/* out = a - b */
static inline void fb_sub3(const double a[3], const double b[3], double out[3]) {
  out[0] = a[0] - b[0], out[1] = a[1] - b[1], out[2] = a[2] - b[2];
}

/* |a| */
static inline double fb_norm3(const double a[3]) { return sqrt(fb_dot3(a, a)); }

#endif
