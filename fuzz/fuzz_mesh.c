/* fuzz_mesh.c: libFuzzer target for the mesh readers (dt2_mesh_read + dt2_mesh_build): OFF, OBJ,
 * gmsh MSH (2.2 and 4.1 ASCII) and PLY ASCII. Built once per format, -DFUZZ_EXT='".off"',
 * '".obj"', '".msh"', '".ply"' (the reader is chosen by extension).  The input goes through a
 * file because dt2_mesh_read takes a path (the regular-file check included). */
#include "dt2.h"
#include "fuzz_util.h"

#ifndef FUZZ_EXT
#define FUZZ_EXT ".off"
#endif

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc; (void)argv;
    dt2fz_init("mesh", FUZZ_EXT);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *path = dt2fz_write(data, size);
    dt2_mesh *m = NULL;
    int st = dt2_mesh_read(path, &m);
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
