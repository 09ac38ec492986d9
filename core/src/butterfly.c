/* butterfly.c: the ring-1 butterflies of 8 consecutive edges, and the face patches of 8 consecutive
 * faces, side by side in AVX-512 lanes for the first pass: bit for bit dt2_patch_edge's and
 * dt2_patch_face's patch where it is the common case (every flap there, no face or vertex twice),
 * which they then build with the same operations in the same order, checks in place of their
 * searches.  Why: the one-patch builder is ~1900 instructions a butterfly, and it is their count
 * that takes its time (docs/performance.md, eighth pass).  Without AVX-512 (at run time, or compiled
 * with -DDT2_NO_AVX512) both entries build nothing and the caller's one-patch builder does it all. */
#include <stddef.h>
#include <string.h>
#include "whitney.h"

#ifdef DT2_X86_AVX512
#include <immintrin.h>

#define DT2_BF DT2_INLINE DT2_TGT_AVX512

typedef struct {          /* one face of 8 patches: per lane its id, corner data and placed corners */
    __m256i g, fv[3], fe[3], fle[3], sg[3];
    __m512d x[3], y[3];
} dt2_bface;

DT2_BF __m256i dt2_bi(int k) { return _mm256_set1_epi32(k); }
DT2_BF __m512d dt2_bgd(const double *base, __m256i idx) { return _mm512_i32gather_pd(idx, base, 8); }
DT2_BF __mmask8 dt2_beq(__m256i a, __m256i b) { return _mm256_cmpeq_epi32_mask(a, b); }
DT2_BF __m256i dt2_bnx(__m256i c) { return _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(2)), _mm256_add_epi32(c, dt2_bi(1)), dt2_bi(0)); }
DT2_BF __m256i dt2_bpv(__m256i c) { return _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(0)), _mm256_sub_epi32(c, dt2_bi(1)), dt2_bi(2)); }
/* the smaller and the larger of {0, 1, 2} \ {c} */
DT2_BF __m256i dt2_blo(__m256i c) { return _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(0)), dt2_bi(0), dt2_bi(1)); }
DT2_BF __m256i dt2_bhi(__m256i c) { return _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(2)), dt2_bi(2), dt2_bi(1)); }
/* v[c] per lane, c in {0, 1, 2} */
DT2_BF __m256i dt2_bseli(const __m256i v[3], __m256i c)
{
    __m256i r = _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(1)), v[0], v[1]);
    return _mm256_mask_blend_epi32(dt2_beq(c, dt2_bi(2)), r, v[2]);
}
DT2_BF __m512d dt2_bseld(const __m512d v[3], __m256i c)
{
    __m512d r = _mm512_mask_blend_pd(dt2_beq(c, dt2_bi(1)), v[0], v[1]);
    return _mm512_mask_blend_pd(dt2_beq(c, dt2_bi(2)), r, v[2]);
}

/* The columns c < 3 of rows r[l] (4 ints each; lane l): an 8 x 4 transpose. */
DT2_BF void dt2_bcols(const __m128i r[8], __m256i col[3])
{
    __m256i y0 = _mm256_set_m128i(r[4], r[0]), y1 = _mm256_set_m128i(r[5], r[1]);
    __m256i y2 = _mm256_set_m128i(r[6], r[2]), y3 = _mm256_set_m128i(r[7], r[3]);
    __m256i t0 = _mm256_unpacklo_epi32(y0, y1), t1 = _mm256_unpackhi_epi32(y0, y1);
    __m256i t2 = _mm256_unpacklo_epi32(y2, y3), t3 = _mm256_unpackhi_epi32(y2, y3);
    col[0] = _mm256_unpacklo_epi64(t0, t2);
    col[1] = _mm256_unpackhi_epi64(t0, t2);
    col[2] = _mm256_unpacklo_epi64(t1, t3);
}

/* a[n * i[l] + c] for c < n (n = 2, 3) of the lanes l, by rows (masked loads: nothing read past a
 * row), rather than n gathers (~14 cycles each here). */
DT2_BF void dt2_brows(const int *a, int n, __m256i i, __m256i col[3])
{
    int il[8], l;
    __m128i r[8];
    _mm256_storeu_si256((__m256i *)il, i);
    for (l = 0; l < 8; l++) r[l] = _mm_maskz_loadu_epi32((__mmask8)((1 << n) - 1), a + (size_t)n * il[l]);
    dt2_bcols(r, col);
}

/* Face g's corner and edge ids and its edges' fsgn (B->g set). */
DT2_BF void dt2_bload(const dt2_mesh *m, dt2_bface *B)
{
    int gi[8], pk[8], l, c;
    __m256i w;
    dt2_brows(m->fv, 3, B->g, B->fv);
    dt2_brows(m->fe, 3, B->g, B->fe);
    _mm256_storeu_si256((__m256i *)gi, B->g);
    for (l = 0; l < 8; l++) {                       /* the three signs in one int per lane */
        const signed char *sg = m->fsgn + 3 * (size_t)gi[l];
        __builtin_prefetch(m->cot + 3 * (size_t)gi[l]);   /* read by the Dirac profiles after the fit */
        pk[l] = (int)((unsigned)(unsigned char)sg[0] | (unsigned)(unsigned char)sg[1] << 8
                      | (unsigned)(unsigned char)sg[2] << 16);
    }
    w = _mm256_loadu_si256((const __m256i *)pk);
    for (c = 0; c < 3; c++) B->sg[c] = _mm256_srai_epi32(_mm256_slli_epi32(w, 24 - 8 * c), 24);
}

/* dt2_place of face B (its edge cg from P to Q), the same operations lane by lane: B's corners. */
DT2_BF void dt2_bplace(const dt2_mesh *m, dt2_bface *B, __m256i cg, __m512d Px, __m512d Py, __m512d Qx, __m512d Qy)
{
    __m256i p = dt2_bnx(cg), q = dt2_bpv(cg);
    __m512d L3[3], ux = _mm512_sub_pd(Qx, Px), uy = _mm512_sub_pd(Qy, Py), L, l, lpr, lqr, d, h, Rx, Ry, two = _mm512_set1_pd(2.0);
    __mmask8 pos;
    int c;
    for (c = 0; c < 3; c++) L3[c] = dt2_bgd(m->len, B->fe[c]);
    L = _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(ux, ux), _mm512_mul_pd(uy, uy)));
    l = dt2_bseld(L3, cg); lpr = dt2_bseld(L3, q); lqr = dt2_bseld(L3, p);
    d = _mm512_div_pd(_mm512_sub_pd(_mm512_add_pd(_mm512_mul_pd(l, l), _mm512_mul_pd(lpr, lpr)), _mm512_mul_pd(lqr, lqr)),
                      _mm512_mul_pd(two, l));
    h = _mm512_div_pd(_mm512_mul_pd(two, dt2_bgd(m->area, B->g)), l);
    pos = _mm512_cmp_pd_mask(L, _mm512_setzero_pd(), _CMP_GT_OQ);
    ux = _mm512_mask_blend_pd(pos, _mm512_set1_pd(1.0), _mm512_div_pd(ux, L));
    uy = _mm512_mask_blend_pd(pos, _mm512_setzero_pd(), _mm512_div_pd(uy, L));
    Rx = _mm512_sub_pd(_mm512_add_pd(Px, _mm512_mul_pd(d, ux)), _mm512_mul_pd(h, uy));
    Ry = _mm512_add_pd(_mm512_add_pd(Py, _mm512_mul_pd(d, uy)), _mm512_mul_pd(h, ux));
    for (c = 0; c < 3; c++) {
        __mmask8 isr = dt2_beq(cg, dt2_bi(c)), isp = dt2_beq(p, dt2_bi(c));
        B->x[c] = _mm512_mask_blend_pd(isr, _mm512_mask_blend_pd(isp, Qx, Px), Rx);
        B->y[c] = _mm512_mask_blend_pd(isr, _mm512_mask_blend_pd(isp, Qy, Py), Ry);
    }
}

/* The patches' arrays, lane-minor, before they are written out lane by lane. */
typedef struct {
    double seg[56][8], fxy[40][8], xy[16][8];    /* rows padded to 8: written out by 8 x 8 transposes */
    int v[8][8], e[16][8], f[8][8], fle[24][8];
} dt2_bout;

/* Edge k of the patch: B's local edge c (per lane), run v0 -> v1 (dt2_patch_put_edge's segment). */
DT2_BF void dt2_bseg(dt2_bout *O, int k, const dt2_bface *B, __m256i c)
{
    __m256i a = dt2_bnx(c), b = dt2_bpv(c), sgc = dt2_bseli(B->sg, c);
    __mmask8 sw;
    __m512d ax, ay, bx, by;
    sw = _mm256_cmpgt_epi32_mask(_mm256_setzero_si256(), sgc);
    ax = dt2_bseld(B->x, a); ay = dt2_bseld(B->y, a); bx = dt2_bseld(B->x, b); by = dt2_bseld(B->y, b);
    _mm512_storeu_pd(O->seg[4 * k], _mm512_mask_blend_pd(sw, ax, bx));
    _mm512_storeu_pd(O->seg[4 * k + 1], _mm512_mask_blend_pd(sw, ay, by));
    _mm512_storeu_pd(O->seg[4 * k + 2], _mm512_mask_blend_pd(sw, bx, ax));
    _mm512_storeu_pd(O->seg[4 * k + 3], _mm512_mask_blend_pd(sw, by, ay));
    _mm256_storeu_si256((__m256i *)O->e[k], dt2_bseli(B->fe, c));
}

DT2_BF void dt2_bface_out(dt2_bout *O, int k, const dt2_bface *B)
{
    int c;
    _mm256_storeu_si256((__m256i *)O->f[k], B->g);
    for (c = 0; c < 3; c++) {
        _mm512_storeu_pd(O->fxy[6 * k + 2 * c], B->x[c]);
        _mm512_storeu_pd(O->fxy[6 * k + 2 * c + 1], B->y[c]);
        _mm256_storeu_si256((__m256i *)O->fle[3 * k + c], B->fle[c]);
    }
}

/* Face N (patch face index kn) unfolded across local edge c of face K (per lane), new with its
 * corner cg: dt2_patch_across + dt2_patch_add_across for that case.  ok: the lanes where it is. */
DT2_BF void dt2_bacross(const dt2_mesh *m, dt2_bout *O, const dt2_bface *K, __m256i c, dt2_bface *N, int kn,
                        __m256i *nvtx, int nv, int ne, __mmask8 *ok)
{
    __m256i E = dt2_bseli(K->fe, c), ef[3], ec[3], ef0, ef1, cg, a, i, ia, ib, pvc, k;
    __m512d Px, Py, Qx, Qy;
    __mmask8 s1;
    int j;
    dt2_brows(m->ef, 2, E, ef);
    dt2_brows(m->ec, 2, E, ec);
    ef0 = ef[0]; ef1 = ef[1];
    s1 = dt2_beq(ef0, K->g);                                   /* K on E's k side: N on its l side */
    N->g = _mm256_mask_blend_epi32(s1, ef0, ef1);
    *ok &= _mm256_cmpge_epi32_mask(N->g, dt2_bi(0));
    for (j = 0; j < kn; j++) *ok &= ~dt2_beq(N->g, _mm256_loadu_si256((const __m256i *)O->f[j]));
    N->g = _mm256_mask_blend_epi32(*ok, dt2_bi(0), N->g);      /* failed lanes read face 0 harmlessly */
    cg = _mm256_mask_blend_epi32(s1, ec[0], ec[1]);
    cg = _mm256_mask_blend_epi32(*ok, dt2_bi(0), cg);
    dt2_bload(m, N);
    a = dt2_bseli(N->fv, dt2_bnx(cg));
    i = dt2_bnx(c); pvc = dt2_bpv(c);
    ia = _mm256_mask_blend_epi32(dt2_beq(dt2_bseli(K->fv, i), a), pvc, i);
    ib = _mm256_mask_blend_epi32(dt2_beq(ia, i), i, pvc);
    Px = dt2_bseld(K->x, ia); Py = dt2_bseld(K->y, ia);
    Qx = dt2_bseld(K->x, ib); Qy = dt2_bseld(K->y, ib);
    dt2_bplace(m, N, cg, Px, Py, Qx, Qy);
    {   /* the new corner cg: a vertex not yet in the patch */
        __m256i v = dt2_bseli(N->fv, cg);
        for (j = 0; j < nv; j++) *ok &= ~dt2_beq(v, nvtx[j]);
        nvtx[nv] = v;
        _mm256_storeu_si256((__m256i *)O->v[nv], v);
        _mm512_storeu_pd(O->xy[2 * nv], dt2_bseld(N->x, cg));
        _mm512_storeu_pd(O->xy[2 * nv + 1], dt2_bseld(N->y, cg));
    }
    k = dt2_bseli(K->fle, c);                                  /* kE: the shared edge's index */
    for (j = 0; j < 3; j++)
        N->fle[j] = _mm256_mask_blend_epi32(dt2_beq(cg, dt2_bi(j)),
                                            _mm256_mask_blend_epi32(dt2_beq(dt2_blo(cg), dt2_bi(j)), dt2_bi(ne + 1), dt2_bi(ne)), k);
    dt2_bseg(O, ne, N, dt2_blo(cg));
    dt2_bseg(O, ne + 1, N, dt2_bhi(cg));
    dt2_bface_out(O, kn, N);
}

/* Rows r[0..7] (lane l in column l) to lane l's array at byte offset off of p[l], for the lanes of
 * ok: an 8 x 8 transpose (rows past a patch's count land within its arrays, not read). */
typedef double dt2_bv8 __attribute__((vector_size(64)));
typedef int dt2_bi8 __attribute__((vector_size(32)));
#define DT2_BTRANS_FN(name, V, E)                                                                         \
    DT2_BF void name(E (*rows)[8], int ok, dt2_patch *p, size_t off)                                      \
    {                                                                                                     \
        V r[8];                                                                                           \
        int l;                                                                                            \
        for (l = 0; l < 8; l++) memcpy(r + l, rows[l], sizeof r[l]);                                      \
        DT2_TRANSPOSE8(V, r);                                                                             \
        for (l = 0; l < 8; l++) if (ok >> l & 1) memcpy((char *)(p + l) + off, r + l, sizeof r[l]);       \
    }
DT2_BTRANS_FN(dt2_btrans_d, dt2_bv8, double)
DT2_BTRANS_FN(dt2_btrans_i, dt2_bi8, int)

/* The lanes ok of O to p[0..7], patches of nv vertices, ne edges and nf faces, all ring 1. */
DT2_BF void dt2_bwrite(dt2_bout *O, int ok, dt2_patch *p, int nv, int ne, int nf)
{
    int k, l;
    for (k = 0; k < 4 * ne; k += 8) dt2_btrans_d(O->seg + k, ok, p, offsetof(dt2_patch, seg) + k * sizeof(double));
    for (k = 0; k < 6 * nf; k += 8) dt2_btrans_d(O->fxy + k, ok, p, offsetof(dt2_patch, fxy) + k * sizeof(double));
    for (k = 0; k < 2 * nv; k += 8) dt2_btrans_d(O->xy + k, ok, p, offsetof(dt2_patch, xy) + k * sizeof(double));
    for (k = 0; k < ne; k += 8) dt2_btrans_i(O->e + k, ok, p, offsetof(dt2_patch, e) + k * sizeof(int));
    for (k = 0; k < 3 * nf; k += 8) dt2_btrans_i(O->fle + k, ok, p, offsetof(dt2_patch, fle) + k * sizeof(int));
    dt2_btrans_i(O->v, ok, p, offsetof(dt2_patch, v));
    dt2_btrans_i(O->f, ok, p, offsetof(dt2_patch, f));
    for (l = 0; l < 8; l++)
        if (ok >> l & 1) { p[l].nv = nv; p[l].ne = ne; p[l].nf = nf; p[l].nring1 = nf; p[l].rings = 1; }
}

/* Face 0 of the patches (dt2_patch_add_first of F placed): its vertices, corners, edges. */
DT2_BF void dt2_bfirst(dt2_bout *O, dt2_bface *F, __m256i *vtx, __mmask8 *ok)
{
    int c;
    *ok &= ~dt2_beq(F->fv[0], F->fv[1]) & ~dt2_beq(F->fv[0], F->fv[2]) & ~dt2_beq(F->fv[1], F->fv[2]);
    for (c = 0; c < 3; c++) {
        vtx[c] = F->fv[c];
        _mm256_storeu_si256((__m256i *)O->v[c], F->fv[c]);
        _mm512_storeu_pd(O->xy[2 * c], F->x[c]);
        _mm512_storeu_pd(O->xy[2 * c + 1], F->y[c]);
        F->fle[c] = dt2_bi(c);
        dt2_bseg(O, c, F, dt2_bi(c));
    }
    dt2_bface_out(O, 0, F);
}

/* The face patches of faces f0 .. f0 + 7 (dt2_patch_face, ring 1) into p[0..7]; returns the lanes
 * built: those whose three flaps exist and whose 4 faces and 6 vertices are distinct. */
DT2_TGT_AVX512 static int dt2_faces8_avx512(const dt2_mesh *m, int f0, dt2_patch *p)
{
    dt2_bout O;
    dt2_bface F[4];
    __m256i vtx[6];
    __m512d L[3], h, cx, cy, third = _mm512_set1_pd(3.0), zero = _mm512_setzero_pd();
    __mmask8 ok = 0xff;
    double hl[8];
    int c, l;
    F[0].g = _mm256_add_epi32(dt2_bi(f0), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    dt2_bload(m, &F[0]);
    for (c = 0; c < 3; c++) L[c] = dt2_bgd(m->len, F[0].fe[c]);
    h = _mm512_div_pd(_mm512_add_pd(_mm512_add_pd(L[0], L[1]), L[2]), third);
    dt2_bplace(m, &F[0], dt2_bi(2), zero, zero, L[2], zero);   /* local edge 2: corner 0 -> corner 1 */
    cx = _mm512_div_pd(_mm512_add_pd(_mm512_add_pd(F[0].x[0], F[0].x[1]), F[0].x[2]), third);
    cy = _mm512_div_pd(_mm512_add_pd(_mm512_add_pd(F[0].y[0], F[0].y[1]), F[0].y[2]), third);
    for (c = 0; c < 3; c++) { F[0].x[c] = _mm512_sub_pd(F[0].x[c], cx); F[0].y[c] = _mm512_sub_pd(F[0].y[c], cy); }
    dt2_bfirst(&O, &F[0], vtx, &ok);
    for (c = 0; c < 3; c++) dt2_bacross(m, &O, &F[0], dt2_bi(c), &F[1 + c], 1 + c, vtx, 3 + c, 3 + 2 * c, &ok);
    dt2_bwrite(&O, ok, p, 6, 9, 4);
    _mm512_storeu_pd(hl, h);
    for (l = 0; l < 8; l++) if (ok >> l & 1) p[l].h = hl[l];
    return ok;
}

/* The butterflies of edges e0 .. e0 + 7 into p[0..7]; returns the lanes built (the others: the
 * caller's dt2_patch_edge).  A lane is built when its edge has two faces, its four flaps exist and
 * its 6 faces and 8 vertices are distinct: the general builder's searches then all miss, and this
 * appends what it would, in its order, with its arithmetic. */
DT2_TGT_AVX512 static int dt2_butterflies8_avx512(const dt2_mesh *m, int e0, dt2_patch *p)
{
    dt2_bout O;
    dt2_bface F[6];
    __m256i e = _mm256_add_epi32(dt2_bi(e0), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)), c0, c1, vtx[8];
    __m512d l, hl, zero = _mm512_setzero_pd();
    __mmask8 ok;
    int k, j, lane;
    {   /* ef, ec of the 8 edges: 16 consecutive ints each, even and odd */
        __m256i lo = _mm256_loadu_si256((const __m256i *)(m->ef + 2 * (size_t)e0)), hi = _mm256_loadu_si256((const __m256i *)(m->ef + 2 * (size_t)e0 + 8));
        __m256i ev = _mm256_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14), od = _mm256_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15);
        F[0].g = _mm256_permutex2var_epi32(lo, ev, hi); F[1].g = _mm256_permutex2var_epi32(lo, od, hi);
        lo = _mm256_loadu_si256((const __m256i *)(m->ec + 2 * (size_t)e0)); hi = _mm256_loadu_si256((const __m256i *)(m->ec + 2 * (size_t)e0 + 8));
        c0 = _mm256_permutex2var_epi32(lo, ev, hi); c1 = _mm256_permutex2var_epi32(lo, od, hi);
    }
    ok = _mm256_cmpge_epi32_mask(F[0].g, dt2_bi(0)) & _mm256_cmpge_epi32_mask(F[1].g, dt2_bi(0)) & ~dt2_beq(F[0].g, F[1].g);
    if (!ok) return 0;
    for (k = 0; k < 2; k++) F[k].g = _mm256_mask_blend_epi32(ok, dt2_bi(0), F[k].g);
    c0 = _mm256_mask_blend_epi32(ok, dt2_bi(0), c0); c1 = _mm256_mask_blend_epi32(ok, dt2_bi(0), c1);
    /* face 0 (dt2_patch_add_first): e from P = (-l/2, 0) to Q = (l/2, 0) */
    dt2_bload(m, &F[0]);
    l = _mm512_loadu_pd(m->len + e0);
    hl = _mm512_mul_pd(_mm512_set1_pd(-0.5), l);
    dt2_bplace(m, &F[0], c0, hl, zero, _mm512_xor_pd(hl, _mm512_set1_pd(-0.0)), zero);   /* Q = -P */
    ok &= dt2_beq(dt2_bseli(F[0].fe, c0), e);                 /* c0: the first local edge that is e */
    ok &= ~(dt2_beq(F[0].fe[0], e) & ~dt2_beq(c0, dt2_bi(0)));
    ok &= ~(dt2_beq(F[0].fe[1], e) & dt2_beq(c0, dt2_bi(2)));
    dt2_bfirst(&O, &F[0], vtx, &ok);
    /* face 1 across e (its edge c1 is e), then the flaps of faces 0 and 1 in their edges' order,
     * e's own skipped: patch faces 2..5, vertices 3..7, edges 3..12 */
    dt2_bacross(m, &O, &F[0], c0, &F[1], 1, vtx, 3, 3, &ok);
    ok &= dt2_beq(dt2_bseli(F[1].fe, c1), e);
    for (k = 0; k < 2; k++) {
        __m256i skip = k ? c1 : c0, cs[2] = {dt2_blo(skip), dt2_bhi(skip)};
        for (j = 0; j < 2; j++) {
            int kn = 2 + 2 * k + j;
            ok &= ~dt2_beq(dt2_bseli(F[k].fe, cs[j]), e);
            dt2_bacross(m, &O, &F[k], cs[j], &F[kn], kn, vtx, kn + 2, 2 * kn + 1, &ok);
        }
    }
    dt2_bwrite(&O, ok, p, 8, 13, 6);
    for (lane = 0; lane < 8; lane++) if (ok >> lane & 1) p[lane].h = m->len[e0 + lane];
    return ok;
}

#else
static int dt2_butterflies8_avx512(const dt2_mesh *m, int e0, dt2_patch *p) { (void)m; (void)e0; (void)p; return 0; }
static int dt2_faces8_avx512(const dt2_mesh *m, int f0, dt2_patch *p) { (void)m; (void)f0; (void)p; return 0; }
#endif

/* 8 patches from i0 (of n) and a CPU with the instructions used */
static int dt2_bready(int i0, int n) { return i0 >= 0 && i0 + 8 <= n && dt2_cpu_avx512(); }

int dt2_patch_edges8(const dt2_mesh *m, int e0, dt2_patch *p)
{
    return dt2_bready(e0, m->ne) ? dt2_butterflies8_avx512(m, e0, p) : 0;
}

int dt2_patch_faces8(const dt2_mesh *m, int f0, dt2_patch *p)
{
    return dt2_bready(f0, m->nf) ? dt2_faces8_avx512(m, f0, p) : 0;
}

int dt2_patches_ring1(const dt2_mesh *m, int is_face, int i0, int cnt, dt2_patch *p)
{
    int built = cnt < 8 ? 0 : is_face ? dt2_patch_faces8(m, i0, p) : dt2_patch_edges8(m, i0, p), l, st;
    for (l = 0; l < cnt; l++)
        if (!(built >> l & 1)
            && (st = is_face ? dt2_patch_face(m, i0 + l, 1, p + l) : dt2_patch_edge(m, i0 + l, 1, p + l)) < 0)
            return st;
    return built;
}
