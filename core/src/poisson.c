/* poisson.c: the anisotropic Poisson problem -div(sigma grad u) = f (Sec. 6.1) and the ellipticity report of
 * Delta^sigma = d0^t diag(H^sigma) d0 (Sec. 5.1). */
#include <math.h>
#include <string.h>
#include "field.h"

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
    if (!(L = dt2_delta_sigma(m, H, 0))) { status = DT2_ERR_NOMEM; goto done; }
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
    if (!(L = dt2_delta_sigma(m, H, 0))) { status = DT2_ERR_NOMEM; goto done; }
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

