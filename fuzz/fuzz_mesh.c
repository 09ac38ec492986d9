/* fuzz_mesh.c: libFuzzer target for the OFF and OBJ readers (dt2_mesh_read + dt2_mesh_build).
 * Built twice, -DFUZZ_EXT='".off"' and '".obj"' (the reader is chosen by extension).  The input
 * goes through a file because dt2_mesh_read takes a path (the regular-file check included). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "dt2.h"

#ifndef FUZZ_EXT
#define FUZZ_EXT ".off"
#endif

static char path[256];

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    const char *dir = getenv("TMPDIR");
    (void)argc; (void)argv;
    snprintf(path, sizeof path, "%s/dt2_fuzz_mesh.%d" FUZZ_EXT, dir && *dir ? dir : "/tmp", (int)getpid());
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    FILE *fp = fopen(path, "wb");
    dt2_mesh *m = NULL;
    int st;
    if (!fp) abort();
    if (size && fwrite(data, 1, size, fp) != size) abort();
    if (fclose(fp) != 0) abort();
    st = dt2_mesh_read(path, &m);
    /* a failure leaves no mesh; success gives a consistent one */
    if (st < 0 && m) abort();
    if (st >= 0) {
        dt2_mesh_stats s;
        if (!m) abort();
        dt2_mesh_get_stats(m, &s);
        if (s.nv != m->nv || s.nf != m->nf || m->nv - m->ne + m->nf != s.euler) abort();
    }
    dt2_mesh_free(&m);
    unlink(path);
    return 0;
}
