/* aniso.c: H^sigma_e = -sum_(f>e) a_f g_i^t S g_j for a piecewise-constant sigma; -div(sigma grad u) = f. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

/* Relative tolerance below which a tangential eigenvalue counts as negative. */
#define DT2_PSD_RTOL 1e-12

void dt2_face_frame(const dt2_mesh *m, int f, double ex[3], double ey[3])
{
    const double *p0, *p1;
    double g[9], n[3], s;
    int k;
    if (!m || !ex || !ey || f < 0 || f >= m->nf) return;
    p0 = m->pos + 3 * m->fv[3 * f];
    p1 = m->pos + 3 * m->fv[3 * f + 1];
    for (k = 0; k < 3; k++) ex[k] = p1[k] - p0[k];
    s = sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
    for (k = 0; k < 3; k++) ex[k] = s > 0 ? ex[k] / s : 0.0;
    dt2_face_gradients(m, f, g, n);
    ey[0] = n[1] * ex[2] - n[2] * ex[1];           /* ey = n x ex */
    ey[1] = n[2] * ex[0] - n[0] * ex[2];
    ey[2] = n[0] * ex[1] - n[1] * ex[0];
}

/* u^t S v for a row-major 3x3 S. */
static double dt2_qf3(const double *S, const double *u, const double *v)
{
    int a, b;
    double s = 0.0;
    for (a = 0; a < 3; a++)
        for (b = 0; b < 3; b++) s += u[a] * S[3 * a + b] * v[b];
    return s;
}

/* The ambient 3x3 tensor (row-major) that the field gives on face f, seen
 * from edge e (only EDGE3 depends on e; e < 0 means "average of f's edges"). */
static void dt2_field_S3(const dt2_mesh *m, const dt2_sym_field *s, int f, int e, double S[9])
{
    int k, c;
    if (!s || !s->S) {                                  /* identity */
        memset(S, 0, 9 * sizeof(double));
        S[0] = S[4] = S[8] = 1.0;
        return;
    }
    if (s->kind == DT2_TENSOR_FACE3) {
        memcpy(S, s->S + 9 * (size_t)f, 9 * sizeof(double));
    } else if (s->kind == DT2_TENSOR_FACE2) {
        const double *t = s->S + 4 * (size_t)f;
        double ex[3], ey[3], b = 0.5 * (t[1] + t[2]);
        int a, q;
        dt2_face_frame(m, f, ex, ey);
        for (a = 0; a < 3; a++)
            for (q = 0; q < 3; q++)
                S[3 * a + q] = t[0] * ex[a] * ex[q] + b * (ex[a] * ey[q] + ey[a] * ex[q]) + t[3] * ey[a] * ey[q];
    } else if (e >= 0) {                                /* EDGE3 */
        memcpy(S, s->S + 9 * (size_t)e, 9 * sizeof(double));
    } else {                                            /* EDGE3, face average */
        memset(S, 0, 9 * sizeof(double));
        for (c = 0; c < 3; c++)
            for (k = 0; k < 9; k++) S[k] += s->S[9 * (size_t)m->fe[3 * f + c] + k] / 3.0;
    }
    for (k = 0; k < 3; k++) {                           /* symmetrize */
        int q;
        for (q = k + 1; q < 3; q++) {
            double a = 0.5 * (S[3 * k + q] + S[3 * q + k]);
            S[3 * k + q] = S[3 * q + k] = a;
        }
    }
}

void dt2_aniso_face_tensor(const dt2_mesh *m, const dt2_sym_field *s, int f, int e, double S2[4])
{
    double S[9], ex[3], ey[3];
    if (!m || !S2 || f < 0 || f >= m->nf) return;
    dt2_field_S3(m, s, f, e, S);
    dt2_face_frame(m, f, ex, ey);
    S2[0] = dt2_qf3(S, ex, ex);
    S2[1] = S2[2] = dt2_qf3(S, ex, ey);
    S2[3] = dt2_qf3(S, ey, ey);
}

/* Eigenvalues l0 <= l1 of a symmetric 2x2 [a b; b d]. */
static void dt2_eig2(const double S2[4], double *l0, double *l1)
{
    double mean = 0.5 * (S2[0] + S2[3]), dif = 0.5 * (S2[0] - S2[3]);
    double r = sqrt(dif * dif + S2[1] * S2[1]);
    *l0 = mean - r; *l1 = mean + r;
}

static int dt2_field_check(const dt2_mesh *m, const dt2_sym_field *s, const char *who)
{
    if (!m) return DT2_ERROR(DT2_ERR_ARG, "%s: NULL mesh", who);
    if (s && s->S && s->kind != DT2_TENSOR_FACE3 && s->kind != DT2_TENSOR_FACE2 && s->kind != DT2_TENSOR_EDGE3)
        return DT2_ERROR(DT2_ERR_ARG, "%s: unknown tensor kind %d", who, s->kind);
    return DT2_OK;
}

int dt2_aniso_weights(const dt2_mesh *m, const dt2_sym_field *s, double *H)
{
    int e, k, status;
    if ((status = dt2_field_check(m, s, "aniso_weights")) < 0) return status;
    if (!H) return DT2_ERROR(DT2_ERR_ARG, "aniso_weights: NULL output");
    for (e = 0; e < m->ne; e++) {
        H[e] = 0.0;
        for (k = 0; k < 2; k++) {
            int f = m->ef[2 * e + k], c, ci, cj;
            double g[9], S[9];
            if (f < 0) continue;
            c = m->ec[2 * e + k];                   /* corner opposite e; e joins c+1, c+2 */
            ci = (c + 1) % 3; cj = (c + 2) % 3;
            dt2_face_gradients(m, f, g, NULL);
            dt2_field_S3(m, s, f, e, S);
            H[e] -= m->area[f] * dt2_qf3(S, g + 3 * ci, g + 3 * cj);
        }
        if (!isfinite(H[e])) return DT2_ERROR(DT2_ERR_NUMERIC, "aniso_weights: edge %d: non-finite weight", e);
    }
    return DT2_OK;
}

int dt2_aniso_weights_cofhess_pl(const dt2_mesh *m, const double *w, double *H)
{
    int e;
    if (!m || !w || !H) return DT2_ERROR(DT2_ERR_ARG, "aniso_weights_kbar_pl: NULL argument");
    for (e = 0; e < m->ne; e++) {
        /* jump of grad w . n across e, n pointing from the k side to the l side */
        int fk = m->ef[2 * e], fl = m->ef[2 * e + 1], k;
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double gw[2][3] = {{0, 0, 0}, {0, 0, 0}}, nn[2][3] = {{0, 0, 0}, {0, 0, 0}}, t[3], jump = 0.0;
        H[e] = 0.0;
        if (fk < 0 || fl < 0) continue;                 /* boundary edge: T = 0 (Neumann, Sec. 5) */
        for (k = 0; k < 3; k++) t[k] = (p1[k] - p0[k]) / m->len[e];
        for (k = 0; k < 2; k++) {
            int f = k ? fl : fk, c, a;
            double g[9], n[3];
            dt2_face_gradients(m, f, g, n);
            for (c = 0; c < 3; c++)
                for (a = 0; a < 3; a++) gw[k][a] += w[m->fv[3 * f + c]] * g[3 * c + a];
            /* in-plane normal of e in face f, pointing out of the k face / into the l face */
            nn[k][0] = t[1] * n[2] - t[2] * n[1];
            nn[k][1] = t[2] * n[0] - t[0] * n[2];
            nn[k][2] = t[0] * n[1] - t[1] * n[0];
        }
        /* k side: k lies to the left of v0->v1, so t x n points away from k. */
        for (k = 0; k < 3; k++) jump += gw[1][k] * nn[1][k] - gw[0][k] * nn[0][k];
        H[e] = jump / m->len[e];
    }
    return DT2_OK;
}

dt2_csr *dt2_aniso_laplacian(const dt2_mesh *m, const double *H)
{
    dt2_triplet *T;
    dt2_csr *L;
    int e;
    if (!m || !H) { DT2_ERROR(DT2_ERR_ARG, "aniso_laplacian: NULL argument"); return NULL; }
    T = dt2_triplet_new(m->nv, m->nv, 4 * m->ne + m->nv);
    if (!T) return NULL;
    for (e = 0; e < m->nv; e++) dt2_triplet_add(T, e, e, 0.0);   /* keep the diagonal */
    for (e = 0; e < m->ne; e++) {                                 /* d0^t diag(H) d0 */
        int a = m->ev[2 * e], b = m->ev[2 * e + 1];
        dt2_triplet_add(T, a, a, H[e]); dt2_triplet_add(T, b, b, H[e]);
        dt2_triplet_add(T, a, b, -H[e]); dt2_triplet_add(T, b, a, -H[e]);
    }
    L = dt2_csr_from_triplet(T);
    dt2_triplet_free(&T);
    return L;
}

int dt2_aniso_psd_check(const dt2_mesh *m, const dt2_sym_field *s, int *bad, double *lmin_rel)
{
    int f, e, k, nbad = 0, status, nent;
    double worst = INFINITY;
    if ((status = dt2_field_check(m, s, "aniso_psd_check")) < 0) return status;
    if (bad) *bad = -1;
    if (lmin_rel) *lmin_rel = 1.0;
    if (!s || !s->S) return DT2_OK;
    nent = s->kind == DT2_TENSOR_EDGE3 ? m->ne : m->nf;
    for (k = 0; k < nent; k++) {
        double S2[4], l0, l1, rel;
        if (s->kind == DT2_TENSOR_EDGE3) {              /* in each incident face's plane */
            int j;
            e = k; rel = INFINITY;
            for (j = 0; j < 2; j++) {
                if ((f = m->ef[2 * e + j]) < 0) continue;
                dt2_aniso_face_tensor(m, s, f, e, S2);
                dt2_eig2(S2, &l0, &l1);
                if (!isfinite(l0 + l1)) { rel = -INFINITY; break; }
                rel = fmin(rel, fmax(fabs(l0), fabs(l1)) > 0 ? l0 / fmax(fabs(l0), fabs(l1)) : 0.0);
            }
        } else {
            dt2_aniso_face_tensor(m, s, k, -1, S2);
            dt2_eig2(S2, &l0, &l1);
            if (!isfinite(l0 + l1)) rel = -INFINITY;
            else rel = fmax(fabs(l0), fabs(l1)) > 0 ? l0 / fmax(fabs(l0), fabs(l1)) : 0.0;
        }
        if (rel < worst) { worst = rel; if (bad && rel < -DT2_PSD_RTOL) *bad = k; }
        if (rel < -DT2_PSD_RTOL) nbad++;
    }
    if (lmin_rel) *lmin_rel = worst;
    return nbad;
}

int dt2_aniso_ellipticity(const dt2_mesh *m, const double *H, const dt2_sym_field *s,
                          dt2_ellip_report *r)
{
    dt2_csr *L = NULL, *Li = NULL;
    dt2_chol *C = NULL;
    int *map = NULL, *comp = NULL, *seen = NULL;
    double *rowsum = NULL, *rowabs = NULL;
    int v, e, ni = 0, status = DT2_OK, nc;
    /* check inputs */
    if (!m || !H || !r) return DT2_ERROR(DT2_ERR_ARG, "aniso_ellipticity: NULL argument");
    memset(r, 0, sizeof *r);
    r->ne = m->ne;
    r->hmin = INFINITY; r->hmax = -INFINITY;
    rowsum = calloc((size_t)m->nv, sizeof(double));
    rowabs = calloc((size_t)m->nv, sizeof(double));
    map = malloc((size_t)m->nv * sizeof(int));
    comp = malloc((size_t)m->nv * sizeof(int));
    if (!rowsum || !rowabs || !map || !comp) {
        status = DT2_ERROR(DT2_ERR_NOMEM, "aniso_ellipticity: out of memory"); goto done;
    }
    /* H^sigma non-negativity and diagonal dominance of Delta^sigma = d0^t H d0 */
    for (e = 0; e < m->ne; e++) {
        int a = m->ev[2 * e], b = m->ev[2 * e + 1];
        if (H[e] < 0) r->nneg++;
        r->hmin = fmin(r->hmin, H[e]); r->hmax = fmax(r->hmax, H[e]);
        rowsum[a] += H[e]; rowsum[b] += H[e];
        rowabs[a] += fabs(H[e]); rowabs[b] += fabs(H[e]);
    }
    r->nv = m->nv;
    r->dd_margin = INFINITY;
    for (v = 0; v < m->nv; v++) {
        double margin = rowabs[v] > 0 ? (fabs(rowsum[v]) - rowabs[v]) / rowabs[v] : 0.0; /* (|L_ii| - sum|L_ij|)/sum|L_ij| */
        if (rowsum[v] < 0) r->ndiag_neg++;
        if (margin < -1e-12) r->ndd_fail++;
        r->dd_margin = fmin(r->dd_margin, margin);
    }
    r->sufficient = (r->nneg == 0);
    /* the tensor itself */
    r->tensor_given = (s && s->S);
    if (r->tensor_given) {
        int nb = dt2_aniso_psd_check(m, s, &r->tensor_worst, &r->tensor_lmin_rel);
        if (nb < 0) { status = nb; goto done; }
        r->tensor_nbad = nb;
    }
    /* definiteness: Cholesky of the Dirichlet block (meshes with boundary) or of
     * Delta^sigma with one vertex per connected component pinned (closed). */
    nc = dt2_mesh_components(m, comp);
    if (nc < 0) { status = nc; goto done; }
    seen = calloc((size_t)nc, sizeof(int));
    if (!seen) { status = DT2_ERROR(DT2_ERR_NOMEM, "aniso_ellipticity: out of memory"); goto done; }
    for (v = 0; v < m->nv; v++) if (m->vbnd[v]) seen[comp[v]] = 1;   /* 1: has a boundary */
    for (v = 0; v < m->nv; v++) {
        if (m->vbnd[v]) { map[v] = -1; continue; }                   /* Dirichlet vertex */
        if (!seen[comp[v]]) { seen[comp[v]] = 2; map[v] = -1; continue; } /* pinned */
        map[v] = ni++;
    }
    r->nint = ni;
    if (ni == 0) { r->chol_pd = 1; goto done; }
    if (!(L = dt2_aniso_laplacian(m, H))) { status = DT2_ERR_NOMEM; goto done; }
    if (!(Li = dt2_csr_submatrix(L, map, ni))) { status = DT2_ERR_NOMEM; goto done; }
    {                                       /* a failure here is a finding, not an error: */
        dt2_common probe = DT2_COMMON_INIT; /* keep it out of the caller's context */
        dt2_common *prev = dt2_common_attach(&probe);
        r->chol_pd = dt2_chol_factor(Li, &C) == DT2_OK;
        dt2_common_attach(prev);
    }
done:
    dt2_chol_free(&C); dt2_csr_free(&L); dt2_csr_free(&Li);
    free(map); free(comp); free(seen); free(rowsum); free(rowabs);
    return status;
}

int dt2_aniso_poisson(const dt2_mesh *m, const double *H, const double *f, const double *g, double *u)
{
    dt2_csr *L = NULL, *Li = NULL;
    dt2_chol *C = NULL;
    int *map = NULL, v, k, ni = 0, nneg = 0, status = DT2_OK;
    double *s0 = NULL, *b = NULL, *x = NULL, hmin = INFINITY;
    /* check inputs */
    if (!m || !H || !f || !g || !u) return DT2_ERROR(DT2_ERR_ARG, "aniso_poisson: NULL argument");
    for (k = 0; k < m->ne; k++) { if (H[k] < 0) nneg++; hmin = fmin(hmin, H[k]); }
    map = malloc((size_t)m->nv * sizeof(int));
    s0 = malloc((size_t)m->nv * sizeof(double));
    b = malloc((size_t)m->nv * sizeof(double));
    x = malloc((size_t)m->nv * sizeof(double));
    if (!map || !s0 || !b || !x) { status = DT2_ERROR(DT2_ERR_NOMEM, "aniso_poisson: out of memory"); goto done; }
    for (v = 0; v < m->nv; v++) map[v] = m->vbnd[v] ? -1 : ni++;
    if (m->nbloops == 0)
        { status = DT2_ERROR(DT2_ERR_MESH, "aniso_poisson: the mesh has no boundary (Dirichlet problem needs one)"); goto done; }
    for (v = 0; v < m->nv; v++) u[v] = m->vbnd[v] ? g[v] : 0.0;
    if (ni == 0) goto done;
    if (!(L = dt2_aniso_laplacian(m, H))) { status = DT2_ERR_NOMEM; goto done; }
    if (!(Li = dt2_csr_submatrix(L, map, ni))) { status = DT2_ERR_NOMEM; goto done; }
    /* b = star0 f - L_IB g on interior vertices (lumped load) */
    dt2_star0(m, s0);
    for (v = 0; v < m->nv; v++) {
        if (map[v] < 0) continue;
        b[map[v]] = s0[v] * f[v];
        for (k = L->p[v]; k < L->p[v + 1]; k++)
            if (map[L->j[k]] < 0) b[map[v]] -= L->x[k] * g[L->j[k]];
    }
    status = dt2_chol_factor(Li, &C);
    if (status < 0) {
        status = DT2_ERROR(DT2_ERR_NOT_PSD, "aniso_poisson: Delta^sigma on the %d interior vertices is not "
                           "positive definite (H^sigma: %d negative weights, min %.3e); refusing to solve",
                           ni, nneg, hmin);
        goto done;
    }
    if ((status = dt2_chol_solve(C, 1, b, x)) < 0) goto done;
    for (v = 0; v < m->nv; v++) if (map[v] >= 0) u[v] = x[map[v]];
done:
    dt2_chol_free(&C); dt2_csr_free(&L); dt2_csr_free(&Li);
    free(map); free(s0); free(b); free(x);
    return status;
}

int dt2_aniso_poisson_field(const dt2_mesh *m, const dt2_sym_field *s, const double *f,
                            const double *g, double *u)
{
    double *H = NULL, lrel = 0.0;
    int status, bad = -1, nb;
    /* check inputs */
    if ((status = dt2_field_check(m, s, "aniso_poisson_field")) < 0) return status;
    if (!f || !g || !u) return DT2_ERROR(DT2_ERR_ARG, "aniso_poisson_field: NULL argument");
    nb = dt2_aniso_psd_check(m, s, &bad, &lrel);
    if (nb < 0) return nb;
    if (nb > 0)
        return DT2_ERROR(DT2_ERR_NOT_PSD, "aniso_poisson_field: tensor is not positive semidefinite on %d %s "
                         "(worst: %s %d, lambda_min/|lambda|_max = %.3e); refusing to solve",
                         nb, s->kind == DT2_TENSOR_EDGE3 ? "edges" : "faces",
                         s->kind == DT2_TENSOR_EDGE3 ? "edge" : "face", bad, lrel);
    H = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!H) return DT2_ERROR(DT2_ERR_NOMEM, "aniso_poisson_field: out of memory");
    status = dt2_aniso_weights(m, s, H);
    if (status >= 0) status = dt2_aniso_poisson(m, H, f, g, u);
    free(H);
    return status;
}

int dt2_aniso_edge_lengths(const dt2_mesh *m, const dt2_sym_field *s, double *lsig)
{
    int e, j, status;
    if ((status = dt2_field_check(m, s, "aniso_edge_lengths")) < 0) return status;
    if (!lsig) return DT2_ERROR(DT2_ERR_ARG, "aniso_edge_lengths: NULL output");
    for (e = 0; e < m->ne; e++) {
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double acc = 0.0;
        int n = 0;
        for (j = 0; j < 2; j++) {
            int f = m->ef[2 * e + j], k;
            double S2[4], ex[3], ey[3], t[2] = {0, 0}, det;
            if (f < 0) continue;
            dt2_aniso_face_tensor(m, s, f, e, S2);
            dt2_face_frame(m, f, ex, ey);
            for (k = 0; k < 3; k++) { t[0] += (p1[k] - p0[k]) * ex[k]; t[1] += (p1[k] - p0[k]) * ey[k]; }
            det = S2[0] * S2[3] - S2[1] * S2[1];
            if (!(det > 0) || !(S2[0] > 0))
                return DT2_ERROR(DT2_ERR_NOT_PSD, "aniso_edge_lengths: edge %d: tensor is not positive "
                                 "definite on face %d (det %.3e)", e, f, det);
            /* t^t S^{-1} t */
            acc += (S2[3] * t[0] * t[0] - 2 * S2[1] * t[0] * t[1] + S2[0] * t[1] * t[1]) / det;
            n++;
        }
        lsig[e] = n ? sqrt(acc / n) : m->len[e];
    }
    return DT2_OK;
}

/* Unit normal of face f (counter-clockwise). */
static void dt2_face_normal(const dt2_mesh *m, int f, double n[3])
{
    double g[9];
    dt2_face_gradients(m, f, g, n);
}

int dt2_aniso_shape_operator(const dt2_mesh *m, double *Lam)
{
    double *beta = NULL;
    int e, k, a, b, status = DT2_OK;
    /* check inputs */
    if (!m || !Lam) return DT2_ERROR(DT2_ERR_ARG, "aniso_shape_operator: NULL argument");
    beta = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!beta) return DT2_ERROR(DT2_ERR_NOMEM, "aniso_shape_operator: out of memory");
    /* signed dihedral angle per edge: > 0 on a convex fold (outward normals) */
    for (e = 0; e < m->ne; e++) {
        const double *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double nk[3], nl[3], t[3], c[3];
        beta[e] = 0.0;
        if (m->ef[2 * e] < 0 || m->ef[2 * e + 1] < 0) continue;
        dt2_face_normal(m, m->ef[2 * e], nk);
        dt2_face_normal(m, m->ef[2 * e + 1], nl);
        for (k = 0; k < 3; k++) t[k] = (p1[k] - p0[k]) / m->len[e];
        c[0] = nk[1] * nl[2] - nk[2] * nl[1];
        c[1] = nk[2] * nl[0] - nk[0] * nl[2];
        c[2] = nk[0] * nl[1] - nk[1] * nl[0];
        beta[e] = atan2(c[0] * t[0] + c[1] * t[1] + c[2] * t[2], nk[0] * nl[0] + nk[1] * nl[1] + nk[2] * nl[2]);
    }
    /* Lambda_e = (1/|B|) sum_(e' in B) w_e' beta_e' l_e' p p^t, p = n_e' x t_e' (the
     * bending direction), B = the faces of e, w = 1 for e and 1/2 for the others. */
    for (e = 0; e < m->ne; e++) {
        double area = 0.0, *L = Lam + 9 * (size_t)e;
        memset(L, 0, 9 * sizeof(double));
        for (k = 0; k < 2; k++) {
            int f = m->ef[2 * e + k], c;
            if (f < 0) continue;
            area += m->area[f];
            for (c = 0; c < 3; c++) {
                int q = m->fe[3 * f + c], j;
                const double *p0 = m->pos + 3 * m->ev[2 * q], *p1 = m->pos + 3 * m->ev[2 * q + 1];
                double wq = 0.5, t[3], n[3] = {0, 0, 0}, p[3], s;
                /* e itself is visited once per face (1/2 + 1/2); others once (1/2) */
                for (j = 0; j < 2; j++) {
                    int g = m->ef[2 * q + j];
                    double ng[3];
                    if (g < 0) continue;
                    dt2_face_normal(m, g, ng);
                    n[0] += ng[0]; n[1] += ng[1]; n[2] += ng[2];
                }
                s = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                for (j = 0; j < 3; j++) { n[j] /= (s > 0 ? s : 1.0); t[j] = (p1[j] - p0[j]) / m->len[q]; }
                p[0] = n[1] * t[2] - n[2] * t[1];
                p[1] = n[2] * t[0] - n[0] * t[2];
                p[2] = n[0] * t[1] - n[1] * t[0];
                for (a = 0; a < 3; a++)
                    for (b = 0; b < 3; b++) L[3 * a + b] += wq * beta[q] * m->len[q] * p[a] * p[b];
            }
        }
        if (area > 0) for (a = 0; a < 9; a++) L[a] /= area;
    }
    free(beta);
    return status;
}

int dt2_aniso_curvature_metric(const dt2_mesh *m, double K, double *S)
{
    double *Lam = NULL;
    int e, status;
    /* check inputs */
    if (!m || !S || !(K >= 0)) return DT2_ERROR(DT2_ERR_ARG, "aniso_curvature_metric: bad arguments");
    Lam = malloc((size_t)9 * (m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (!Lam) return DT2_ERROR(DT2_ERR_NOMEM, "aniso_curvature_metric: out of memory");
    if ((status = dt2_aniso_shape_operator(m, Lam)) < 0) goto done;
    for (e = 0; e < m->ne; e++) {
        const double *L = Lam + 9 * (size_t)e, *p0 = m->pos + 3 * m->ev[2 * e], *p1 = m->pos + 3 * m->ev[2 * e + 1];
        double n[3] = {0, 0, 0}, t[2][3], L2[4], A[4], det, Si[4], s;
        int j, a, b, q;
        for (j = 0; j < 2; j++) {
            int f = m->ef[2 * e + j];
            double nf[3];
            if (f < 0) continue;
            dt2_face_normal(m, f, nf);
            for (a = 0; a < 3; a++) n[a] += nf[a];
        }
        s = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (a = 0; a < 3; a++) { n[a] /= s; t[0][a] = (p1[a] - p0[a]) / m->len[e]; }
        t[1][0] = n[1] * t[0][2] - n[2] * t[0][1];
        t[1][1] = n[2] * t[0][0] - n[0] * t[0][2];
        t[1][2] = n[0] * t[0][1] - n[1] * t[0][0];
        /* Lambda in the tangent basis (t0, t1), then A = I + K Lambda^2, S = A^{-1} */
        for (a = 0; a < 2; a++)
            for (b = 0; b < 2; b++) L2[2 * a + b] = dt2_qf3(L, t[a], t[b]);
        L2[1] = L2[2] = 0.5 * (L2[1] + L2[2]);
        A[0] = 1 + K * (L2[0] * L2[0] + L2[1] * L2[2]);
        A[1] = K * (L2[0] * L2[1] + L2[1] * L2[3]);
        A[2] = A[1];
        A[3] = 1 + K * (L2[2] * L2[1] + L2[3] * L2[3]);
        det = A[0] * A[3] - A[1] * A[2];
        Si[0] = A[3] / det; Si[1] = Si[2] = -A[1] / det; Si[3] = A[0] / det;
        for (a = 0; a < 3; a++)
            for (q = 0; q < 3; q++) {
                double v = 0.0;
                int c, d;
                for (c = 0; c < 2; c++)
                    for (d = 0; d < 2; d++) v += Si[2 * c + d] * t[c][a] * t[d][q];
                S[9 * (size_t)e + 3 * a + q] = v;
            }
    }
done:
    free(Lam);
    return status;
}
