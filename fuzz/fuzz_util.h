/* fuzz_util.h: the input bytes of a libFuzzer target as a file (the readers take paths, the
 * regular-file check included): one path per process under $TMPDIR, rewritten per input. */
#ifndef DT2_FUZZ_UTIL_H
#define DT2_FUZZ_UTIL_H
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

static char dt2fz_path[256];

/* the path $TMPDIR/dt2_fuzz_<name>.<pid><ext> */
static void dt2fz_init(const char *name, const char *ext)
{
    const char *dir = getenv("TMPDIR");
    snprintf(dt2fz_path, sizeof dt2fz_path, "%s/dt2_fuzz_%s.%d%s", dir && *dir ? dir : "/tmp", name,
             (int)getpid(), ext);
}

/* write the input to the path (abort on an I/O error: the harness, not the reader, failed) */
static const char *dt2fz_write(const uint8_t *data, size_t size)
{
    FILE *fp = fopen(dt2fz_path, "wb");
    if (!fp) abort();
    if (size && fwrite(data, 1, size, fp) != size) abort();
    if (fclose(fp) != 0) abort();
    return dt2fz_path;
}
#endif
