/* test_pairing.c: every App. D closed form equals the direct path (quadrature in unfolded triangles), entry by entry. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"
#include "util_direct.h"

static dt2_mesh *mesh_k(int k)
{
    switch (k) {
    case 0: return tu_mesh_disk(6, 0.25, 0, 11);              /* planar, jittered */
    case 1: return tu_mesh_square(5, 0.2, 1, 12);             /* planar, obtuse */
    case 2: return tu_mesh_paraboloid(5, 0.2, 0, 0.7, 13);    /* curved */
    default: return tu_mesh_sphere_cap(5, 0.15, 0, 1.0, 14);  /* curved */
    }
}
#define NMESH 4


/* max |closed - direct| over the whole pattern (diagonal + pairs sharing a face) */
static double cmp_all(const dt2_mesh *m, const dt2_csr *M, double (*dir)(const dt2_mesh *, int, int, void *), void *ctx,
                      double *scale)
{
    double err = 0, sc = 0;
    int f, c, d;
    for (f = 0; f < m->nf; f++)
        for (c = 0; c < 3; c++)
            for (d = 0; d < 3; d++) {
                int a = m->fe[3 * f + c], b = m->fe[3 * f + d];
                double x = dt2_csr_get(M, a, b), y = dir(m, a, b, ctx);
                err = fmax(err, fabs(x - y)); sc = fmax(sc, fabs(y));
            }
    *scale = sc;
    return err;
}

typedef struct { const double *e, *f; } cst_ctx;
static double dir_const(const dt2_mesh *m, int a, int b, void *ctx)
{
    cst_ctx *q = ctx;
    return td_pair_const(m, a, b, q->e, q->f);
}
static double dir_mu(const dt2_mesh *m, int a, int b, void *ctx) { return td_pair_mu(m, a, b, ctx); }
static double dir_K(const dt2_mesh *m, int a, int b, void *ctx) { return td_pair_dirac(m, a, b, ctx, 0); }
static double dir_Kbar(const dt2_mesh *m, int a, int b, void *ctx) { return td_pair_dirac(m, a, b, ctx, 1); }

/* Eq. 25 against quadrature and against dec.c's M^Id */
static void test_id(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *e1 = calloc(3 * (size_t)m->ne, sizeof(double)), *f1 = calloc(3 * (size_t)m->nf, sizeof(double)), sc, err;
        dt2_csr *M, *M0 = dt2_mass1(m);
        cst_ctx q = {e1, f1};
        int i, f, c;
        for (i = 0; i < m->ne; i++) e1[3 * i] = 1;
        for (i = 0; i < m->nf; i++) f1[3 * i] = 1;
        M = dt2_pairing_const(m, e1, f1);
        err = cmp_all(m, M, dir_const, &q, &sc);
        assert_true(err < 1e-12 * sc);
        for (i = 0; i < m->ne; i++) assert_true(fabs(dt2_pair_id_diag(m, i) - dt2_csr_get(M0, i, i)) < 1e-12 * sc);
        for (f = 0; f < m->nf; f++)
            for (c = 0; c < 3; c++) {
                int a = m->fe[3 * f + c], b = m->fe[3 * f + (c + 1) % 3];
                double v = dt2_pair_id_off(m, f, c) * m->fsgn[3 * f + c] * m->fsgn[3 * f + (c + 1) % 3];
                assert_true(fabs(v - dt2_csr_get(M0, a, b)) < 1e-12 * sc);
            }
        dt2_csr_free(&M); dt2_csr_free(&M0); free(e1); free(f1); dt2_mesh_free(&m);
    }
}

/* M^B, M^C (App. D with eta) for random per-edge and per-face tensors, planar and curved */
static void test_bc(void **state)
{
    tu_rng r;
    int k;
    (void)state;
    tu_rng_seed(&r, 5);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *e1 = tu_rng_vector(&r, 3 * m->ne), *f1 = tu_rng_vector(&r, 3 * m->nf), sc, err;
        cst_ctx q = {e1, f1};
        dt2_csr *M = dt2_pairing_const(m, e1, f1);
        err = cmp_all(m, M, dir_const, &q, &sc);
        assert_true(sc > 0.1);
        assert_true(err < 1e-12 * sc);
        dt2_csr_free(&M); free(e1); free(f1); dt2_mesh_free(&m);
    }
}

/* Eq. 26: the direct path gives +mu/(6a) for (ij, jk); the printed -mu/(6a) is refuted */
static void test_mu(void **state)
{
    tu_rng r;
    int k;
    (void)state;
    tu_rng_seed(&r, 6);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *mu = tu_rng_vector(&r, m->nf), sc, err;
        dt2_csr *M = dt2_pairing_mu(m, mu);
        int f = m->nf / 2, a = m->fe[3 * f], b = m->fe[3 * f + 1];
        double printed = -mu[f] / (6 * m->area[f]) * m->fsgn[3 * f] * m->fsgn[3 * f + 1];
        err = cmp_all(m, M, dir_mu, mu, &sc);
        assert_true(err < 1e-12 * sc);
        assert_true(fabs(td_pair_mu(m, a, b, mu) + printed) < 1e-12 * sc);       /* == -printed */
        assert_true(fabs(td_pair_mu(m, a, b, mu) - printed) > 1e-3 * fabs(printed));
        dt2_csr_free(&M); free(mu); dt2_mesh_free(&m);
    }
}

/* M^K(omega): face-block closed form == direct (average of one-sided products), all entries incl.
 * boundary (T = 0 there); App. D as printed with its typos corrected == both on interior entries. */
static void test_K(void **state)
{
    tu_rng r;
    int k;
    (void)state;
    tu_rng_seed(&r, 7);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *w = tu_rng_vector(&r, m->ne), *T = malloc(sizeof(double) * m->ne), *d1 = malloc(sizeof(double) * m->nf), sc, err;
        dt2_csr *M = dt2_pairing_K(m, w);
        int e, f, c, nint = 0;
        err = cmp_all(m, M, dir_K, w, &sc);
        assert_true(sc > 0.1);
        assert_true(err < 1e-12 * sc);
        dt2_dirac_T(m, w, T, NULL);
        for (f = 0; f < m->nf; f++) d1[f] = w[m->fe[3 * f]] * m->fsgn[3 * f] + w[m->fe[3 * f + 1]] * m->fsgn[3 * f + 1]
                                          + w[m->fe[3 * f + 2]] * m->fsgn[3 * f + 2];
        for (e = 0; e < m->ne; e++) {
            double v = dt2_pair_K_appd_diag(m, e, T, d1);
            if (isnan(v)) continue;
            nint++;
            assert_true(fabs(v - dt2_csr_get(M, e, e)) < 1e-12 * sc);
        }
        for (f = 0; f < m->nf; f++)
            for (c = 0; c < 3; c++) {
                int a = m->fe[3 * f + c], b = m->fe[3 * f + (c + 1) % 3];
                double v = dt2_pair_K_appd_off(m, f, c, T, d1);
                if (isnan(v)) continue;
                v *= m->fsgn[3 * f + c] * m->fsgn[3 * f + (c + 1) % 3];
                assert_true(fabs(v - dt2_csr_get(M, a, b)) < 1e-12 * sc);
            }
        assert_true(nint > m->ne / 4);
        dt2_csr_free(&M); free(w); free(T); free(d1); dt2_mesh_free(&m);
    }
}

/* The three index typos of App. D's M^K_(ij,ij) each change the value: the printed form fails. */
static void test_K_printed_typos(void **state)
{
    dt2_mesh *m = mesh_k(0);
    tu_rng r;
    double *w, *T, *d1;
    int e, f, found = 0;
    (void)state;
    tu_rng_seed(&r, 8);
    w = tu_rng_vector(&r, m->ne); T = malloc(sizeof(double) * m->ne); d1 = malloc(sizeof(double) * m->nf);
    dt2_dirac_T(m, w, T, NULL);
    for (f = 0; f < m->nf; f++) d1[f] = w[m->fe[3 * f]] * m->fsgn[3 * f] + w[m->fe[3 * f + 1]] * m->fsgn[3 * f + 1]
                                      + w[m->fe[3 * f + 2]] * m->fsgn[3 * f + 2];
    for (e = 0; e < m->ne && !found; e++) {
        double v = dt2_pair_K_appd_diag(m, e, T, d1), d = td_pair_dirac(m, e, e, w, 0);
        int F1 = m->ef[2 * e + 1], i = m->ev[2 * e], j = m->ev[2 * e + 1], l, c, cl = 0, ci = 0, cj = 0, Eij = e;
        double typo;
        if (isnan(v)) continue;
        found = 1;
        assert_true(fabs(v - d) < 1e-12);
        l = m->fv[3 * F1 + m->ec[2 * e + 1]];
        for (c = 0; c < 3; c++) {
            int x = m->fv[3 * F1 + c];
            if (x == l) cl = c; else if (x == i) ci = c; else if (x == j) cj = c;
        }
        /* printed: ... + T_ij (cot ilj + cot lji) / (12 a_jil) in place of T_lj: differs unless T_ij = T_lj */
        {
            int Elj = m->fe[3 * F1 + ci];           /* edge lj is opposite i */
            typo = v + (T[Eij] - T[Elj]) * (m->cot[3 * F1 + cl] + m->cot[3 * F1 + cj]) / (12 * m->area[F1]);
            assert_true(fabs(typo - d) > 1e-6);
        }
    }
    assert_true(found);
    free(w); free(T); free(d1); dt2_mesh_free(&m);
}

static void test_Kbar(void **state)
{
    tu_rng r;
    int k;
    (void)state;
    tu_rng_seed(&r, 9);
    for (k = 0; k < NMESH; k++) {
        dt2_mesh *m = mesh_k(k);
        double *w = tu_rng_vector(&r, m->ne), sc, err;
        dt2_csr *M = dt2_pairing_Kbar(m, w);
        err = cmp_all(m, M, dir_Kbar, w, &sc);
        assert_true(sc > 0.1);
        assert_true(err < 1e-12 * sc);
        dt2_csr_free(&M); free(w); dt2_mesh_free(&m);
    }
}

/* T_ij(d0 f) = 0 for linear f on planar meshes (Sec. 5); not for quadratic f */
static void test_T_linear(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        dt2_mesh *m = mesh_k(k);
        double *w = malloc(sizeof(double) * m->ne), *T = malloc(sizeof(double) * m->ne), mx = 0, mq = 0;
        int e;
        for (e = 0; e < m->ne; e++) {
            const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
            w[e] = (0.3 + 2 * b[0] - 1.5 * b[1]) - (0.3 + 2 * a[0] - 1.5 * a[1]);
        }
        dt2_dirac_T(m, w, T, NULL);
        for (e = 0; e < m->ne; e++) mx = fmax(mx, fabs(T[e]));
        assert_true(mx < 1e-12);
        for (e = 0; e < m->ne; e++) {
            const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
            w[e] = b[0] * b[0] - a[0] * a[0];
        }
        dt2_dirac_T(m, w, T, NULL);
        for (e = 0; e < m->ne; e++) mq = fmax(mq, fabs(T[e]));
        assert_true(mq > 1e-3);
        free(w); free(T); dt2_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_id),
        cmocka_unit_test(test_bc),
        cmocka_unit_test(test_mu),
        cmocka_unit_test(test_K),
        cmocka_unit_test(test_K_printed_typos),
        cmocka_unit_test(test_Kbar),
        cmocka_unit_test(test_T_linear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
