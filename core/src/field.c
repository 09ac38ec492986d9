/* field.c: piecewise-constant symmetric tensor fields sigma (face or edge tensors, Sec. 6.1 and 6.3): face
 * frames, the tangential 2x2 tensor of a face, the PSD check, edge lengths in the metric sigma^-1. */
#include <math.h>
#include <string.h>
#include "field.h"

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

/* The ambient 3x3 tensor (row-major) that the field gives on face f, seen
 * from edge e (only EDGE3 depends on e; e < 0 means "average of f's edges"). */
void dt2_field_S3(const dt2_mesh *m, const dt2_sym_field *s, int f, int e, double S[9])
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

int dt2_field_check(const dt2_mesh *m, const dt2_sym_field *s, const char *who)
{
    if (!m) return DT2_ERROR(DT2_ERR_ARG, "%s: NULL mesh", who);
    if (s && s->S && s->kind != DT2_TENSOR_FACE3 && s->kind != DT2_TENSOR_FACE2 && s->kind != DT2_TENSOR_EDGE3)
        return DT2_ERROR(DT2_ERR_ARG, "%s: unknown tensor kind %d", who, s->kind);
    return DT2_OK;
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
            if (!isfinite(det) || !isfinite(S2[0]))
                return DT2_ERROR(DT2_ERR_NOT_PSD, "aniso_edge_lengths: edge %d: tensor on face %d is not "
                                 "finite or too large (entries %.3g %.3g %.3g)", e, f, S2[0], S2[1], S2[3]);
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

