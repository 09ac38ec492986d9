/* covariant.c: M^Id omega = (M^K(alpha) - 1/2 M^(d1 alpha)) beta (Eq. 21), variants full/mean/oracle; Lie bracket (Sec. 6.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "tensor_internal.h"

#ifdef _OPENMP
#define DT2_OMP_FOR(clauses) _Pragma(clauses)
#else
#define DT2_OMP_FOR(clauses)
#endif

struct dt2_cov {
    const dt2_mesh *m;   /* not owned */
    dt2_csr *M;          /* M^Id, |E| x |E| */
    dt2_chol *L;         /* its factorization, computed once */
    int *fpos;           /* 9*nf: index in M->x of entry (fe[3f+c], fe[3f+d]) */
    int *dpos;           /* ne: index of the diagonal entry */
    dt2_timings tm;      /* accumulated */
};

double dt2_ti_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int dt2_variant_from_name(const char *name)
{
    if (!name) return -1;
    if (!strcmp(name, "full")) return DT2_VARIANT_FULL;
    if (!strcmp(name, "mean")) return DT2_VARIANT_MEAN;
    if (!strcmp(name, "oracle")) return DT2_VARIANT_ORACLE;
    return -1;
}

const char *dt2_variant_name(int variant)
{
    switch (variant) {
    case DT2_VARIANT_FULL: return "full";
    case DT2_VARIANT_MEAN: return "mean";
    case DT2_VARIANT_ORACLE: return "oracle";
    default: return "unknown";
    }
}

void dt2_cov_free(dt2_cov **c)
{
    if (!c || !*c) return;
    dt2_csr_free(&(*c)->M);
    dt2_chol_free(&(*c)->L);
    free((*c)->fpos); free((*c)->dpos);
    free(*c); *c = NULL;
}

static int dt2_csr_find(const dt2_csr *A, int i, int j)
{
    int k;
    for (k = A->p[i]; k < A->p[i + 1]; k++) if (A->j[k] == j) return k;
    return -1;
}

int dt2_cov_new(const dt2_mesh *m, dt2_cov **out)
{
    dt2_cov *c = NULL;
    int status = DT2_OK, f, k, e;
    double t0;
    if (!out) return DT2_ERROR(DT2_ERR_ARG, "cov_new: NULL output");
    *out = NULL;
    if (!m || m->ne < 1) return DT2_ERROR(DT2_ERR_ARG, "cov_new: empty or NULL mesh");
    c = calloc(1, sizeof *c);
    if (!c) return DT2_ERROR(DT2_ERR_NOMEM, "cov_new: out of memory");
    c->m = m;
    c->M = dt2_mass1(m);
    c->fpos = malloc((size_t)9 * (m->nf > 0 ? m->nf : 1) * sizeof(int));
    c->dpos = malloc((size_t)m->ne * sizeof(int));
    if (!c->M || !c->fpos || !c->dpos) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_new: out of memory"); goto done; }
    for (f = 0; f < m->nf; f++)
        for (k = 0; k < 9; k++) {
            int q = dt2_csr_find(c->M, m->fe[3 * f + k / 3], m->fe[3 * f + k % 3]);
            if (q < 0) { status = DT2_ERROR(DT2_ERR_NUMERIC, "cov_new: M^Id lacks entry of face %d", f); goto done; }
            c->fpos[9 * f + k] = q;
        }
    for (e = 0; e < m->ne; e++) {
        c->dpos[e] = dt2_csr_find(c->M, e, e);
        if (c->dpos[e] < 0) { status = DT2_ERROR(DT2_ERR_NUMERIC, "cov_new: M^Id lacks diagonal %d", e); goto done; }
    }
    t0 = dt2_ti_now();
    status = dt2_chol_factor(c->M, &c->L);
    c->tm.t_factor += dt2_ti_now() - t0;
done:
    if (status < 0) dt2_cov_free(&c);
    *out = c;
    return status;
}

const dt2_csr *dt2_cov_mass(const dt2_cov *c) { return c ? c->M : NULL; }
const dt2_timings *dt2_cov_timings(const dt2_cov *c) { return c ? &c->tm : NULL; }

/* Normal-jump profiles of the patch residual on the three edges of face F
 * (patch face index kF), at F's corners (c+1, c+2): t[2c], t[2c+1].  Every
 * face across an edge of F must be a ring-1 face of p (true for the butterfly
 * of an edge of F and for the face patch of F).  Boundary edges: t = 0. */
static void dt2_cov_profiles(const dt2_mesh *m, const dt2_patch *p, const double *res, int kF, double t[6])
{
    int F = p->f[kF], c;
    for (c = 0; c < 3; c++) {
        int E = m->fe[3 * F + c], s, X, kX, cX, d;
        double A[3], u[2];
        t[2 * c] = t[2 * c + 1] = 0.0;
        if (m->ef[2 * E] < 0 || m->ef[2 * E + 1] < 0) continue;   /* Neumann */
        for (s = 0; s < 2; s++) {
            X = m->ef[2 * E + s];
            if (X == F) kX = kF;
            else for (kX = 0; kX < p->nring1 && p->f[kX] != X; kX++) ;
            cX = m->ec[2 * E + s];
            for (d = 0; d < 3; d++) A[d] = m->fsgn[3 * X + d] * res[p->fle[3 * kX + d]];
            dt2_dirac_trace(m, X, cX, A, u);
            if (X == F) { t[2 * c] += u[0]; t[2 * c + 1] += u[1]; }
            else { t[2 * c] += u[1]; t[2 * c + 1] += u[0]; }   /* X runs E the other way */
        }
    }
}

/* sum_c 1/2 int t_c (W_d . n)^2 over the edges of face F (diagonal of the Dirac block). */
static double dt2_cov_dirac_diag(const dt2_mesh *m, int F, int d, const double t[6])
{
    double s = 0.0, N[6];
    int c;
    for (c = 0; c < 3; c++) {
        if (t[2 * c] == 0.0 && t[2 * c + 1] == 0.0) continue;
        dt2_ti_normal_traces(m, F, c, N);
        s += 0.5 * dt2_ti_cubic(m->len[m->fe[3 * F + c]], t[2 * c], t[2 * c + 1],
                                N[2 * d], N[2 * d + 1], N[2 * d], N[2 * d + 1]);
    }
    return s;
}

/* Oracle: per-face blocks B[9f + 3c + d] = int_f W_c^t G W_d (ambient, 7-point degree-5 rule). */
static int dt2_cov_oracle_blocks(const dt2_mesh *m, const dt2_oracle *orc, double *blk)
{
    static const double qb[7][3] = {
        {1.0 / 3, 1.0 / 3, 1.0 / 3},
        {0.059715871789770, 0.470142064105115, 0.470142064105115},
        {0.470142064105115, 0.059715871789770, 0.470142064105115},
        {0.470142064105115, 0.470142064105115, 0.059715871789770},
        {0.797426985353087, 0.101286507323456, 0.101286507323456},
        {0.101286507323456, 0.797426985353087, 0.101286507323456},
        {0.101286507323456, 0.101286507323456, 0.797426985353087}};
    static const double qw[7] = {0.225, 0.132394152788506, 0.132394152788506, 0.132394152788506,
                                 0.125939180544827, 0.125939180544827, 0.125939180544827};
    int f;
    for (f = 0; f < m->nf; f++) {
        double g[9], x[3], G[9], W[9], GW[9], A;
        const double *p0 = m->pos + 3 * m->fv[3 * f], *p1 = m->pos + 3 * m->fv[3 * f + 1],
                     *p2 = m->pos + 3 * m->fv[3 * f + 2];
        int q, c, d, k, r;
        double u[3], w[3], N[3];
        for (k = 0; k < 3; k++) { u[k] = p1[k] - p0[k]; w[k] = p2[k] - p0[k]; }
        N[0] = u[1] * w[2] - u[2] * w[1]; N[1] = u[2] * w[0] - u[0] * w[2]; N[2] = u[0] * w[1] - u[1] * w[0];
        A = 0.5 * sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);   /* ambient area: oracle is ambient */
        dt2_face_gradients(m, f, g, NULL);
        for (k = 0; k < 9; k++) blk[9 * f + k] = 0.0;
        for (q = 0; q < 7; q++) {
            for (k = 0; k < 3; k++) x[k] = qb[q][0] * p0[k] + qb[q][1] * p1[k] + qb[q][2] * p2[k];
            orc->grad(x, G, orc->ctx);
            for (c = 0; c < 3; c++) {                /* W_c = phi_p g_q - phi_q g_p */
                int pp = (c + 1) % 3, qq = (c + 2) % 3;
                for (k = 0; k < 3; k++) W[3 * c + k] = qb[q][pp] * g[3 * qq + k] - qb[q][qq] * g[3 * pp + k];
            }
            for (d = 0; d < 3; d++)
                for (r = 0; r < 3; r++)
                    GW[3 * d + r] = G[3 * r] * W[3 * d] + G[3 * r + 1] * W[3 * d + 1] + G[3 * r + 2] * W[3 * d + 2];
            for (c = 0; c < 3; c++)
                for (d = 0; d < 3; d++)
                    blk[9 * f + 3 * c + d] += qw[q] * A * (W[3 * c] * GW[3 * d] + W[3 * c + 1] * GW[3 * d + 1]
                                                          + W[3 * c + 2] * GW[3 * d + 2]);
        }
        for (k = 0; k < 9; k++) if (!isfinite(blk[9 * f + k]))
            return DT2_ERROR(DT2_ERR_NUMERIC, "cov_operator: oracle tensor is not finite on face %d", f);
    }
    return DT2_OK;
}

int dt2_cov_operator(dt2_cov *c, const double *alpha, int variant, const dt2_oracle *orc, dt2_csr **Rout)
{
    const dt2_mesh *m;
    dt2_csr *R = NULL;
    double *ed = NULL, *fd = NULL, t0;
    int status = DT2_OK, ngrown = 0, nill = 0, nnz, e, f;
    int full = variant == DT2_VARIANT_FULL;
    /* check inputs */
    if (!Rout) return DT2_ERROR(DT2_ERR_ARG, "cov_operator: NULL output");
    *Rout = NULL;
    if (!c || !alpha) return DT2_ERROR(DT2_ERR_ARG, "cov_operator: NULL argument");
    if (variant < DT2_VARIANT_FULL || variant > DT2_VARIANT_ORACLE)
        return DT2_ERROR(DT2_ERR_ARG, "cov_operator: unknown variant %d", variant);
    if (variant == DT2_VARIANT_ORACLE && (!orc || !orc->grad))
        return DT2_ERROR(DT2_ERR_ARG, "cov_operator: the oracle variant needs a dt2_oracle callback");
    m = c->m;
    nnz = c->M->p[m->ne];
    R = calloc(1, sizeof *R);
    if (R) {
        R->nrow = R->ncol = m->ne;
        R->p = malloc((size_t)(m->ne + 1) * sizeof(int));
        R->j = malloc((size_t)nnz * sizeof(int));
        R->x = calloc((size_t)nnz, sizeof(double));
    }
    if (!R || !R->p || !R->j || !R->x) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_operator: out of memory"); goto done; }
    memcpy(R->p, c->M->p, (size_t)(m->ne + 1) * sizeof(int));
    memcpy(R->j, c->M->j, (size_t)nnz * sizeof(int));

    if (variant == DT2_VARIANT_ORACLE) {
        t0 = dt2_ti_now();
        fd = malloc((size_t)9 * (m->nf > 0 ? m->nf : 1) * sizeof(double));
        if (!fd) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_operator: out of memory"); goto done; }
        status = dt2_cov_oracle_blocks(m, orc, fd);
        if (status < 0) goto done;
        for (f = 0; f < m->nf; f++) {
            int k;
            for (k = 0; k < 9; k++)
                R->x[c->fpos[9 * f + k]] += fd[9 * f + k] * m->fsgn[3 * f + k / 3] * m->fsgn[3 * f + k % 3];
        }
        c->tm.t_assembly += dt2_ti_now() - t0;
        c->tm.ngrown = 0;
        goto done;
    }

    /* pass 1: patches and fits.  ed: per edge v3 v4 v5 + the residual profiles
     * on the edges of its k-side and l-side faces (12); fd: per face v3 v4 v5 +
     * the profiles on its edges (6). */
    t0 = dt2_ti_now();
    ed = malloc((size_t)15 * m->ne * sizeof(double));
    fd = malloc((size_t)9 * (m->nf > 0 ? m->nf : 1) * sizeof(double));
    if (!ed || !fd) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_operator: out of memory"); goto done; }
    DT2_OMP_FOR("omp parallel for schedule(dynamic, 256) reduction(+:ngrown, nill) reduction(min:status)")
    for (e = 0; e < m->ne; e++) {
        dt2_patch p;
        dt2_fit fit;
        double res[DT2_PATCH_MAXE], *o = ed + 15 * (size_t)e;
        int st = dt2_fit_edge(m, e, alpha, &p, &fit, res), s;
        if (st < 0) { status = st < status ? st : status; continue; }
        ngrown += fit.grown; nill += st > 0;
        o[0] = fit.v[2]; o[1] = fit.v[3]; o[2] = fit.v[4];
        for (s = 0; s < 2; s++) {
            int F = m->ef[2 * e + s], kF;
            if (F < 0 || !full) { memset(o + 3 + 6 * s, 0, 6 * sizeof(double)); continue; }
            for (kF = 0; kF < p.nring1 && p.f[kF] != F; kF++) ;
            dt2_cov_profiles(m, &p, res, kF, o + 3 + 6 * s);
        }
    }
    DT2_OMP_FOR("omp parallel for schedule(dynamic, 256) reduction(+:ngrown, nill) reduction(min:status)")
    for (f = 0; f < m->nf; f++) {
        dt2_patch p;
        dt2_fit fit;
        double res[DT2_PATCH_MAXE], *o = fd + 9 * (size_t)f;
        int st = dt2_fit_face(m, f, alpha, &p, &fit, res);
        if (st < 0) { status = st < status ? st : status; continue; }
        ngrown += fit.grown; nill += st > 0;
        o[0] = fit.v[2]; o[1] = fit.v[3]; o[2] = fit.v[4];
        if (full) dt2_cov_profiles(m, &p, res, 0, o + 3);
        else memset(o + 3, 0, 6 * sizeof(double));
    }
    c->tm.t_patches += dt2_ti_now() - t0;
    c->tm.ngrown = ngrown;
    if (status < 0) goto done;

    /* pass 2: assembly of M^K(alpha) - 1/2 M^(d1 alpha) on the pattern of M^Id */
    t0 = dt2_ti_now();
    DT2_OMP_FOR("omp parallel for schedule(static)")
    for (e = 0; e < m->ne; e++) {
        const double *o = ed + 15 * (size_t)e;
        double mb, mc, v;
        int s;
        dt2_pair_bc_diag(m, e, &mb, &mc);
        v = o[0] * dt2_pair_id_diag(m, e) + o[1] * mb + o[2] * mc;
        if (full)
            for (s = 0; s < 2; s++) {
                int F = m->ef[2 * e + s];
                if (F >= 0) v += dt2_cov_dirac_diag(m, F, m->ec[2 * e + s], o + 3 + 6 * s);
            }
        R->x[c->dpos[e]] = v;
    }
    DT2_OMP_FOR("omp parallel for schedule(static)")
    for (f = 0; f < m->nf; f++) {
        const double *o = fd + 9 * (size_t)f;
        double K[9], A[3], mu;
        int k;
        if (full) dt2_pair_dirac_face(m, f, o + 3, K);
        else memset(K, 0, sizeof K);
        dt2_ti_local(m, alpha, f, A);
        mu = (A[0] + A[1] + A[2]) / (6.0 * m->area[f]);    /* (d1 alpha)_f / 6a: M^mu(W_c, W_c+1) */
        for (k = 0; k < 3; k++) {
            int k1 = (k + 1) % 3;
            double c2, s2, mb, mc, v, sg = m->fsgn[3 * f + k] * m->fsgn[3 * f + k1];
            dt2_face_eta2(m, f, k, &c2, &s2);
            dt2_pair_bc_off(m, f, k, c2, s2, &mb, &mc);
            v = o[0] * dt2_pair_id_off(m, f, k) + o[1] * mb + o[2] * mc + K[3 * k + k1];
            R->x[c->fpos[9 * f + 3 * k + k1]] = sg * (v - 0.5 * mu);
            R->x[c->fpos[9 * f + 3 * k1 + k]] = sg * (v + 0.5 * mu);
        }
    }
    c->tm.t_assembly += dt2_ti_now() - t0;
    if (nill > 0) status = DT2_WARN_ILL_PATCH;
done:
    free(ed); free(fd);
    if (status < 0) dt2_csr_free(&R);
    *Rout = R;
    return status;
}

int dt2_cov_derivative(dt2_cov *c, const double *alpha, const double *beta,
                       int variant, const dt2_oracle *orc, double *omega)
{
    dt2_csr *R = NULL;
    double *y = NULL, t0;
    int status, st;
    if (!c || !alpha || !beta || !omega) return DT2_ERROR(DT2_ERR_ARG, "cov_derivative: NULL argument");
    status = dt2_cov_operator(c, alpha, variant, orc, &R);
    if (status < 0) return status;
    y = malloc((size_t)c->m->ne * sizeof(double));
    if (!y) { status = DT2_ERROR(DT2_ERR_NOMEM, "cov_derivative: out of memory"); goto done; }
    dt2_csr_spmv(R, beta, y);
    t0 = dt2_ti_now();
    st = dt2_chol_solve(c->L, 1, y, omega);
    c->tm.t_solve += dt2_ti_now() - t0;
    if (st < 0) status = st;
done:
    free(y); dt2_csr_free(&R);
    return status;
}

int dt2_lie_bracket(dt2_cov *c, const double *alpha, const double *beta, int variant, double *gamma)
{
    dt2_csr *Ra = NULL, *Rb = NULL;
    double *y = NULL, *z = NULL, t0;
    int status = DT2_OK, st, e;
    if (!c || !alpha || !beta || !gamma) return DT2_ERROR(DT2_ERR_ARG, "lie_bracket: NULL argument");
    if (variant != DT2_VARIANT_FULL && variant != DT2_VARIANT_MEAN)
        return DT2_ERROR(DT2_ERR_ARG, "lie_bracket: variant must be full or mean");
    st = dt2_cov_operator(c, alpha, variant, NULL, &Ra);
    if (st < 0) return st;
    status = st;
    st = dt2_cov_operator(c, beta, variant, NULL, &Rb);
    if (st < 0) { status = st; goto done; }
    if (st > 0) status = st;
    y = malloc((size_t)c->m->ne * sizeof(double));
    z = malloc((size_t)c->m->ne * sizeof(double));
    if (!y || !z) { status = DT2_ERROR(DT2_ERR_NOMEM, "lie_bracket: out of memory"); goto done; }
    dt2_csr_spmv(Ra, beta, y);                    /* R(alpha) beta - R(beta) alpha */
    dt2_csr_spmv(Rb, alpha, z);
    for (e = 0; e < c->m->ne; e++) y[e] -= z[e];
    t0 = dt2_ti_now();
    st = dt2_chol_solve(c->L, 1, y, gamma);
    c->tm.t_solve += dt2_ti_now() - t0;
    if (st < 0) status = st;
done:
    free(y); free(z); dt2_csr_free(&Ra); dt2_csr_free(&Rb);
    return status;
}
