/* test_fit_lanes.c: the lane kernels of fit.c (8 ring-1 fits side by side; a patch's adjoints side
 * by side) under every instruction set the CPU runs (AVX-512 F/VL/DQ, AVX2, the default target) are
 * bitwise the scalar fit and adjoint: tolerance 0, on five meshes (planar, obtuse, curved, closed,
 * an unjittered grid with exact zeros in the design), lanes filled with repeated patches too, lanes
 * written to other slots; and the fit step of a block of 64 patches. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"
#include "../src/fit.h"

enum { NMESH = 5 };

static dt2_mesh *mesh_k(int k)
{
    switch (k) {
    case 0: return tu_mesh_disk(12, 0.25, 1, 91);
    case 1: return tu_mesh_paraboloid(10, 0.2, 0, 0.7, 92);
    case 2: return tu_mesh_sphere_cap(9, 0.2, 1, 1.2, 93);
    case 3: return tu_mesh_icosphere(2, 0.2, 94);
    default: return tu_mesh_square(8, 0.0, 0, 95);
    }
}

/* The scalar reference of patch id: the ring-1 fit with its residual and QR (dt2_fit_rule_qr). */
typedef struct {
    dt2_patch p;
    dt2_fit fit;
    double resid[DT2_PATCH_MAXE];
    dt2_fit_qr qr;
} ref_patch;

static void ref_fit(const dt2_mesh *m, int id, int is_face, const double *alpha, ref_patch *r)
{
    dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
    o.max_rings = 1;
    o.rcond_min = 0.0;
    assert_true(dt2_fit_rule_qr(m, id, is_face, alpha, &o, &r->p, &r->fit, alpha ? r->resid : NULL, &r->qr) >= 0);
}

/* The same call with lane l's outputs sent to slot (l + 3) mod 8 (dt2_fit_lanes_slots): the same
 * flags, and each lane's fit, residual and QR bitwise those of the identity call (fit, resid, qr). */
static void check_slots(int isa, const dt2_patch *const pp[DT2_FIT_LANES], int out, int bad, const double *alpha,
                        const dt2_fit *fit, const double *resid, const dt2_fit_qr *qr)
{
    static dt2_fit sf[DT2_FIT_LANES];
    static double sr[DT2_FIT_LANES * DT2_PATCH_MAXE];
    static dt2_fit_qr sq[DT2_FIT_LANES];
    unsigned char slot[DT2_FIT_LANES];
    int l;
    for (l = 0; l < DT2_FIT_LANES; l++) slot[l] = (unsigned char)((l + 3) % DT2_FIT_LANES);
    assert_int_equal(dt2_fit_lanes_slots(isa, pp, slot, out, alpha, sf, alpha ? sr : NULL, sq), bad);
    for (l = 0; l < DT2_FIT_LANES; l++) {
        int s = slot[l], n = pp[l]->ne;
        if (!(out >> l & 1) || (bad >> l & 1)) continue;
        assert_memory_equal(&sf[s], &fit[l], sizeof fit[l]);
        if (alpha) assert_memory_equal(sr + (size_t)s * DT2_PATCH_MAXE, resid + (size_t)l * DT2_PATCH_MAXE, (size_t)n * sizeof(double));
        assert_memory_equal(sq[s].A, qr[l].A, 6 * (size_t)n * sizeof(double));
        assert_memory_equal(sq[s].A0, qr[l].A0, 6 * (size_t)n * sizeof(double));
        assert_memory_equal(sq[s].tau, qr[l].tau, sizeof qr[l].tau);
        assert_int_equal(sq[s].n, n);
    }
}

/* One kernel call on the references g[0..cnt-1] (same edge count; the other lanes repeat g[0]):
 * every valid lane bitwise its reference; a lane flagged not valid is one the scalar fit took
 * another way (no Householder QR, or a column already reduced).  Returns the valid lanes. */
static int check_group(int isa, ref_patch *const *g, int cnt, const double *alpha)
{
    static dt2_fit fit[DT2_FIT_LANES];
    static double resid[DT2_FIT_LANES * DT2_PATCH_MAXE];
    static dt2_fit_qr qr[DT2_FIT_LANES];
    const dt2_patch *pp[DT2_FIT_LANES];
    int l, j, bad, out = (1 << cnt) - 1, nok = 0;
    for (l = 0; l < DT2_FIT_LANES; l++) pp[l] = &g[l < cnt ? l : 0]->p;
    bad = dt2_fit_lanes_isa(isa, pp, out, alpha, fit, alpha ? resid : NULL, qr);
    check_slots(isa, pp, out, bad, alpha, fit, resid, qr);
    for (l = 0; l < cnt; l++) {
        const ref_patch *r = g[l];
        int n = r->p.ne;
        if (bad >> l & 1) {
            int reduced = 0;
            for (j = 0; j < 6; j++) reduced |= r->qr.tau[j] == 0.0;
            assert_true(!r->qr.ok || reduced);
            continue;
        }
        assert_true(r->qr.ok);
        assert_memory_equal(&fit[l], &r->fit, sizeof fit[l]);
        if (alpha) assert_memory_equal(resid + (size_t)l * DT2_PATCH_MAXE, r->resid, (size_t)n * sizeof(double));
        assert_int_equal(qr[l].n, n);
        assert_int_equal(qr[l].ok, 1);
        assert_memory_equal(qr[l].A, r->qr.A, 6 * (size_t)n * sizeof(double));
        assert_memory_equal(qr[l].A0, r->qr.A0, 6 * (size_t)n * sizeof(double));
        assert_memory_equal(qr[l].tau, r->qr.tau, sizeof r->qr.tau);
        nok++;
    }
    return nok;
}

static int by_ne(const void *a, const void *b)
{
    const ref_patch *x = *(ref_patch *const *)a, *y = *(ref_patch *const *)b;
    return x->p.ne - y->p.ne;
}

/* Every ring-1 patch of every mesh, in groups of one edge count (8 lanes, and 3 lanes with the
 * other 5 repeating the first), alpha given and not (the prepared operator's QRs), each ISA. */
static void test_fit_lanes_bitwise(void **state)
{
    int k, isa, nisa = 0, nok = 0, nl, nby[DT2_FIT_LANES_MAXE + 1] = {0};
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        int np = m->ne + m->nf, i, a;
        ref_patch *ref = malloc((size_t)np * sizeof *ref);
        ref_patch **ord = malloc((size_t)np * sizeof *ord);
        double *alpha;
        tu_rng r;
        assert_non_null(ref); assert_non_null(ord);
        tu_rng_seed(&r, 96 + k);
        alpha = tu_rng_vector(&r, m->ne);
        for (a = 0; a < 2; a++) {
            for (i = 0; i < np; i++) {
                ref_fit(m, i < m->ne ? i : i - m->ne, i >= m->ne, a ? alpha : NULL, ref + i);
                ord[i] = ref + i;
            }
            qsort(ord, (size_t)np, sizeof *ord, by_ne);
            for (isa = DT2_ISA_BASE; isa <= DT2_ISA_AVX512; isa++) {
                int c, j;
                if (!dt2_fit_isa_supported(isa)) continue;
                nisa += k == 0 && a == 0;
                for (c = 0; c < 2; c++) {           /* full groups, then groups of 3 */
                    int w = c ? 3 : DT2_FIT_LANES;
                    for (i = 0; i < np; i = j) {
                        for (j = i; j < np && j < i + w && ord[j]->p.ne == ord[i]->p.ne; j++) ;
                        if (ord[i]->p.ne < 6 || ord[i]->p.ne > DT2_FIT_LANES_MAXE) continue;
                        nl = check_group(isa, ord + i, j - i, a ? alpha : NULL);
                        nok += nl;
                        nby[ord[i]->p.ne] += nl;
                    }
                }
            }
        }
        free(alpha); free(ord); free(ref);
        dt2_mesh_free(&m);
    }
    assert_true(nisa >= 1);
    assert_true(nok > 4000);
    /* the kernels' copies for 13, 12 and 9 edges (fit_lanes.h) and the generic one (7, 11) */
    assert_true(nby[13] > 100 && nby[12] > 100 && nby[9] > 100 && nby[7] + nby[11] > 20);
}

/* g = Q [R^-T y; 0] one vector at a time, the operations of dt2_fit_reflect in order. */
static void adjoint_scalar(const dt2_fit_qr *q, const double *y, double *g)
{
    int n = q->n, i, j, k;
    for (i = 0; i < 6; i++) {
        double t = y[i];
        for (k = 0; k < i; k++) t -= q->A[k + (size_t)i * n] * g[k];
        g[i] = t / q->A[i + (size_t)i * n];
    }
    for (i = 6; i < n; i++) g[i] = 0.0;
    for (j = 5; j >= 0; j--) {
        const double *a = q->A + (size_t)j * n;
        double t = g[j];
        if (q->tau[j] == 0.0) continue;
        for (i = j + 1; i < n; i++) t += a[i] * g[i];
        t *= q->tau[j];
        g[j] -= t;
        for (i = j + 1; i < n; i++) g[i] -= t * a[i];
    }
}

/* The adjoints of 1..8 vectors side by side, each ISA: bitwise the scalar adjoint, and the adjoint
 * of the solve (y . w(b) = g . b to 1e-12 relative, w(b) by dt2_fit_qr_solve). */
static void test_adjoint_lanes_bitwise(void **state)
{
    static double G[DT2_FIT_LANES * DT2_PATCH_MAXE];
    double Y[6 * DT2_FIT_LANES], g[DT2_PATCH_MAXE], b[DT2_PATCH_MAXE + 6], w[6];
    int k, isa, ncheck = 0;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        int id, cnt, l, i;
        tu_rng r;
        tu_rng_seed(&r, 97 + k);
        for (id = 0; id < m->ne + m->nf; id += 3) {
            ref_patch ref;
            ref_fit(m, id < m->ne ? id : id - m->ne, id >= m->ne, NULL, &ref);
            if (!ref.qr.ok) continue;
            for (i = 0; i < 6 * DT2_FIT_LANES; i++) Y[i] = tu_rng_range(&r, -1, 1);
            for (isa = DT2_ISA_BASE; isa <= DT2_ISA_AVX512; isa++) {
                if (!dt2_fit_isa_supported(isa)) continue;
                for (cnt = 1; cnt <= DT2_FIT_LANES; cnt += cnt < 2 ? 1 : 3) {   /* 1, 2, 5, 8 */
                    dt2_fit_qr_adjoint_isa(isa, &ref.qr, cnt, Y, G);
                    for (l = 0; l < cnt; l++) {
                        double yw = 0.0, gb = 0.0, sc = 0.0;
                        adjoint_scalar(&ref.qr, Y + 6 * l, g);
                        assert_memory_equal(G + (size_t)l * DT2_PATCH_MAXE, g, (size_t)ref.qr.n * sizeof(double));
                        for (i = 0; i < ref.qr.n; i++) b[i] = tu_rng_range(&r, -1, 1);
                        for (i = 0; i < ref.qr.n; i++) { gb += g[i] * b[i]; sc += fabs(g[i] * b[i]); }
                        dt2_fit_qr_solve(&ref.qr, b, w);
                        for (i = 0; i < 6; i++) { yw += Y[6 * l + i] * w[i]; sc += fabs(Y[6 * l + i] * w[i]); }
                        assert_true(fabs(yw - gb) <= 1e-12 * sc);
                        ncheck++;
                    }
                }
            }
        }
        dt2_mesh_free(&m);
    }
    assert_true(ncheck > 1000);
}

/* dt2_fit_lanes_fit on blocks of 64 patches (8 groups unfolded by dt2_fit_lanes_unfold, some slots
 * left out of the mask): the kernel's lanes are filled across the groups, one edge count per call,
 * and every slot's fit, residual and QR land in that slot, bitwise the scalar ring-1 fit; a slot
 * is accepted exactly when dt2_fit_rule_qr would accept its ring-1 Householder fit, and the slots
 * outside the mask are not written. */
static void test_fit_lanes_block(void **state)
{
    enum { NS = 64 };
    static dt2_patch p[NS];
    static dt2_fit fit[NS];
    static double resid[NS * DT2_PATCH_MAXE];
    static dt2_fit_qr qr[NS];
    static ref_patch ref;
    dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
    int k, nok = 0, nout = 0;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *alpha;
        int is_face, b;
        tu_rng r;
        tu_rng_seed(&r, 98 + k);
        alpha = tu_rng_vector(&r, m->ne);
        for (is_face = 0; is_face < 2; is_face++) {
            int total = is_face ? m->nf : m->ne;
            for (b = 0; b < total; b += NS) {
                uint64_t left = 0, common = 0, done, keep = 0;
                int j, s;
                for (s = 0; s < NS; s++) keep |= (uint64_t)(tu_rng_range(&r, 0, 1) < 0.85) << s;
                for (j = 0; j < NS / DT2_FIT_LANES && b + j * DT2_FIT_LANES < total; j++) {
                    int id0 = b + j * DT2_FIT_LANES, cnt = total - id0 < DT2_FIT_LANES ? total - id0 : DT2_FIT_LANES;
                    int c, l = dt2_fit_lanes_unfold(m, id0, cnt, is_face, &o, p + j * DT2_FIT_LANES, &c);
                    left |= (uint64_t)l << (j * DT2_FIT_LANES);
                    common |= (uint64_t)c << (j * DT2_FIT_LANES);
                }
                if (b % (2 * NS)) left &= keep, common &= keep;   /* every other block: holes */
                for (s = 0; s < NS; s++) fit[s].rcond = -1.0;   /* a sentinel: not written outside left */
                done = dt2_fit_lanes_fit(p, left, common, alpha, &o, fit, resid, qr);
                assert_true((done & ~left) == 0);
                for (s = 0; s < NS && b + s < total; s++) {
                    int reduced = 0, t, n;
                    if (!(left >> s & 1)) { assert_true(fit[s].rcond == -1.0); nout++; continue; }
                    ref_fit(m, b + s, is_face, alpha, &ref);
                    for (t = 0; t < 6; t++) reduced |= ref.qr.tau[t] == 0.0;
                    assert_int_equal((int)(done >> s & 1), ref.qr.ok && !reduced && ref.fit.rcond >= o.rcond_min);
                    if (!(done >> s & 1)) continue;
                    n = ref.p.ne;
                    assert_memory_equal(&fit[s], &ref.fit, sizeof fit[s]);
                    assert_memory_equal(resid + (size_t)s * DT2_PATCH_MAXE, ref.resid, (size_t)n * sizeof(double));
                    assert_memory_equal(qr[s].A, ref.qr.A, 6 * (size_t)n * sizeof(double));
                    assert_memory_equal(qr[s].A0, ref.qr.A0, 6 * (size_t)n * sizeof(double));
                    assert_memory_equal(qr[s].tau, ref.qr.tau, sizeof ref.qr.tau);
                    nok++;
                }
            }
        }
        free(alpha);
        dt2_mesh_free(&m);
    }
    assert_true(nok > 2000);
    assert_true(nout > 200);
}

/* The dispatch picks an instruction set the CPU runs, and every name is known. */
static void test_isa_dispatch(void **state)
{
    int isa;
    (void)state;
    assert_true(dt2_fit_isa_supported(dt2_fit_isa_best()));
    assert_true(dt2_fit_isa_supported(DT2_ISA_BASE));
    assert_false(dt2_fit_isa_supported(DT2_ISA_AVX512 + 1));
    for (isa = DT2_ISA_BASE; isa <= DT2_ISA_AVX512; isa++) assert_string_not_equal(dt2_fit_isa_name(isa), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isa_dispatch),
        cmocka_unit_test(test_fit_lanes_bitwise),
        cmocka_unit_test(test_adjoint_lanes_bitwise),
        cmocka_unit_test(test_fit_lanes_block),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
