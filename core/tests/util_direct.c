/* util_direct.c: direct evaluation of pairings by quadrature in unfolded triangles (tests only; clarity over speed). */
#include <math.h>
#include "util_direct.h"

static const double GS[3] = {0.1127016653792583, 0.5, 0.8872983346207417};   /* 3-point Gauss on [0,1] */
static const double GW[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

void td_face_xy(const dt2_mesh *m, int f, double P[6])
{
    double l2 = m->len[m->fe[3 * f + 2]], l1 = m->len[m->fe[3 * f + 1]], l0 = m->len[m->fe[3 * f]];
    double x = (l2 * l2 + l1 * l1 - l0 * l0) / (2.0 * l2);   /* corner 2: |P2-P0| = l1, |P2-P1| = l0 */
    P[0] = 0; P[1] = 0; P[2] = l2; P[3] = 0; P[4] = x; P[5] = sqrt(fmax(0.0, l1 * l1 - x * x));
}

static double td_area(const double P[6])
{
    return 0.5 * ((P[2] - P[0]) * (P[5] - P[1]) - (P[4] - P[0]) * (P[3] - P[1]));
}

static void td_grads(const dt2_mesh *m, int f, double g[6])
{
    double P[6], A2;
    int c;
    td_face_xy(m, f, P);
    A2 = 2.0 * td_area(P);
    for (c = 0; c < 3; c++) {                     /* J (P_{c+2} - P_{c+1}) / 2A */
        int p = (c + 1) % 3, q = (c + 2) % 3;
        g[2 * c] = -(P[2 * q + 1] - P[2 * p + 1]) / A2;
        g[2 * c + 1] = (P[2 * q] - P[2 * p]) / A2;
    }
}

void td_grad(const dt2_mesh *m, int f, int v, double out[2])
{
    double g[6];
    int c;
    out[0] = out[1] = 0;
    td_grads(m, f, g);
    for (c = 0; c < 3; c++) if (m->fv[3 * f + c] == v) { out[0] = g[2 * c]; out[1] = g[2 * c + 1]; }
}

void td_whitney(const dt2_mesh *m, int f, int a, const double b[3], double out[2])
{
    double g[6];
    int c, i = -1, j = -1;
    out[0] = out[1] = 0;
    for (c = 0; c < 3; c++) {
        if (m->fv[3 * f + c] == m->ev[2 * a]) i = c;
        if (m->fv[3 * f + c] == m->ev[2 * a + 1]) j = c;
    }
    if (i < 0 || j < 0) return;
    td_grads(m, f, g);                            /* Phi_ij = phi_i grad phi_j - phi_j grad phi_i */
    out[0] = b[i] * g[2 * j] - b[j] * g[2 * i];
    out[1] = b[i] * g[2 * j + 1] - b[j] * g[2 * i + 1];
}

void td_field(const dt2_mesh *m, int f, const double *w, const double b[3], double out[2])
{
    int c;
    out[0] = out[1] = 0;
    for (c = 0; c < 3; c++) {
        double u[2];
        int a = m->fe[3 * f + c];
        td_whitney(m, f, a, b, u);
        out[0] += w[a] * u[0]; out[1] += w[a] * u[1];
    }
}

void td_edge_frame(const dt2_mesh *m, int f, int E, double n[2], double tan[2])
{
    double P[6], t[2], L;
    int c, i = -1, j = -1, k = -1;
    td_face_xy(m, f, P);
    for (c = 0; c < 3; c++) {
        int v = m->fv[3 * f + c];
        if (v == m->ev[2 * E]) i = c; else if (v == m->ev[2 * E + 1]) j = c; else k = c;
    }
    t[0] = P[2 * j] - P[2 * i]; t[1] = P[2 * j + 1] - P[2 * i + 1];
    L = hypot(t[0], t[1]); t[0] /= L; t[1] /= L;
    n[0] = -t[1]; n[1] = t[0];
    if (n[0] * (P[2 * k] - P[2 * i]) + n[1] * (P[2 * k + 1] - P[2 * i + 1]) < 0) { n[0] = -n[0]; n[1] = -n[1]; }
    if (tan) { tan[0] = t[0]; tan[1] = t[1]; }
}

void td_edge_bary(const dt2_mesh *m, int f, int E, double s, double b[3])
{
    int c;
    for (c = 0; c < 3; c++) {
        int v = m->fv[3 * f + c];
        b[c] = v == m->ev[2 * E] ? 1.0 - s : v == m->ev[2 * E + 1] ? s : 0.0;
    }
}

double td_jump(const dt2_mesh *m, const double *w, int E, double s)
{
    double t = 0;
    int k;
    if (m->ef[2 * E] < 0 || m->ef[2 * E + 1] < 0) return 0.0;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * E + k];
        double b[3], u[2], n[2];
        td_edge_bary(m, f, E, s, b);
        td_field(m, f, w, b, u);
        td_edge_frame(m, f, E, n, NULL);
        t += u[0] * n[0] + u[1] * n[1];           /* inward normal of each side */
    }
    return t;
}

/* the 2x2 tensor a I + b B + c C given in the frame with x axis ux (unit, f's coordinates) */
static void td_tensor(const double abc[3], const double ux[2], double S[4])
{
    double c2 = ux[0] * ux[0] - ux[1] * ux[1], s2 = 2 * ux[0] * ux[1];
    double b = abc[1] * c2 + abc[2] * s2, c = abc[2] * c2 - abc[1] * s2;   /* R (aI+bB+cC) R^t */
    S[0] = abc[0] + c; S[3] = abc[0] - c; S[1] = S[2] = b;
}

static int td_has(const dt2_mesh *m, int f, int a)
{
    return m->fe[3 * f] == a || m->fe[3 * f + 1] == a || m->fe[3 * f + 2] == a;
}

double td_pair_const(const dt2_mesh *m, int a, int b, const double *ecoef, const double *fcoef)
{
    static const double mb[3][3] = {{0.5, 0.5, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}};
    double s = 0;
    int k, f, q;
    for (k = 0; k < 2; k++) {
        double ux[2], nn[2], S[4], P[6];
        f = m->ef[2 * a + k];
        if (f < 0 || !td_has(m, f, b)) continue;
        if (a == b) { td_edge_frame(m, f, a, nn, ux); }
        else { ux[0] = 1; ux[1] = 0; }
        td_tensor(a == b ? ecoef + 3 * a : fcoef + 3 * f, ux, S);
        td_face_xy(m, f, P);
        for (q = 0; q < 3; q++) {                 /* edge-midpoint rule: exact for quadratics */
            double u[2], w[2];
            td_whitney(m, f, a, mb[q], u);
            td_whitney(m, f, b, mb[q], w);
            s += td_area(P) / 3.0 * (u[0] * (S[0] * w[0] + S[1] * w[1]) + u[1] * (S[2] * w[0] + S[3] * w[1]));
        }
    }
    return s;
}

double td_pair_mu(const dt2_mesh *m, int a, int b, const double *mu)
{
    static const double mb[3][3] = {{0.5, 0.5, 0}, {0, 0.5, 0.5}, {0.5, 0, 0.5}};
    double s = 0;
    int k, f, q;
    for (k = 0; k < 2; k++) {
        double P[6];
        f = m->ef[2 * a + k];
        if (f < 0 || !td_has(m, f, b)) continue;
        td_face_xy(m, f, P);
        for (q = 0; q < 3; q++) {
            double u[2], w[2];
            td_whitney(m, f, a, mb[q], u);
            td_whitney(m, f, b, mb[q], w);
            s += mu[f] / td_area(P) * td_area(P) / 3.0 * (u[0] * w[1] - u[1] * w[0]);
        }
    }
    return s;
}

/* 1/2 sum over the faces X of E of (U_a|X . d)(U_b|X . d), d = normal (kbar 0) or tangent (kbar 1) */
static double td_side_products(const dt2_mesh *m, int E, int a, int b, double s, int kbar, int grad)
{
    double r = 0;
    int k;
    for (k = 0; k < 2; k++) {
        int X = m->ef[2 * E + k];
        double bb[3], u[2], w[2], n[2], t[2], *d = kbar ? t : n;
        if (X < 0) continue;
        td_edge_bary(m, X, E, s, bb);
        td_edge_frame(m, X, E, n, t);
        if (grad) { td_grad(m, X, a, u); td_grad(m, X, b, w); }
        else {
            if (!td_has(m, X, a) || !td_has(m, X, b)) continue;
            td_whitney(m, X, a, bb, u); td_whitney(m, X, b, bb, w);
        }
        r += 0.5 * (u[0] * d[0] + u[1] * d[1]) * (w[0] * d[0] + w[1] * d[1]);
    }
    return r;
}

static double td_line(const dt2_mesh *m, int E, int a, int b, const double *w, int kbar, int grad)
{
    double s = 0;
    int q;
    for (q = 0; q < 3; q++)
        s += GW[q] * m->len[E] * td_jump(m, w, E, GS[q]) * td_side_products(m, E, a, b, GS[q], kbar, grad);
    return kbar ? -s : s;
}

double td_pair_dirac(const dt2_mesh *m, int a, int b, const double *w, int kbar)
{
    double s = 0;
    int k, c, done[6], nd = 0, i;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * a + k];
        if (f < 0 || !td_has(m, f, b)) continue;
        for (c = 0; c < 3; c++) {
            int E = m->fe[3 * f + c];
            for (i = 0; i < nd && done[i] != E; i++) ;
            if (i < nd) continue;
            done[nd++] = E;
            s += td_line(m, E, a, b, w, kbar, 0);
        }
    }
    return s;
}

double td_h_const(const dt2_mesh *m, int e, const double *ecoef)
{
    double s = 0;
    int k;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * e + k];
        double ux[2], nn[2], S[4], gi[2], gj[2], P[6];
        if (f < 0) continue;
        td_edge_frame(m, f, e, nn, ux);
        td_tensor(ecoef + 3 * e, ux, S);
        td_grad(m, f, m->ev[2 * e], gi); td_grad(m, f, m->ev[2 * e + 1], gj);
        td_face_xy(m, f, P);
        s -= td_area(P) * (gi[0] * (S[0] * gj[0] + S[1] * gj[1]) + gi[1] * (S[2] * gj[0] + S[3] * gj[1]));
    }
    return s;
}

double td_h_mu(const dt2_mesh *m, int e, const double *mu)
{
    double s = 0;
    int k;
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * e + k];
        double gi[2], gj[2];
        if (f < 0) continue;
        td_grad(m, f, m->ev[2 * e], gi); td_grad(m, f, m->ev[2 * e + 1], gj);
        s -= mu[f] * (gi[0] * gj[1] - gi[1] * gj[0]);   /* int s gi x gj = mu_f gi x gj */
    }
    return s;
}

double td_h_dirac(const dt2_mesh *m, int e, const double *w, int kbar)
{
    double s = 0;
    int k, c, done[6], nd = 0, i;
    int vi = m->ev[2 * e], vj = m->ev[2 * e + 1];
    for (k = 0; k < 2; k++) {
        int f = m->ef[2 * e + k];
        if (f < 0) continue;
        for (c = 0; c < 3; c++) {
            int E = m->fe[3 * f + c];
            for (i = 0; i < nd && done[i] != E; i++) ;
            if (i < nd) continue;
            done[nd++] = E;
            s += td_line(m, E, vi, vj, w, kbar, 1);
        }
    }
    return -s;
}
