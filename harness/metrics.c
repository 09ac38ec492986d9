/* metrics.c: relative errors of omega_h: M^Id norm, Whitney L2, edge l2 and max; the same restricted to regions. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "dt2h.h"

void dt2h_triangle_rule(double b[3 * DT2H_TRI_POINTS], double w[DT2H_TRI_POINTS])
{
    /* Radon's 7-point rule, exact for degree 5 (Dunavant's table) */
    const double r = sqrt(15.0);
    const double a1 = (6.0 - r) / 21.0, b1 = (9.0 + 2.0 * r) / 21.0;
    const double a2 = (6.0 + r) / 21.0, b2 = (9.0 - 2.0 * r) / 21.0;
    const double w1 = (155.0 - r) / 1200.0, w2 = (155.0 + r) / 1200.0;
    const double pts[7][3] = {{1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0},
                              {b1, a1, a1}, {a1, b1, a1}, {a1, a1, b1},
                              {b2, a2, a2}, {a2, b2, a2}, {a2, a2, b2}};
    const double ww[7] = {9.0 / 40.0, w1, w1, w1, w2, w2, w2};
    for (int q = 0; q < 7; q++) {
        for (int i = 0; i < 3; i++) b[3 * q + i] = pts[q][i];
        w[q] = ww[q];
    }
}

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

#define NSOL_MAX DT2H_NSOL_MAX

/* The sums of case j (its omega ex at the point, the Whitney fields WX of its we and WV of its
 * solutions there) at one point of weight aw. */
static void point_sums(int nsol, const double ex[3], const double *wx, const double (*WV)[3 * DT2H_TRI_POINTS],
                       int q, double aw, int r, dt2h_l2sums *S)
{
    double e2 = dot3(ex, ex);
    S->l2d[r] += aw * e2;
    S->td += aw * e2;
    S->md[r] += aw * dot3(wx, wx);
    for (int k = 0; k < nsol; k++) {
        const double *wv = WV[k] + 3 * q;
        double d2 = 0.0, m2 = 0.0;
        for (int i = 0; i < 3; i++) {
            d2 += (wv[i] - ex[i]) * (wv[i] - ex[i]);
            m2 += (wv[i] - wx[i]) * (wv[i] - wx[i]);
        }
        S->l2n[2 * k + r] += aw * d2;
        S->tn[k] += aw * d2;
        S->mn[2 * k + r] += aw * m2;
    }
}

/* The sums of nc cases in one pass over the faces: case j's exact omega is v[j] of fn, its
 * solutions wh[j][k < nsol[j]], its exact integrals we[j]; the face's geometry and Whitney basis
 * once for all. */
static int l2_sums_n(const dt2_mesh *m, int nc, const int *nsol, const double *const *const *wh,
                     const double *const *we, int sphere, dt2h_fields_fn fn, void *ctx,
                     const unsigned char *in, dt2h_l2sums *S)
{
    double b[3 * DT2H_TRI_POINTS], w[DT2H_TRI_POINTS];
    dt2h_triangle_rule(b, w);
    for (int j = 0; j < nc; j++) memset(S + j, 0, sizeof *S);
    for (int f = 0; f < m->nf; f++) {
        const double *x0 = m->pos + 3 * m->fv[3 * f], *x1 = m->pos + 3 * m->fv[3 * f + 1],
                     *x2 = m->pos + 3 * m->fv[3 * f + 2];
        double u[3], v[3], n[3];
        int r = in ? in[f] != 0 : 1;
        for (int i = 0; i < 3; i++) u[i] = x1[i] - x0[i], v[i] = x2[i] - x0[i];
        n[0] = u[1] * v[2] - u[2] * v[1];
        n[1] = u[2] * v[0] - u[0] * v[2];
        n[2] = u[0] * v[1] - u[1] * v[0];
        double nn = sqrt(dot3(n, n)), area = 0.5 * nn;
        if (!(nn > 0.0)) return DT2_ERROR(DT2_ERR_MESH, "face %d is degenerate", f);
        for (int i = 0; i < 3; i++) n[i] /= nn;
        for (int j = 0; j < nc; j++) S[j].area[r] += area;
        double WB[9 * DT2H_TRI_POINTS], WX[DT2H_MAX_CASES_PASS][3 * DT2H_TRI_POINTS];
        double WV[DT2H_MAX_CASES_PASS][NSOL_MAX][3 * DT2H_TRI_POINTS];   /* the Whitney fields at the points */
        dt2_whitney_basis(m, f, DT2H_TRI_POINTS, b, WB);   /* one basis for every 1-form */
        for (int j = 0; j < nc; j++) {
            dt2_whitney_apply(m, we[j], f, DT2H_TRI_POINTS, WB, WX[j]);
            for (int k = 0; k < nsol[j]; k++) dt2_whitney_apply(m, wh[j][k], f, DT2H_TRI_POINTS, WB, WV[j][k]);
        }
        for (int q = 0; q < DT2H_TRI_POINTS; q++) {
            const double *bq = b + 3 * q;
            double p[3], ex[DT2H_MAX_FIELDS][3];
            for (int i = 0; i < 3; i++) p[i] = bq[0] * x0[i] + bq[1] * x1[i] + bq[2] * x2[i];
            if (sphere) {
                double rr = sqrt(dot3(p, p));
                for (int i = 0; i < 3; i++) p[i] /= rr;
            }
            fn(p, ex, ctx);
            for (int j = 0; j < nc; j++) {
                if (sphere) { /* the analytic field at x/|x|, projected onto the face */
                    double en = dot3(ex[j], n);
                    for (int i = 0; i < 3; i++) ex[j][i] -= en * n[i];
                }
                if (!isfinite(dot3(ex[j], ex[j])))
                    return DT2_ERROR(DT2_ERR_NUMERIC, "the exact omega is not finite at (%.6g, %.6g, %.6g) in face %d",
                                      p[0], p[1], p[2], f);
                point_sums(nsol[j], ex[j], WX[j] + 3 * q, (const double (*)[3 * DT2H_TRI_POINTS])WV[j], q,
                           area * w[q], r, S + j);
            }
        }
    }
    return DT2_OK;
}

int dt2h_errors_sums_cases(const dt2_mesh *m, const dt2h_case *const *c, int nc, const int *nsol,
                           const double *const *const *wh, const double *const *we,
                           const unsigned char *in, dt2h_l2sums *S)
{
    dt2h_cases_ctx F;
    if (!m || !nsol || !wh || !we || !S) return DT2_ERROR(DT2_ERR_ARG, "dt2h_errors_sums_cases: NULL argument");
    int st = dt2h_cases_ctx_init(&F, c, nc);
    if (st != DT2_OK) return st;
    for (int j = 0; j < nc; j++)
        if (nsol[j] < 1 || nsol[j] > NSOL_MAX || !we[j] || !wh[j])
            return DT2_ERROR(DT2_ERR_ARG, "dt2h_errors_sums_cases: bad solutions of case %d", j);
    return l2_sums_n(m, nc, nsol, wh, we, c[0]->frame == DT2H_SPHERICAL, dt2h_cases_omega_ambient, &F, in, S);
}

/* sqrt(num / den), NaN for an empty region (den = 0) */
static double ratio(double num, double den)
{
    return den > 0.0 ? sqrt(num / den) : NAN;
}

/* The region-restricted errors of solution k from the sums. */
static void region_errors(const dt2h_l2sums *S, int k, dt2h_errors *e)
{
    double tot = S->mn[2 * k] + S->mn[2 * k + 1];
    e->err_mass_in = ratio(S->mn[2 * k + 1], S->md[1]);
    e->err_mass_out = ratio(S->mn[2 * k], S->md[0]);
    e->err_l2_in = ratio(S->l2n[2 * k + 1], S->l2d[1]);
    e->err_l2_out = ratio(S->l2n[2 * k], S->l2d[0]);
    e->share_out = tot > 0.0 ? S->mn[2 * k] / tot : NAN;
}

/* the edge-based errors of one solution; d and Md are workspace (size ne) */
static int edge_errors(const dt2_mesh *m, const dt2_csr *M, const double *wh, const double *we,
                       double wmass, double *d, double *Md, dt2h_errors *err)
{
    double l2n = 0.0, l2d = 0.0, mxn = 0.0, mxd = 0.0, num = 0.0;
    for (int e = 0; e < m->ne; e++) {
        if (!isfinite(wh[e]))
            return DT2_ERROR(DT2_ERR_NUMERIC, "omega_h is not finite on edge %d", e);
        d[e] = wh[e] - we[e];
        l2n += d[e] * d[e];
        l2d += we[e] * we[e];
        mxn = fmax(mxn, fabs(d[e]));
        mxd = fmax(mxd, fabs(we[e]));
    }
    dt2_csr_spmv(M, d, Md);
    for (int e = 0; e < m->ne; e++) num += d[e] * Md[e];
    if (!(num >= -1e-14 * wmass))
        return DT2_ERROR(DT2_ERR_NUMERIC, "M^Id norm of the error is negative (%.3e)", num);
    err->err_mass = sqrt(fmax(num, 0.0) / wmass);
    err->err_edge_l2 = sqrt(l2n / l2d);
    err->err_edge_max = mxn / mxd;
    return DT2_OK;
}

int dt2h_errors_compute_regions(const dt2_mesh *m, const dt2_csr *M, int nsol,
                                const double *const *wh, const double *we, int sphere,
                                dt2h_field_fn f, void *ctx, const unsigned char *in,
                                dt2h_errors *err)
{
    return dt2h_errors_compute_pre(m, M, nsol, wh, we, sphere, f, ctx, in, NULL, err);
}

int dt2h_errors_compute_pre(const dt2_mesh *m, const dt2_csr *M, int nsol,
                            const double *const *wh, const double *we, int sphere,
                            dt2h_field_fn f, void *ctx, const unsigned char *in,
                            const dt2h_l2sums *pre, dt2h_errors *err)
{
    double *d = NULL, *Md = NULL, wmass = 0.0, wl2 = 0.0;
    dt2h_l2sums S;
    int status = DT2_OK;
    if (!m || !M || !wh || !we || !f || !err || nsol < 1 || nsol > NSOL_MAX)
        return DT2_ERROR(DT2_ERR_ARG, "dt2h_errors_compute: bad argument");
    for (int k = 0; k < nsol; k++) {
        if (!wh[k]) return DT2_ERROR(DT2_ERR_ARG, "dt2h_errors_compute: solution %d is NULL", k);
        err[k].err_mass = err[k].err_l2 = err[k].err_edge_l2 = err[k].err_edge_max = NAN;
        err[k].err_mass_in = err[k].err_mass_out = err[k].err_l2_in = err[k].err_l2_out = NAN;
        err[k].share_out = NAN;
    }
    if (M->nrow != m->ne || M->ncol != m->ne)
        return DT2_ERROR(DT2_ERR_ARG, "dt2h_errors_compute: M^Id is %d x %d, mesh has %d edges",
                          M->nrow, M->ncol, m->ne);
    d = malloc(sizeof(double) * (size_t)(m->ne > 0 ? m->ne : 1));
    Md = malloc(sizeof(double) * (size_t)(m->ne > 0 ? m->ne : 1));
    if (!d || !Md) status = DT2_ERROR(DT2_ERR_NOMEM, "dt2h_errors_compute: out of memory");
    for (int e = 0; status == DT2_OK && e < m->ne; e++) {
        if (!isfinite(we[e]))
            status = DT2_ERROR(DT2_ERR_NUMERIC, "omega (exact) is not finite on edge %d", e);
        wl2 += we[e] * we[e];
    }
    if (status == DT2_OK && !(wl2 > 0.0))
        status = DT2_ERROR(DT2_ERR_NUMERIC, "the exact omega is zero on every edge: relative errors are undefined");
    if (status == DT2_OK) {
        dt2_csr_spmv(M, we, Md);
        for (int e = 0; e < m->ne; e++) wmass += we[e] * Md[e];
        if (!(wmass > 0.0))
            status = DT2_ERROR(DT2_ERR_NUMERIC, "M^Id norm of the exact omega is not positive (%.3e)", wmass);
    }
    for (int k = 0; status == DT2_OK && k < nsol; k++)
        status = edge_errors(m, M, wh[k], we, wmass, d, Md, err + k);
    if (status == DT2_OK && pre) S = *pre;
    else if (status == DT2_OK) {
        dt2h_one_field F1 = {f, ctx};
        const double *const *whs[1] = {wh};
        status = l2_sums_n(m, 1, &nsol, whs, &we, sphere, dt2h_one_field_fn, &F1, in, &S);
    }
    if (status == DT2_OK && !(S.td > 0.0))
        status = DT2_ERROR(DT2_ERR_NUMERIC, "the exact omega has zero L2 norm: relative errors are undefined");
    for (int k = 0; status == DT2_OK && k < nsol; k++) {
        err[k].err_l2 = sqrt(S.tn[k] / S.td);
        if (in) region_errors(&S, k, err + k);
        if (!isfinite(err[k].err_mass) || !isfinite(err[k].err_l2) ||
            !isfinite(err[k].err_edge_l2) || !isfinite(err[k].err_edge_max))
            status = DT2_ERROR(DT2_ERR_NUMERIC, "an error metric is not finite");
    }
    free(d);
    free(Md);
    return status;
}

int dt2h_errors_compute_n(const dt2_mesh *m, const dt2_csr *M, int nsol,
                          const double *const *wh, const double *we, int sphere,
                          dt2h_field_fn f, void *ctx, dt2h_errors *err)
{
    return dt2h_errors_compute_regions(m, M, nsol, wh, we, sphere, f, ctx, NULL, err);
}

int dt2h_errors_compute(const dt2_mesh *m, const dt2_csr *M, const double *wh,
                        const double *we, int sphere, dt2h_field_fn f, void *ctx,
                        dt2h_errors *err)
{
    const double *const w[1] = {wh};
    return dt2h_errors_compute_n(m, M, 1, w, we, sphere, f, ctx, err);
}
