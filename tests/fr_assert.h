/* A double-precision closeness assertion for the cmocka tests (cmocka's assert_float_equal
 * compares in single precision). Include after <cmocka.h>. */
#ifndef FLEXRIDE_TESTS_FR_ASSERT_H
#define FLEXRIDE_TESTS_FR_ASSERT_H

#include <math.h>

#define fr_assert_near(a, b, tol)                                                                  \
  do {                                                                                             \
    double fr_a_ = (a), fr_b_ = (b), fr_t_ = (tol);                                                \
    if (!(fabs(fr_a_ - fr_b_) <= fr_t_)) {                                                         \
      print_error("%s = %.17g, %s = %.17g, |difference| %.3g > %.3g\n", #a, fr_a_, #b, fr_b_,      \
                  fabs(fr_a_ - fr_b_), fr_t_);                                                     \
      fail();                                                                                      \
    }                                                                                              \
  } while (0)

#endif
