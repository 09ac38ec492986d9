/* mesh.c: connectivity (V, E low->high, F with edge signs) and geometry from lengths. */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

/* A face is degenerate unless area > DT2_AREA_RTOL * h^2, h its longest edge.
 * Below that, an area computed from rounded lengths has no reliable digits
 * for flat (near-180 degree) triangles: its relative error is ~ 1e-17 h^4/A^2. */
#define DT2_AREA_RTOL 1e-8
/* |cot| never exceeds this (only reached by faces that are rejected anyway). */
#define DT2_COT_MAX 1e12

void dt2_mesh_free(dt2_mesh **m)
{
    dt2_mesh *M;
    if (!m || !*m) return;
    M = *m;
    free(M->pos); free(M->fv); free(M->fe); free(M->fsgn);
    free(M->ev); free(M->ef); free(M->ec); free(M->ebnd); free(M->vbnd);
    free(M->len); free(M->area); free(M->cot); free(M->angle);
    free(M); *m = NULL;
}

/* Kahan's stable Heron: sort a >= b >= c; the product is clamped at 0. */
static double dt2_heron(double a, double b, double c)
{
    double t, p;
    if (a < b) { t = a; a = b; b = t; }
    if (b < c) { t = b; b = c; c = t; }
    if (a < b) { t = a; a = b; b = t; }
    p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
    return 0.25 * sqrt(fmax(0.0, p));
}

/* Area, angles and cotangents of every face from m->len.  Returns the first
 * degenerate face (or -1); guarded values are written for every face. */
static int dt2_mesh_geometry(dt2_mesh *m)
{
    int f, c, bad = -1;
    for (f = 0; f < m->nf; f++) {
        double l[3], l2[3], A, lmax;
        for (c = 0; c < 3; c++) { l[c] = m->len[m->fe[3 * f + c]]; l2[c] = l[c] * l[c]; }
        A = dt2_heron(l[0], l[1], l[2]);
        lmax = fmax(l[0], fmax(l[1], l[2]));
        m->area[f] = A;
        if (!(A > DT2_AREA_RTOL * lmax * lmax) && bad < 0) bad = f;
        for (c = 0; c < 3; c++) {
            /* law of cosines: cos = num / (2 l1 l2), sin = 2A / (l1 l2) */
            double num = l2[(c + 1) % 3] + l2[(c + 2) % 3] - l2[c];
            double ct = A > 0 ? num / (4.0 * A) : (num >= 0 ? DT2_COT_MAX : -DT2_COT_MAX);
            m->cot[3 * f + c] = fmax(-DT2_COT_MAX, fmin(DT2_COT_MAX, ct));
            m->angle[3 * f + c] = atan2(4.0 * A, num);
        }
    }
    return bad;
}

int dt2_mesh_set_lengths(dt2_mesh *m, const double *len)
{
    int e, bad;
    if (!m || !len) return DT2_ERROR(DT2_ERR_ARG, "mesh_set_lengths: NULL argument");
    for (e = 0; e < m->ne; e++)
        if (!(len[e] > 0) || !isfinite(len[e]))
            return DT2_ERROR(DT2_ERR_ARG, "mesh_set_lengths: edge %d: length %g is not positive and finite", e, len[e]);
    memcpy(m->len, len, (size_t)m->ne * sizeof(double));
    bad = dt2_mesh_geometry(m);
    if (bad >= 0)
        return DT2_ERROR(DT2_ERR_MESH, "mesh_set_lengths: face %d: lengths violate the triangle "
                         "inequality or give near-zero area (%.3g)", bad, m->area[bad]);
    return DT2_OK;
}

static int dt2_cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* Edges: half-edges bucketed by their low vertex, each bucket sorted by the
 * high vertex, so edges come out in (v0,v1) order in O(F) (+ d log d per
 * high-degree vertex). */
static int dt2_mesh_edges(dt2_mesh *m, const char *name)
{
    int nh = 3 * m->nf, v, h, k, q, status = DT2_OK;
    int *start = calloc((size_t)m->nv + 1, sizeof(int));
    int64_t *key = malloc((size_t)nh * sizeof(int64_t));
    m->ev = malloc((size_t)2 * nh * sizeof(int));
    m->ef = malloc((size_t)2 * nh * sizeof(int));
    m->ec = malloc((size_t)2 * nh * sizeof(int));
    if (!start || !key || !m->ev || !m->ef || !m->ec) { status = DT2_ERROR(DT2_ERR_NOMEM, "%s: out of memory", name); goto done; }
    for (h = 0; h < nh; h++) {
        int a = m->fv[3 * (h / 3) + (h % 3 + 1) % 3], b = m->fv[3 * (h / 3) + (h % 3 + 2) % 3];
        start[(a < b ? a : b) + 1]++;
    }
    for (v = 0; v < m->nv; v++) start[v + 1] += start[v];
    for (h = 0; h < nh; h++) {
        int a = m->fv[3 * (h / 3) + (h % 3 + 1) % 3], b = m->fv[3 * (h / 3) + (h % 3 + 2) % 3];
        int lo = a < b ? a : b, hi = a < b ? b : a;
        key[start[lo]++] = ((int64_t)hi << 32) | (int64_t)h;
    }
    for (v = m->nv; v > 0; v--) start[v] = start[v - 1];
    start[0] = 0;
    m->ne = 0;
    for (v = 0; v < m->nv; v++) {
        int s = start[v], t = start[v + 1];
        if (t - s > 16) qsort(key + s, (size_t)(t - s), sizeof(int64_t), dt2_cmp_i64);
        else for (k = s + 1; k < t; k++) {            /* insertion sort: degree is small */
            int64_t x = key[k];
            for (q = k; q > s && key[q - 1] > x; q--) key[q] = key[q - 1];
            key[q] = x;
        }
        for (k = s; k < t; ) {
            int hi = (int)(key[k] >> 32), g = k, e = m->ne++;
            while (g < t && (int)(key[g] >> 32) == hi) g++;
            m->ev[2 * e] = v; m->ev[2 * e + 1] = hi;
            m->ef[2 * e] = m->ef[2 * e + 1] = -1;
            m->ec[2 * e] = m->ec[2 * e + 1] = -1;
            if (g - k > 2) {
                status = DT2_ERROR(DT2_ERR_MESH, "%s: non-manifold edge (%d,%d): shared by %d faces "
                                   "(faces %d, %d, %d)", name, v, hi, g - k, (int)(key[k] & 0xffffffff) / 3,
                                   (int)(key[k + 1] & 0xffffffff) / 3, (int)(key[k + 2] & 0xffffffff) / 3);
                goto done;
            }
            for (; k < g; k++) {
                int hh = (int)(key[k] & 0xffffffff), f = hh / 3, c = hh % 3;
                int side = m->fv[3 * f + (c + 1) % 3] == v ? 0 : 1;   /* 0: v0->v1 is ccw in f */
                if (m->ef[2 * e + side] >= 0) {
                    status = DT2_ERROR(DT2_ERR_MESH, "%s: inconsistent orientation: faces %d and %d "
                                       "both traverse edge (%d,%d) as %d->%d", name, m->ef[2 * e + side], f,
                                       v, hi, side ? hi : v, side ? v : hi);
                    goto done;
                }
                m->ef[2 * e + side] = f; m->ec[2 * e + side] = c;
                m->fe[hh] = e; m->fsgn[hh] = (signed char)(side ? -1 : 1);
            }
        }
    }
    if (status == DT2_OK && m->ne > 0) {       /* give back the 3F upper bound */
        int *t;
        if ((t = realloc(m->ev, (size_t)2 * m->ne * sizeof(int)))) m->ev = t;
        if ((t = realloc(m->ef, (size_t)2 * m->ne * sizeof(int)))) m->ef = t;
        if ((t = realloc(m->ec, (size_t)2 * m->ne * sizeof(int)))) m->ec = t;
    }
done:
    free(start); free(key);
    return status;
}

/* Bow-ties: the faces around every used vertex must form one fan.  Also sets
 * vbnd, ebnd and nbloops; reports unused vertices as a warning. */
static int dt2_mesh_vertices(dt2_mesh *m, const char *name)
{
    int *deg = calloc((size_t)m->nv, sizeof(int));
    int *first = malloc((size_t)m->nv * sizeof(int));
    int *bout = malloc((size_t)m->nv * sizeof(int));
    int v, h, e, status = DT2_OK, nunused = 0, funused = -1;
    m->ebnd = calloc((size_t)m->ne > 0 ? (size_t)m->ne : 1, 1);
    m->vbnd = calloc((size_t)m->nv, 1);
    if (!deg || !first || !bout || !m->ebnd || !m->vbnd) { status = DT2_ERROR(DT2_ERR_NOMEM, "%s: out of memory", name); goto done; }
    for (h = 3 * m->nf - 1; h >= 0; h--) { deg[m->fv[h]]++; first[m->fv[h]] = h; }
    for (v = 0; v < m->nv; v++) {
        int f0, c0, f, c, g, n = 1, closed = 0;
        bout[v] = -1;
        if (!deg[v]) { if (!nunused++) funused = v; continue; }
        f0 = first[v] / 3; c0 = first[v] % 3;
        for (f = f0, c = c0; n <= deg[v]; n++) {          /* forward: across edge c -> c+1 */
            g = dt2_nav_other_face(m, m->fe[3 * f + (c + 2) % 3], f);
            if (g < 0) break;
            if (g == f0) { closed = 1; break; }
            f = g; c = dt2_nav_corner(m, g, v);
        }
        if (!closed)
            for (f = f0, c = c0; n <= deg[v]; ) {         /* backward: across edge c+2 -> c */
                g = dt2_nav_other_face(m, m->fe[3 * f + (c + 1) % 3], f);
                if (g < 0) break;
                f = g; c = dt2_nav_corner(m, g, v); n++;
            }
        if (n != deg[v]) {
            status = DT2_ERROR(DT2_ERR_MESH, "%s: non-manifold vertex %d (bow-tie): its %d faces "
                               "form more than one fan", name, v, deg[v]);
            goto done;
        }
    }
    for (e = 0; e < m->ne; e++) {
        int side, f, c;
        if (m->ef[2 * e] >= 0 && m->ef[2 * e + 1] >= 0) continue;
        m->ebnd[e] = 1;
        m->vbnd[m->ev[2 * e]] = m->vbnd[m->ev[2 * e + 1]] = 1;
        side = m->ef[2 * e] >= 0 ? 0 : 1;
        f = m->ef[2 * e + side]; c = m->ec[2 * e + side];
        bout[m->fv[3 * f + (c + 1) % 3]] = m->fv[3 * f + (c + 2) % 3]; /* ccw boundary step */
    }
    m->nbloops = 0;                    /* one outgoing boundary step per vertex: cycles */
    for (v = 0; v < m->nv; v++) {
        int w = v, n = 0;
        if (bout[v] < 0) continue;
        m->nbloops++;
        while (bout[w] >= 0 && n++ <= m->nv) { int x = bout[w]; bout[w] = -1; w = x; }
    }
    if (nunused)
        status = DT2_ERROR(DT2_WARN_UNUSED_VERTEX, "%s: %d unused vertex%s (used by no face; first: vertex %d)",
                           name, nunused, nunused > 1 ? "es" : "", funused);
done:
    free(deg); free(first); free(bout);
    return status;
}

/* Input checks of dt2_mesh_build: counts, finite coordinates, index range,
 * repeated indices. */
static int dt2_mesh_check_soup(const char *name, int nv, const double *pos, int nf, const int *fv)
{
    int v, f, c;
    if (nv < 1 || nf < 1 || !pos || !fv)
        return DT2_ERROR(DT2_ERR_MESH, "%s: empty mesh (%d vertices, %d faces)", name, nv, nf);
    if (nf > INT_MAX / 6) return DT2_ERROR(DT2_ERR_MESH, "%s: too many faces (%d)", name, nf);
    for (v = 0; v < nv; v++)
        for (c = 0; c < 3; c++)
            if (!isfinite(pos[3 * v + c]))
                return DT2_ERROR(DT2_ERR_MESH, "%s: vertex %d: non-finite coordinate", name, v);
    for (f = 0; f < nf; f++) {
        const int *t = fv + 3 * f;
        for (c = 0; c < 3; c++)
            if (t[c] < 0 || t[c] >= nv)
                return DT2_ERROR(DT2_ERR_MESH, "%s: face %d: vertex index %d out of range [0,%d)", name, f, t[c], nv);
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0])
            return DT2_ERROR(DT2_ERR_MESH, "%s: face %d: repeated vertex index (%d %d %d)", name, f, t[0], t[1], t[2]);
    }
    return DT2_OK;
}

/* Geometry from edge lengths (len, area, cot, angle), with the degeneracy and
 * (planar) orientation checks. */
static int dt2_mesh_lengths(dt2_mesh *m, const char *name)
{
    int f, e, bad, status = DT2_OK;
    m->len = malloc((size_t)m->ne * sizeof(double));
    m->area = malloc((size_t)m->nf * sizeof(double));
    m->cot = malloc((size_t)3 * m->nf * sizeof(double));
    m->angle = malloc((size_t)3 * m->nf * sizeof(double));
    if (!m->len || !m->area || !m->cot || !m->angle) { status = DT2_ERROR(DT2_ERR_NOMEM, "%s: out of memory", name); return status; }
    for (e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        m->len[e] = sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
        if (!isfinite(m->len[e]) || m->len[e] > 1e150) {   /* squares of lengths must stay finite */
            status = DT2_ERROR(DT2_ERR_MESH, "%s: edge (%d,%d): coordinates too large (length %g overflows)",
                               name, m->ev[2 * e], m->ev[2 * e + 1], m->len[e]);
            return status;
        }
    }
    bad = dt2_mesh_geometry(m);
    if (bad >= 0) {
        const int *t = m->fv + 3 * bad;
        double lmax = fmax(m->len[m->fe[3 * bad]], fmax(m->len[m->fe[3 * bad + 1]], m->len[m->fe[3 * bad + 2]]));
        if (m->area[bad] == 0.0)
            status = DT2_ERROR(DT2_ERR_MESH, "%s: face %d (%d %d %d): zero area (degenerate triangle)",
                               name, bad, t[0], t[1], t[2]);
        else
            status = DT2_ERROR(DT2_ERR_MESH, "%s: face %d (%d %d %d): near-zero area %.3g <= %g h^2 "
                               "(h = longest edge = %.3g)", name, bad, t[0], t[1], t[2], m->area[bad],
                               DT2_AREA_RTOL, lmax);
        return status;
    }
    if (m->planar)                    /* the header promises counter-clockwise faces */
        for (f = 0; f < m->nf; f++) {
            const double *a = m->pos + 3 * m->fv[3 * f], *b = m->pos + 3 * m->fv[3 * f + 1], *d = m->pos + 3 * m->fv[3 * f + 2];
            if ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]) < 0) {
                status = DT2_ERROR(DT2_ERR_MESH, "%s: face %d (%d %d %d): clockwise in the plane "
                                   "(inverted or folded; planar faces must be counter-clockwise)",
                                   name, f, m->fv[3 * f], m->fv[3 * f + 1], m->fv[3 * f + 2]);
                return status;
            }
        }
    return status;
}

int dt2_mesh_build(const char *name, int nv, const double *pos, int nf,
                   const int *fv, dt2_mesh **out)
{
    dt2_mesh *m = NULL;
    int v, status = DT2_OK, wstatus = DT2_OK;
    /* check inputs */
    if (!name) name = "mesh";
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "%s: NULL output", name);
    *out = NULL;
    if ((status = dt2_mesh_check_soup(name, nv, pos, nf, fv)) < 0) return status;
    m = calloc(1, sizeof *m);
    if (!m) return DT2_ERROR(DT2_ERR_NOMEM, "%s: out of memory", name);
    m->nv = nv; m->nf = nf;
    m->pos = malloc((size_t)3 * nv * sizeof(double));
    m->fv = malloc((size_t)3 * nf * sizeof(int));
    m->fe = malloc((size_t)3 * nf * sizeof(int));
    m->fsgn = malloc((size_t)3 * nf);
    if (!m->pos || !m->fv || !m->fe || !m->fsgn) { status = DT2_ERROR(DT2_ERR_NOMEM, "%s: out of memory", name); goto done; }
    memcpy(m->pos, pos, (size_t)3 * nv * sizeof(double));
    memcpy(m->fv, fv, (size_t)3 * nf * sizeof(int));
    m->planar = 1;
    for (v = 0; v < nv; v++) if (pos[3 * v + 2] != 0.0) { m->planar = 0; break; }
    /* topology */
    if ((status = dt2_mesh_edges(m, name)) < 0) goto done;
    status = dt2_mesh_vertices(m, name);
    if (status < 0) goto done;
    wstatus = status; status = DT2_OK;
    status = dt2_mesh_lengths(m, name);
done:
    if (status < 0) { dt2_mesh_free(&m); return status; }
    *out = m;
    return wstatus;
}

void dt2_mesh_get_stats(const dt2_mesh *m, dt2_mesh_stats *s)
{
    int e, f, c, nobt = 0;
    if (!s) return;
    memset(s, 0, sizeof *s);
    if (!m) return;
    s->nv = m->nv; s->ne = m->ne; s->nf = m->nf;
    s->euler = m->nv - m->ne + m->nf;
    s->nbloops = m->nbloops;
    s->hmin = DBL_MAX; s->hmax = 0.0;
    for (e = 0; e < m->ne; e++) {
        s->hmean += m->len[e];
        s->hmin = fmin(s->hmin, m->len[e]); s->hmax = fmax(s->hmax, m->len[e]);
    }
    s->hmean = m->ne ? s->hmean / m->ne : 0.0;
    if (!m->ne) s->hmin = 0.0;
    s->amin_deg = m->nf ? 180.0 : 0.0;
    for (f = 0; f < m->nf; f++) {
        int obt = 0;
        for (c = 0; c < 3; c++) {
            double a = m->angle[3 * f + c] * (180.0 / 3.14159265358979323846);
            s->amin_deg = fmin(s->amin_deg, a); s->amax_deg = fmax(s->amax_deg, a);
            obt |= m->cot[3 * f + c] < -1e-10;     /* > 90 deg + 1e-10 rad: right angles stay right */
        }
        nobt += obt;
    }
    s->obtuse = m->nf ? (double)nobt / m->nf : 0.0;
}

int dt2_mesh_components(const dt2_mesh *m, int *comp)
{
    int v, nc = 0, e, top;
    int *first = NULL, *next = NULL, *stack = NULL;
    if (!m || !comp) return DT2_ERROR(DT2_ERR_ARG, "mesh_components: NULL argument");
    /* vertex -> incident edge ends as linked lists; flood fill */
    first = malloc((size_t)m->nv * sizeof(int));
    next = malloc((size_t)(2 * m->ne + 1) * sizeof(int));
    stack = malloc((size_t)m->nv * sizeof(int));
    if (!first || !next || !stack) { nc = DT2_ERROR(DT2_ERR_NOMEM, "mesh_components: out of memory"); goto done; }
    for (v = 0; v < m->nv; v++) { first[v] = -1; comp[v] = -1; }
    for (e = 0; e < 2 * m->ne; e++) { next[e] = first[m->ev[e]]; first[m->ev[e]] = e; }
    for (v = 0; v < m->nv; v++) {
        if (comp[v] >= 0) continue;
        comp[v] = nc; top = 0; stack[top++] = v;
        while (top > 0) {
            int a = stack[--top], q;
            for (q = first[a]; q >= 0; q = next[q]) {
                int b = m->ev[q ^ 1];
                if (comp[b] < 0) { comp[b] = nc; stack[top++] = b; }
            }
        }
        nc++;
    }
done:
    free(first); free(next); free(stack);
    return nc;
}

void dt2_icosahedron(double pos[36], int fv[60])
{
    static const int F[60] = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                              11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                              3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    const double t = (1.0 + sqrt(5.0)) / 2.0, n = sqrt(1.0 + t * t);   /* every vertex has |p| = n */
    const double P[36] = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                          0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
    int k;
    if (!pos || !fv) return;
    for (k = 0; k < 36; k++) pos[k] = P[k] / n;
    for (k = 0; k < 60; k++) fv[k] = F[k];
}
