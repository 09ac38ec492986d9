/* mesh_io_internal.h: the line reader and vertex/face soup shared by the mesh readers
 * (mesh_io.c: OFF, OBJ; mesh_io_msh.c: gmsh MSH 2.2/4.1 ASCII; mesh_io_ply.c: PLY ASCII),
 * defined in mesh_soup.c.
 * Every reader reports a fault as one line "path:line: problem" and builds through
 * dt2_mesh_build, so all formats get the same validation. */
#ifndef DT2_MESH_IO_INTERNAL_H
#define DT2_MESH_IO_INTERNAL_H
#include "dt2.h"

#define DT2_MAXTOK 16      /* tokens kept per line; more are counted */

typedef struct {
    const char *path;      /* file name, for messages */
    char *buf;             /* whole file, NUL-terminated, size n+1 */
    size_t n;              /* bytes */
    size_t at;             /* read position */
    int line;              /* current line number (1-based) */
    char *tok[DT2_MAXTOK]; /* tokens of the current line */
    int ntok;              /* number of tokens on the line (may exceed DT2_MAXTOK) */
} dt2_rd;

typedef struct {
    int nv, nf;            /* counts */
    int vcap, fcap;        /* capacities */
    double *pos;           /* 3 per vertex */
    int *fv;               /* 3 per face */
} dt2_soup;

/* Next line with at least one token ('#' comments stripped); 0 at end of file. */
int dt2_rd_next(dt2_rd *r);
/* Whole token is a number (strtod) / an int (strtol, stopping at '\0' or at stop). */
int dt2_parse_double(const char *s, double *x);
int dt2_parse_int(const char *s, long *x, char stop);
/* Append a vertex from ntok coordinate tokens (2: z = 0; 3; more: must be finite numbers). */
int dt2_soup_vertex(dt2_rd *r, dt2_soup *S, char **tok, int ntok);
/* Append face t (0-based, range-checked by the caller); refuses repeated indices. */
int dt2_soup_face(dt2_rd *r, dt2_soup *S, const long t[3]);

/* The format readers: fill S from r (positioned at the start), DT2_OK or an error. */
int dt2_read_msh(dt2_rd *r, dt2_soup *S);
int dt2_read_ply(dt2_rd *r, dt2_soup *S);

#endif
