/* heat.c: (star0 + eps d0^t H^sigma d0) z = star0 z0, X = -grad z/|grad z|, L phi = div X (Sec. 6.3);
 * dt2_heat_new_from shares the factors of equal matrices between heat objects on one mesh. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2.h"

struct dt2_heat {
    const dt2_mesh *m;   /* the mesh (not owned) */
    dt2_heat_opts o;     /* options */
    double eps;          /* time step */
    double hsig;         /* mean edge length in the metric sigma^{-1} */
    double *s0;          /* star0, size nv */
    double *S2;          /* per-face 2x2 tensor in the face frame, size 4*nf */
    double *F;           /* per-face frame gradients g_c . (ex, ey), size 6*nf */
    dt2_chol *AN;        /* step 1, Neumann: star0 + eps L^sigma, all vertices */
    dt2_chol *AD;        /* step 1, Dirichlet: the interior block (NULL if closed) */
    int *dmap;           /* vertex -> row of AD, -1 on the boundary */
    int nd;              /* rows of AD */
    dt2_chol *P;         /* step 2: L (cotan or L^sigma), one vertex per component pinned */
    int *pmap;           /* vertex -> row of P, -1 if pinned */
    int np;              /* rows of P */
    double *wv;          /* workspace, size 4*nv */
    double *H;           /* H^sigma, size ne: with eps it fixes the step-1 matrix */
    int hin;             /* 1 if H was given (not computed from the field) */
    int fkind;           /* the field: kind, -1 for the identity */
    double *fS;          /* a copy of its data (fn doubles; NULL for the identity) */
    size_t fn;
    double t_AN, t_AD, t_P;  /* seconds each factor took when first computed */
    double t_shared;     /* sum of t_* of the factors shared from earlier objects */
    dt2_heat_stats st;   /* timings */
};

void dt2_heat_opts_default(dt2_heat_opts *o)
{
    if (!o) return;
    o->step2 = DT2_HEAT_PAPER;
    o->bc = DT2_BC_ROBIN;
    o->tscale = 1.0;
}

int dt2_heat_variant_from_name(const char *s)
{
    if (!s) return -1;
    if (!strcmp(s, "paper")) return DT2_HEAT_PAPER;
    if (!strcmp(s, "metric")) return DT2_HEAT_METRIC;
    return -1;
}

int dt2_heat_bc_from_name(const char *s)
{
    if (!s) return -1;
    if (!strcmp(s, "robin")) return DT2_BC_ROBIN;
    if (!strcmp(s, "neumann")) return DT2_BC_NEUMANN;
    if (!strcmp(s, "dirichlet")) return DT2_BC_DIRICHLET;
    return -1;
}

void dt2_heat_free(dt2_heat **h)
{
    if (!h || !*h) return;
    dt2_chol_free(&(*h)->AN); dt2_chol_free(&(*h)->AD); dt2_chol_free(&(*h)->P);
    free((*h)->s0); free((*h)->S2); free((*h)->F); free((*h)->dmap); free((*h)->pmap); free((*h)->wv);
    free((*h)->H); free((*h)->fS);
    free(*h); *h = NULL;
}

/* The earlier objects a factor may come from: prev on the same mesh (others NULL). */
typedef struct {
    const dt2_heat *const *h;
    int n;
} dt2_heat_prev;

/* Which factor of a heat object: step 1 Neumann / Dirichlet, step 2. */
enum { DT2_HF_AN, DT2_HF_AD, DT2_HF_P };

static dt2_chol *dt2_heat_factor(const dt2_heat *h, int which)
{
    return which == DT2_HF_AN ? h->AN : which == DT2_HF_AD ? h->AD : h->P;
}

/* Factor the symmetric submatrix of A on the rows with map >= 0 (in t, the seconds
 * it took), reusing the analysis of factor `which` of an earlier object with the
 * same pattern; a failure means that the operator is not positive definite. */
static int dt2_factor_sub(const dt2_csr *A, const int *map, int n, const char *what, const dt2_heat_prev *pv,
                          int which, dt2_chol **C, double *t)
{
    const dt2_chol **like = NULL;
    dt2_csr *B;
    double t0 = dt2_now();
    int status, k;
    if (pv->n > 0 && !(like = malloc((size_t)pv->n * sizeof *like))) return DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory");
    for (k = 0; k < pv->n; k++) like[k] = pv->h[k] ? dt2_heat_factor(pv->h[k], which) : NULL;
    if (!(B = dt2_csr_submatrix(A, map, n))) { free(like); return DT2_ERR_NOMEM; }
    status = dt2_chol_factor_like(B, like, pv->n, C);
    dt2_csr_free(&B);
    free(like);
    *t = dt2_now() - t0;
    if (status == DT2_ERR_NOMEM) return status;
    if (status < 0)
        return DT2_ERROR(DT2_ERR_NOT_PSD, "heat: %s is not positive definite (n = %d); "
                         "is H^sigma elliptic? (see dt2_aniso_ellipticity)", what, n);
    return DT2_OK;
}

/* Per-face tensors (face frame) and frame gradients of the barycentric functions. */
static void dt2_heat_faces(dt2_heat *h, const dt2_sym_field *s)
{
    const dt2_mesh *m = h->m;
    int f, c;
    for (f = 0; f < m->nf; f++) {
        double g[9], ex[3], ey[3];
        dt2_aniso_face_tensor(m, s, f, -1, h->S2 + 4 * f);
        dt2_face_gradients(m, f, g, NULL);
        dt2_face_frame(m, f, ex, ey);
        for (c = 0; c < 3; c++) {
            h->F[6 * f + 2 * c] = g[3 * c] * ex[0] + g[3 * c + 1] * ex[1] + g[3 * c + 2] * ex[2];
            h->F[6 * f + 2 * c + 1] = g[3 * c] * ey[0] + g[3 * c + 1] * ey[1] + g[3 * c + 2] * ey[2];
        }
    }
}

/* Share factor `which` of an earlier object p (same matrix, checked by the caller). */
static void dt2_heat_take(dt2_heat *h, const dt2_heat *p, int which)
{
    if (which == DT2_HF_AN) { h->AN = dt2_chol_share(p->AN); h->t_AN = p->t_AN; h->t_shared += p->t_AN; }
    else if (which == DT2_HF_AD) { h->AD = dt2_chol_share(p->AD); h->t_AD = p->t_AD; h->t_shared += p->t_AD; }
    else { h->P = dt2_chol_share(p->P); h->t_P = p->t_P; h->t_shared += p->t_P; }
}

/* Keep a copy of the field s in h (compared by later objects: dt2_heat_same_field). */
static int dt2_heat_keep_field(dt2_heat *h, const dt2_sym_field *s)
{
    const dt2_mesh *m = h->m;
    h->fkind = -1; h->fn = 0;
    if (!s || !s->S) return DT2_OK;
    h->fkind = s->kind;
    h->fn = (size_t)(s->kind == DT2_TENSOR_EDGE3 ? 9 * m->ne : s->kind == DT2_TENSOR_FACE2 ? 4 * m->nf : 9 * m->nf);
    if (!(h->fS = malloc(h->fn * sizeof(double)))) return DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory");
    memcpy(h->fS, s->S, h->fn * sizeof(double));
    return DT2_OK;
}

/* An earlier object (same mesh) of a field equal to s entry by entry: its per-face tensors,
 * frame gradients, mean metric edge length and (when both were computed from the field)
 * H^sigma are functions of the mesh and the field only, so they are copied, not recomputed
 * (the tscale sweep and the two variants of one sigma build many objects of one field). */
static const dt2_heat *dt2_heat_same_field(const dt2_heat *h, const dt2_sym_field *s, const dt2_heat_prev *pv)
{
    int k, kind = s && s->S ? s->kind : -1;
    for (k = 0; k < pv->n; k++) {
        const dt2_heat *p = pv->h[k];
        if (!p || p->fkind != kind || p->hsig < 0) continue;
        if (kind < 0 || (p->fn == h->fn && !memcmp(p->fS, s->S, p->fn * sizeof(double)))) return p;
    }
    return NULL;
}

/* Step 1: eps = tscale (mean edge length in sigma^-1)^2 and the factors of
 * star0 + eps Delta^sigma (Neumann and/or Dirichlet); an earlier object with the
 * same H^sigma and eps has the same matrix (star0 is the mesh's). */
static int dt2_heat_step1(dt2_heat *h, const dt2_sym_field *s, const dt2_heat_prev *pv)
{
    const dt2_mesh *m = h->m;
    dt2_csr *L = NULL, *A = NULL, *D = NULL;
    double *lsig = NULL;
    int v, e, k, status = DT2_OK, needN, needD;
    if (h->hsig < 0) {       /* not copied from an object of the same field */
        if (!(lsig = malloc((size_t)m->ne * sizeof(double)))) return DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory");
        if ((status = dt2_aniso_edge_lengths(m, s, lsig)) < 0) goto done;
        h->hsig = 0.0;
        for (e = 0; e < m->ne; e++) h->hsig += lsig[e] / m->ne;
    }
    h->eps = h->o.tscale * h->hsig * h->hsig;
    h->nd = 0;
    for (v = 0; v < m->nv; v++) h->dmap[v] = m->vbnd[v] ? -1 : h->nd++;
    needN = m->nbloops == 0 || h->o.bc != DT2_BC_DIRICHLET;
    needD = m->nbloops > 0 && h->o.bc != DT2_BC_NEUMANN && h->nd > 0;
    for (k = 0; k < pv->n; k++) {
        const dt2_heat *p = pv->h[k];
        if (!p || p->eps != h->eps || memcmp(p->H, h->H, (size_t)m->ne * sizeof(double))) continue;
        if (needN && !h->AN && p->AN) dt2_heat_take(h, p, DT2_HF_AN);
        if (needD && !h->AD && p->AD) dt2_heat_take(h, p, DT2_HF_AD);
    }
    if ((!needN || h->AN) && (!needD || h->AD)) goto done;
    if (!(L = dt2_delta_sigma(m, h->H, 0))) { status = DT2_ERR_NOMEM; goto done; }
    if (!(D = dt2_csr_diag(m->nv, h->s0))) { status = DT2_ERR_NOMEM; goto done; }
    if (!(A = dt2_csr_add(1.0, D, h->eps, L))) { status = DT2_ERR_NOMEM; goto done; }
    if (needN && !h->AN) {
        for (v = 0; v < m->nv; v++) h->pmap[v] = v;           /* identity map */
        if ((status = dt2_factor_sub(A, h->pmap, m->nv, "step 1 (star0 + eps Delta^sigma, Neumann)", pv,
                                     DT2_HF_AN, &h->AN, &h->t_AN)) < 0)
            goto done;
    }
    if (needD && !h->AD)
        status = dt2_factor_sub(A, h->dmap, h->nd, "step 1 (star0 + eps Delta^sigma, Dirichlet)", pv,
                                DT2_HF_AD, &h->AD, &h->t_AD);
done:
    dt2_csr_free(&L); dt2_csr_free(&A); dt2_csr_free(&D);
    free(lsig);
    return status < 0 ? status : DT2_OK;
}

/* Step 2: the factor of L (cotan or Delta^sigma), one vertex per connected
 * component pinned (natural Neumann); the cotan one is the mesh's, Delta^sigma
 * that of H^sigma. */
static int dt2_heat_step2(dt2_heat *h, const dt2_heat_prev *pv)
{
    const dt2_mesh *m = h->m;
    dt2_csr *L2 = NULL;
    int *comp = malloc((size_t)m->nv * sizeof(int)), nc, v, k, status = DT2_OK;
    char *pinned = NULL;
    if (!comp) return DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory");
    if ((nc = dt2_mesh_components(m, comp)) < 0) { status = nc; goto done; }
    pinned = calloc((size_t)(nc > 0 ? nc : 1), 1);
    if (!pinned) { status = DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory"); goto done; }
    h->np = 0;
    for (v = 0; v < m->nv; v++) {
        if (!pinned[comp[v]]) { pinned[comp[v]] = 1; h->pmap[v] = -1; }
        else h->pmap[v] = h->np++;
    }
    if (h->np == 0) goto done;
    for (k = 0; k < pv->n && !h->P; k++) {
        const dt2_heat *p = pv->h[k];
        if (p && p->P && p->o.step2 == h->o.step2 &&
            (h->o.step2 == DT2_HEAT_PAPER || !memcmp(p->H, h->H, (size_t)m->ne * sizeof(double))))
            dt2_heat_take(h, p, DT2_HF_P);
    }
    if (h->P) goto done;
    if (h->o.step2 == DT2_HEAT_PAPER) L2 = dt2_cotan_laplacian(m);
    else L2 = dt2_delta_sigma(m, h->H, 0);
    if (!L2) { status = DT2_ERR_NOMEM; goto done; }
    status = dt2_factor_sub(L2, h->pmap, h->np, h->o.step2 == DT2_HEAT_PAPER ?
                            "step 2 (cotan Laplacian, pinned)" : "step 2 (Delta^sigma, pinned)", pv,
                            DT2_HF_P, &h->P, &h->t_P);
done:
    dt2_csr_free(&L2);
    free(comp); free(pinned);
    return status < 0 ? status : DT2_OK;
}

int dt2_heat_new(const dt2_mesh *m, const dt2_sym_field *s, const double *Hin,
                 const dt2_heat_opts *o, dt2_heat **out)
{
    return dt2_heat_new_from(m, s, Hin, o, NULL, 0, out);
}

int dt2_heat_new_from(const dt2_mesh *m, const dt2_sym_field *s, const double *Hin,
                      const dt2_heat_opts *o, const dt2_heat *const *prev, int nprev, dt2_heat **out)
{
    dt2_heat *h = NULL;
    const dt2_heat **same = NULL, *geo = NULL;
    dt2_heat_prev pv = {NULL, 0};
    double *H, t0 = dt2_now();
    int status = DT2_OK, k;
    /* check inputs */
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "heat_new: NULL output");
    *out = NULL;
    if (!m) return DT2_ERROR(DT2_ERR_ARG, "heat_new: NULL mesh");
    if (nprev < 0 || (nprev > 0 && !prev)) return DT2_ERROR(DT2_ERR_ARG, "heat_new_from: bad list of earlier objects");
    if (o && (o->step2 < DT2_HEAT_PAPER || o->step2 > DT2_HEAT_METRIC || o->bc < DT2_BC_ROBIN ||
              o->bc > DT2_BC_DIRICHLET || !(o->tscale > 0)))
        return DT2_ERROR(DT2_ERR_ARG, "heat_new: bad options (step2 %d, bc %d, tscale %g)",
                         o->step2, o->bc, o->tscale);
    h = calloc(1, sizeof *h);
    if (!h) return DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory");
    h->m = m;
    if (o) h->o = *o; else dt2_heat_opts_default(&h->o);
    h->s0 = malloc((size_t)m->nv * sizeof(double));
    h->S2 = malloc((size_t)4 * m->nf * sizeof(double));
    h->F = malloc((size_t)6 * m->nf * sizeof(double));
    h->dmap = malloc((size_t)m->nv * sizeof(int));
    h->pmap = malloc((size_t)m->nv * sizeof(int));
    h->wv = malloc((size_t)4 * m->nv * sizeof(double));
    H = h->H = malloc((size_t)(m->ne > 0 ? m->ne : 1) * sizeof(double));
    if (nprev > 0) same = malloc((size_t)nprev * sizeof *same);
    if (!h->s0 || !h->S2 || !h->F || !h->dmap || !h->pmap || !h->wv || !H || (nprev > 0 && !same)) {
        status = DT2_ERROR(DT2_ERR_NOMEM, "heat_new: out of memory"); goto done;
    }
    dt2_star0(m, h->s0);
    for (int v = 0; v < m->nv; v++)    /* an unused vertex makes every system singular */
        if (!(h->s0[v] > 0)) {
            status = DT2_ERROR(DT2_ERR_MESH, "heat_new: vertex %d is used by no face (isolated vertex): "
                               "the heat method needs every vertex in a triangle", v);
            goto done;
        }
    for (k = 0; k < nprev; k++) same[k] = prev[k] && prev[k]->m == m ? prev[k] : NULL;
    pv.h = same; pv.n = nprev;
    h->hsig = -1.0;          /* step 1 computes it unless copied */
    h->hin = Hin != NULL;
    if ((status = dt2_heat_keep_field(h, s)) < 0) goto done;
    geo = dt2_heat_same_field(h, s, &pv);
    if (Hin) memcpy(H, Hin, (size_t)m->ne * sizeof(double));
    else if (geo && !geo->hin) memcpy(H, geo->H, (size_t)m->ne * sizeof(double));
    else if ((status = dt2_aniso_weights(m, s, H)) < 0) goto done;
    if (geo) {
        memcpy(h->S2, geo->S2, (size_t)4 * m->nf * sizeof(double));
        memcpy(h->F, geo->F, (size_t)6 * m->nf * sizeof(double));
        h->hsig = geo->hsig;
    } else dt2_heat_faces(h, s);
    if ((status = dt2_heat_step1(h, s, &pv)) < 0 || (status = dt2_heat_step2(h, &pv)) < 0) goto done;
    h->st.eps = h->eps;
    h->st.hsig = h->hsig;
    h->st.t_setup = dt2_now() - t0 + h->t_shared;
done:
    free(same);
    if (status < 0) { dt2_heat_free(&h); return status; }
    *out = h;
    return DT2_OK;
}

/* Solve with the factor C on the rows map >= 0 (n of them); b, x full-size. */
static int dt2_solve_sub(dt2_chol *C, const int *map, int n, int nv, const double *b, double *x,
                         double *wb, double *wx)
{
    int v, status;
    for (v = 0; v < nv; v++) if (map[v] >= 0) wb[map[v]] = b[v];
    if ((status = dt2_chol_solve(C, 1, wb, wx)) < 0) return status;
    for (v = 0; v < nv; v++) x[v] = map[v] >= 0 ? wx[map[v]] : 0.0;
    (void)n;
    return DT2_OK;
}

int dt2_heat_distance(dt2_heat *h, int nsrc, const int *src, double *dist)
{
    const dt2_mesh *m;
    double *b, *z, *wb, *wx, t0 = dt2_now(), dmin;
    int v, f, c, k, status = DT2_OK, bsrc = 0;
    /* check inputs */
    if (!h || !src || !dist || nsrc < 1) return DT2_ERROR(DT2_ERR_ARG, "heat_distance: bad arguments");
    m = h->m;
    for (k = 0; k < nsrc; k++) {
        if (src[k] < 0 || src[k] >= m->nv)
            return DT2_ERROR(DT2_ERR_ARG, "heat_distance: source %d out of range [0,%d)", src[k], m->nv);
        if (m->vbnd[src[k]]) bsrc = 1;
    }
    b = h->wv; z = h->wv + m->nv; wb = h->wv + 2 * m->nv; wx = h->wv + 3 * m->nv;
    /* step 1: heat flow, star0 z0 with z0 = indicator of the sources */
    for (v = 0; v < m->nv; v++) b[v] = 0.0;
    for (k = 0; k < nsrc; k++) b[src[k]] = h->s0[src[k]];
    {
        int useN = h->AN != NULL && (h->o.bc != DT2_BC_DIRICHLET || bsrc || !h->AD);
        int useD = h->AD != NULL && !bsrc;
        if (!useN && !useD) {
            /* Dirichlet only was requested but a source is on the boundary */
            return DT2_ERROR(DT2_ERR_ARG, "heat_distance: Dirichlet step 1 with a source on the boundary "
                             "(use robin or neumann)");
        }
        for (v = 0; v < m->nv; v++) dist[v] = 0.0;
        if (useN) {
            if ((status = dt2_chol_solve(h->AN, 1, b, z)) < 0) return status;
            for (v = 0; v < m->nv; v++) dist[v] += z[v];
        }
        if (useD) {
            if ((status = dt2_solve_sub(h->AD, h->dmap, h->nd, m->nv, b, z, wb, wx)) < 0) return status;
            for (v = 0; v < m->nv; v++) dist[v] += z[v];
        }
        if (useN && useD) for (v = 0; v < m->nv; v++) dist[v] *= 0.5;   /* Robin: the average */
        memcpy(z, dist, (size_t)m->nv * sizeof(double));
    }
    h->st.nzneg = 0;
    for (v = 0; v < m->nv; v++) h->st.nzneg += !(z[v] > 0);
    /* step 2a: X = -grad z / |grad z| per face (Euclidean or sigma norm), b = div X */
    for (v = 0; v < m->nv; v++) b[v] = 0.0;
    for (f = 0; f < m->nf; f++) {
        const int *t = m->fv + 3 * f;
        const double *F = h->F + 6 * f, *S = h->S2 + 4 * f;
        double zmax = fmax(fabs(z[t[0]]), fmax(fabs(z[t[1]]), fabs(z[t[2]]))), gz[2] = {0, 0}, X[2], nrm;
        if (!(zmax > 0)) continue;
        for (c = 0; c < 3; c++) { gz[0] += z[t[c]] / zmax * F[2 * c]; gz[1] += z[t[c]] / zmax * F[2 * c + 1]; }
        if (h->o.step2 == DT2_HEAT_PAPER) nrm = sqrt(gz[0] * gz[0] + gz[1] * gz[1]);
        else nrm = sqrt(gz[0] * (S[0] * gz[0] + S[1] * gz[1]) + gz[1] * (S[2] * gz[0] + S[3] * gz[1]));
        if (!(nrm > 0) || !isfinite(nrm)) continue;
        X[0] = -gz[0] / nrm; X[1] = -gz[1] / nrm;
        if (h->o.step2 == DT2_HEAT_METRIC) {          /* weak divergence int grad phi_i . sigma X */
            double SX0 = S[0] * X[0] + S[1] * X[1], SX1 = S[2] * X[0] + S[3] * X[1];
            X[0] = SX0; X[1] = SX1;
        }
        for (c = 0; c < 3; c++) b[t[c]] += m->area[f] * (F[2 * c] * X[0] + F[2 * c + 1] * X[1]);
    }
    /* step 2b: L phi = b with natural (Neumann) conditions, pinned vertices phi = 0 */
    if (h->P) { if ((status = dt2_solve_sub(h->P, h->pmap, h->np, m->nv, b, dist, wb, wx)) < 0) return status; }
    else for (v = 0; v < m->nv; v++) dist[v] = 0.0;
    /* shift: the smallest value over the sources is 0 */
    dmin = INFINITY;
    for (k = 0; k < nsrc; k++) dmin = fmin(dmin, dist[src[k]]);
    for (v = 0; v < m->nv; v++) dist[v] -= dmin;
    h->st.t_solve += dt2_now() - t0;
    h->st.nsolve++;
    return DT2_OK;
}

const dt2_heat_stats *dt2_heat_get_stats(const dt2_heat *h) { return h ? &h->st : NULL; }
