/* dt2h_test.h: |a - b| <= tol in double precision (cmocka's assert_float_equal casts to float). */
#ifndef DT2H_TEST_H
#define DT2H_TEST_H

#include <math.h>

#define assert_near(a, b, tol)                                                          \
    do {                                                                                \
        double a_ = (a), b_ = (b), t_ = (tol);                                          \
        if (!(fabs(a_ - b_) <= t_)) {                                                   \
            print_error("%s = %.17g, %s = %.17g: |diff| = %.3e > %.3e\n", #a, a_, #b, b_, \
                        fabs(a_ - b_), t_);                                             \
            fail();                                                                     \
        }                                                                               \
    } while (0)

#endif
