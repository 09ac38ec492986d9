/* error.c: the harness's error funnel: one line "harness: <message>" per failure. */
#include <stdarg.h>
#include <stdio.h>
#include "dt2h.h"

static char last_msg[1024];
static int quiet;

int dt2h_error(int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_msg, sizeof last_msg, fmt, ap);
    va_end(ap);
    if (!quiet) fprintf(stderr, "harness: %s\n", last_msg);
    return status;
}

const char *dt2h_last_error(void) { return last_msg; }

void dt2h_error_set_quiet(int q) { quiet = q; }

int dt2h_error_get_quiet(void) { return quiet; }
