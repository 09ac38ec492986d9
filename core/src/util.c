/* util.c: the library's monotonic clock (stage timings). */
#include <time.h>
#include "util.h"

double dt2_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
