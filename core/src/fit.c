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

/* dt2_fit_patch_qr's return when lazy and the patch needs the SVD (nothing else is written then). */
#define DT2_FIT_SKIPPED 100

/* 1 when q's design is finite and its R fails dt2_fit_rcond's test |R_jj| > 1e-14 ||R||_F (rcond 0
 * for that reason, not by an overflow). */
static int dt2_fit_r_singular(const dt2_fit_qr *q)
{
    double z = 0.0, nr = 0.0;
    int k, i, j;
    for (k = 0; k < 6 * q->n; k++) z += q->A0[k] * 0.0;   /* NaN if an entry is not finite */
    if (z != 0.0) return 0;
    for (j = 0; j < 6; j++)
        for (i = 0; i <= j; i++) nr += q->A[i + (size_t)j * q->n] * q->A[i + (size_t)j * q->n];
    for (j = 0; j < 6; j++) if (!(fabs(q->A[j + (size_t)j * q->n]) > 1e-14 * sqrt(nr))) return 1;
    return 0;
}

/* dt2_fit_patch, with the Householder QR it used in *qr (when qr != NULL; qr->ok 0 otherwise).
 * alpha NULL (with resid NULL): the patch's geometry only -- rcond and status, no solve.  lazy: a
 * finite design whose Householder R is singular returns DT2_FIT_SKIPPED instead of the SVD fit, which
 * would then fail the growth rule for sure (R_jj <= 1e-14 ||R||_F makes the smallest singular value
 * <= 2.5e-14 of the largest, under dgelss's rank threshold 1e-10: rank < 6, DT2_WARN_ILL_PATCH). */
static int dt2_fit_patch_qr(const dt2_patch *p, const double *alpha, const dt2_tensor_opts *o,
                            dt2_fit *fit, double *resid, dt2_fit_qr *qr, int lazy)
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
        if (fit->rcond == 0.0 && lazy && dt2_fit_r_singular(qr)) return DT2_FIT_SKIPPED;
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
    return dt2_fit_patch_qr(p, alpha, o, fit, resid, NULL, 0);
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
    int r, st, ok = 0, status = DT2_OK, pending = 0;
    if (!o) o = &def;
    if (!is_face && id == o->test_fail_edge)
        return DT2_ERROR(DT2_ERR_NUMERIC, "fit_edge: edge %d: forced failure (test_fail_edge)", id);
    for (r = 1; r <= o->max_rings; r++) {
        int sp = dt2_fit_grow(m, id, is_face, r, o, p);
        if (sp < 0) return sp;
        if (r > 1 && p->rings < r) break;          /* could not grow: capacity or whole mesh */
        /* fewer than 6 edges or a singular R fail the rule whatever the fit (an SVD, dgelss): fitted only
         * if no ring follows; a growth that fails leaves p as this patch (it only appends past the counts) */
        if ((pending = p->ne < 6 && r < o->max_rings)) continue;
        st = dt2_fit_patch_qr(p, alpha, o, fit, resid, qr, r < o->max_rings);
        if ((pending = st == DT2_FIT_SKIPPED)) continue;
        if (st < 0) return st;
        ok = st == DT2_OK && p->ne >= 6 && fit->rcond >= o->rcond_min;
        if (ok) break;
    }
    if (pending && (st = dt2_fit_patch_qr(p, alpha, o, fit, resid, qr, 0)) < 0) return st;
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


/* ---- DT2_FIT_LANES ring-1 fits at once ----
 * The Householder fit of dt2_fit_patch_qr is a chain of dependent sqrt, division and short sums
 * (~11 rows): latency-bound.  Eight patches with the same edge count run side by side, one per
 * lane of GCC vectors (SoA), each lane performing exactly the scalar code's IEEE operations in the
 * same order (no FMA: -std=c11 does not contract), so every result is bitwise the same.  The
 * kernels (fit_lanes.h) are compiled once per instruction set -- AVX-512 F, VL, DQ (8 lanes per register),
 * AVX2 (4 lanes: two bodies), the default target (4 lanes in SSE2 pairs on x86-64) -- and the best
 * one the CPU runs is chosen at run time; all give the same bits. */
#if DT2_FIT_LANES != 8
#error "the lane kernels are written for 8 lanes (one AVX-512 register of doubles)"
#endif
typedef double dt2_v8 __attribute__((vector_size(64)));
typedef long long dt2_m8 __attribute__((vector_size(64)));
typedef double dt2_v4 __attribute__((vector_size(32)));
typedef long long dt2_m4 __attribute__((vector_size(32)));

/* the kernels' lane expressions, for DT2_VINIT (pp, k, kr and alpha are the kernel's) */
#define DT2_H_(l) pp[l]->h
#define DT2_B_(l) alpha[pp[l]->e[kr]]
#define DT2_S0_(l) pp[l]->seg[4 * k]
#define DT2_S1_(l) pp[l]->seg[4 * k + 1]
#define DT2_S2_(l) pp[l]->seg[4 * k + 2]
#define DT2_S3_(l) pp[l]->seg[4 * k + 3]
#define DT2_VINIT8(F) {F(0), F(1), F(2), F(3), F(4), F(5), F(6), F(7)}
#define DT2_VINIT4(F) {F(0), F(1), F(2), F(3)}

/* r[i] (row i, lane l) -> r[l] (lane l, row i): the 8 x 8 and 4 x 4 transposes, by rounds of shuffles */
DT2_INLINE void dt2_v8_transpose(dt2_v8 r[8])
{
    DT2_TRANSPOSE8(dt2_v8, r);
}

DT2_INLINE void dt2_v4_transpose(dt2_v4 r[4])
{
    dt2_v4 t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 2, 6), t1 = __builtin_shufflevector(r[0], r[1], 1, 5, 3, 7);
    dt2_v4 t2 = __builtin_shufflevector(r[2], r[3], 0, 4, 2, 6), t3 = __builtin_shufflevector(r[2], r[3], 1, 5, 3, 7);
    r[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
    r[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
    r[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
    r[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

#if defined(__GNUC__) && defined(__x86_64__)
#define DT2_FIT_X86 1
#include <immintrin.h>
#else
#define DT2_FIT_X86 0
#endif

/* the default target: 4 lanes; SSE2 square roots on x86-64 (correctly rounded, as sqrt), sqrt per
 * lane elsewhere */
#if DT2_FIT_X86
typedef double dt2_v2 __attribute__((vector_size(16)));
DT2_INLINE dt2_v4 dt2_v4_sqrt_base(dt2_v4 x)
{
    dt2_v2 a = __builtin_shufflevector(x, x, 0, 1), b = __builtin_shufflevector(x, x, 2, 3);
    a = (dt2_v2)_mm_sqrt_pd((__m128d)a);
    b = (dt2_v2)_mm_sqrt_pd((__m128d)b);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3);
}
#else
DT2_INLINE dt2_v4 dt2_v4_sqrt_base(dt2_v4 x)
{
    int l;
    for (l = 0; l < 4; l++) x[l] = sqrt(x[l]);
    return x;
}
#endif
#define DT2_L(name) dt2_##name##_base
#define DT2_TGT
#define DT2_SPECIALIZE 0
#define DT2_NL 4
#define DT2_V dt2_v4
#define DT2_VM dt2_m4
#define DT2_VSQRT dt2_v4_sqrt_base
#define DT2_VINIT DT2_VINIT4
#define DT2_VTRANS dt2_v4_transpose
#include "fit_lanes.h"
#undef DT2_L
#undef DT2_TGT
#undef DT2_VSQRT

#if DT2_FIT_X86
#define DT2_TGT __attribute__((target("avx2")))
DT2_INLINE DT2_TGT dt2_v4 dt2_v4_sqrt_avx2(dt2_v4 x)
{
    return (dt2_v4)_mm256_sqrt_pd((__m256d)x);
}
#define DT2_L(name) dt2_##name##_avx2
#define DT2_VSQRT dt2_v4_sqrt_avx2
#include "fit_lanes.h"
#undef DT2_L
#undef DT2_NL
#undef DT2_V
#undef DT2_VM
#undef DT2_VSQRT
#undef DT2_VINIT
#undef DT2_VTRANS
#undef DT2_TGT

/* F, VL and DQ (util.h), as butterfly.c's builders: VL gives the 128/256-bit operations of the
 * transposes and of alpha's gathers the registers 16-31 (tenth pass: the kernel in cache 1.03x) */
#define DT2_TGT DT2_TGT_AVX512
DT2_INLINE DT2_TGT dt2_v8 dt2_v8_sqrt_avx512(dt2_v8 x)
{
    return (dt2_v8)_mm512_sqrt_pd((__m512d)x);
}
#define DT2_L(name) dt2_##name##_avx512
#undef DT2_SPECIALIZE
#define DT2_SPECIALIZE 1
#define DT2_NL 8
#define DT2_V dt2_v8
#define DT2_VM dt2_m8
#define DT2_VSQRT dt2_v8_sqrt_avx512
#define DT2_VINIT DT2_VINIT8
#define DT2_VTRANS dt2_v8_transpose
#include "fit_lanes.h"
#endif

int dt2_fit_isa_best(void)
{
#if DT2_FIT_X86
    if (dt2_cpu_avx512_fvd()) return DT2_ISA_AVX512;
    if (__builtin_cpu_supports("avx2")) return DT2_ISA_AVX2;
#endif
    return DT2_ISA_BASE;
}

int dt2_fit_isa_supported(int isa)
{
    return isa >= DT2_ISA_BASE && isa <= dt2_fit_isa_best();
}

const char *dt2_fit_isa_name(int isa)
{
    static const char *name[] = {"default target (SSE2 on x86-64)", "AVX2", "AVX-512 (F, VL, DQ)"};
    return isa >= DT2_ISA_BASE && isa <= DT2_ISA_AVX512 ? name[isa] : "?";
}

int dt2_fit_lanes_slots(int isa, const dt2_patch *const pp[DT2_FIT_LANES], const unsigned char slot[DT2_FIT_LANES],
                        int out, const double *alpha, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    switch (isa) {
#if DT2_FIT_X86
    case DT2_ISA_AVX512: return dt2_fit_avx512(pp, slot, out, alpha, fit, resid, qr);
    case DT2_ISA_AVX2: return dt2_fit_avx2(pp, slot, out, alpha, fit, resid, qr);
#endif
    default: return dt2_fit_base(pp, slot, out, alpha, fit, resid, qr);
    }
}

int dt2_fit_lanes_isa(int isa, const dt2_patch *const pp[DT2_FIT_LANES], int out, const double *alpha,
                      dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    static const unsigned char id[DT2_FIT_LANES] = {0, 1, 2, 3, 4, 5, 6, 7};
    return dt2_fit_lanes_slots(isa, pp, id, out, alpha, fit, resid, qr);
}

void dt2_fit_qr_adjoint_isa(int isa, const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    switch (isa) {
#if DT2_FIT_X86
    case DT2_ISA_AVX512: dt2_adj_avx512(q, cnt, Y, G); return;
    case DT2_ISA_AVX2: dt2_adj_avx2(q, cnt, Y, G); return;
#endif
    default: dt2_adj_base(q, cnt, Y, G);
    }
}

void dt2_fit_qr_adjoint_lanes(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    dt2_fit_qr_adjoint_isa(dt2_fit_isa_best(), q, cnt, Y, G);
}

int dt2_fit_lanes_unfold(const dt2_mesh *m, int id0, int cnt, int is_face, const dt2_tensor_opts *o,
                         dt2_patch *p, int *common)
{
    int l, left = 0, built;
    *common = 0;
    if (o->driver != DT2_FIT_HOUSEHOLDER) return 0;
    if ((built = dt2_patches_ring1(m, is_face, id0, cnt, p)) < 0) return 0;   /* the scalar rule raises its error */
    for (l = 0; l < cnt; l++) {
        int id = id0 + l;
        if (!is_face && id == o->test_fail_edge) p[l].ne = -1, built &= ~(1 << l);   /* the scalar rule raises its error */
        if (p[l].ne >= 6 && p[l].ne <= DT2_FIT_LANES_MAXE && p[l].h > 0) left |= 1 << l;
    }
    *common = left & built;                         /* one edge count (13 or 9) */
    return left;
}

void dt2_fit_lanes_unfold_block(const dt2_mesh *m, int id0, int cnt, int is_face, const dt2_tensor_opts *o,
                                dt2_patch *p, uint64_t *left, uint64_t *common)
{
    int j, c, l;
    *left = *common = 0;
    for (j = 0; j * DT2_FIT_LANES < cnt; j++) {
        int k = j * DT2_FIT_LANES, n = cnt - k < DT2_FIT_LANES ? cnt - k : DT2_FIT_LANES;
        l = dt2_fit_lanes_unfold(m, id0 + k, n, is_face, o, p + k, &c);
        *left |= (uint64_t)l << k;
        *common |= (uint64_t)c << k;
    }
}

/* The lanes of one kernel call: pp[l] = p + slot[l], out the first k; the lanes past k repeat the
 * first (not written).  Adds the slots dt2_fit_rule_qr accepts to *done. */
static void dt2_fit_lanes_call(int isa, const dt2_patch *p, unsigned char slot[DT2_FIT_LANES], int k,
                               const double *alpha, const dt2_tensor_opts *o, dt2_fit *fit, double *resid,
                               dt2_fit_qr *qr, uint64_t *done)
{
    const dt2_patch *pp[DT2_FIT_LANES];
    int l, bad;
    for (l = 0; l < DT2_FIT_LANES; l++) {
        if (l >= k) slot[l] = slot[0];
        pp[l] = p + slot[l];
    }
    bad = dt2_fit_lanes_slots(isa, pp, slot, (1 << k) - 1, alpha, fit, resid, qr);
    for (l = 0; l < k; l++)                         /* dt2_fit_rule_qr's acceptance of ring 1 */
        if (!(bad >> l & 1) && fit[slot[l]].rcond >= o->rcond_min) *done |= (uint64_t)1 << slot[l];
}

uint64_t dt2_fit_lanes_fit(const dt2_patch *p, uint64_t left, uint64_t common, const double *alpha,
                           const dt2_tensor_opts *o, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    unsigned char ord[64], slot[DT2_FIT_LANES];
    int at[DT2_FIT_LANES_MAXE + 2] = {0}, n, i, j, k, l, tot, isa = dt2_fit_isa_best();
    uint64_t done = 0, q, all = (1 << DT2_FIT_LANES) - 1;
    for (j = 0; j < 64; j += DT2_FIT_LANES)         /* groups the builders made whole: as they are */
        if ((common >> j & all) == all) {
            for (l = 0; l < DT2_FIT_LANES; l++) slot[l] = (unsigned char)(j + l);
            dt2_fit_lanes_call(isa, p, slot, DT2_FIT_LANES, alpha, o, fit, resid, qr, &done);
            left &= ~(all << j);
        }
    /* the other slots by edge count (a counting sort: at[n] is where count n starts in ord), then
     * DT2_FIT_LANES of one count per call */
    tot = __builtin_popcountll(left);
    for (q = left; q; q &= q - 1) at[p[__builtin_ctzll(q)].ne + 1]++;
    for (n = 1; n <= DT2_FIT_LANES_MAXE + 1; n++) at[n] += at[n - 1];
    for (q = left; q; q &= q - 1) ord[at[p[__builtin_ctzll(q)].ne]++] = (unsigned char)__builtin_ctzll(q);
    for (i = 0; i < tot; i += k) {
        for (k = 1; k < DT2_FIT_LANES && i + k < tot && p[ord[i + k]].ne == p[ord[i]].ne; k++) ;
        for (l = 0; l < k; l++) slot[l] = ord[i + l];
        dt2_fit_lanes_call(isa, p, slot, k, alpha, o, fit, resid, qr, &done);
    }
    return done;
}

int dt2_fit_rule_lanes(const dt2_mesh *m, int id0, int cnt, int is_face, const double *alpha,
                       const dt2_tensor_opts *o, dt2_patch *p, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    int common, left = dt2_fit_lanes_unfold(m, id0, cnt, is_face, o, p, &common);
    return (int)dt2_fit_lanes_fit(p, (uint64_t)left, (uint64_t)common, alpha, o, fit, resid, qr);
}
