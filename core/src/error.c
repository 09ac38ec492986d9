/* error.c: the one error path.  Every failure is recorded in the calling thread's
 * context (dt2_common, CHOLMOD's cholmod_common in spirit) and handed to its
 * optional handler; the library itself prints nothing.  Errors raised inside an
 * item of a parallel loop are kept per thread (par.c collects them). */
#include <stdarg.h>
#include <string.h>
#include "util.h"

/* Per-thread state, never shared: the context errors go to when none is
 * attached, the attached one, and the scratch record of a worker in a region. */
static _Thread_local dt2_common dt2_tls_default;
static _Thread_local dt2_common *dt2_tls_cur;
static _Thread_local dt2_common dt2_tls_par;
static _Thread_local int dt2_tls_defer;   /* > 0: inside an item of a parallel loop */

void dt2_common_init(dt2_common *cm)
{
    if (!cm) return;
    memset(cm, 0, sizeof *cm);
}

dt2_common *dt2_common_attach(dt2_common *cm)
{
    dt2_common *prev = dt2_tls_cur;
    dt2_tls_cur = cm;
    return prev;
}

static dt2_common *dt2_cur(void) { return dt2_tls_cur ? dt2_tls_cur : &dt2_tls_default; }

/* Copy src into dst (size DT2_MSG_MAX), truncating. */
static void dt2_msg_copy(char *dst, const char *src)
{
    size_t n = strlen(src);
    if (n >= DT2_MSG_MAX) n = DT2_MSG_MAX - 1;
    memmove(dst, src, n);
    dst[n] = '\0';
}

/* Base name of a source path, so messages do not depend on the build dir. */
static const char *dt2_basename(const char *p)
{
    const char *s = p ? strrchr(p, '/') : NULL;
    return s ? s + 1 : (p ? p : "?");
}

/* Record (status, message, place) in cm and call its handler. */
static int dt2_raise(dt2_common *cm, int status, const char *file, int line, const char *msg)
{
    cm->status = status;
    cm->file = dt2_basename(file);
    cm->line = line;
    if (msg != cm->msg) dt2_msg_copy(cm->msg, msg);
    if (cm->handler) cm->handler(status, cm->file, cm->line, cm->msg, cm->handler_data);
    return status;
}

int dt2_error(int status, const char *file, int line, const char *fmt, ...)
{
    char buf[DT2_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt ? fmt : "(no message)", ap);
    va_end(ap);
    if (dt2_tls_defer > 0) {              /* an item of a parallel loop: kept for dt2_par_end */
        dt2_common *w = &dt2_tls_par;
        w->status = status; w->file = dt2_basename(file); w->line = line;
        dt2_msg_copy(w->msg, buf);
        return status;
    }
    return dt2_raise(dt2_cur(), status, file, line, buf);
}

int dt2_error_context(int status, const char *fmt, ...)
{
    dt2_common *cm = dt2_cur();
    char ctx[DT2_MSG_MAX], buf[2 * DT2_MSG_MAX + 4];
    va_list ap;
    ctx[0] = '\0';
    if (fmt) {
        va_start(ap, fmt);
        vsnprintf(ctx, sizeof ctx, fmt, ap);
        va_end(ap);
    }
    if (cm->msg[0]) snprintf(buf, sizeof buf, "%s: %s", ctx, cm->msg);
    else snprintf(buf, sizeof buf, "%s", ctx);
    dt2_msg_copy(cm->msg, buf);
    cm->status = status;
    return status;
}

void dt2_error_print(FILE *fp, const char *prog)
{
    const dt2_common *cm = dt2_cur();
    fprintf(fp ? fp : stderr, "%s: %s%s\n", prog ? prog : "dt2", cm->status > 0 ? "warning: " : "",
            cm->msg[0] ? cm->msg : "unknown error");
}

void dt2_handler_stderr(int status, const char *file, int line, const char *msg, void *data)
{
    (void)data;
    fprintf(stderr, "dt2: %s:%d: %s%s\n", file, line, status > 0 ? "warning: " : "", msg);
}

const char *dt2_last_error(void) { return dt2_cur()->msg; }
int dt2_last_status(void) { return dt2_cur()->status; }

void dt2_error_clear(void)
{
    dt2_common *cm = dt2_cur();
    cm->status = DT2_OK; cm->msg[0] = '\0'; cm->file = NULL; cm->line = 0;
}

/* ---- the per-thread side of parallel loops (par.c, util.h) ---- */

void dt2_par_begin(void)
{
    dt2_tls_defer++;
    dt2_tls_par.status = DT2_OK;
}

const dt2_common *dt2_par_leave(void)
{
    dt2_tls_defer--;
    return &dt2_tls_par;
}

int dt2_error_reraise(const dt2_common *rec)
{
    return dt2_raise(dt2_cur(), rec->status, rec->file ? rec->file : "?", rec->line, rec->msg);
}
