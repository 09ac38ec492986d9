/* test_patch.c: unfolded patches are isometric and framed as documented; fits are exact for linear forms; the growth rule;
 * dt2_tensor_new's fits (four patches at a time) are bitwise those of the one-patch API, its Dirac profiles
 * bitwise the reference sums; dt2_cov_operator writes every value of its R; the first pass's eight-at-a-time
 * butterflies and face patches (butterfly.c) are bitwise dt2_patch_edge / dt2_patch_face, and the second
 * pass's eight-face entries bitwise the per-face formula. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "dt2.h"
#include "util_mesh.h"
#include "../src/whitney.h"

static double dist(const double *a, const double *b) { return hypot(a[0] - b[0], a[1] - b[1]); }

static void check_isometric(const dt2_mesh *m, const dt2_patch *p)
{
    int k, c;
    for (k = 0; k < p->nf; k++) {
        int f = p->f[k];
        for (c = 0; c < 3; c++) {
            const double *a = p->fxy + 6 * k + 2 * ((c + 1) % 3), *b = p->fxy + 6 * k + 2 * ((c + 2) % 3);
            assert_true(fabs(dist(a, b) - m->len[m->fe[3 * f + c]]) < 1e-12);
        }
        /* counter-clockwise in the plane */
        assert_true((p->fxy[6 * k + 2] - p->fxy[6 * k]) * (p->fxy[6 * k + 5] - p->fxy[6 * k + 1])
                    - (p->fxy[6 * k + 4] - p->fxy[6 * k]) * (p->fxy[6 * k + 3] - p->fxy[6 * k + 1]) > 0);
    }
    for (k = 0; k < p->ne; k++) assert_true(fabs(dist(p->seg + 4 * k, p->seg + 4 * k + 2) - m->len[p->e[k]]) < 1e-12);
}

static void test_unfold_frames(void **state)
{
    int mk;
    (void)state;
    for (mk = 0; mk < 2; mk++) {
        dt2_mesh *m = mk ? tu_mesh_paraboloid(6, 0.2, 0, 0.8, 1) : tu_mesh_disk(6, 0.25, 1, 2);
        dt2_patch p;
        int e, f, r;
        for (r = 1; r <= 2; r++)
            for (e = 0; e < m->ne; e++) {
                assert_true(dt2_patch_edge(m, e, r, &p) >= 0);
                check_isometric(m, &p);
                if (r == 1 && !m->ebnd[e]) assert_true(p.nf <= 6 && p.ne <= 13 && p.nf >= 2);
                /* frame: v0 at (-l/2, 0), v1 at (l/2, 0), k side above */
                {
                    int q;
                    for (q = 0; q < p.ne && p.e[q] != e; q++) ;
                    assert_true(q < p.ne);
                    assert_true(fabs(p.seg[4 * q] + 0.5 * m->len[e]) < 1e-12 && fabs(p.seg[4 * q + 1]) < 1e-12);
                    assert_true(fabs(p.seg[4 * q + 2] - 0.5 * m->len[e]) < 1e-12 && fabs(p.seg[4 * q + 3]) < 1e-12);
                }
                if (m->ef[2 * e] >= 0) {
                    int c = m->ec[2 * e];
                    assert_int_equal(p.f[0], m->ef[2 * e]);
                    assert_true(p.fxy[2 * c + 1] > 0);
                }
            }
        for (f = 0; f < m->nf; f++) {
            assert_true(dt2_patch_face(m, f, 1, &p) >= 0);
            check_isometric(m, &p);
            assert_true(p.nf <= 4 && p.ne <= 9);
            assert_true(fabs(p.fxy[1] - p.fxy[3]) < 1e-12 && p.fxy[2] > p.fxy[0] && p.fxy[5] > p.fxy[1]);
            assert_true(fabs(p.fxy[0] + p.fxy[2] + p.fxy[4]) < 1e-12 && fabs(p.fxy[1] + p.fxy[3] + p.fxy[5]) < 1e-12);
        }
        if (m->planar)                                 /* planar: a rigid motion of the mesh */
            for (e = 0; e < m->ne; e++) {
                int i, j;
                dt2_patch_edge(m, e, 2, &p);
                for (i = 0; i < p.nv; i++)
                    for (j = 0; j < i; j++) {
                        const double *a = m->pos + 3 * p.v[i], *b = m->pos + 3 * p.v[j];
                        assert_true(fabs(dist(p.xy + 2 * i, p.xy + 2 * j) - hypot(a[0] - b[0], a[1] - b[1])) < 1e-11);
                    }
            }
        dt2_mesh_free(&m);
    }
}

/* A general linear 1-form u = b + A x (planar): zero residual, sigma_bar = sym(A) rotated into the
 * patch frame, v6 = -(A21 - A12)/2, for all three LAPACK/Householder drivers. */
static void test_fit_linear(void **state)
{
    dt2_mesh *m = tu_mesh_disk(7, 0.25, 0, 3);
    const double A[4] = {0.7, -1.1, 0.4, 0.25}, b[2] = {0.3, -0.8};
    double *al = malloc(sizeof(double) * m->ne), res[DT2_PATCH_MAXE];
    int e, drv, k;
    (void)state;
    for (e = 0; e < m->ne; e++) {
        const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
        double x = 0.5 * (p[0] + q[0]), y = 0.5 * (p[1] + q[1]);
        al[e] = (b[0] + A[0] * x + A[1] * y) * (q[0] - p[0]) + (b[1] + A[2] * x + A[3] * y) * (q[1] - p[1]);
    }
    for (drv = 0; drv < 3; drv++) {
        dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
        o.driver = drv;
        for (e = 0; e < m->ne; e++) {
            dt2_patch p;
            dt2_fit fit;
            const double *a = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
            double ux = q[0] - a[0], uy = q[1] - a[1], L = hypot(ux, uy), S11, S12, S22, c2, s2;
            assert_true(dt2_fit_edge(m, e, al, &o, &p, &fit, res) >= 0);
            for (k = 0; k < p.ne; k++) assert_true(fabs(res[k]) < 1e-13);
            ux /= L; uy /= L;
            /* sym(A) in the frame (u, Ju): R^t S R */
            S11 = A[0]; S22 = A[3]; S12 = 0.5 * (A[1] + A[2]);
            c2 = ux * ux - uy * uy; s2 = 2 * ux * uy;
            assert_true(fabs(fit.v[2] - 0.5 * (S11 + S22)) < 1e-11);
            assert_true(fabs(fit.v[3] - (S12 * c2 - 0.5 * (S11 - S22) * s2)) < 1e-11);
            assert_true(fabs(fit.v[4] - (0.5 * (S11 - S22) * c2 + S12 * s2)) < 1e-11);
            assert_true(fabs(fit.v[5] - 0.5 * (A[1] - A[2])) < 1e-11);
            assert_true(fit.rcond > 0 && fit.rcond <= 1);
        }
    }
    free(al); dt2_mesh_free(&m);
}

/* The drivers agree on non-linear data (least squares, not interpolation) to 1e-12. */
static void test_drivers_agree(void **state)
{
    dt2_mesh *m = tu_mesh_paraboloid(6, 0.2, 0, 0.5, 4);
    tu_rng r;
    double *al = malloc(sizeof(double) * m->ne);
    int e, k;
    (void)state;
    tu_rng_seed(&r, 9);
    for (e = 0; e < m->ne; e++) al[e] = tu_rng_range(&r, -1, 1);
    for (e = 0; e < m->ne; e++) {
        dt2_patch p;
        dt2_fit f0, f1, f2;
        dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
        dt2_patch_edge(m, e, 1, &p);
        if (p.ne < 8) continue;
        o.driver = DT2_FIT_HOUSEHOLDER; dt2_fit_patch(&p, al, &o, &f0, NULL);
        o.driver = DT2_FIT_DGELS; dt2_fit_patch(&p, al, &o, &f1, NULL);
        o.driver = DT2_FIT_DGELSS; dt2_fit_patch(&p, al, &o, &f2, NULL);
        for (k = 0; k < 6; k++) {
            double s = 1 + fabs(f2.v[k]);
            assert_true(fabs(f0.v[k] - f2.v[k]) < 1e-10 * s && fabs(f1.v[k] - f2.v[k]) < 1e-10 * s);
        }
        /* Frobenius rcond within a factor 6 of sigma_min / sigma_max */
        assert_true(f0.rcond <= f2.rcond * (1 + 1e-12) && f0.rcond >= f2.rcond / 6.0);
    }
    free(al); dt2_mesh_free(&m);
}

/* Degenerate patches: (1) a corner triangle of a square whose face patch has 5 edges (rank <= 5)
 * must grow and then fit linear data exactly; (2) a two-triangle mesh cannot grow: warning and
 * minimum-norm fit; (3) an rcond threshold of 0.9 makes every patch grow (counted). */
static void test_growth_rule(void **state)
{
    static const double P[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    static const int F[6] = {0, 1, 2, 0, 2, 3};
    /* 4 x 4 vertex grid, every cell cut along the same diagonal: two corner "ears" */
    double G[48];
    int GF[54], i, j, n = 0;
    dt2_mesh *m, *m2 = tu_mesh_from_arrays("two", 4, P, 2, F);
    for (j = 0; j < 4; j++) for (i = 0; i < 4; i++) { G[3 * (4 * j + i)] = i; G[3 * (4 * j + i) + 1] = j; G[3 * (4 * j + i) + 2] = 0; }
    for (j = 0; j < 3; j++) for (i = 0; i < 3; i++) {
        int a = 4 * j + i;
        GF[n++] = a; GF[n++] = a + 1; GF[n++] = a + 5;
        GF[n++] = a; GF[n++] = a + 5; GF[n++] = a + 4;
    }
    m = tu_mesh_from_arrays("ears", 16, G, 18, GF);
    double *al = malloc(sizeof(double) * m->ne), res[DT2_PATCH_MAXE], al2[5];
    dt2_tensor *T = NULL;
    dt2_tensor_opts o9 = DT2_TENSOR_OPTS_INIT;
    dt2_patch p;
    dt2_fit fit;
    int e, f, k, ncorner = 0, ng;
    (void)state;
    for (e = 0; e < m->ne; e++) {
        const double *a = m->pos + 3 * m->ev[2 * e], *b = m->pos + 3 * m->ev[2 * e + 1];
        al[e] = (b[0] * b[0] - a[0] * a[0]) * 0.5 + 2 * (b[1] - a[1]) + (b[0] * b[1] - a[0] * a[1]);
    }
    for (f = 0; f < m->nf; f++) {
        int nb = m->ebnd[m->fe[3 * f]] + m->ebnd[m->fe[3 * f + 1]] + m->ebnd[m->fe[3 * f + 2]];
        if (nb < 2) continue;
        ncorner++;
        dt2_patch_face(m, f, 1, &p);
        assert_true(p.ne < 6);
        assert_int_equal(dt2_fit_face(m, f, al, NULL, &p, &fit, res), DT2_OK);
        assert_true(fit.grown == 1 && fit.rings >= 2 && p.ne >= 6 && fit.rcond >= 0.02);   /* the default rcond_min */
        for (k = 0; k < p.ne; k++) assert_true(fabs(res[k]) < 1e-13);
        assert_true(fabs(fit.v[2] - 0.5) < 1e-12);          /* sym grad of x dx/1 + y dx + x dy: I/2 + B */
        assert_true(fabs(fabs(fit.v[3]) + fabs(fit.v[4]) - 1.0) < 1e-12 || fit.v[3] * fit.v[3] + fit.v[4] * fit.v[4] > 0.99);
    }
    assert_true(ncorner >= 1);
    assert_true(dt2_tensor_new(m, al, NULL, &T) >= 0);
    assert_true(T->ngrown >= ncorner);
    ng = T->ngrown;
    dt2_tensor_free(&T);
    o9.rcond_min = 0.9;
    assert_true(dt2_tensor_new(m, al, &o9, &T) >= 0);
    assert_true(T->ngrown > ng && T->ngrown + T->nill >= m->ne + m->nf - 1);
    dt2_tensor_free(&T);
    for (e = 0; e < 5; e++) {                          /* a linear form: u = (0.3 + x, 2 - y + x) */
        const double *a = m2->pos + 3 * m2->ev[2 * e], *b = m2->pos + 3 * m2->ev[2 * e + 1];
        double x = 0.5 * (a[0] + b[0]), y = 0.5 * (a[1] + b[1]);
        al2[e] = (0.3 + x) * (b[0] - a[0]) + (2 - y + x) * (b[1] - a[1]);
    }
    assert_int_equal(dt2_fit_edge(m2, 0, al2, NULL, &p, &fit, res), DT2_WARN_ILL_PATCH);
    assert_true(fit.rcond < 1e-8);
    for (k = 0; k < 6; k++) assert_true(isfinite(fit.v[k]));
    for (k = 0; k < p.ne; k++) assert_true(fabs(res[k]) < 1e-12);   /* rank 4 < 6, yet linear data are met */
    free(al); dt2_mesh_free(&m); dt2_mesh_free(&m2);
}

/* dt2_tensor_new fits its ring-1 patches four at a time (fit.c's vector lanes); every edge and face fit
 * must be bitwise the one-patch dt2_fit_edge / dt2_fit_face, on meshes with boundary edges, grown
 * patches, obtuse triangles and curvature, for both growth rules and a driver without lanes. */
static void test_lanes_bitwise(void **state)
{
    int k, g, e, f, nlane = 0;
    (void)state;
    for (k = 0; k < 4; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(14, 0.25, 1, 81) : k == 1 ? tu_mesh_paraboloid(12, 0.2, 0, 0.7, 82)
                    : k == 2 ? tu_mesh_sphere_cap(10, 0.2, 1, 1.2, 83) : tu_mesh_icosphere(2, 0.2, 84);
        tu_rng r;
        double *alpha;
        tu_rng_seed(&r, 85);
        alpha = tu_rng_vector(&r, m->ne);
        for (g = 0; g < 3; g++) {
            dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
            dt2_tensor *T = NULL;
            dt2_patch p;
            dt2_fit fit;
            if (g == 1) o.growth = DT2_GROW_EDGES;
            if (g == 2) o.driver = DT2_FIT_DGELS;
            o.rcond_min = k == 0 ? 0.05 : o.rcond_min;   /* more grown patches on the obtuse disk */
            assert_true(dt2_tensor_new(m, alpha, &o, &T) >= 0);
            for (e = 0; e < m->ne; e++) {
                assert_true(dt2_fit_edge(m, e, alpha, &o, &p, &fit, NULL) >= 0);
                assert_memory_equal(&fit, T->efit + e, sizeof fit);
                nlane += g == 0 && p.rings == 1 && p.ne >= 6;
            }
            for (f = 0; f < m->nf; f++) {
                assert_true(dt2_fit_face(m, f, alpha, &o, &p, &fit, NULL) >= 0);
                assert_memory_equal(&fit, T->ffit + f, sizeof fit);
            }
            if (g == 0) assert_true(T->ngrown > 0 || k == 3);
            dt2_tensor_free(&T);
        }
        free(alpha); dt2_mesh_free(&m);
    }
    assert_true(nlane > 1000);
}

/* The reference profiles (dt2_tensor's eprof / fprof) of patch p with residual res on the edges of its
 * ring-1 face F, by the public dt2_dirac_trace in the order of the documented sums: for each edge,
 * 0.0 + the trace of the face on side 0 + that of side 1 (a face running the edge the other way
 * contributes its two values swapped); 0 on boundary edges. */
static void ref_profiles(const dt2_mesh *m, const dt2_patch *p, const double *res, int F, double t[6])
{
    int c, s, d, k, i;
    for (c = 0; c < 3; c++) {
        int E = m->fe[3 * F + c];
        double t0 = 0.0, t1 = 0.0;
        if (m->ef[2 * E] < 0 || m->ef[2 * E + 1] < 0) { t[2 * c] = t[2 * c + 1] = 0.0; continue; }
        for (s = 0; s < 2; s++) {
            int X = m->ef[2 * E + s];
            double A[3], u[2];
            for (d = 0; d < 3; d++) {              /* X's local residual: its edges' entries in p */
                for (i = 0; i < p->ne && p->e[i] != m->fe[3 * X + d]; i++) ;
                assert_true(i < p->ne);
                A[d] = m->fsgn[3 * X + d] * res[i];
            }
            for (k = 0; k < p->nring1 && p->f[k] != X; k++) ;
            assert_true(k < p->nring1);            /* the faces across F's edges are ring-1 faces */
            dt2_dirac_trace(m, X, m->ec[2 * E + s], A, u);
            if (X == F) { t0 += u[0]; t1 += u[1]; } else { t0 += u[1]; t1 += u[0]; }
        }
        t[2 * c] = t0; t[2 * c + 1] = t1;
    }
}

/* dt2_tensor_new's Dirac profiles (full) are bitwise the reference sums of the one-patch fit's
 * residual, on meshes with boundaries, grown patches and curvature, for both growth rules, and for a
 * 1-form with exact zeros (residuals of +-0: the sums' signed zeros). */
static void test_profiles_bitwise(void **state)
{
    int k, g, e, f, s;
    (void)state;
    for (k = 0; k < 4; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(14, 0.25, 1, 91) : k == 1 ? tu_mesh_paraboloid(12, 0.2, 0, 0.7, 92)
                    : k == 2 ? tu_mesh_sphere_cap(10, 0.2, 1, 1.2, 93) : tu_mesh_square(10, 0.0, 0, 94);
        tu_rng r;
        double *alpha;
        tu_rng_seed(&r, 95);
        alpha = tu_rng_vector(&r, m->ne);
        if (k == 3) for (e = 0; e < m->ne; e++) alpha[e] = e % 3 ? 0.0 : -0.0;   /* every residual a zero */
        for (g = 0; g < 2; g++) {
            dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
            dt2_tensor *T = NULL;
            dt2_patch p;
            dt2_fit fit;
            double res[DT2_PATCH_MAXE], t[6];
            if (g == 1) o.growth = DT2_GROW_EDGES;
            assert_true(dt2_tensor_new(m, alpha, &o, &T) >= 0);
            for (e = 0; e < m->ne; e++) {
                assert_true(dt2_fit_edge(m, e, alpha, &o, &p, &fit, res) >= 0);
                for (s = 0; s < 2; s++) {
                    int F = m->ef[2 * e + s];
                    if (F < 0) { t[0] = t[1] = t[2] = t[3] = t[4] = t[5] = 0.0; }
                    else ref_profiles(m, &p, res, F, t);
                    assert_memory_equal(t, T->eprof + 12 * e + 6 * s, sizeof t);
                }
            }
            for (f = 0; f < m->nf; f++) {
                assert_true(dt2_fit_face(m, f, alpha, &o, &p, &fit, res) >= 0);
                ref_profiles(m, &p, res, f, t);
                assert_memory_equal(t, T->fprof + 6 * f, sizeof t);
            }
            dt2_tensor_free(&T);
        }
        free(alpha); dt2_mesh_free(&m);
    }
}

/* R of nnz values after the heap was left holding a block of them filled with x (malloc hands the
 * freed chunk back: R->x is no longer zeroed, so an entry the assembly missed would keep x). */
static dt2_csr *operator_after(dt2_cov *c, const dt2_tensor *T, size_t nnz, double x)
{
    double *junk = malloc(nnz * sizeof(double));
    dt2_csr *R = NULL;
    size_t k;
    assert_non_null(junk);
    for (k = 0; k < nnz; k++) junk[k] = x;
    free(junk);
    assert_true(dt2_cov_operator(c, T, &R) >= 0);
    return R;
}

/* A random 1-form on m (seed) and the covariant context of m (PCG: no factor is needed). */
static double *operator_setup(const dt2_mesh *m, uint64_t seed, dt2_cov **c)
{
    tu_rng r;
    tu_rng_seed(&r, seed);
    assert_true(dt2_cov_new_solver(m, DT2_SOLVER_PCG, 0, c) >= 0);
    return tu_rng_vector(&r, m->ne);
}

/* dt2_cov_operator writes every value of R (full and mean, open and closed meshes, both growth
 * rules): the same bits after the heap held NaN or 1e300 where R's values go, and all finite. */
static void test_operator_every_entry(void **state)
{
    int k, v, g;
    (void)state;
    for (k = 0; k < 3; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(12, 0.25, 1, 96) : k == 1 ? tu_mesh_icosphere(2, 0.2, 97)
                    : tu_mesh_square(8, 0.0, 0, 98);
        dt2_cov *c = NULL;
        double *alpha = operator_setup(m, 99, &c);
        for (v = 0; v < 2; v++)
            for (g = 0; g < 2; g++) {
                dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
                dt2_tensor *T = NULL;
                dt2_csr *A, *B;
                size_t nnz = (size_t)dt2_cov_mass(c)->p[m->ne], q;
                o.variant = v ? DT2_VARIANT_MEAN : DT2_VARIANT_FULL;
                if (g) o.growth = DT2_GROW_EDGES;
                assert_true(dt2_tensor_new(m, alpha, &o, &T) >= 0);
                A = operator_after(c, T, nnz, NAN);
                B = operator_after(c, T, nnz, 1e300);
                for (q = 0; q < nnz; q++) assert_true(isfinite(A->x[q]));
                assert_memory_equal(A->x, B->x, nnz * sizeof(double));
                dt2_csr_free(&A); dt2_csr_free(&B); dt2_tensor_free(&T);
            }
        dt2_cov_free(&c); free(alpha); dt2_mesh_free(&m);
    }
}

/* A patch of fewer than 6 edges or with a singular R is fitted only when it stays the last
 * (dt2_fit_rule_qr): whatever the rule did, the fit, status and residual of dt2_fit_edge / _face are
 * those of dt2_fit_patch on the patch returned -- on one and two triangles and a face with its flaps
 * (the whole mesh at once), a small grid with corner ears and an unjittered grid, max_rings 1..4,
 * rcond_min 0.02 and 0.9. */
static void test_small_patch_fit(void **state)
{
    static const double pos[] = {0, 0, 0, 1, 0, 0, 0.2, 0.9, 0, 1.1, 1.0, 0};
    static const int fv[] = {0, 1, 2, 1, 3, 2};
    /* a face and its two flaps, the whole mesh: the boundary edge 0-1's ring-1 patch has 7 edges, a
     * singular R (all its faces share vertex 2), and cannot grow */
    static const double fan[] = {0, 0, 0, 1, 0, 0, 0.4, 0.8, 0, 1.3, 0.9, 0, -0.5, 0.7, 0};
    static const int ffv[] = {0, 1, 2, 1, 3, 2, 0, 2, 4};
    double G[48];
    int GF[54], i, j, n = 0, mi, mr, rc, id, is_face, k, nsmall = 0;
    (void)state;
    for (j = 0; j < 4; j++) for (i = 0; i < 4; i++) { G[3 * (4 * j + i)] = i; G[3 * (4 * j + i) + 1] = j; G[3 * (4 * j + i) + 2] = 0; }
    for (j = 0; j < 3; j++) for (i = 0; i < 3; i++) {
        int a = 4 * j + i;
        GF[n++] = a; GF[n++] = a + 1; GF[n++] = a + 5;
        GF[n++] = a; GF[n++] = a + 5; GF[n++] = a + 4;
    }
    for (mi = 0; mi < 5; mi++) {
        dt2_mesh *m = mi < 2 ? tu_mesh_from_arrays("small", 3 + mi, pos, 1 + mi, fv)
                    : mi == 2 ? tu_mesh_from_arrays("ears", 16, G, 18, GF)
                    : mi == 3 ? tu_mesh_square(4, 0.0, 0, 96) : tu_mesh_from_arrays("fan", 5, fan, 3, ffv);
        double *alpha;
        tu_rng r;
        assert_non_null(m);
        tu_rng_seed(&r, 97);
        alpha = tu_rng_vector(&r, m->ne);
        for (mr = 1; mr <= 4; mr++)
            for (rc = 0; rc < 2; rc++)
                for (is_face = 0; is_face < 2; is_face++)
                    for (id = 0; id < (is_face ? m->nf : m->ne); id++) {
                        dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
                        dt2_patch p;
                        dt2_fit fit, ref;
                        double res[DT2_PATCH_MAXE], rr[DT2_PATCH_MAXE];
                        int st, st2;
                        o.max_rings = mr;
                        o.rcond_min = rc ? 0.9 : 0.02;
                        st = is_face ? dt2_fit_face(m, id, alpha, &o, &p, &fit, res) : dt2_fit_edge(m, id, alpha, &o, &p, &fit, res);
                        st2 = dt2_fit_patch(&p, alpha, &o, &ref, rr);
                        assert_true(st >= 0 && st2 >= 0);
                        if (st2 == DT2_WARN_ILL_PATCH || p.ne < 6 || ref.rcond < o.rcond_min) assert_int_equal(st, DT2_WARN_ILL_PATCH);
                        else assert_int_equal(st, DT2_OK);
                        assert_memory_equal(&fit, &ref, sizeof fit);
                        for (k = 0; k < p.ne; k++) assert_memory_equal(res + k, rr + k, sizeof(double));
                        nsmall += p.ne < 6;
                    }
        free(alpha);
        dt2_mesh_free(&m);
    }
    assert_true(nsmall > 0);
}


/* R's entry (i, j) (on M^Id's pattern). */
static double csr_at(const dt2_csr *R, int i, int j)
{
    int q;
    for (q = R->p[i]; q < R->p[i + 1]; q++) if (R->j[q] == j) return R->x[q];
    fail_msg("entry (%d, %d) not on the pattern", i, j);
    return NAN;
}

/* dt2_cov_operator's face entries (eight faces at a time where the CPU has AVX-512) bitwise the
 * per-face formula of dt2_cov_face, written here with the public pairings: full and mean, 3 meshes. */
static void test_operator_faces_bitwise(void **state)
{
    int k, v, f, j;
    (void)state;
    for (k = 0; k < 3; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(12, 0.25, 1, 61) : k == 1 ? tu_mesh_icosphere(2, 0.2, 62)
                    : tu_mesh_paraboloid(9, 0.2, 0, 0.7, 63);
        dt2_cov *c = NULL;
        double *alpha = operator_setup(m, 64, &c);
        for (v = 0; v < 2; v++) {
            dt2_tensor_opts o = DT2_TENSOR_OPTS_INIT;
            dt2_tensor *T = NULL;
            dt2_csr *R = NULL;
            o.variant = v ? DT2_VARIANT_MEAN : DT2_VARIANT_FULL;
            assert_true(dt2_tensor_new(m, alpha, &o, &T) >= 0);
            assert_true(dt2_cov_operator(c, T, &R) >= 0);
            for (f = 0; f < m->nf; f++) {
                const double *w = T->ffit[f].v;
                double K[9] = {0.0}, mu = T->curl[f] / (6.0 * m->area[f]);
                if (T->fprof) dt2_pair_dirac_face(m, f, T->fprof + 6 * (size_t)f, K);
                for (j = 0; j < 3; j++) {
                    int j1 = (j + 1) % 3, a = m->fe[3 * f + j], b = m->fe[3 * f + j1];
                    double c2, s2, mb, mc, x, sg = m->fsgn[3 * f + j] * m->fsgn[3 * f + j1], want, got;
                    dt2_face_eta2(m, f, j, &c2, &s2);
                    dt2_pair_bc_off(m, f, j, c2, s2, &mb, &mc);
                    x = w[2] * dt2_pair_id_off(m, f, j) + w[3] * mb + w[4] * mc + K[3 * j + j1];
                    want = sg * (x - 0.5 * mu); got = csr_at(R, a, b);
                    assert_memory_equal(&want, &got, sizeof want);
                    want = sg * (x + 0.5 * mu); got = csr_at(R, b, a);
                    assert_memory_equal(&want, &got, sizeof want);
                }
            }
            dt2_csr_free(&R); dt2_tensor_free(&T);
        }
        dt2_cov_free(&c); free(alpha); dt2_mesh_free(&m);
    }
}

/* Every field a patch holds (within its counts) equal bit for bit. */
static void assert_same_patch(const dt2_patch *a, const dt2_patch *b)
{
    assert_int_equal(a->nv, b->nv); assert_int_equal(a->ne, b->ne); assert_int_equal(a->nf, b->nf);
    assert_int_equal(a->nring1, b->nring1); assert_int_equal(a->rings, b->rings);
    assert_memory_equal(&a->h, &b->h, sizeof a->h);
    assert_memory_equal(a->v, b->v, (size_t)a->nv * sizeof(int));
    assert_memory_equal(a->xy, b->xy, (size_t)a->nv * 2 * sizeof(double));
    assert_memory_equal(a->e, b->e, (size_t)a->ne * sizeof(int));
    assert_memory_equal(a->seg, b->seg, (size_t)a->ne * 4 * sizeof(double));
    assert_memory_equal(a->f, b->f, (size_t)a->nf * sizeof(int));
    assert_memory_equal(a->fxy, b->fxy, (size_t)a->nf * 6 * sizeof(double));
    assert_memory_equal(a->fle, b->fle, (size_t)a->nf * 3 * sizeof(int));
}

/* dt2_patch_edges8 / dt2_patch_faces8 against the one-patch builders on every group of 8: the
 * lanes they build are bitwise the general builder's patch; where the CPU has AVX-512 they build
 * the common case (every patch of the icosphere, some of each other mesh), none of two
 * tetrahedra's (valence 3: the flaps coincide) and no butterfly of an octahedron (valence 4: two
 * flaps share their apex), whose face patches are the common case. */
static void test_patches8_bitwise(void **state)
{
    static const double tet[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 3, 0, 0, 4, 0, 0, 3, 1, 0, 3, 0, 1};
    static const int tetf[] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3, 4, 6, 5, 4, 5, 7, 4, 7, 6, 5, 6, 7};
    static const double oct[] = {1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1};
    static const int octf[] = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
    static dt2_patch P[8], Q;
    int k, avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")
                    && __builtin_cpu_supports("avx512dq");
    (void)state;
    for (k = 0; k < 7; k++) {
        dt2_mesh *m = k == 0 ? tu_mesh_disk(14, 0.25, 1, 71) : k == 1 ? tu_mesh_paraboloid(12, 0.2, 0, 0.7, 72)
                    : k == 2 ? tu_mesh_sphere_cap(10, 0.2, 1, 1.2, 73) : k == 3 ? tu_mesh_icosphere(2, 0.2, 74)
                    : k == 4 ? tu_mesh_square(8, 0.0, 0, 75) : k == 5 ? tu_mesh_from_arrays("tets", 8, tet, 8, tetf)
                    : tu_mesh_from_arrays("oct", 6, oct, 8, octf);
        int is_face, i0, l, built[2] = {0, 0}, total[2] = {0, 0};
        assert_non_null(m);
        for (is_face = 0; is_face < 2; is_face++) {
            int n = is_face ? m->nf : m->ne;
            for (i0 = 0; i0 + 8 <= n; i0 += 8) {
                int ok = is_face ? dt2_patch_faces8(m, i0, P) : dt2_patch_edges8(m, i0, P);
                for (l = 0; l < 8; l++) {
                    total[is_face]++;
                    if (!(ok >> l & 1)) continue;
                    built[is_face]++;
                    assert_true((is_face ? dt2_patch_face(m, i0 + l, 1, &Q) : dt2_patch_edge(m, i0 + l, 1, &Q)) >= 0);
                    assert_same_patch(P + l, &Q);
                }
            }
            if (!avx512 || k == 5 || (k == 6 && !is_face)) assert_int_equal(built[is_face], 0);
            else if (k == 3 || k == 6) assert_int_equal(built[is_face], total[is_face]);
            else assert_true(built[is_face] > 0);
        }
        dt2_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unfold_frames),
        cmocka_unit_test(test_fit_linear),
        cmocka_unit_test(test_drivers_agree),
        cmocka_unit_test(test_growth_rule),
        cmocka_unit_test(test_lanes_bitwise),
        cmocka_unit_test(test_profiles_bitwise),
        cmocka_unit_test(test_small_patch_fit),
        cmocka_unit_test(test_operator_every_entry),
        cmocka_unit_test(test_patches8_bitwise),
        cmocka_unit_test(test_operator_faces_bitwise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
