/* dt2h_test.h: |a - b| <= tol in double precision (cmocka's assert_float_equal casts to float); case helpers. */
#ifndef DT2H_TEST_H
#define DT2H_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dt2h.h"

#define assert_near(a, b, tol)                                                          \
    do {                                                                                \
        double a_ = (a), b_ = (b), t_ = (tol);                                          \
        if (!(fabs(a_ - b_) <= t_)) {                                                   \
            print_error("%s = %.17g, %s = %.17g: |diff| = %.3e > %.3e\n", #a, a_, #b, b_, \
                        fabs(a_ - b_), t_);                                             \
            fail();                                                                     \
        }                                                                               \
    } while (0)

/* Parse a case from text through a temporary file (asserts success). */
static inline dt2h_case *test_case_from_text(const char *text)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/dt2h_case_XXXXXX");
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fputs(text, fp);
    fclose(fp);
    dt2h_case *c = NULL;
    assert_int_equal(dt2h_case_parse(path, &c), DT2_OK);
    remove(path);
    return c;
}

/* Load a case file, printing the harness's message on failure. */
static inline dt2h_case *test_case_load(const char *path)
{
    dt2h_case *c = NULL;
    int st = dt2h_case_load(path, &c);
    if (st != DT2_OK) print_error("%s: %s\n", path, dt2_last_error());
    assert_int_equal(st, DT2_OK);
    return c;
}

#endif
