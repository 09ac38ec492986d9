/* fit.c: least-squares fit of v1 dx + v2 dy + v3(x dx+y dy) + v4(y dx+x dy) + v5(x dx-y dy) + v6(y dx-x dy) to a patch. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "whitney.h"
#include "fit.h"

/* Design matrix (column-major, leading dimension n = p->ne) in the frame
 * scaled by 1/h: row k holds the integrals of the six basis 1-forms along
 * edge k, exact by the midpoint rule since each basis form is linear. */
void dt2_fit_design(const dt2_patch *p, double *A)
{
    int n = p->ne, k;
    double s = 1.0 / p->h;
    for (k = 0; k < n; k++) {
        const double *g = p->seg + 4 * k;
        double mx = 0.5 * (g[0] + g[2]) * s, my = 0.5 * (g[1] + g[3]) * s;
        double dx = (g[2] - g[0]) * s, dy = (g[3] - g[1]) * s;
        A[k] = dx;
        A[k + n] = dy;
        A[k + 2 * n] = mx * dx + my * dy;
        A[k + 3 * n] = my * dx + mx * dy;
        A[k + 4 * n] = mx * dx - my * dy;
        A[k + 5 * n] = my * dx - mx * dy;
    }
}

/* 1 / (||R||_F ||R^-1||_F) of the 6 x 6 upper triangle R (column-major), 0 if R is singular. */
static double dt2_fit_rcond(const double R[36])
{
    double Ri[36], nr = 0.0, ni = 0.0;
    int i, j, k;
    for (j = 0; j < 36; j++) nr += R[j] * R[j];
    for (j = 0; j < 6; j++) if (!(fabs(R[j + 6 * j]) > 1e-14 * sqrt(nr))) return 0.0;
    memset(Ri, 0, sizeof Ri);                       /* R^-1, column by column */
    for (j = 0; j < 6; j++) {
        for (i = j; i >= 0; i--) {
            double t = i == j ? 1.0 : 0.0;
            for (k = i + 1; k <= j; k++) t -= R[i + 6 * k] * Ri[k + 6 * j];
            Ri[i + 6 * j] = t / R[i + 6 * i];
            ni += Ri[i + 6 * j] * Ri[i + 6 * j];
        }
    }
    return 1.0 / sqrt(nr * ni);
}

/* Householder QR of q->A (n x 6, n >= 6) in place.  Returns its rcond (dt2_fit_rcond). */
static double dt2_fit_qr_factor(dt2_fit_qr *q)
{
    double *A = q->A, R[36];
    int n = q->n, i, j, k;
    for (j = 0; j < 6; j++) {
        double *a = A + (size_t)j * n, x0 = a[j], xn = 0.0, nrm, beta, tau, sc, t;
        q->tau[j] = 0.0;
        for (i = j + 1; i < n; i++) xn += a[i] * a[i];
        if (xn == 0.0) continue;                    /* already triangular in this column */
        nrm = sqrt(x0 * x0 + xn);
        beta = x0 > 0 ? -nrm : nrm;
        tau = (beta - x0) / beta;
        sc = 1.0 / (x0 - beta);
        for (i = j + 1; i < n; i++) a[i] *= sc;     /* v = (1, a[j+1..n-1]) */
        a[j] = beta;
        for (k = j + 1; k < 6; k++) {
            double *c = A + (size_t)k * n;
            t = c[j];
            for (i = j + 1; i < n; i++) t += a[i] * c[i];
            t *= tau;
            c[j] -= t;
            for (i = j + 1; i < n; i++) c[i] -= t * a[i];
        }
        q->tau[j] = tau;
    }
    for (j = 0; j < 6; j++)
        for (i = 0; i < 6; i++) R[i + 6 * j] = i <= j ? A[i + (size_t)j * n] : 0.0;
    return dt2_fit_rcond(R);
}

/* x := H_j x, H_j = I - tau_j v_j v_j^t (reflector j of q). */
static void dt2_fit_reflect(const dt2_fit_qr *q, int j, double *x)
{
    const double *a = q->A + (size_t)j * q->n;
    double t = x[j];
    int i, n = q->n;
    if (q->tau[j] == 0.0) return;
    for (i = j + 1; i < n; i++) t += a[i] * x[i];
    t *= q->tau[j];
    x[j] -= t;
    for (i = j + 1; i < n; i++) x[i] -= t * a[i];
}

void dt2_fit_qr_solve(const dt2_fit_qr *q, double *b, double w[6])
{
    int i, j, k;
    for (j = 0; j < 6; j++) dt2_fit_reflect(q, j, b);   /* Q^t b = H_5 .. H_0 b */
    for (i = 5; i >= 0; i--) {                      /* back substitution */
        double t = b[i];
        for (k = i + 1; k < 6; k++) t -= q->A[i + (size_t)k * q->n] * w[k];
        w[i] = t / q->A[i + (size_t)i * q->n];
    }
}

/* dt2_fit_patch, with the Householder QR it used in *qr (when qr != NULL; qr->ok 0 otherwise).
 * alpha NULL (with resid NULL): the patch's geometry only -- rcond and status, no solve. */
static int dt2_fit_patch_qr(const dt2_patch *p, const double *alpha, const dt2_tensor_opts *o,
                            dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    dt2_fit_qr local;
    double *A0, *A, b[DT2_PATCH_MAXE + 6], w[6] = {0};
    double h2;
    int n, k, j, status = DT2_OK, drv = o ? o->driver : DT2_FIT_HOUSEHOLDER;
    if (!p || !fit || (!alpha && resid) || p->ne < 1 || p->ne > DT2_PATCH_MAXE || !(p->h > 0))
        return DT2_ERROR(DT2_ERR_ARG, "fit_patch: bad argument");
    if (drv < DT2_FIT_HOUSEHOLDER || drv > DT2_FIT_DGELSS)
        return DT2_ERROR(DT2_ERR_ARG, "fit_patch: unknown driver %d", drv);
    if (!qr) qr = &local;
    n = qr->n = p->ne;
    qr->ok = 0;
    A = qr->A; A0 = qr->A0;
    dt2_fit_design(p, A0);
    memcpy(A, A0, sizeof(double) * 6 * (size_t)n);
    for (k = 0; k < n; k++) b[k] = alpha ? alpha[p->e[k]] : 0.0;
    for (k = n; k < n + 6; k++) b[k] = 0.0;
    fit->rcond = 0.0;
    if (n >= 6 && drv == DT2_FIT_HOUSEHOLDER) {
        fit->rcond = dt2_fit_qr_factor(qr);
        if (fit->rcond == 0.0) drv = DT2_FIT_DGELSS;
        else {
            if (alpha) dt2_fit_qr_solve(qr, b, w);
            qr->ok = 1;
        }
    } else if (n >= 6 && drv == DT2_FIT_DGELS) {
        double work[64 * 6 + 64];
        lapack_int iw[6];
        int info = (int)LAPACKE_dgels_work(LAPACK_COL_MAJOR, 'N', n, 6, 1, A, n, b, n,
                                           work, (lapack_int)(sizeof work / sizeof work[0]));
        double rc = 0.0;
        if (info == 0) info = (int)LAPACKE_dtrcon_work(LAPACK_COL_MAJOR, '1', 'U', 'N', 6, A, n, &rc, work, iw);
        if (info != 0 || !(rc > 1e-14)) drv = DT2_FIT_DGELSS;
        else { fit->rcond = rc; memcpy(w, b, sizeof w); }
    } else drv = DT2_FIT_DGELSS;
    if (drv == DT2_FIT_DGELSS) {                   /* SVD; minimum norm when rank deficient */
        double s[6], work[2048], *bb = b;
        lapack_int rank = 0, ldb = n > 6 ? n : 6;
        int info;
        memcpy(A, A0, sizeof(double) * 6 * (size_t)n);
        for (k = 0; k < n; k++) bb[k] = alpha ? alpha[p->e[k]] : 0.0;
        info = (int)LAPACKE_dgelss_work(LAPACK_COL_MAJOR, n, 6, 1, A, n, bb, ldb, s, 1e-10, &rank,
                                        work, (lapack_int)(sizeof work / sizeof work[0]));
        if (info != 0) return DT2_ERROR(DT2_ERR_NUMERIC, "fit_patch: dgelss failed (info %d)", info);
        memcpy(w, bb, sizeof w);
        fit->rcond = (n >= 6 && s[0] > 0) ? s[5] / s[0] : 0.0;
        if (rank < 6) status = DT2_WARN_ILL_PATCH;
    }
    if (resid)
        for (k = 0; k < n; k++) {
            double t = alpha[p->e[k]];
            for (j = 0; j < 6; j++) t -= A0[k + (size_t)j * n] * w[j];
            resid[k] = t;
        }
    h2 = p->h * p->h;
    fit->v[0] = w[0] / p->h; fit->v[1] = w[1] / p->h;
    for (j = 2; j < 6; j++) fit->v[j] = w[j] / h2;
    fit->rings = p->rings;
    fit->grown = p->rings > 1;
    return status;
}

int dt2_fit_patch(const dt2_patch *p, const double *alpha, const dt2_tensor_opts *o,
                  dt2_fit *fit, double *resid)
{
    if (!alpha) return DT2_ERROR(DT2_ERR_ARG, "fit_patch: bad argument");
    return dt2_fit_patch_qr(p, alpha, o, fit, resid, NULL);
}

/* One patch of the growth rule o->growth (DT2_GROW_*). */
static int dt2_fit_grow(const dt2_mesh *m, int id, int is_face, int r, const dt2_tensor_opts *o,
                        dt2_patch *p)
{
    switch (o->growth) {
    case DT2_GROW_RINGS: return is_face ? dt2_patch_face(m, id, r, p) : dt2_patch_edge(m, id, r, p);
    case DT2_GROW_EDGES:
        return is_face ? dt2_patch_face_grow(m, id, r, DT2_GROW_EDGES, p) : dt2_patch_edge_grow(m, id, r, DT2_GROW_EDGES, p);
    default: return DT2_ERROR(DT2_ERR_ARG, "fit: unknown patch growth rule %d", o->growth);
    }
}

/* The boundary/ill-conditioning rule shared by edge and face fits. */
int dt2_fit_rule_qr(const dt2_mesh *m, int id, int is_face, const double *alpha, const dt2_tensor_opts *o,
                    dt2_patch *p, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    dt2_tensor_opts def = DT2_TENSOR_OPTS_INIT;
    int r, st, ok = 0, status = DT2_OK;
    if (!o) o = &def;
    if (!is_face && id == o->test_fail_edge)
        return DT2_ERROR(DT2_ERR_NUMERIC, "fit_edge: edge %d: forced failure (test_fail_edge)", id);
    for (r = 1; r <= o->max_rings; r++) {
        int sp = dt2_fit_grow(m, id, is_face, r, o, p);
        if (sp < 0) return sp;
        if (r > 1 && p->rings < r) break;          /* could not grow: capacity or whole mesh */
        st = dt2_fit_patch_qr(p, alpha, o, fit, resid, qr);
        if (st < 0) return st;
        ok = st == DT2_OK && p->ne >= 6 && fit->rcond >= o->rcond_min;
        if (ok) break;
    }
    if (!ok) status = DT2_WARN_ILL_PATCH;
    return status;
}

int dt2_fit_edge(const dt2_mesh *m, int e, const double *alpha, const dt2_tensor_opts *o,
                 dt2_patch *p, dt2_fit *fit, double *resid)
{
    if (!m || !alpha || !p || !fit || e < 0 || e >= m->ne)
        return DT2_ERROR(DT2_ERR_ARG, "fit_edge: bad argument");
    return dt2_fit_rule_qr(m, e, 0, alpha, o, p, fit, resid, NULL);
}

int dt2_fit_face(const dt2_mesh *m, int f, const double *alpha, const dt2_tensor_opts *o,
                 dt2_patch *p, dt2_fit *fit, double *resid)
{
    if (!m || !alpha || !p || !fit || f < 0 || f >= m->nf)
        return DT2_ERROR(DT2_ERR_ARG, "fit_face: bad argument");
    return dt2_fit_rule_qr(m, f, 1, alpha, o, p, fit, resid, NULL);
}


/* ---- four ring-1 fits at once ----
 * The Householder fit of dt2_fit_patch_qr is a chain of dependent sqrt, division and short sums
 * (~11 rows): latency-bound.  Four patches with the same edge count run here side by side, one
 * per lane of a GCC vector (SoA), each lane performing exactly the scalar code's IEEE operations
 * in the same order (no FMA: -std=c11 does not contract), so every result is bitwise the same. */
typedef double dt2_v4 __attribute__((vector_size(32)));
typedef long long dt2_m4 __attribute__((vector_size(32)));

#define DT2_INLINE static inline __attribute__((always_inline))
DT2_INLINE dt2_v4 dt2_v4_sqrt(dt2_v4 x)
{
    int l;
    for (l = 0; l < DT2_FIT_LANES; l++) x[l] = sqrt(x[l]);
    return x;
}

/* (m ? a : b) lane by lane, m from a vector comparison (all bits set or clear). */
DT2_INLINE dt2_v4 dt2_v4_select(dt2_m4 m, dt2_v4 a, dt2_v4 b)
{
    return (dt2_v4)(((dt2_m4)a & m) | ((dt2_m4)b & ~m));
}

DT2_INLINE int dt2_m4_bits(dt2_m4 m)
{
    int l, r = 0;
    for (l = 0; l < DT2_FIT_LANES; l++) r |= (m[l] != 0) << l;
    return r;
}

/* The Householder branch of dt2_fit_patch_qr on the patches pp[0..3] (same ne = n in [6,
 * DT2_FIT4_MAXE]); lane l's outputs go to fit[l], resid + l * DT2_PATCH_MAXE (resid, alpha not
 * NULL) and qr[l] (qr not NULL).  Returns the lanes whose fit is not that branch's plain case
 * (a column already reduced, or R singular: the scalar code goes other ways); their outputs are
 * not valid. */
DT2_INLINE int dt2_fit4_body(const dt2_patch *const pp[DT2_FIT_LANES], const double *alpha, dt2_fit *fit,
                             double *resid, dt2_fit_qr *qr)
{
    /* A's column 6 is b: Q^t b = H_5 .. H_0 b is the reflectors' update of a seventh column, the
     * same operations as dt2_fit_reflect's, done along with the others */
    dt2_v4 zero = {0.0, 0.0, 0.0, 0.0}, one = zero + 1.0, xn = zero;
    dt2_v4 A0[6 * DT2_FIT4_MAXE], A[7 * DT2_FIT4_MAXE], b0[DT2_FIT4_MAXE], *b;
    dt2_v4 tau[6], w[6], R[36], Ri[36], s, h;
    dt2_v4 nr = zero, ni = zero, thr, rc, h2;
    int n = pp[0]->ne, i, j, k, l, bad = 0;
    if (n < 6 || n > DT2_FIT4_MAXE) return (1 << DT2_FIT_LANES) - 1;
    b = A + 6 * n;
    {
        dt2_v4 t = {pp[0]->h, pp[1]->h, pp[2]->h, pp[3]->h};
        h = t;
        s = 1.0 / h;
    }
    for (k = 0; k < n; k++) {                       /* dt2_fit_design */
        /* lanes assembled in registers (lane-by-lane stores would stall the vector loads) */
        const double *q0 = pp[0]->seg + 4 * k, *q1 = pp[1]->seg + 4 * k, *q2 = pp[2]->seg + 4 * k,
                     *q3 = pp[3]->seg + 4 * k;
        dt2_v4 g0 = {q0[0], q1[0], q2[0], q3[0]}, g1 = {q0[1], q1[1], q2[1], q3[1]};
        dt2_v4 g2 = {q0[2], q1[2], q2[2], q3[2]}, g3 = {q0[3], q1[3], q2[3], q3[3]}, mx, my, dx, dy;
        if (alpha) {
            dt2_v4 t = {alpha[pp[0]->e[k]], alpha[pp[1]->e[k]], alpha[pp[2]->e[k]], alpha[pp[3]->e[k]]};
            b0[k] = t;
        } else b0[k] = zero;
        mx = 0.5 * (g0 + g2) * s; my = 0.5 * (g1 + g3) * s;
        dx = (g2 - g0) * s; dy = (g3 - g1) * s;
        A[k] = A0[k] = dx;
        A[k + n] = A0[k + n] = dy;
        A[k + 2 * n] = A0[k + 2 * n] = mx * dx + my * dy;
        A[k + 3 * n] = A0[k + 3 * n] = my * dx + mx * dy;
        A[k + 4 * n] = A0[k + 4 * n] = mx * dx - my * dy;
        A[k + 5 * n] = A0[k + 5 * n] = my * dx - mx * dy;
        b[k] = b0[k];
    }
    /* the loops over the 6 columns are unrolled so that the sums stay in registers */
#pragma GCC unroll 6
    for (j = 0; j < 6; j++) {                       /* dt2_fit_qr_factor */
        dt2_v4 *a = A + j * n, x0 = a[j], nrm, beta, tj, sc, t[7];
        if (j == 0)                                 /* later columns: summed by the previous update */
            for (i = j + 1; i < n; i++) xn += a[i] * a[i];
        bad |= dt2_m4_bits(xn == zero);
        nrm = dt2_v4_sqrt(x0 * x0 + xn);
        beta = dt2_v4_select(x0 > zero, -nrm, nrm);
        tj = (beta - x0) / beta;
        bad |= dt2_m4_bits(tj == zero);             /* never (|tj| >= 1), as the scalar reflector tests it */
        sc = 1.0 / (x0 - beta);
        for (i = j + 1; i < n; i++) a[i] *= sc;
        a[j] = beta;
        /* the columns' dot products are independent: one pass over the rows, each sum in its order */
#pragma GCC unroll 7
        for (k = j + 1; k < 7; k++) t[k] = A[j + k * n];
        for (i = j + 1; i < n; i++)
#pragma GCC unroll 7
            for (k = j + 1; k < 7; k++) t[k] += a[i] * A[i + k * n];
        xn = zero;
#pragma GCC unroll 7
        for (k = j + 1; k < 7; k++) {
            dt2_v4 *c = A + k * n;
            t[k] *= tj;
            c[j] -= t[k];
            if (k == j + 1 && j < 5) {              /* and the next column's sum of squares, in its order */
                c[j + 1] -= t[k] * a[j + 1];
                for (i = j + 2; i < n; i++) { c[i] -= t[k] * a[i]; xn += c[i] * c[i]; }
            } else
                for (i = j + 1; i < n; i++) c[i] -= t[k] * a[i];
        }
        tau[j] = tj;
    }
    for (j = 0; j < 6; j++)                         /* dt2_fit_rcond; the zeros below R's diagonal add nothing */
        for (i = 0; i <= j; i++) { R[i + 6 * j] = A[i + j * n]; nr += R[i + 6 * j] * R[i + 6 * j]; }
    thr = 1e-14 * dt2_v4_sqrt(nr);
    for (j = 0; j < 6; j++) bad |= ~dt2_m4_bits(R[7 * j] > thr) & ~dt2_m4_bits(-R[7 * j] > thr) & 15;
#pragma GCC unroll 6
    for (j = 0; j < 6; j++)
#pragma GCC unroll 6
        for (i = j; i >= 0; i--) {
            dt2_v4 t = i == j ? one : zero;
#pragma GCC unroll 6
            for (k = i + 1; k <= j; k++) t -= R[i + 6 * k] * Ri[k + 6 * j];
            Ri[i + 6 * j] = t / R[7 * i];
            ni += Ri[i + 6 * j] * Ri[i + 6 * j];
        }
    rc = 1.0 / dt2_v4_sqrt(nr * ni);
    for (j = 0; j < 6; j++) w[j] = zero;
    if (alpha) {                                    /* dt2_fit_qr_solve: b is Q^t b already */
#pragma GCC unroll 6
        for (i = 5; i >= 0; i--) {
            dt2_v4 t = b[i];
#pragma GCC unroll 6
            for (k = i + 1; k < 6; k++) t -= A[i + k * n] * w[k];
            w[i] = t / A[i + i * n];
        }
    }
    h2 = h * h;
    for (l = 0; l < DT2_FIT_LANES; l++) {
        dt2_fit *f = fit + l;
        if (bad >> l & 1) continue;
        f->rcond = rc[l];
        f->v[0] = w[0][l] / h[l]; f->v[1] = w[1][l] / h[l];
        for (j = 2; j < 6; j++) f->v[j] = w[j][l] / h2[l];
        f->rings = pp[l]->rings;
        f->grown = pp[l]->rings > 1;
        if (qr) {
            dt2_fit_qr *q = qr + l;
            q->n = n; q->ok = 1;
            for (k = 0; k < 6 * n; k++) { q->A0[k] = A0[k][l]; q->A[k] = A[k][l]; }
            for (j = 0; j < 6; j++) q->tau[j] = tau[j][l];
        }
    }
    if (alpha && resid)
        for (k = 0; k < n; k++) {                   /* the residual */
            dt2_v4 t = b0[k];
#pragma GCC unroll 6
            for (j = 0; j < 6; j++) t -= A0[k + j * n] * w[j];
            for (l = 0; l < DT2_FIT_LANES; l++) resid[(size_t)l * DT2_PATCH_MAXE + k] = t[l];
        }
    return bad;
}

/* The kernel compiled twice: for AVX2, where the 4-lane vectors are native (GCC splits them into
 * pairs of SSE2 registers otherwise, through memory), and for any x86-64; chosen at run time.
 * Both perform the same IEEE operations (AVX2 brings no FMA), so the results do not depend on
 * the machine. */
#if defined(__GNUC__) && defined(__x86_64__)
__attribute__((target("avx2"))) static int dt2_fit4_avx2(const dt2_patch *const pp[DT2_FIT_LANES],
                                                         const double *alpha, dt2_fit *fit, double *resid,
                                                         dt2_fit_qr *qr)
{
    return dt2_fit4_body(pp, alpha, fit, resid, qr);
}
#endif

static int dt2_fit4_householder(const dt2_patch *const pp[DT2_FIT_LANES], const double *alpha, dt2_fit *fit,
                                double *resid, dt2_fit_qr *qr)
{
#if defined(__GNUC__) && defined(__x86_64__)
    if (__builtin_cpu_supports("avx2")) return dt2_fit4_avx2(pp, alpha, fit, resid, qr);
#endif
    return dt2_fit4_body(pp, alpha, fit, resid, qr);
}

/* g = Q [R^-T y; 0] (forward substitution with R^t, then H_5 .. H_0 as dt2_fit_reflect applies
 * them) of cnt <= 4 vectors y side by side, one per lane: each lane the operations of one vector
 * alone, in order. */
DT2_INLINE void dt2_adj4_body(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    dt2_v4 g[DT2_PATCH_MAXE], zero = {0.0, 0.0, 0.0, 0.0};
    int n = q->n, i, j, k, l;
    for (i = 0; i < 6; i++) {                       /* forward substitution with R^t */
        dt2_v4 t;
        for (l = 0; l < DT2_FIT_LANES; l++) t[l] = l < cnt ? Y[6 * l + i] : 0.0;
        for (k = 0; k < i; k++) t -= q->A[k + (size_t)i * n] * g[k];
        g[i] = t / q->A[i + (size_t)i * n];
    }
    for (i = 6; i < n; i++) g[i] = zero;
    for (j = 5; j >= 0; j--) {                      /* Q = H_0 .. H_5 (dt2_fit_reflect) */
        const double *a = q->A + (size_t)j * n;
        dt2_v4 t = g[j];
        if (q->tau[j] == 0.0) continue;
        for (i = j + 1; i < n; i++) t += a[i] * g[i];
        t *= q->tau[j];
        g[j] -= t;
        for (i = j + 1; i < n; i++) g[i] -= t * a[i];
    }
    for (l = 0; l < cnt; l++)
        for (i = 0; i < n; i++) G[(size_t)l * DT2_PATCH_MAXE + i] = g[i][l];
}

#if defined(__GNUC__) && defined(__x86_64__)
__attribute__((target("avx2"))) static void dt2_adj4_avx2(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    dt2_adj4_body(q, cnt, Y, G);
}
#endif

void dt2_fit_qr_adjoint4(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
#if defined(__GNUC__) && defined(__x86_64__)
    if (__builtin_cpu_supports("avx2")) { dt2_adj4_avx2(q, cnt, Y, G); return; }
#endif
    dt2_adj4_body(q, cnt, Y, G);
}

int dt2_fit_rule4(const dt2_mesh *m, int id0, int cnt, int is_face, const double *alpha, const dt2_tensor_opts *o,
                  dt2_patch *p, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    const dt2_patch *pp[DT2_FIT_LANES];
    int l, k, n = -1, best = 0, act = 0, bad;
    if (o->driver != DT2_FIT_HOUSEHOLDER || cnt < 2) return 0;
    for (l = 0; l < cnt; l++) {
        int id = id0 + l;
        if (dt2_fit_grow(m, id, is_face, 1, o, p + l) < 0) return 0;
        if (!is_face && id == o->test_fail_edge) p[l].ne = -1;   /* the scalar rule raises its error */
    }
    for (l = 0; l < cnt; l++) {                     /* the most frequent batchable edge count */
        int c = 0, nl = p[l].ne;
        if (nl < 6 || nl > DT2_FIT4_MAXE || !(p[l].h > 0)) continue;
        for (k = 0; k < cnt; k++) c += p[k].ne == nl;
        if (c > best) { best = c; n = nl; }
    }
    if (best < 2) return 0;
    for (l = 0; l < cnt; l++) if (p[l].ne == n) act |= 1 << l;
    for (l = 0; l < DT2_FIT_LANES; l++) pp[l] = l < cnt && (act >> l & 1) ? p + l : p + __builtin_ctz(act);
    bad = dt2_fit4_householder(pp, alpha, fit, resid, qr);
    act &= ~bad;
    for (l = 0; l < cnt; l++)                       /* dt2_fit_rule_qr's acceptance of ring 1 */
        if ((act >> l & 1) && !(fit[l].rcond >= o->rcond_min)) act &= ~(1 << l);
    return act;
}
