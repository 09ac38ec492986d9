/* util.c: the library's monotonic clock (stage timings) and its allocation of big blocks. */
#define _DEFAULT_SOURCE   /* madvise */
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include "util.h"

double dt2_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A block of `bytes` (>= DT2_BIG_BYTES) on 2 MB boundaries, marked for transparent huge pages
 * where the kernel offers them (Linux: madvise mode): a per-mesh array of a 600k-edge mesh is
 * written once, and its first touch cost one page fault per 4 kB page -- under virtualization
 * ~15 % of the first 1-form's time; with huge pages it is one per 2 MB.  Freed by free(). */
void *dt2_alloc_big(size_t bytes, int zero)
{
    const size_t huge = (size_t)2 << 20;
    void *p = NULL;
    if (posix_memalign(&p, huge, bytes) != 0) return NULL;
#ifdef MADV_HUGEPAGE
    madvise(p, bytes, MADV_HUGEPAGE);   /* advice only: failure is harmless */
#endif
    if (zero) memset(p, 0, bytes);
    return p;
}
