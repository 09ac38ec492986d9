/* trace.c: integral curves of the Whitney interpolant of a 1-form, traced across triangles.
 * Unit-speed (streamline) curves: midpoint steps of length <= step inside a face, cut at the
 * face's boundary and continued in the neighbour across that edge; stops on a boundary edge,
 * a vanishing field, a sink (the field turns back at an edge), the step / length limits, or
 * when the curve closes (returns within step/2 of its seed after a length of 4 steps). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

void dt2_trace_opts_default(dt2_trace_opts *o)
{
    if (!o) return;
    o->step = 0.0;
    o->max_length = 0.0;
    o->max_steps = 10000;
    o->direction = 1;
    o->stop_closed = 1;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

static void point_of(const dt2_mesh *m, int f, const double b[3], double p[3])
{
    for (int k = 0; k < 3; k++)
        p[k] = b[0] * m->pos[3 * m->fv[3 * f] + k] + b[1] * m->pos[3 * m->fv[3 * f + 1] + k] +
               b[2] * m->pos[3 * m->fv[3 * f + 2] + k];
}

/* Unit direction (sign dir) at b in f, and its barycentric rate db (per unit length).
 * Returns 0 where the field vanishes. */
static int direction(const dt2_mesh *m, const double *alpha, int f, const double b[3], int dir,
                     double db[3])
{
    double v[3], g[9], n;
    dt2_whitney_eval(m, alpha, f, b, v);
    n = sqrt(dot3(v, v));
    if (!(n > 1e-300) || !isfinite(n)) return 0;
    dt2_face_gradients(m, f, g, NULL);
    for (int c = 0; c < 3; c++) db[c] = dir * dot3(g + 3 * c, v) / n;
    return 1;
}

/* Largest t in [0, tmax] with b + t db >= 0; *exit = the corner whose coordinate hits 0
 * first, or -1 if the step stays inside. */
static double clip(const double b[3], const double db[3], double tmax, int *exit)
{
    double t = tmax;
    *exit = -1;
    for (int c = 0; c < 3; c++)
        if (db[c] < 0 && b[c] + t * db[c] < 0) {
            t = fmax(0.0, -b[c] / db[c]);
            *exit = c;
        }
    return t;
}

/* Move from f across its local edge c (opposite corner c) into the neighbour: new face
 * and barycentrics (the point is on the shared edge).  -1 on a boundary edge. */
static int cross(const dt2_mesh *m, int f, int c, double b[3])
{
    int e = m->fe[3 * f + c], g = m->ef[2 * e] == f ? m->ef[2 * e + 1] : m->ef[2 * e];
    double nb[3] = {0, 0, 0};
    if (g < 0) return -1;
    for (int k = 1; k <= 2; k++) {
        int v = m->fv[3 * f + (c + k) % 3];
        for (int q = 0; q < 3; q++)
            if (m->fv[3 * g + q] == v) nb[q] = b[(c + k) % 3];
    }
    double s = nb[0] + nb[1] + nb[2];
    for (int q = 0; q < 3; q++) b[q] = s > 0 ? nb[q] / s : 1.0 / 3;
    return g;
}

static int trace_check(const dt2_mesh *m, const double *alpha, int f0, const double b0[3],
                       const dt2_trace_opts *o, int maxpts, const double *pts, const int *npts)
{
    if (!m || !alpha || !b0 || !o || !pts || !npts) return DT2_ERROR(DT2_ERR_ARG, "trace: NULL argument");
    if (f0 < 0 || f0 >= m->nf) return DT2_ERROR(DT2_ERR_ARG, "trace: seed face %d out of range [0, %d)", f0, m->nf);
    if (!(b0[0] >= 0 && b0[1] >= 0 && b0[2] >= 0) || fabs(b0[0] + b0[1] + b0[2] - 1) > 1e-9)
        return DT2_ERROR(DT2_ERR_ARG, "trace: seed barycentrics must be >= 0 and sum to 1");
    if (!(o->step > 0) || !(o->max_length > 0) || o->max_steps < 1 || maxpts < 2 ||
        (o->direction != 1 && o->direction != -1))
        return DT2_ERROR(DT2_ERR_ARG, "trace: need step > 0, max_length > 0, max_steps >= 1, maxpts >= 2, direction +-1");
    return DT2_OK;
}

int dt2_trace(const dt2_mesh *m, const double *alpha, int f0, const double b0[3],
              const dt2_trace_opts *o, int maxpts, double *pts, int *pface, int *npts, int *why)
{
    double b[3], db[3], bm[3], dbm[3], len = 0, seed[3], p[3];
    int f = f0, n = 1, it, reason = DT2_TRACE_STEPS, st = trace_check(m, alpha, f0, b0, o, maxpts, pts, npts);
    if (st != DT2_OK) return st;
    memcpy(b, b0, sizeof b);
    point_of(m, f, b, seed);
    memcpy(pts, seed, sizeof seed);
    if (pface) pface[0] = f;
    for (it = 0; it < o->max_steps; it++) {
        int ex, ex2;
        double t, rest = fmin(o->step, o->max_length - len);
        if (rest <= 0) { reason = DT2_TRACE_LENGTH; break; }
        if (!direction(m, alpha, f, b, o->direction, db)) { reason = DT2_TRACE_ZERO; break; }
        /* midpoint rule inside f (the Whitney field is smooth in a face) */
        t = clip(b, db, 0.5 * rest, &ex);
        for (int c = 0; c < 3; c++) bm[c] = b[c] + t * db[c];
        if (direction(m, alpha, f, bm, o->direction, dbm)) memcpy(db, dbm, sizeof db);
        t = clip(b, db, rest, &ex2);
        for (int c = 0; c < 3; c++) b[c] = fmax(0.0, b[c] + t * db[c]);
        len += t;
        if (ex2 >= 0) {                                      /* left f through edge ex2 */
            int g = cross(m, f, ex2, b);
            if (g < 0) { reason = DT2_TRACE_BOUNDARY; point_of(m, f, b, p); goto add; }
            double dg[3];
            if (!direction(m, alpha, g, b, o->direction, dg)) { f = g; reason = DT2_TRACE_ZERO; point_of(m, f, b, p); goto add; }
            int back = 0;                                    /* does g's field point straight back? */
            for (int q = 0; q < 3; q++) if (b[q] == 0.0 && dg[q] < 0) back = 1;
            f = g;
            if (back) { reason = DT2_TRACE_SINK; point_of(m, f, b, p); goto add; }
        }
        point_of(m, f, b, p);
        if (n >= maxpts) { reason = DT2_TRACE_STEPS; break; }
        memcpy(pts + 3 * n, p, sizeof p);
        if (pface) pface[n] = f;
        n++;
        if (o->stop_closed && len > 4 * o->step) {
            double d[3] = {p[0] - seed[0], p[1] - seed[1], p[2] - seed[2]};
            if (sqrt(dot3(d, d)) < 0.5 * o->step) { reason = DT2_TRACE_CLOSED; break; }
        }
        continue;
    add:
        if (n < maxpts) {
            memcpy(pts + 3 * n, p, sizeof p);
            if (pface) pface[n] = f;
            n++;
        }
        break;
    }
    *npts = n;
    if (why) *why = reason;
    return DT2_OK;
}
