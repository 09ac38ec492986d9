/* test_dec.c: d1 d0 = 0, cotan Laplacian, M^Id (Eq. 25) vs exact quadrature, BK99 identity, scaling. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"

#define NMESH 9
static dt2_mesh *meshes[NMESH];

static int setup(void **state)
{
    int n = 0;
    (void)state;
    meshes[n++] = tu_mesh_square(9, 0.3, 0, 101);
    meshes[n++] = tu_mesh_square(6, 0.3, 1, 102);          /* ~50% obtuse */
    meshes[n++] = tu_mesh_disk(8, 0.25, 0, 103);
    meshes[n++] = tu_mesh_disk(6, 0.2, 1, 104);
    meshes[n++] = tu_mesh_paraboloid(7, 0.3, 0, 0.8, 105);
    meshes[n++] = tu_mesh_paraboloid(5, 0.2, 1, 0.5, 106);  /* curved and obtuse */
    meshes[n++] = tu_mesh_sphere_cap(7, 0.2, 0, 1.3, 107);
    meshes[n++] = tu_mesh_sphere_cap(5, 0.2, 1, 0.9, 108);
    meshes[n++] = tu_mesh_icosphere(2, 0.3, 109);
    return 0;
}

static int teardown(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMESH; k++) dt2_mesh_free(&meshes[k]);
    return 0;
}

static double csr_maxabs(const dt2_csr *A)
{
    double m = 0;
    int k;
    for (k = 0; k < A->p[A->nrow]; k++) m = fmax(m, fabs(A->x[k]));
    return m;
}

/* max |A - B| over the union of both patterns */
static double csr_maxdiff(const dt2_csr *A, const dt2_csr *B)
{
    dt2_csr *D = dt2_csr_add(1.0, A, -1.0, B);
    double m;
    assert_non_null(D);
    m = csr_maxabs(D);
    dt2_csr_free(&D);
    return m;
}

static dt2_csr *diag_of(const dt2_mesh *m, int which)
{
    double *d = malloc((size_t)(which ? m->nv : m->ne) * sizeof(double));
    dt2_csr *D;
    if (which) dt2_star0(m, d); else dt2_hodge1_diag(m, d);
    D = dt2_csr_diag(which ? m->nv : m->ne, d);
    free(d);
    return D;
}

static void test_d1_d0_zero(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_csr *d0 = dt2_d0(meshes[k]), *d1 = dt2_d1(meshes[k]), *P = dt2_csr_multiply(d1, d0);
        assert_int_equal(d0->nrow, meshes[k]->ne); assert_int_equal(d0->ncol, meshes[k]->nv);
        assert_int_equal(d1->nrow, meshes[k]->nf); assert_int_equal(d1->ncol, meshes[k]->ne);
        assert_true(csr_maxabs(P) == 0.0);                       /* exactly */
        dt2_csr_free(&d0); dt2_csr_free(&d1); dt2_csr_free(&P);
    }
}

/* Sign conventions: d0 f = f(v1) - f(v0); d1 is the ccw circulation, so the
 * rotation u = (-y, x) (curl 2) gives (d1 alpha)_f = 2 area_f on planar meshes. */
static void test_signs(void **state)
{
    int k, e, f;
    (void)state;
    for (k = 0; k < 4; k++) {
        const dt2_mesh *m = meshes[k];
        double *a = malloc((size_t)m->ne * sizeof(double)), *c = malloc((size_t)m->nf * sizeof(double));
        double *fx = malloc((size_t)m->nv * sizeof(double)), *g = malloc((size_t)m->ne * sizeof(double));
        dt2_csr *d0 = dt2_d0(m), *d1 = dt2_d1(m);
        for (e = 0; e < m->ne; e++) {
            const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
            double mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]);
            a[e] = -my * (q[0] - p[0]) + mx * (q[1] - p[1]);     /* exact: u is linear */
        }
        dt2_csr_spmv(d1, a, c);
        for (f = 0; f < m->nf; f++) assert_true(fabs(c[f] - 2.0 * m->area[f]) < 1e-13);
        for (e = 0; e < m->nv; e++) fx[e] = m->pos[3 * e] + 3.0 * m->pos[3 * e + 1];
        dt2_csr_spmv(d0, fx, g);
        for (e = 0; e < m->ne; e++) assert_true(g[e] == fx[m->ev[2 * e + 1]] - fx[m->ev[2 * e]]);
        dt2_csr_free(&d0); dt2_csr_free(&d1);
        free(a); free(c); free(fx); free(g);
    }
}

static void test_cotan_laplacian(void **state)
{
    int k, v;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        dt2_csr *L = dt2_cotan_laplacian(m), *d0 = dt2_d0(m), *d0t = dt2_csr_transpose(d0);
        dt2_csr *H = diag_of(m, 0), *Hd0 = dt2_csr_multiply(H, d0), *L2 = dt2_csr_multiply(d0t, Hd0);
        double *f = malloc((size_t)m->nv * sizeof(double)), *y = malloc((size_t)m->nv * sizeof(double));
        assert_true(csr_maxdiff(L, L2) < 1e-14);                 /* it is d0^t H d0 */
        for (v = 0; v < m->nv; v++) f[v] = 1.0;
        dt2_csr_spmv(L, f, y);
        for (v = 0; v < m->nv; v++) assert_true(fabs(y[v]) < 1e-12);
        if (m->planar) {                                         /* linear precision inside */
            for (v = 0; v < m->nv; v++) f[v] = 0.7 - 1.3 * m->pos[3 * v] + 2.1 * m->pos[3 * v + 1];
            dt2_csr_spmv(L, f, y);
            for (v = 0; v < m->nv; v++) if (!m->vbnd[v]) assert_true(fabs(y[v]) < 1e-12);
        }
        dt2_csr_free(&L); dt2_csr_free(&d0); dt2_csr_free(&d0t); dt2_csr_free(&H);
        dt2_csr_free(&Hd0); dt2_csr_free(&L2);
        free(f); free(y);
    }
}

static void test_star0_hodge1(void **state)
{
    int k, v, e;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        double *s = malloc((size_t)m->nv * sizeof(double)), *h = malloc((size_t)m->ne * sizeof(double));
        double A = 0, S = 0;
        dt2_star0(m, s); dt2_hodge1_diag(m, h);
        for (v = 0; v < m->nf; v++) A += m->area[v];
        for (v = 0; v < m->nv; v++) { assert_true(s[v] > 0); S += s[v]; }
        assert_true(fabs(S - A) < 1e-13 * A);
        for (e = 0; e < m->ne; e++) {
            double want = 0;
            int sd;
            for (sd = 0; sd < 2; sd++)
                if (m->ef[2 * e + sd] >= 0) want += 0.5 * m->cot[3 * m->ef[2 * e + sd] + m->ec[2 * e + sd]];
            assert_true(h[e] == want);                           /* one term on the boundary */
        }
        free(s); free(h);
    }
}

/* M^Id by exact quadrature of Phi_ij = phi_i grad phi_j - phi_j grad phi_i
 * with ambient gradients from positions; the edge-midpoint rule is exact for
 * the quadratic integrands. */
static dt2_csr *mass1_quadrature(const dt2_mesh *m)
{
    static const double B[3][3] = {{0, .5, .5}, {.5, 0, .5}, {.5, .5, 0}};
    dt2_triplet *T = dt2_triplet_new(m->ne, m->ne, 9 * m->nf);
    dt2_csr *M;
    int f, q, c, d, k;
    for (f = 0; f < m->nf; f++) {
        double g[9], nrm[3], P[3][3][3], Ml[9] = {0}, A, u[3], w[3];
        const double *p0 = m->pos + 3 * m->fv[3 * f], *p1 = m->pos + 3 * m->fv[3 * f + 1], *p2 = m->pos + 3 * m->fv[3 * f + 2];
        dt2_face_gradients(m, f, g, nrm);
        for (k = 0; k < 3; k++) { u[k] = p1[k] - p0[k]; w[k] = p2[k] - p0[k]; }
        A = 0.5 * ((u[1] * w[2] - u[2] * w[1]) * nrm[0] + (u[2] * w[0] - u[0] * w[2]) * nrm[1] + (u[0] * w[1] - u[1] * w[0]) * nrm[2]);
        for (q = 0; q < 3; q++)
            for (c = 0; c < 3; c++) {
                int a = (c + 1) % 3, b = (c + 2) % 3;
                for (k = 0; k < 3; k++)
                    P[q][c][k] = m->fsgn[3 * f + c] * (B[q][a] * g[3 * b + k] - B[q][b] * g[3 * a + k]);
            }
        for (q = 0; q < 3; q++)
            for (c = 0; c < 3; c++)
                for (d = 0; d < 3; d++)
                    Ml[3 * c + d] += A / 3.0 * (P[q][c][0] * P[q][d][0] + P[q][c][1] * P[q][d][1] + P[q][c][2] * P[q][d][2]);
        for (c = 0; c < 3; c++)
            for (d = 0; d < 3; d++) dt2_triplet_add(T, m->fe[3 * f + c], m->fe[3 * f + d], Ml[3 * c + d]);
    }
    M = dt2_csr_from_triplet(T);
    dt2_triplet_free(&T);
    return M;
}

static void test_mass1_quadrature(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        dt2_csr *M = dt2_mass1(meshes[k]), *Q = mass1_quadrature(meshes[k]), *Mt = dt2_csr_transpose(M);
        double diff = csr_maxdiff(M, Q), scale = fmax(1.0, csr_maxabs(M));
        if (diff >= 1e-12 * scale) fprintf(stderr, "mesh %d: |M - quadrature| = %g (max %g)\n", k, diff, scale);
        assert_true(diff < 1e-12 * scale);
        assert_true(csr_maxdiff(M, Mt) == 0.0);                 /* symmetric */
        dt2_csr_free(&M); dt2_csr_free(&Q); dt2_csr_free(&Mt);
    }
}

/* The paper's closed form, entry by entry. */
static void test_mass1_eq25(void **state)
{
    int k, e, s, f, c;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        dt2_csr *M = dt2_mass1(m);
        for (e = 0; e < m->ne; e++) {
            double want = 0;
            for (s = 0; s < 2; s++) {
                const double *ct;
                if (m->ef[2 * e + s] < 0) continue;
                ct = m->cot + 3 * m->ef[2 * e + s]; c = m->ec[2 * e + s];
                want += ct[c] / 4.0 + (ct[(c + 1) % 3] + ct[(c + 2) % 3]) / 12.0;
            }
            assert_true(fabs(dt2_csr_get(M, e, e) - want) < 1e-14 * (1 + fabs(want)));
        }
        for (f = 0; f < m->nf; f++)
            for (c = 0; c < 3; c++) {      /* ij = edge c, jk = edge c+1, j = corner c+2 */
                const double *ct = m->cot + 3 * f;
                int d = (c + 1) % 3, j = (c + 2) % 3;
                double want = (ct[j] - ct[c] - ct[d]) / 12.0 * m->fsgn[3 * f + c] * m->fsgn[3 * f + d];
                assert_true(fabs(dt2_csr_get(M, m->fe[3 * f + c], m->fe[3 * f + d]) - want) < 1e-14);
            }
        dt2_csr_free(&M);
    }
}

/* [BK99]: d0^t M^Id d0 == d0^t H^Id d0 (App. B). */
static void test_bk99_identity(void **state)
{
    int k;
    (void)state;
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        dt2_csr *M = dt2_mass1(m), *d0 = dt2_d0(m), *d0t = dt2_csr_transpose(d0);
        dt2_csr *Md0 = dt2_csr_multiply(M, d0), *LM = dt2_csr_multiply(d0t, Md0), *L = dt2_cotan_laplacian(m);
        assert_true(csr_maxdiff(LM, L) < 1e-12);
        dt2_csr_free(&M); dt2_csr_free(&d0); dt2_csr_free(&d0t); dt2_csr_free(&Md0);
        dt2_csr_free(&LM); dt2_csr_free(&L);
    }
}

static void test_mass1_spd_solve(void **state)
{
    int k, e;
    tu_rng r;
    (void)state;
    tu_rng_seed(&r, 5);
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        dt2_csr *M = dt2_mass1(m), *Mn = dt2_csr_add(-1.0, M, 0.0, M);
        dt2_chol *C = NULL;
        double *x = malloc((size_t)2 * m->ne * sizeof(double)), *b = malloc((size_t)2 * m->ne * sizeof(double));
        double *y = malloc((size_t)2 * m->ne * sizeof(double)), xmax = 0;
        for (e = 0; e < 2 * m->ne; e++) { x[e] = tu_rng_range(&r, -1, 1); xmax = fmax(xmax, fabs(x[e])); }
        dt2_csr_spmv(M, x, b); dt2_csr_spmv(M, x + m->ne, b + m->ne);
        assert_int_equal(dt2_chol_factor(M, &C), DT2_OK);
        assert_int_equal(dt2_chol_solve(C, 2, b, y), DT2_OK);
        for (e = 0; e < 2 * m->ne; e++) assert_true(fabs(y[e] - x[e]) < 1e-10 * xmax);
        dt2_chol_free(&C);
        assert_int_equal(dt2_chol_factor(Mn, &C), DT2_ERR_NUMERIC);  /* -M is not */
        assert_null(C);
        dt2_csr_free(&M); dt2_csr_free(&Mn);
        free(x); free(b); free(y);
    }
}

/* Whitney forms reproduce constant fields (planar) and have tangential
 * component alpha_e / l_e along every edge (all meshes). */
static void test_whitney(void **state)
{
    int k, e, f, c, i;
    tu_rng r;
    (void)state;
    tu_rng_seed(&r, 17);
    for (k = 0; k < NMESH; k++) {
        const dt2_mesh *m = meshes[k];
        double *a = malloc((size_t)m->ne * sizeof(double)), u[3] = {0.3, -1.7, 0}, out[3];
        if (m->planar) {
            for (e = 0; e < m->ne; e++) {
                const double *p = m->pos + 3 * m->ev[2 * e], *q = m->pos + 3 * m->ev[2 * e + 1];
                a[e] = u[0] * (q[0] - p[0]) + u[1] * (q[1] - p[1]);
            }
            for (f = 0; f < m->nf; f++) {
                double b[3] = {tu_rng_uniform(&r), tu_rng_uniform(&r), 0};
                if (b[0] + b[1] > 1) { b[0] = 1 - b[0]; b[1] = 1 - b[1]; }
                b[2] = 1 - b[0] - b[1];
                dt2_whitney_eval(m, a, f, b, out);
                for (i = 0; i < 3; i++) assert_true(fabs(out[i] - u[i]) < 1e-12);
            }
        }
        for (e = 0; e < m->ne; e++) a[e] = tu_rng_range(&r, -1, 1);
        for (f = 0; f < m->nf; f++)
            for (c = 0; c < 3; c++) {
                int ed = m->fe[3 * f + c];
                const double *p = m->pos + 3 * m->ev[2 * ed], *q = m->pos + 3 * m->ev[2 * ed + 1];
                double b[3], t = tu_rng_uniform(&r), tan = 0;
                b[c] = 0; b[(c + 1) % 3] = t; b[(c + 2) % 3] = 1 - t;
                dt2_whitney_eval(m, a, f, b, out);
                for (i = 0; i < 3; i++) tan += out[i] * (q[i] - p[i]);
                assert_true(fabs(tan - a[ed]) < 1e-12);
            }
        free(a);
    }
}

/* Scaling positions by s: d0, d1 fixed; star0 ~ s^2; H, M, L ~ s^0;
 * gradients and Whitney fields ~ 1/s. */
/* dt2_whitney_eval_pts (the face's gradients once) and dt2_whitney_basis + dt2_whitney_apply give
 * every point bitwise what dt2_whitney_eval gives, on a curved mesh with a random 1-form; invalid faces and npts < 1 leave zeros / nothing. */
static void test_whitney_pts(void **state)
{
    dt2_mesh *m = tu_mesh_paraboloid(6, 0.2, 1, 0.5, 9);
    tu_rng r;
    double *a, b[3 * 7], out[3 * 7], one[3];
    int f, i;
    (void)state;
    tu_rng_seed(&r, 5);
    a = tu_rng_vector(&r, m->ne);
    for (i = 0; i < 7; i++) {
        double x = tu_rng_uniform(&r), y = tu_rng_uniform(&r) * (1.0 - x);
        b[3 * i] = x; b[3 * i + 1] = y; b[3 * i + 2] = 1.0 - x - y;
    }
    for (f = 0; f < m->nf; f++) {
        double B[9 * 7], two[3 * 7];
        dt2_whitney_eval_pts(m, a, f, 7, b, out);
        dt2_whitney_basis(m, f, 7, b, B);            /* the two-step form: the same bits */
        dt2_whitney_apply(m, a, f, 7, B, two);
        assert_memory_equal(two, out, sizeof two);
        for (i = 0; i < 7; i++) {
            dt2_whitney_eval(m, a, f, b + 3 * i, one);
            assert_memory_equal(one, out + 3 * i, sizeof one);
        }
    }
    out[0] = 1.0;
    dt2_whitney_eval_pts(m, a, m->nf, 1, b, out);
    assert_true(out[0] == 0.0 && out[1] == 0.0 && out[2] == 0.0);
    out[0] = 1.0;
    dt2_whitney_eval_pts(m, a, 0, 0, b, out);
    assert_true(out[0] == 1.0);
    free(a);
    dt2_mesh_free(&m);
}

static void test_scaling(void **state)
{
    static const double S[2] = {1e-6, 1e6};
    int k, i, t;
    (void)state;
    for (k = 0; k < NMESH; k++)
        for (t = 0; t < 2; t++) {
            const dt2_mesh *m = meshes[k];
            dt2_mesh *ms = tu_mesh_scaled(m, S[t]);
            double s = S[t], g[9], gs[9], b[3] = {0.2, 0.3, 0.5}, w[3], ws[3];
            double *a = malloc((size_t)m->nv * sizeof(double)), *as = malloc((size_t)m->nv * sizeof(double));
            double *al = malloc((size_t)m->ne * sizeof(double));
            dt2_csr *A, *As;
            A = dt2_d0(m); As = dt2_d0(ms); assert_true(csr_maxdiff(A, As) == 0.0); dt2_csr_free(&A); dt2_csr_free(&As);
            A = dt2_d1(m); As = dt2_d1(ms); assert_true(csr_maxdiff(A, As) == 0.0); dt2_csr_free(&A); dt2_csr_free(&As);
            A = dt2_mass1(m); As = dt2_mass1(ms); assert_true(csr_maxdiff(A, As) < 1e-12 * csr_maxabs(A)); dt2_csr_free(&A); dt2_csr_free(&As);
            A = dt2_cotan_laplacian(m); As = dt2_cotan_laplacian(ms); assert_true(csr_maxdiff(A, As) < 1e-12 * csr_maxabs(A)); dt2_csr_free(&A); dt2_csr_free(&As);
            dt2_hodge1_diag(m, al);
            {
                double *hs = malloc((size_t)m->ne * sizeof(double));
                dt2_hodge1_diag(ms, hs);
                for (i = 0; i < m->ne; i++) assert_true(fabs(hs[i] - al[i]) < 1e-12 * (1 + fabs(al[i])));
                for (i = 0; i < m->ne; i++) assert_true(fabs(ms->len[i] - s * m->len[i]) < 1e-14 * s * m->len[i]);
                free(hs);
            }
            dt2_star0(m, a); dt2_star0(ms, as);
            for (i = 0; i < m->nv; i++) assert_true(fabs(as[i] - s * s * a[i]) < 1e-12 * s * s * a[i]);
            for (i = 0; i < m->ne; i++) al[i] = sin(i + 1.0);
            for (i = 0; i < m->nf; i += 7) {
                int j;
                dt2_face_gradients(m, i, g, NULL); dt2_face_gradients(ms, i, gs, NULL);
                for (j = 0; j < 9; j++) assert_true(fabs(gs[j] * s - g[j]) < 1e-12 * (1 + fabs(g[j])));
                dt2_whitney_eval(m, al, i, b, w); dt2_whitney_eval(ms, al, i, b, ws);
                for (j = 0; j < 3; j++) assert_true(fabs(ws[j] * s - w[j]) < 1e-12 * (1 + fabs(w[j])));
            }
            dt2_mesh_free(&ms);
            free(a); free(as); free(al);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_d1_d0_zero),
        cmocka_unit_test(test_signs),
        cmocka_unit_test(test_cotan_laplacian),
        cmocka_unit_test(test_star0_hodge1),
        cmocka_unit_test(test_mass1_quadrature),
        cmocka_unit_test(test_mass1_eq25),
        cmocka_unit_test(test_bk99_identity),
        cmocka_unit_test(test_mass1_spd_solve),
        cmocka_unit_test(test_whitney),
        cmocka_unit_test(test_scaling),
        cmocka_unit_test(test_whitney_pts),
    };
    return cmocka_run_group_tests_name("dec", tests, setup, teardown);
}
