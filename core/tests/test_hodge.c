/* test_hodge.c: the Hodge Laplacian on 1-forms (hodge.c) with ARPACK: flat torus (two zero
 * eigenvalues, eigenfields harmonic and spanning du, dv; first nonzero = (2 pi / L)^2), unit
 * sphere (l(l+1) with multiplicity 2(2l+1), converging under refinement), genus counts,
 * M1-orthonormal eigenvectors, eigen-residuals, bad arguments. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "util_mesh.h"

#define PI 3.14159265358979323846

/* Periodic n x k grid on a torus of revolution (R = 1, r = 0.4) for the connectivity, with
 * (if flat) the edge lengths of the flat torus [0, Lu) x [0, Lv): geometry comes from the
 * lengths only, so this is a flat torus.  Vertex (i, j) = i k + j. */
static dt2_mesh *torus(int n, int k, int flat, double Lu, double Lv)
{
    double *p = malloc(3 * n * k * sizeof(double));
    int *f = malloc(6 * n * k * sizeof(int)), q = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < k; j++) {
            double u = 2 * PI * i / n, v = 2 * PI * j / k, *x = p + 3 * (i * k + j);
            x[0] = (1 + 0.4 * cos(v)) * cos(u); x[1] = (1 + 0.4 * cos(v)) * sin(u); x[2] = 0.4 * sin(v);
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < k; j++) {
            int a = i * k + j, b = ((i + 1) % n) * k + j, c = ((i + 1) % n) * k + (j + 1) % k, d = i * k + (j + 1) % k;
            f[q++] = a; f[q++] = b; f[q++] = c; f[q++] = a; f[q++] = c; f[q++] = d;
        }
    dt2_mesh *m = tu_mesh_from_arrays("torus", n * k, p, 2 * n * k, f);
    if (flat) {
        double *len = malloc(m->ne * sizeof(double));
        for (int e = 0; e < m->ne; e++) {
            int a = m->ev[2 * e], b = m->ev[2 * e + 1];
            double du = remainder((double)(b / k - a / k), n) * Lu / n, dv = remainder((double)(b % k - a % k), k) * Lv / k;
            len[e] = hypot(du, dv);
        }
        assert_int_equal(dt2_mesh_set_lengths(m, len), DT2_OK);
        free(len);
    }
    free(p); free(f);
    return m;
}

/* The discrete constant form du (which = 0) or dv (1) of the flat torus. */
static void flat_form(const dt2_mesh *m, int n, int k, double Lu, double Lv, int which, double *x)
{
    for (int e = 0; e < m->ne; e++) {
        int a = m->ev[2 * e], b = m->ev[2 * e + 1];
        x[e] = which == 0 ? remainder((double)(b / k - a / k), n) * Lu / n : remainder((double)(b % k - a % k), k) * Lv / k;
    }
}

static double mdot(const dt2_csr *M, const double *x, const double *y, double *w)
{
    double s = 0;
    dt2_csr_spmv(M, y, w);
    for (int i = 0; i < M->nrow; i++) s += x[i] * w[i];
    return s;
}

static double maxabs(const double *x, int n)
{
    double s = 0;
    for (int i = 0; i < n; i++) s = fmax(s, fabs(x[i]));
    return s;
}

/* Eigen-residual |K x - lambda M1 x| relative to |lambda M1 x| + |K x|, K applied as
 * M1 d0 M0^-1 d0^t M1 x + d1^t M2 d1 x, and M1-orthonormality. */
static void check_pairs(const dt2_mesh *m, int nev, const double *lam, const double *X, double tol)
{
    dt2_csr *M = dt2_mass1(m);
    double *w = malloc(m->ne * sizeof(double)), *dx = malloc(m->nf * sizeof(double));
    double *dl = malloc(m->nv * sizeof(double)), *g = malloc(m->ne * sizeof(double)), *h = malloc(m->ne * sizeof(double));
    double *s0 = malloc(m->nv * sizeof(double));
    dt2_star0(m, s0);
    for (int a = 0; a < nev; a++) {
        const double *x = X + (size_t)a * m->ne;
        for (int b = 0; b <= a; b++)
            assert_true(fabs(mdot(M, x, X + (size_t)b * m->ne, w) - (a == b)) < 1e-8);
        assert_int_equal(dt2_hodge1_parts(m, x, dx, dl), DT2_OK);
        for (int v = 0; v < m->nv; v++) dl[v] *= s0[v];              /* d0^t M1 x */
        memset(g, 0, m->ne * sizeof(double));
        for (int e = 0; e < m->ne; e++) g[e] = dl[m->ev[2 * e + 1]] / s0[m->ev[2 * e + 1]] - dl[m->ev[2 * e]] / s0[m->ev[2 * e]];
        dt2_csr_spmv(M, g, h);                                          /* M1 d0 M0^-1 d0^t M1 x */
        for (int f = 0; f < m->nf; f++)
            for (int c = 0; c < 3; c++) h[m->fe[3 * f + c]] += m->fsgn[3 * f + c] * dx[f] / m->area[f];
        dt2_csr_spmv(M, x, w);
        double r = 0, sc = 0;
        for (int e = 0; e < m->ne; e++) { r = fmax(r, fabs(h[e] - lam[a] * w[e])); sc = fmax(sc, fabs(h[e]) + fabs(lam[a] * w[e])); }
        assert_true(r <= tol * sc + 1e-12);
    }
    dt2_csr_free(&M);
    free(w); free(dx); free(dl); free(g); free(h); free(s0);
}

static void test_flat_torus(void **state)
{
    (void)state;
    const int n = 24, k = 12, nev = 6;
    const double Lu = 2.0, Lv = 1.0;
    dt2_mesh *m = torus(n, k, 1, Lu, Lv);
    double lam[6], *X = malloc(nev * m->ne * sizeof(double)), *dx = malloc(m->nf * sizeof(double));
    double *dl = malloc(m->nv * sizeof(double)), *u = malloc(m->ne * sizeof(double)), *w = malloc(m->ne * sizeof(double));
    dt2_hodge_stats st;
    assert_int_equal(dt2_hodge1_eigs(m, nev, NULL, lam, X, &st), DT2_OK);
    assert_true(st.nconv >= nev);
    /* two zero eigenvalues to round-off, then (2 pi / Lu)^2 = pi^2 (four times: du, dv x cos, sin) */
    assert_true(fabs(lam[0]) < 1e-10 * lam[2] && fabs(lam[1]) < 1e-10 * lam[2]);
    for (int a = 2; a < 6; a++) assert_true(fabs(lam[a] - PI * PI) < 0.02 * PI * PI);
    for (int a = 0; a < 2; a++) {                 /* harmonic: d x = 0 and delta x = 0 */
        const double *x = X + (size_t)a * m->ne;
        assert_int_equal(dt2_hodge1_parts(m, x, dx, dl), DT2_OK);
        double xs = maxabs(x, m->ne);
        assert_true(maxabs(dx, m->nf) < 1e-10 * xs);
        assert_true(maxabs(dl, m->nv) < 1e-8 * xs / (Lv / k));
    }
    /* the harmonic space is span(du, dv): both project onto it with no residual */
    dt2_csr *M = dt2_mass1(m);
    for (int which = 0; which < 2; which++) {
        flat_form(m, n, k, Lu, Lv, which, u);
        double nu = sqrt(mdot(M, u, u, w));
        for (int a = 0; a < 2; a++) {
            double c = mdot(M, X + (size_t)a * m->ne, u, w);
            for (int e = 0; e < m->ne; e++) u[e] -= c * X[(size_t)a * m->ne + e];
        }
        assert_true(sqrt(fabs(mdot(M, u, u, w))) < 1e-8 * nu);
    }
    check_pairs(m, nev, lam, X, 1e-8);
    dt2_csr_free(&M);
    free(X); free(dx); free(dl); free(u); free(w);
    dt2_mesh_free(&m);
}

/* Largest relative error of the first 16 eigenvalues against 2 (x6) and 6 (x10). */
static double sphere_error(int level, double *lam16)
{
    dt2_mesh *m = tu_mesh_icosphere(level, 0.0, 1);
    double *X = malloc(16 * m->ne * sizeof(double)), err = 0;
    assert_int_equal(dt2_hodge1_eigs(m, 16, NULL, lam16, X, NULL), DT2_OK);
    for (int a = 0; a < 16; a++) err = fmax(err, fabs(lam16[a] - (a < 6 ? 2.0 : 6.0)) / (a < 6 ? 2.0 : 6.0));
    if (level == 3) check_pairs(m, 16, lam16, X, 1e-8);
    free(X);
    dt2_mesh_free(&m);
    return err;
}

static void test_sphere_spectrum(void **state)
{
    (void)state;
    double lam[3][16], err[3];
    for (int L = 2; L <= 4; L++) err[L - 2] = sphere_error(L, lam[L - 2]);
    print_message("sphere spectrum: max relative error of l(l+1), l = 1, 2: %.3e (162 v), %.3e (642 v), %.3e (2562 v)\n",
                  err[0], err[1], err[2]);
    /* multiplicities: a gap after the 6th eigenvalue (l = 1 -> 2) */
    for (int L = 0; L < 3; L++) assert_true(lam[L][6] > 2.0 * lam[L][5]);
    assert_true(err[1] < 0.01);                                /* stated level: 1 % at 642 vertices */
    assert_true(err[2] < 0.0025);                              /* 0.25 % at 2562 vertices */
    assert_true(err[2] < err[1] / 3.0 && err[1] < err[0] / 3.0);  /* O(h^2): ~4x per level */
}

static void test_genus_torus_of_revolution(void **state)
{
    (void)state;
    dt2_mesh *m = torus(30, 12, 0, 0, 0);
    double lam[4], *X = malloc(4 * m->ne * sizeof(double));
    assert_int_equal(dt2_hodge1_eigs(m, 4, NULL, lam, X, NULL), DT2_OK);
    assert_true(fabs(lam[0]) < 1e-9 * lam[2] && fabs(lam[1]) < 1e-9 * lam[2] && lam[2] > 0.05);
    free(X);
    dt2_mesh_free(&m);
}

static void test_bad_args(void **state)
{
    (void)state;
    dt2_mesh *m = tu_mesh_icosphere(1, 0.0, 1);
    double lam[4], *X = malloc(4 * m->ne * sizeof(double));
    dt2_hodge_opts o;
    assert_int_equal(dt2_hodge1_eigs(m, 0, NULL, lam, X, NULL), DT2_ERR_ARG);
    assert_int_equal(dt2_hodge1_eigs(m, m->ne, NULL, lam, X, NULL), DT2_ERR_ARG);
    assert_int_equal(dt2_hodge1_eigs(NULL, 2, NULL, lam, X, NULL), DT2_ERR_ARG);
    dt2_hodge_opts_default(&o);
    o.shift = 1.0;
    assert_int_equal(dt2_hodge1_eigs(m, 2, &o, lam, X, NULL), DT2_ERR_ARG);
    assert_true(strstr(dt2_last_error(), "negative") != NULL);
    dt2_hodge_opts_default(&o);
    o.maxit = 1;                                   /* cannot converge: a clear error, no hang */
    o.tol = 1e-15;
    int st = dt2_hodge1_eigs(m, 4, &o, lam, X, NULL);
    assert_true(st == DT2_OK || st == DT2_ERR_NUMERIC);
    if (st != DT2_OK) assert_true(strstr(dt2_last_error(), "ARPACK") != NULL);
    free(X);
    dt2_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_torus),
        cmocka_unit_test(test_sphere_spectrum),
        cmocka_unit_test(test_genus_torus_of_revolution),
        cmocka_unit_test(test_bad_args),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
