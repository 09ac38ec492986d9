/* par.c: errors of the library's parallel loops, collected and re-raised on the caller's thread (util.h).
 * Its own unit, so that programs that run no parallel loop do not link the OpenMP runtime. */
#include <string.h>
#include "util.h"

void dt2_par_init(dt2_par_err *pe)
{
    memset(pe, 0, sizeof *pe);
    pe->item = -1;
}

void dt2_par_end(dt2_par_err *pe, long item, int status)
{
    const dt2_common *w = dt2_par_leave();
    if (status >= 0) return;
    DT2_OMP("omp critical")
    {
        if (pe->item < 0 || item < pe->item) {   /* the lowest item: same message on any thread count */
            int ours = w->status == status;      /* else the item failed without a message */
            pe->item = item;
            pe->rec.status = status;
            pe->rec.file = ours ? w->file : NULL;
            pe->rec.line = ours ? w->line : 0;
            memcpy(pe->rec.msg, ours ? w->msg : "failed", ours ? sizeof pe->rec.msg : sizeof "failed");
        }
    }
}

int dt2_par_raise(const dt2_par_err *pe)
{
    if (pe->item < 0) return DT2_OK;
    return dt2_error_reraise(&pe->rec);
}
