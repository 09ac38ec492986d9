/* mesh_soup.c: the line reader, number parsing and vertex/face soup that every mesh reader
 * (mesh_io.c, mesh_io_msh.c, mesh_io_ply.c) builds on; declared in mesh_io_internal.h. */
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"
#include "mesh_io_internal.h"

/* Next line with at least one token (comments '#' stripped); 0 at end of file. */
int dt2_rd_next(dt2_rd *r)
{
    while (r->at < r->n) {
        char *s = r->buf + r->at, *e = memchr(s, '\n', r->n - r->at), *h;
        if (!e) e = r->buf + r->n;
        r->at = (size_t)(e - r->buf) + 1;
        r->line++;
        *e = '\0';
        if ((h = strchr(s, '#'))) *h = '\0';
        r->ntok = 0;
        for (;;) {
            while (*s && isspace((unsigned char)*s)) s++;
            if (!*s) break;
            if (r->ntok < DT2_MAXTOK) r->tok[r->ntok] = s;
            r->ntok++;
            while (*s && !isspace((unsigned char)*s)) s++;
            if (*s) *s++ = '\0';
        }
        if (r->ntok) return 1;
    }
    return 0;
}

int dt2_parse_double(const char *s, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(s, &end);
    return end != s && *end == '\0';
}

int dt2_parse_int(const char *s, long *x, char stop)
{
    char *end;
    errno = 0;
    *x = strtol(s, &end, 10);
    return end != s && (*end == '\0' || *end == stop) && errno == 0 && *x >= INT_MIN && *x <= INT_MAX;
}

int dt2_soup_vertex(dt2_rd *r, dt2_soup *S, char **tok, int ntok)
{
    int c;
    double x;
    if (S->nv == S->vcap) {
        int cap = S->vcap ? 2 * S->vcap : 1024;
        double *p = S->vcap > INT_MAX / 6 ? NULL : realloc(S->pos, (size_t)3 * cap * sizeof(double));
        if (!p) return DT2_ERROR(DT2_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
        S->pos = p; S->vcap = cap;
    }
    for (c = 0; c < 3; c++) {
        if (c >= ntok) { S->pos[3 * S->nv + c] = 0.0; continue; }   /* planar: z = 0 */
        if (!dt2_parse_double(tok[c], &x))
            return DT2_ERROR(DT2_ERR_PARSE, "%s:%d: vertex %d: non-numeric coordinate '%.32s'",
                             r->path, r->line, S->nv, tok[c]);
        if (!isfinite(x))
            return DT2_ERROR(DT2_ERR_PARSE, "%s:%d: vertex %d: non-finite coordinate '%.32s'",
                             r->path, r->line, S->nv, tok[c]);
        S->pos[3 * S->nv + c] = x;
    }
    for (c = 3; c < ntok && c < DT2_MAXTOK; c++)     /* extras (w, colors) must be numbers */
        if (!dt2_parse_double(tok[c], &x) || !isfinite(x))
            return DT2_ERROR(DT2_ERR_PARSE, "%s:%d: vertex %d: non-numeric or non-finite value '%.32s'",
                             r->path, r->line, S->nv, tok[c]);
    S->nv++;
    return DT2_OK;
}

/* Append face (a,b,c) (0-based, already range-checked by the caller). */
int dt2_soup_face(dt2_rd *r, dt2_soup *S, const long t[3])
{
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
        return DT2_ERROR(DT2_ERR_MESH, "%s:%d: face %d: repeated vertex index (%ld %ld %ld)",
                         r->path, r->line, S->nf, t[0], t[1], t[2]);
    if (S->nf == S->fcap) {
        int cap = S->fcap ? 2 * S->fcap : 1024, *p;
        if (S->fcap > INT_MAX / 6) return DT2_ERROR(DT2_ERR_NOMEM, "%s:%d: too many faces", r->path, r->line);
        if (!(p = realloc(S->fv, (size_t)3 * cap * sizeof(int))))
            return DT2_ERROR(DT2_ERR_NOMEM, "%s:%d: out of memory", r->path, r->line);
        S->fv = p; S->fcap = cap;
    }
    S->fv[3 * S->nf] = (int)t[0]; S->fv[3 * S->nf + 1] = (int)t[1]; S->fv[3 * S->nf + 2] = (int)t[2];
    S->nf++;
    return DT2_OK;
}
