/* patch.c: unfold a face tree isometrically from edge lengths: butterfly of an edge, face + flaps, grown by vertex rings or by edge-adjacent faces. */
#include <math.h>
#include <string.h>
#include "whitney.h"

/* Corner coordinates (out, size 6) of face g placed with its local edge cg
 * running from P (corner cg+1) to Q (corner cg+2), the third corner to the
 * left of P -> Q (g is counter-clockwise).  Only intrinsic lengths are used. */
DT2_INLINE void dt2_place(const dt2_mesh *m, int g, int cg, const double P[2], const double Q[2],
                      double out[6])
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};   /* (c + 1) % 3, (c + 2) % 3 */
    int p = nx[cg], q = pv[cg];
    double ux = Q[0] - P[0], uy = Q[1] - P[1], L = sqrt(ux * ux + uy * uy);
    double l = m->len[m->fe[3 * g + cg]];
    double lpr = m->len[m->fe[3 * g + q]], lqr = m->len[m->fe[3 * g + p]];
    double d = (l * l + lpr * lpr - lqr * lqr) / (2.0 * l), h = 2.0 * m->area[g] / l;
    if (L > 0) { ux /= L; uy /= L; } else { ux = 1.0; uy = 0.0; }
    out[2 * p] = P[0]; out[2 * p + 1] = P[1];
    out[2 * q] = Q[0]; out[2 * q + 1] = Q[1];
    out[2 * cg] = P[0] + d * ux - h * uy;
    out[2 * cg + 1] = P[1] + d * uy + h * ux;
}

DT2_INLINE int dt2_patch_has_face(const dt2_patch *p, int g)
{
    int k;
    for (k = 0; k < p->nf; k++) if (p->f[k] == g) return k;
    return -1;
}

/* dt2_patch_add into an empty patch, straight through: corners and edges are all new, appended in
 * order.  Returns -1 (nothing counted) if g repeats a vertex: the general path handles that. */
static int dt2_patch_add_first(const dt2_mesh *m, dt2_patch *p, int g, const double xy6[6])
{
    int c, nv = 0;
    p->f[0] = g;
    memcpy(p->fxy, xy6, 6 * sizeof(double));
    for (c = 0; c < 3; c++) {
        int v = m->fv[3 * g + c], k;
        for (k = 0; k < nv && p->v[k] != v; k++) ;
        if (k < nv) return -1;
        p->v[nv++] = v;
    }
    memcpy(p->xy, xy6, 6 * sizeof(double));
    for (c = 0; c < 3; c++) {
        int a = (c + 1) % 3, b = (c + 2) % 3, sw = -(m->fsgn[3 * g + c] < 0);
        int a2 = a ^ ((a ^ b) & sw), b2 = b ^ ((a ^ b) & sw);
        double *s = p->seg + 4 * c;
        s[0] = xy6[2 * a2]; s[1] = xy6[2 * a2 + 1]; s[2] = xy6[2 * b2]; s[3] = xy6[2 * b2 + 1];
        p->e[c] = m->fe[3 * g + c];
        p->fle[c] = c;
    }
    p->nv = p->ne = 3;
    p->nf = 1;
    return 0;
}

/* Edge c of face g (unfolded at xy6) in the patch: its index, appended as a segment run v0 -> v1
 * when new (search 0: known to be new), or -1 when the patch is full. */
static inline int dt2_patch_put_edge(const dt2_mesh *m, dt2_patch *p, int g, int c, const double xy6[6], int search)
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};   /* (c + 1) % 3, (c + 2) % 3 */
    int E = m->fe[3 * g + c], a = nx[c], b = pv[c], k = p->ne;
    if (search) for (k = 0; k < p->ne && p->e[k] != E; k++) ;
    if (k == p->ne) {
        double *s = p->seg + 4 * k;
        if (p->ne >= DT2_PATCH_MAXE) return -1;
        /* run v0 -> v1: swap a and b where fsgn < 0, without a branch (the sign is a coin flip) */
        int sw = -(m->fsgn[3 * g + c] < 0), a2 = a ^ ((a ^ b) & sw), b2 = b ^ ((a ^ b) & sw);
        s[0] = xy6[2 * a2]; s[1] = xy6[2 * a2 + 1]; s[2] = xy6[2 * b2]; s[3] = xy6[2 * b2 + 1];
        p->e[k] = E;
        p->ne++;
    }
    return k;
}

/* Append face g with corners xy6 (the first face of a patch; dt2_patch_add_across the others);
 * returns 0, or -1 if a capacity is exceeded.  An edge is looked up only if both its ends were in
 * the patch already (a patch's edges join its vertices). */
DT2_INLINE int dt2_patch_add(const dt2_mesh *m, dt2_patch *p, int g, const double xy6[6])
{
    int c, k, nf = p->nf, isnew[3] = {0, 0, 0};
    if (nf >= DT2_PATCH_MAXF) return -1;
    if (nf == 0 && p->nv == 0 && p->ne == 0 && dt2_patch_add_first(m, p, g, xy6) == 0) return 0;
    p->f[nf] = g;
    memcpy(p->fxy + 6 * nf, xy6, 6 * sizeof(double));
    for (c = 0; c < 3; c++) {                       /* vertices: first placement wins */
        int v = m->fv[3 * g + c];
        for (k = 0; k < p->nv && p->v[k] != v; k++) ;
        if (k == p->nv) {
            if (p->nv >= DT2_PATCH_MAXV) return -1;
            isnew[c] = 1;
            p->v[k] = v; p->xy[2 * k] = xy6[2 * c]; p->xy[2 * k + 1] = xy6[2 * c + 1];
            p->nv++;
        }
    }
    for (c = 0; c < 3; c++) {                       /* edges: first face wins */
        if ((k = dt2_patch_put_edge(m, p, g, c, xy6, !(isnew[(c + 1) % 3] || isnew[(c + 2) % 3]))) < 0)
            return -1;
        p->fle[3 * nf + c] = k;
    }
    p->nf++;
    return 0;
}

/* Append face g unfolded across its local edge cg, already the patch's edge kE with both its ends
 * (returns as dt2_patch_add; the same appends in the same order): only corner cg is looked up, and
 * g's two other edges both end at it, so they are new with it and looked up otherwise. */
DT2_INLINE int dt2_patch_add_across(const dt2_mesh *m, dt2_patch *p, int g, const double xy6[6], int cg, int kE)
{
    int c, k, nf = p->nf, v = m->fv[3 * g + cg], isnew;
    if (nf >= DT2_PATCH_MAXF) return -1;
    __builtin_prefetch(m->cot + 3 * (size_t)g);   /* read by the Dirac profiles after the fit: its miss now */
    p->f[nf] = g;
    memcpy(p->fxy + 6 * nf, xy6, 6 * sizeof(double));
    for (k = 0; k < p->nv && p->v[k] != v; k++) ;
    isnew = k == p->nv;
    if (isnew) {
        if (p->nv >= DT2_PATCH_MAXV) return -1;
        p->v[k] = v; p->xy[2 * k] = xy6[2 * cg]; p->xy[2 * k + 1] = xy6[2 * cg + 1];
        p->nv++;
    }
    for (c = 0; c < 3; c++) {
        if (c == cg) { p->fle[3 * nf + c] = kE; continue; }
        if ((k = dt2_patch_put_edge(m, p, g, c, xy6, !isnew)) < 0) return -1;
        p->fle[3 * nf + c] = k;
    }
    p->nf++;
    return 0;
}

/* Place the neighbour of patch face k across its local edge c (if it exists
 * and is not yet in the patch, and, when cand != NULL, is a candidate). */
DT2_INLINE int dt2_patch_across(const dt2_mesh *m, dt2_patch *p, int k, int c, const int *cand, int ncand)
{
    static const int nx[3] = {1, 2, 0}, pv[3] = {2, 0, 1};   /* (c + 1) % 3, (c + 2) % 3 */
    int f = p->f[k], E = m->fe[3 * f + c], side, g, cg, a, i, ia, ib;
    double P[2], Q[2], xy6[6];
    side = m->ef[2 * E] == f ? 1 : 0;
    g = m->ef[2 * E + side];
    if (g < 0 || dt2_patch_has_face(p, g) >= 0) return 0;
    if (cand) {
        for (i = 0; i < ncand && cand[i] != g; i++) ;
        if (i == ncand) return 0;
    }
    cg = m->ec[2 * E + side];
    a = m->fv[3 * g + nx[cg]];                      /* P: where g's corner cg+1 is in f, Q: the other end of E */
    i = nx[c];                                      /* E's ends: f's corners c+1 and c+2 */
    ia = m->fv[3 * f + i] == a ? i : pv[c];
    ib = ia == i ? pv[c] : i;
    P[0] = p->fxy[6 * k + 2 * ia]; P[1] = p->fxy[6 * k + 2 * ia + 1];
    Q[0] = p->fxy[6 * k + 2 * ib]; Q[1] = p->fxy[6 * k + 2 * ib + 1];
    dt2_place(m, g, cg, P, Q, xy6);
    return dt2_patch_add_across(m, p, g, xy6, cg, p->fle[3 * k + c]);
}

/* Faces around vertex v, starting from face f0 (walk both ways); appended to
 * cand (no duplicates) up to cap.  Returns the new count. */
static int dt2_fan(const dt2_mesh *m, int v, int f0, int *cand, int n, int cap)
{
    int dir;
    for (dir = 0; dir < 2; dir++) {
        int f = f0, from = -1, it;
        for (it = 0; it < 256; it++) {
            int cv, c, E = -1, i, side, g;
            for (i = 0; i < n && cand[i] != f; i++) ;
            if (i == n) { if (n >= cap) return n; cand[n++] = f; }
            for (cv = 0; cv < 3 && m->fv[3 * f + cv] != v; cv++) ;
            if (cv == 3) break;
            for (c = 1; c <= 2; c++) {             /* the two edges of f at v */
                int e = m->fe[3 * f + (cv + c) % 3];
                if (e == from) continue;
                if (from < 0 && c != dir + 1) continue;
                E = e; break;
            }
            if (E < 0) break;
            side = m->ef[2 * E] == f ? 1 : 0;
            g = m->ef[2 * E + side];
            if (g < 0 || g == f0) break;
            from = E; f = g;
        }
    }
    return n;
}

/* Grow p from ring 1 to `rings`.  Returns DT2_OK or DT2_WARN_ILL_PATCH. */
static int dt2_patch_grow(const dt2_mesh *m, dt2_patch *p, int rings)
{
    int cand[4 * DT2_PATCH_MAXF];
    while (p->rings < rings) {
        int nc = 0, k, c, nf0 = p->nf, ne0 = p->ne, nv0 = p->nv, fail = 0;
        for (k = 0; k < nf0; k++)
            for (c = 0; c < 3; c++) nc = dt2_fan(m, m->fv[3 * p->f[k] + c], p->f[k], cand, nc,
                                                 4 * DT2_PATCH_MAXF);
        for (k = 0; k < p->nf && !fail; k++)        /* breadth first over the growing list */
            for (c = 0; c < 3 && !fail; c++) fail = dt2_patch_across(m, p, k, c, cand, nc) < 0;
        if (fail) { p->nf = nf0; p->ne = ne0; p->nv = nv0; return DT2_WARN_ILL_PATCH; }
        if (p->nf == nf0) return DT2_OK;           /* nothing left to add: whole component */
        p->rings++;
    }
    return DT2_OK;
}

/* Grow p by `steps` - 1 layers of edge-adjacent faces: each step adds the faces
 * across the edges of the faces present when it starts (DT2_GROW_EDGES).
 * Returns DT2_OK or DT2_WARN_ILL_PATCH (capacity: the last complete step is kept). */
static int dt2_patch_grow_edges(const dt2_mesh *m, dt2_patch *p, int steps)
{
    while (p->rings < steps) {
        int nf0 = p->nf, ne0 = p->ne, nv0 = p->nv, fail = 0, k, c;
        for (k = 0; k < nf0 && !fail; k++)
            for (c = 0; c < 3 && !fail; c++) fail = dt2_patch_across(m, p, k, c, NULL, 0) < 0;
        if (fail) { p->nf = nf0; p->ne = ne0; p->nv = nv0; return DT2_WARN_ILL_PATCH; }
        if (p->nf == nf0) return DT2_OK;           /* nothing left to add: whole component */
        p->rings++;
    }
    return DT2_OK;
}

static int dt2_patch_grow_by(const dt2_mesh *m, dt2_patch *p, int steps, int growth)
{
    if (steps <= 1) return DT2_OK;
    return growth == DT2_GROW_EDGES ? dt2_patch_grow_edges(m, p, steps) : dt2_patch_grow(m, p, steps);
}

int dt2_patch_edge(const dt2_mesh *m, int e, int rings, dt2_patch *p)
{
    return dt2_patch_edge_grow(m, e, rings, DT2_GROW_RINGS, p);
}

int dt2_patch_face(const dt2_mesh *m, int f, int rings, dt2_patch *p)
{
    return dt2_patch_face_grow(m, f, rings, DT2_GROW_RINGS, p);
}

int dt2_patch_edge_grow(const dt2_mesh *m, int e, int rings, int growth, dt2_patch *p)
{
    double P[2], Q[2], xy6[6], l;
    int s, k, nc;
    if (!m || !p || e < 0 || e >= m->ne || rings < 1 || !dt2_grow_name(growth))
        return DT2_ERROR(DT2_ERR_ARG, "patch_edge: bad argument (e = %d, rings = %d, growth = %d)", e, rings,
                         growth);
    p->nv = p->ne = p->nf = 0;
    p->rings = 1;
    l = m->len[e];
    p->h = l;
    for (s = 0; s < 2; s++) {                      /* the face(s) of e */
        int g = m->ef[2 * e + s];
        if (g < 0) continue;
        if (p->nf == 0) {
            /* k side: v0 -> v1 is counter-clockwise; l side: v1 -> v0 is */
            P[0] = s == 0 ? -0.5 * l : 0.5 * l; P[1] = 0.0;
            Q[0] = -P[0]; Q[1] = 0.0;
            dt2_place(m, g, m->ec[2 * e + s], P, Q, xy6);
            dt2_patch_add(m, p, g, xy6);
        } else {
            int c0;
            for (c0 = 0; c0 < 3 && m->fe[3 * p->f[0] + c0] != e; c0++) ;
            dt2_patch_across(m, p, 0, c0, NULL, 0);
        }
    }
    nc = p->nf;
    for (k = 0; k < nc; k++) {                     /* flaps */
        int c;
        for (c = 0; c < 3; c++)
            if (m->fe[3 * p->f[k] + c] != e) dt2_patch_across(m, p, k, c, NULL, 0);
    }
    p->nring1 = p->nf;
    return dt2_patch_grow_by(m, p, rings, growth);
}

int dt2_patch_face_grow(const dt2_mesh *m, int f, int rings, int growth, dt2_patch *p)
{
    double P[2] = {0.0, 0.0}, Q[2], xy6[6], cx, cy;
    int c, status = DT2_OK;
    if (!m || !p || f < 0 || f >= m->nf || rings < 1 || !dt2_grow_name(growth))
        return DT2_ERROR(DT2_ERR_ARG, "patch_face: bad argument (f = %d, rings = %d, growth = %d)", f, rings,
                         growth);
    p->nv = p->ne = p->nf = 0;
    p->rings = 1;
    p->h = (m->len[m->fe[3 * f]] + m->len[m->fe[3 * f + 1]] + m->len[m->fe[3 * f + 2]]) / 3.0;
    Q[0] = m->len[m->fe[3 * f + 2]]; Q[1] = 0.0;    /* local edge 2: corner 0 -> corner 1 */
    dt2_place(m, f, 2, P, Q, xy6);
    cx = (xy6[0] + xy6[2] + xy6[4]) / 3.0; cy = (xy6[1] + xy6[3] + xy6[5]) / 3.0;
    for (c = 0; c < 3; c++) { xy6[2 * c] -= cx; xy6[2 * c + 1] -= cy; }
    dt2_patch_add(m, p, f, xy6);
    for (c = 0; c < 3; c++) dt2_patch_across(m, p, 0, c, NULL, 0);
    p->nring1 = p->nf;
    if (rings > 1) status = dt2_patch_grow_by(m, p, rings, growth);
    return status;
}

int dt2_grow_from_name(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "ring")) return DT2_GROW_RINGS;
    if (!strcmp(name, "edge")) return DT2_GROW_EDGES;
    return -1;
}

const char *dt2_grow_name(int growth)
{
    return growth == DT2_GROW_RINGS ? "ring" : growth == DT2_GROW_EDGES ? "edge" : NULL;
}
