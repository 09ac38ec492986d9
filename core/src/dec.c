/* dec.c: DEC operators d0, d1, star0, H^Id (Eq. 23), M^Id (Eq. 25), Whitney forms. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "util.h"

dt2_csr *dt2_d0(const dt2_mesh *m)
{
    dt2_triplet *T;
    int e, st = DT2_OK;
    if (!m) { DT2_ERROR(DT2_ERR_ARG, "d0: NULL mesh"); return NULL; }
    T = dt2_triplet_new(m->ne, m->nv, 2 * m->ne);
    if (!T) return NULL;
    for (e = 0; e < m->ne; e++) {               /* (d0 f)_e = f(v1) - f(v0) */
        DT2_TADD(st, T, e, m->ev[2 * e], -1.0);
        DT2_TADD(st, T, e, m->ev[2 * e + 1], 1.0);
    }
    return dt2_triplet_finish(&T, st);
}

dt2_csr *dt2_d1(const dt2_mesh *m)
{
    dt2_triplet *T;
    int f, c, st = DT2_OK;
    if (!m) { DT2_ERROR(DT2_ERR_ARG, "d1: NULL mesh"); return NULL; }
    T = dt2_triplet_new(m->nf, m->ne, 3 * m->nf);
    if (!T) return NULL;
    for (f = 0; f < m->nf; f++)                 /* counter-clockwise circulation */
        for (c = 0; c < 3; c++) DT2_TADD(st, T, f, m->fe[3 * f + c], (double)m->fsgn[3 * f + c]);
    return dt2_triplet_finish(&T, st);
}

void dt2_star0(const dt2_mesh *m, double *s0)
{
    int f, c;
    if (!m || !s0) return;
    memset(s0, 0, (size_t)m->nv * sizeof(double));
    for (f = 0; f < m->nf; f++)
        for (c = 0; c < 3; c++) s0[m->fv[3 * f + c]] += m->area[f] / 3.0;
}

void dt2_hodge1_diag(const dt2_mesh *m, double *h)
{
    int e, s;
    if (!m || !h) return;
    for (e = 0; e < m->ne; e++) {               /* 1/2 cot of each opposite corner */
        h[e] = 0.0;
        for (s = 0; s < 2; s++)
            if (m->ef[2 * e + s] >= 0) h[e] += 0.5 * m->cot[3 * m->ef[2 * e + s] + m->ec[2 * e + s]];
    }
}

/* Local Whitney mass matrix of face f: Ml[3c+d] = int Phi_c . Phi_d, where
 * Phi_c = fsgn_c (phi_p grad phi_q - phi_q grad phi_p), p,q = c+1,c+2; uses
 * int phi_a phi_b = A (1 + delta_ab) / 12 and G = A grad phi_a . grad phi_b
 * from the cotangents, so A cancels. */
static void dt2_mass1_local(const dt2_mesh *m, int f, double Ml[9])
{
    const double *ct = m->cot + 3 * f;
    double G[9];
    for (int c = 0; c < 3; c++) {
        G[4 * c] = 0.5 * (ct[(c + 1) % 3] + ct[(c + 2) % 3]);
        G[3 * c + (c + 1) % 3] = G[3 * ((c + 1) % 3) + c] = -0.5 * ct[(c + 2) % 3];
    }
    for (int c = 0; c < 3; c++)
        for (int d = c; d < 3; d++) {                /* upper half, mirrored: exactly symmetric */
            int p = (c + 1) % 3, q = (c + 2) % 3, r = (d + 1) % 3, s = (d + 2) % 3;
#define DT2_I(a, b) ((a) == (b) ? 2.0 / 12.0 : 1.0 / 12.0)
            double v = DT2_I(p, r) * G[3 * q + s] - DT2_I(p, s) * G[3 * q + r]
                     - DT2_I(q, r) * G[3 * p + s] + DT2_I(q, s) * G[3 * p + r];
#undef DT2_I
            Ml[3 * c + d] = Ml[3 * d + c] = v * m->fsgn[3 * f + c] * m->fsgn[3 * f + d];
        }
}

/* The columns of row e of M^Id into col: e and the other edges of its faces,
 * sorted, no repeats (at most 5).  Returns how many.  A face's three edges are
 * distinct, so a repeat can only be an edge of the second face that the first
 * has too (two faces on the same three vertices). */
static int dt2_mass1_row(const dt2_mesh *m, int e, int *col)
{
    int n = 1, n0 = 1;
    col[0] = e;
    for (int s = 0; s < 2; s++) {
        int f = m->ef[2 * e + s];
        if (f < 0) continue;
        for (int c = 0; c < 3; c++) {
            int g = m->fe[3 * f + c], k = n, t = 0;
            if (g == e) continue;
            while (t < n0 && col[t] != g) t++;                             /* among the first face's */
            if (t < n0) continue;
            while (k > 0 && col[k - 1] > g) { col[k] = col[k - 1]; k--; }   /* insertion sort */
            col[k] = g, n++;
        }
        n0 = n;
    }
    return n;
}

/* The pattern is known from the mesh, so the CSR arrays are filled directly
 * (no triplets): the columns row by row, then the values face by face in
 * increasing face order.  x starts at -0.0, the additive identity that keeps
 * a signed zero, so x += v is bitwise the former triplet sum (first
 * contribution assigned, core/tests/test_mass_direct.c). */
dt2_csr *dt2_mass1(const dt2_mesh *m)
{
    dt2_csr *M = NULL;
    double Ml[9];
    if (!m) { DT2_ERROR(DT2_ERR_ARG, "mass1: NULL mesh"); return NULL; }
    size_t ne = (size_t)(m->ne > 0 ? m->ne : 1);
    M = calloc(1, sizeof *M);
    if (M) M->p = malloc((ne + 1) * sizeof(int));
    if (M && M->p) M->j = dt2_malloc(5 * ne, sizeof(int));
    if (!M || !M->p || !M->j) goto nomem;
    M->nrow = M->ncol = m->ne;
    M->p[0] = 0;
    for (int e = 0; e < m->ne; e++) M->p[e + 1] = M->p[e] + dt2_mass1_row(m, e, M->j + M->p[e]);
    size_t nz = (size_t)M->p[m->ne];
    M->x = dt2_malloc(nz, sizeof(double));   /* huge pages at 300k+ edges (util.c) */
    if (!M->x) goto nomem;
    for (size_t q = 0; q < nz; q++) M->x[q] = -0.0;
    for (int f = 0; f < m->nf; f++) {
        dt2_mass1_local(m, f, Ml);
        for (int c = 0; c < 3; c++) {
            int r = m->fe[3 * f + c], q0 = M->p[r];
            for (int d = 0; d < 3; d++) {
                int g = m->fe[3 * f + d], q = q0;
                while (M->j[q] != g) q++;   /* <= 5 columns; g is among them: row r holds every edge of f */
                M->x[q] += Ml[3 * c + d];
            }
        }
    }
    return M;
nomem:
    dt2_csr_free(&M);
    DT2_ERROR(DT2_ERR_NOMEM, "mass1: out of memory (|E| = %d)", m->ne);
    return NULL;
}

/* grad phi_c = N x (p_{c+2} - p_{c+1}) / |N|^2 with N = (p1-p0) x (p2-p0). */
void dt2_face_gradients(const dt2_mesh *m, int f, double g[9], double nrm[3])
{
    const double *p[3];
    double u[3], w[3], N[3], n2;
    int c, k;
    if (!m || !g || f < 0 || f >= m->nf) return;
    for (c = 0; c < 3; c++) p[c] = m->pos + 3 * m->fv[3 * f + c];
    for (k = 0; k < 3; k++) { u[k] = p[1][k] - p[0][k]; w[k] = p[2][k] - p[0][k]; }
    N[0] = u[1] * w[2] - u[2] * w[1];
    N[1] = u[2] * w[0] - u[0] * w[2];
    N[2] = u[0] * w[1] - u[1] * w[0];
    n2 = N[0] * N[0] + N[1] * N[1] + N[2] * N[2];
    for (c = 0; c < 3; c++) {
        double t[3];
        for (k = 0; k < 3; k++) t[k] = p[(c + 2) % 3][k] - p[(c + 1) % 3][k];
        g[3 * c + 0] = n2 > 0 ? (N[1] * t[2] - N[2] * t[1]) / n2 : 0.0;
        g[3 * c + 1] = n2 > 0 ? (N[2] * t[0] - N[0] * t[2]) / n2 : 0.0;
        g[3 * c + 2] = n2 > 0 ? (N[0] * t[1] - N[1] * t[0]) / n2 : 0.0;
    }
    if (nrm) {
        double s = n2 > 0 ? 1.0 / sqrt(n2) : 0.0;
        for (k = 0; k < 3; k++) nrm[k] = N[k] * s;
    }
}

/* The local fields B[9 i + 3 c + k] = (phi_p grad phi_q - phi_q grad phi_p)_k at point i (p, q = c+1, c+2). */
static void dt2_whitney_basis_g(const double g[9], int npts, const double *b, double *B)
{
    for (int i = 0; i < npts; i++)
        for (int c = 0; c < 3; c++) {
            int p = (c + 1) % 3, q = (c + 2) % 3;
            for (int k = 0; k < 3; k++) B[9 * i + 3 * c + k] = b[3 * i + p] * g[3 * q + k] - b[3 * i + q] * g[3 * p + k];
        }
}

void dt2_whitney_basis(const dt2_mesh *m, int f, int npts, const double *b, double *B)
{
    double g[9];
    if (!B || npts < 1) return;
    for (int i = 0; i < 9 * npts; i++) B[i] = 0.0;
    if (!m || !b || f < 0 || f >= m->nf) return;
    dt2_face_gradients(m, f, g, NULL);
    dt2_whitney_basis_g(g, npts, b, B);
}

void dt2_whitney_apply(const dt2_mesh *m, const double *alpha, int f, int npts, const double *B, double *out)
{
    double a[3];
    if (!out || npts < 1) return;
    for (int i = 0; i < 3 * npts; i++) out[i] = 0.0;
    if (!m || !alpha || !B || f < 0 || f >= m->nf) return;
    for (int c = 0; c < 3; c++) a[c] = alpha[m->fe[3 * f + c]] * m->fsgn[3 * f + c];
    for (int i = 0; i < npts; i++)                /* sum_c a_c W_c */
        for (int k = 0; k < 3; k++) {
            double o = 0.0;
            for (int c = 0; c < 3; c++) o += a[c] * B[9 * i + 3 * c + k];
            out[3 * i + k] = o;
        }
}

void dt2_whitney_eval_pts(const dt2_mesh *m, const double *alpha, int f, int npts, const double *b, double *out)
{
    double g[9];
    if (!out || npts < 1) return;
    for (int i = 0; i < 3 * npts; i++) out[i] = 0.0;
    if (!m || !alpha || !b || f < 0 || f >= m->nf) return;
    dt2_face_gradients(m, f, g, NULL);            /* once for every point of the face */
    for (int i = 0; i < npts; i++) {             /* point by point: no buffer for the basis */
        double Bi[9];
        dt2_whitney_basis_g(g, 1, b + 3 * i, Bi);
        dt2_whitney_apply(m, alpha, f, 1, Bi, out + 3 * i);
    }
}

void dt2_whitney_eval(const dt2_mesh *m, const double *alpha, int f,
                      const double b[3], double out[3])
{
    dt2_whitney_eval_pts(m, alpha, f, 1, b, out);
}
