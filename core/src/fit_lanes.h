/* fit_lanes.h: the lane kernels of fit.c -- DT2_FIT_LANES ring-1 Householder fits side by side, and
 * a patch's adjoints side by side -- included by fit.c once per instruction set (never elsewhere),
 * with these defined:
 *   DT2_L(name)    the set's function names
 *   DT2_TGT        the set's target attribute (a per-function attribute: clang ignores #pragma GCC target)
 *   DT2_NL         lanes of the native vector (8 AVX-512, 4 AVX2 and the default target)
 *   DT2_V, DT2_VM  GCC vectors of DT2_NL doubles / 64-bit masks
 *   DT2_VSQRT(x)   lane-wise IEEE square root (correctly rounded, as sqrt)
 *   DT2_VINIT(F)   the vector {F(0), .., F(DT2_NL - 1)}
 *   DT2_VTRANS(r)  r[i][l] -> r[l][i], i, l < DT2_NL
 *   DT2_SPECIALIZE 1: copies of the kernel for 13, 12 and 9 edges (constant n), 0: none
 * A body fits DT2_NL patches; the entry runs DT2_FIT_LANES / DT2_NL bodies.  Every lane performs the
 * scalar code's IEEE operations in its order (fit.c: -std=c11, no FMA contraction), so every
 * instruction set gives the same bits. */

#define DT2_VALL ((1 << DT2_NL) - 1)
#define DT2_SEGROWS (DT2_NL / 4)                    /* segment rows (4 doubles) per lane vector */

DT2_INLINE DT2_TGT DT2_V DT2_L(select)(DT2_VM m, DT2_V a, DT2_V b)   /* (m ? a : b), m all bits set or clear */
{
    return (DT2_V)(((DT2_VM)a & m) | ((DT2_VM)b & ~m));
}

DT2_INLINE DT2_TGT int DT2_L(bits)(DT2_VM m)
{
    int l, r = 0;
    for (l = 0; l < DT2_NL; l++) r |= (m[l] != 0) << l;
    return r;
}

/* The Householder branch of dt2_fit_patch_qr on the patches pp[0..DT2_NL-1] (same ne = n in [6,
 * DT2_FIT_LANES_MAXE]); lane l's outputs go to slot s = slot[l]: fit[s], resid + s * DT2_PATCH_MAXE
 * (resid, alpha not NULL) and qr[s] (qr not NULL), for the lanes l of the mask out only.  Returns the lanes whose fit
 * is not that branch's plain case (a column already reduced, or R singular: the scalar code goes
 * other ways); their outputs are not valid.  Inlined with n a constant for the common edge counts
 * (the loops then unroll). */
DT2_INLINE DT2_TGT int DT2_L(fit_n)(const dt2_patch *const *pp, const unsigned char *slot, int n, int out,
                                    const double *alpha, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    /* A's column 6 is b: Q^t b = H_5 .. H_0 b is the reflectors' update of a seventh column, the
     * same operations as dt2_fit_reflect's, done along with the others */
    DT2_V zero = {0.0}, one = zero + 1.0, xn = zero;
    DT2_V A0[6 * DT2_FIT_LANES_MAXE], A[7 * DT2_FIT_LANES_MAXE], b0[DT2_FIT_LANES_MAXE], *b;
    DT2_V tau[6], w[6], R[36], Ri[36], s, h;
    DT2_V nr = zero, ni = zero, thr, rc, h2;
    DT2_VM badv = {0};
    int i, j, k, l, bad;
    b = A + 6 * n;
    h = (DT2_V)DT2_VINIT(DT2_H_);
    s = 1.0 / h;
    for (k = 0; k < n; k += DT2_SEGROWS) {          /* dt2_fit_design, DT2_SEGROWS rows per transpose */
        DT2_V g[DT2_NL];
        int r, nrow = k + DT2_SEGROWS <= n ? DT2_SEGROWS : n - k;
        if (nrow == DT2_SEGROWS) {                  /* lane l's rows k.. in g[l], transposed */
            for (l = 0; l < DT2_NL; l++) memcpy(g + l, pp[l]->seg + 4 * k, sizeof g[l]);
            DT2_VTRANS(g);
        } else {                                    /* the last row alone (g past 4: not read) */
            g[0] = (DT2_V)DT2_VINIT(DT2_S0_); g[1] = (DT2_V)DT2_VINIT(DT2_S1_);
            g[2] = (DT2_V)DT2_VINIT(DT2_S2_); g[3] = (DT2_V)DT2_VINIT(DT2_S3_);
            for (l = 4; l < DT2_NL; l++) g[l] = zero;
        }
        /* both rows of a transpose in one body: their loads, products and stores interleave
         * (eleventh pass: 13 edges 0.94x, 9 edges 0.97x) */
#pragma GCC unroll 2
        for (r = 0; r < nrow; r++) {
            int kr = k + r;
            DT2_V g0 = g[4 * r], g1 = g[4 * r + 1], g2 = g[4 * r + 2], g3 = g[4 * r + 3], mx, my, dx, dy;
            if (alpha) {
                DT2_V t = DT2_VINIT(DT2_B_);
                b0[kr] = t;
            } else b0[kr] = zero;
            mx = 0.5 * (g0 + g2) * s; my = 0.5 * (g1 + g3) * s;
            dx = (g2 - g0) * s; dy = (g3 - g1) * s;
            A[kr] = A0[kr] = dx;
            A[kr + n] = A0[kr + n] = dy;
            A[kr + 2 * n] = A0[kr + 2 * n] = mx * dx + my * dy;
            A[kr + 3 * n] = A0[kr + 3 * n] = my * dx + mx * dy;
            A[kr + 4 * n] = A0[kr + 4 * n] = mx * dx - my * dy;
            A[kr + 5 * n] = A0[kr + 5 * n] = my * dx - mx * dy;
            b[kr] = b0[kr];
        }
    }
    /* the loops over the 6 columns are unrolled so that the sums stay in registers */
#pragma GCC unroll 6
    for (j = 0; j < 6; j++) {                       /* dt2_fit_qr_factor */
        DT2_V *a = A + j * n, x0 = a[j], nrm, beta, tj, sc, t[7], nt[7];
        if (j == 0)                                 /* later columns: summed by the previous update */
            for (i = j + 1; i < n; i++) xn += a[i] * a[i];
        badv |= xn == zero;
        nrm = DT2_VSQRT(x0 * x0 + xn);
        beta = DT2_L(select)(x0 > zero, -nrm, nrm);
        tj = (beta - x0) / beta;
        badv |= tj == zero;                         /* never (|tj| >= 1), as the scalar reflector tests it */
        sc = 1.0 / (x0 - beta);
        /* the columns' dot products are independent: one pass over the rows, each sum in its order,
         * with the reflector's scaling a[i] *= sc (each row loaded once, not once per pass) */
#pragma GCC unroll 7
        for (k = j + 1; k < 7; k++) t[k] = A[j + k * n];
        for (i = j + 1; i < n; i++) {
            DT2_V ai = a[i] * sc;
            a[i] = ai;
#pragma GCC unroll 7
            for (k = j + 1; k < 7; k++) t[k] += ai * A[i + k * n];
        }
        a[j] = beta;
        xn = zero;
        /* c - t a as c + (-t) a: the same IEEE result (x - y is x + (-y), and (-t) a = -(t a)); the
         * columns updated row by row (a[i] loaded once a row), and the next column's sum of squares
         * in its order */
#pragma GCC unroll 7
        for (k = j + 1; k < 7; k++) {
            t[k] *= tj;
            A[j + k * n] -= t[k];
            nt[k] = -t[k];
        }
        for (i = j + 1; i < n; i++) {
            DT2_V ai = a[i];
#pragma GCC unroll 7
            for (k = j + 1; k < 7; k++) A[i + k * n] = A[i + k * n] + nt[k] * ai;
            if (j < 5 && i >= j + 2) xn += A[i + (j + 1) * n] * A[i + (j + 1) * n];
        }
        tau[j] = tj;
    }
    for (j = 0; j < 6; j++)                         /* dt2_fit_rcond; the zeros below R's diagonal add nothing */
        for (i = 0; i <= j; i++) { R[i + 6 * j] = A[i + j * n]; nr += R[i + 6 * j] * R[i + 6 * j]; }
    thr = 1e-14 * DT2_VSQRT(nr);
    for (j = 0; j < 6; j++) badv |= ~((R[7 * j] > thr) | (-R[7 * j] > thr));
    bad = DT2_L(bits)(badv);
#pragma GCC unroll 6
    for (j = 0; j < 6; j++)
#pragma GCC unroll 6
        for (i = j; i >= 0; i--) {
            DT2_V t = i == j ? one : zero;
#pragma GCC unroll 6
            for (k = i + 1; k <= j; k++) t -= R[i + 6 * k] * Ri[k + 6 * j];
            Ri[i + 6 * j] = t / R[7 * i];
            ni += Ri[i + 6 * j] * Ri[i + 6 * j];
        }
    rc = 1.0 / DT2_VSQRT(nr * ni);
    for (j = 0; j < 6; j++) w[j] = zero;
    if (alpha) {                                    /* dt2_fit_qr_solve: b is Q^t b already */
#pragma GCC unroll 6
        for (i = 5; i >= 0; i--) {
            DT2_V t = b[i];
#pragma GCC unroll 6
            for (k = i + 1; k < 6; k++) t -= A[i + k * n] * w[k];
            w[i] = t / A[i + i * n];
        }
    }
    h2 = h * h;
    out &= ~bad;
    {
        DT2_V v0 = w[0] / h, v1 = w[1] / h, v2 = w[2] / h2, v3 = w[3] / h2, v4 = w[4] / h2, v5 = w[5] / h2;
        for (l = 0; l < DT2_NL; l++) {
            dt2_fit *f = fit + slot[l];
            if (!(out >> l & 1)) continue;
            f->rcond = rc[l];
            f->v[0] = v0[l]; f->v[1] = v1[l]; f->v[2] = v2[l]; f->v[3] = v3[l]; f->v[4] = v4[l]; f->v[5] = v5[l];
            f->rings = pp[l]->rings;
            f->grown = pp[l]->rings > 1;
            if (qr) { qr[slot[l]].n = n; qr[slot[l]].ok = 1; }
        }
    }
    if (qr) {                                       /* A0, A and tau of each lane, DT2_NL entries per transpose */
        for (k = 0; k < 6 * n; k += DT2_NL) {
            DT2_V t[DT2_NL], u[DT2_NL];
            for (i = 0; i < DT2_NL; i++) {
                t[i] = k + i < 6 * n ? A0[k + i] : zero;
                u[i] = k + i < 6 * n ? A[k + i] : zero;
            }
            DT2_VTRANS(t);
            DT2_VTRANS(u);
            for (l = 0; l < DT2_NL; l++)            /* past 6 n: within the arrays, not read */
                if (out >> l & 1) { memcpy(qr[slot[l]].A0 + k, t + l, sizeof t[l]); memcpy(qr[slot[l]].A + k, u + l, sizeof u[l]); }
        }
        for (l = 0; l < DT2_NL; l++)
            if (out >> l & 1) for (j = 0; j < 6; j++) qr[slot[l]].tau[j] = tau[j][l];
    }
    if (alpha && resid)
        for (k = 0; k < n; k += DT2_NL) {           /* the residual, DT2_NL rows per transpose */
            DT2_V t[DT2_NL];
            for (i = 0; i < DT2_NL; i++) {
                t[i] = zero;
                if (k + i < n) {
                    t[i] = b0[k + i];
#pragma GCC unroll 6
                    for (j = 0; j < 6; j++) t[i] -= A0[k + i + j * n] * w[j];
                }
            }
            DT2_VTRANS(t);
            for (l = 0; l < DT2_NL; l++)            /* rows past n: within resid's DT2_PATCH_MAXE, not read */
                if (out >> l & 1) memcpy(resid + (size_t)slot[l] * DT2_PATCH_MAXE + k, t + l, sizeof t[l]);
        }
    return bad;
}

/* DT2_NL patches for any n.  The interior ring-1 edge and face patches have 13 and 9 edges, an
 * edge patch with an end of valence 4 has 12 (4.6 % of the 600k disk's edges); with n a constant
 * the row loops unroll: the 12-edge copy takes 364 ns per call against 687 for the generic code
 * (AVX-512, in cache), and each copy costs ~0.6 s of compilation (docs/performance.md, eleventh
 * pass). */
DT2_INLINE DT2_TGT int DT2_L(fit_nl)(const dt2_patch *const *pp, const unsigned char *slot, int out, const double *alpha,
                                     dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    int n = pp[0]->ne;
    if (n < 6 || n > DT2_FIT_LANES_MAXE) return DT2_VALL;
#if DT2_SPECIALIZE                                  /* the best set only: each copy costs compile time */
    switch (n) {
    case 13: return DT2_L(fit_n)(pp, slot, 13, out, alpha, fit, resid, qr);
    case 12: return DT2_L(fit_n)(pp, slot, 12, out, alpha, fit, resid, qr);
    case 9: return DT2_L(fit_n)(pp, slot, 9, out, alpha, fit, resid, qr);
    default: break;
    }
#endif
    return DT2_L(fit_n)(pp, slot, n, out, alpha, fit, resid, qr);
}

/* The DT2_FIT_LANES patches, DT2_NL at a time (dt2_fit_lanes_slots). */
DT2_TGT static int DT2_L(fit)(const dt2_patch *const pp[DT2_FIT_LANES], const unsigned char slot[DT2_FIT_LANES], int out,
                              const double *alpha, dt2_fit *fit, double *resid, dt2_fit_qr *qr)
{
    int c, bad = 0;
    for (c = 0; c < DT2_FIT_LANES; c += DT2_NL) {
        if (!(out >> c & DT2_VALL)) { bad |= DT2_VALL << c; continue; }
        bad |= DT2_L(fit_nl)(pp + c, slot + c, out >> c & DT2_VALL, alpha, fit, resid, qr) << c;
    }
    return bad;
}

/* g = Q [R^-T y; 0] (forward substitution with R^t, then H_5 .. H_0 as dt2_fit_reflect applies
 * them) of cnt <= DT2_NL vectors y side by side, one per lane: each lane the operations of one
 * vector alone, in order. */
DT2_INLINE DT2_TGT void DT2_L(adj_nl)(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    DT2_V g[DT2_PATCH_MAXE], zero = {0.0};
    int n = q->n, i, j, k, l;
    for (i = 0; i < 6; i++) {                       /* forward substitution with R^t */
        DT2_V t;
        for (l = 0; l < DT2_NL; l++) t[l] = l < cnt ? Y[6 * l + i] : 0.0;
        for (k = 0; k < i; k++) t -= q->A[k + (size_t)i * n] * g[k];
        g[i] = t / q->A[i + (size_t)i * n];
    }
    for (i = 6; i < n; i++) g[i] = zero;
    for (j = 5; j >= 0; j--) {                      /* Q = H_0 .. H_5 (dt2_fit_reflect) */
        const double *a = q->A + (size_t)j * n;
        DT2_V t = g[j];
        if (q->tau[j] == 0.0) continue;
        for (i = j + 1; i < n; i++) t += a[i] * g[i];
        t *= q->tau[j];
        g[j] -= t;
        for (i = j + 1; i < n; i++) g[i] -= t * a[i];
    }
    for (l = 0; l < cnt; l++)
        for (i = 0; i < n; i++) G[(size_t)l * DT2_PATCH_MAXE + i] = g[i][l];
}

/* cnt <= DT2_FIT_LANES vectors, DT2_NL at a time (dt2_fit_qr_adjoint_isa). */
DT2_TGT static void DT2_L(adj)(const dt2_fit_qr *q, int cnt, const double *Y, double *G)
{
    int c;
    for (c = 0; c < cnt; c += DT2_NL)
        DT2_L(adj_nl)(q, cnt - c < DT2_NL ? cnt - c : DT2_NL, Y + 6 * c, G + (size_t)c * DT2_PATCH_MAXE);
}

#undef DT2_VALL
#undef DT2_SEGROWS
