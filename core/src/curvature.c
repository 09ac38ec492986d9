/* curvature.c: the per-edge shape operator (Cohen-Steiner & Morvan 2003) and the curvature metric of
 * Fig. 6, S_e = (I + K Lambda_e^2)^-1 in the tangent plane of e. */
#include <math.h>
#include <string.h>
#include "field.h"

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

