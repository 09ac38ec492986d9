/* error.c: the error funnel.  Every failure is one recorded line, printed once. */
#include <stdarg.h>
#include <string.h>
#include "dt2.h"

#define DT2_MSG_MAX 1024

static _Thread_local char dt2_msg[DT2_MSG_MAX]; /* last message, "" if none */
static int dt2_quiet = 0;                         /* 1: record, do not print */

/* Base name of a source path, so messages do not depend on the build dir. */
static const char *dt2_basename(const char *p)
{
    const char *s = p ? strrchr(p, '/') : NULL;
    return s ? s + 1 : (p ? p : "?");
}

int dt2_error(int status, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(dt2_msg, sizeof dt2_msg, fmt ? fmt : "(no message)", ap);
    va_end(ap);
    if (!dt2_quiet)
        fprintf(stderr, "dt2: %s:%d: %s%s\n", dt2_basename(file), line,
                status > 0 ? "warning: " : "", dt2_msg);
    return status;
}

const char *dt2_last_error(void) { return dt2_msg; }

void dt2_error_set_quiet(int quiet) { dt2_quiet = quiet ? 1 : 0; }
